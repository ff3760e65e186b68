# Host-side closed-loop simulation ("hardware in the loop" on the host) and the hion-sim tool.
add_library(hion_sim INTERFACE)
add_library(hion::sim ALIAS hion_sim)
target_include_directories(hion_sim INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hion_sim INTERFACE hion::runtime)
