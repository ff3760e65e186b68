# hion::sim — host-side closed-loop simulation ("hardware in the loop" on the host): the plant
# integrated finely with the controller at the firmware tick, fault injection, the type-erased
# controller. Header-only, on the runtime alone.
add_library(hion_sim INTERFACE)
add_library(hion::sim ALIAS hion_sim)
target_include_directories(hion_sim INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hion_sim INTERFACE hion::runtime)
