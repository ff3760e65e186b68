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

install(TARGETS hion-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# hion-sim --plot finds it as share/hion/plot.sh above the installed executable.
install(PROGRAMS ${PROJECT_SOURCE_DIR}/examples/experiments/plot.sh
                 ${PROJECT_SOURCE_DIR}/examples/experiments/labels.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/hion)
