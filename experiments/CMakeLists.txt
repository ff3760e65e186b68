# hion::experiments — scenario files, the controller kinds a scenario may name (Hion and the
# baselines), the runner behind hion-sim and its outputs (docs/experiments.md).
add_library(hion_experiments STATIC src/scenario.cpp src/experiment.cpp)
add_library(hion::experiments ALIAS hion_experiments)
target_include_directories(hion_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hion_experiments PUBLIC hion::sim hion::model hion::baselines hion::pinc
                                              hion::trainer)
target_compile_options(hion_experiments PRIVATE -Wall -Wextra)

add_executable(hion-sim tools/hion_sim.cpp)
target_link_libraries(hion-sim PRIVATE hion::experiments hion::cli)
target_compile_options(hion-sim PRIVATE -Wall -Wextra)
# --plot runs plot.py of the source tree it was built from, or the install's share/hion/plot.py;
# a scenario's relative paths are tried in that tree last (hion/model/shipped_files.h).
hion_record_locations(hion-sim)

install(TARGETS hion-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS ${PROJECT_SOURCE_DIR}/examples/experiments/plot.py
                 ${PROJECT_SOURCE_DIR}/examples/experiments/plot.sh
                 ${PROJECT_SOURCE_DIR}/examples/experiments/atomic_write.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/hion)
