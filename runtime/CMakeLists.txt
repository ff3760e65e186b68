# hion::runtime — header-only, heap-free, exception-free inference runtime.
add_library(hion_runtime INTERFACE)
add_library(hion::runtime ALIAS hion_runtime)
set_target_properties(hion_runtime PROPERTIES EXPORT_NAME runtime)
target_include_directories(hion_runtime INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hion_runtime INTERFACE Eigen3::Eigen)
target_compile_features(hion_runtime INTERFACE cxx_std_17)

install(TARGETS hion_runtime EXPORT hionTargets)
install(DIRECTORY include/hion DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
