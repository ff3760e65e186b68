# Host-side closed-loop simulation ("hardware in the loop" on the host) and the hion-sim tool.
add_library(hion_sim INTERFACE)
add_library(hion::sim ALIAS hion_sim)
target_include_directories(hion_sim INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hion_sim INTERFACE hion::runtime)

# Scenario files, the controller kinds and the runner behind hion-sim (docs/experiments.md).
# They need the trainer (weights files, the direct-transcription optimum), hence Ceres.
if(TARGET hion::trainer)
  add_library(hion_sim_scenarios STATIC src/scenario.cpp src/experiment.cpp)
  add_library(hion::sim_scenarios ALIAS hion_sim_scenarios)
  target_link_libraries(hion_sim_scenarios PUBLIC hion::sim hion::trainer hion::baselines hion::pinc)
  target_compile_options(hion_sim_scenarios PRIVATE -Wall -Wextra)

  add_executable(hion-sim tools/hion_sim.cpp)
  target_link_libraries(hion-sim PRIVATE hion::sim_scenarios hion::cli)
  target_compile_definitions(hion-sim PRIVATE HION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(hion-sim PRIVATE -Wall -Wextra)
endif()
