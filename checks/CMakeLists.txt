# hion::system_checks (checks/): the checks every system gets, a GoogleTest typed test suite
# (include/hion/checks/system_checks.h). Header-only; whoever instantiates it links GoogleTest:
# tests/checks/ for the shipped systems, hion_add_system() for a project's own.
add_library(hion_system_checks INTERFACE)
add_library(hion::system_checks ALIAS hion_system_checks)
target_include_directories(hion_system_checks INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hion_system_checks INTERFACE hion::trainer)
