# The controllers Hion is compared with (paper Table 1): SLMPC, PINC and ideal NMPC.
add_library(hion_baselines INTERFACE)
add_library(hion::baselines ALIAS hion_baselines)
target_include_directories(hion_baselines INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hion_baselines INTERFACE hion::runtime hion::ocp)
include(${CMAKE_CURRENT_SOURCE_DIR}/pinc.cmake OPTIONAL)
