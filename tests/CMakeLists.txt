if(NOT HION_WITH_CERES)
  message(FATAL_ERROR "the tests use ceres::Jet as an oracle: configure with -DHION_WITH_CERES=ON "
                      "or -DHION_BUILD_TESTS=OFF")
endif()
find_package(GTest REQUIRED)
include(GoogleTest)

# One folder per library of docs/architecture.md (tests/README.md); what several share is in
# support/, the input files in data/.
set(HION_TEST_SUPPORT_DIR ${CMAKE_CURRENT_SOURCE_DIR}/support)
set(HION_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# One executable per area, from <name>.cpp in the calling folder; every test is registered with
# CTest.
function(hion_add_test name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${HION_TEST_SUPPORT_DIR})
  target_link_libraries(${name} PRIVATE hion::runtime GTest::gtest_main ${ARGN})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(runtime)
add_subdirectory(model)
add_subdirectory(ocp)
add_subdirectory(trainer)
add_subdirectory(checks)

# Firmware: cross sub-builds for Cortex-M4F/M7 run under QEMU (toolchains/README.md).
if(HION_BUILD_FIRMWARE_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/toolchains/tests ${CMAKE_CURRENT_BINARY_DIR}/toolchain-tests)
  add_subdirectory(${PROJECT_SOURCE_DIR}/examples/firmware-smoke ${CMAKE_CURRENT_BINARY_DIR}/firmware-smoke)
endif()

# Code generator (codegen/, docs/codegen.md): generated headers against the template model.
add_subdirectory(codegen)

add_subdirectory(baselines)
add_subdirectory(sim)
add_subdirectory(experiments)
add_subdirectory(tools)

# Inputs the tools must reject cleanly, at the command line (issue #6; tests/rejected/, the table
# docs/rejected-inputs.md): one test per case (label `rejected`), training that diverges, and
# training killed with SIGKILL and resumed to the same bytes.
add_subdirectory(rejected)

# The library layering of docs/architecture.md: every include and every internal:: name used by
# a library is its own or one of a library below it (tests/architecture/check_layers.py).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME architecture_layers
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.py
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(architecture_layers PROPERTIES LABELS architecture)
else()
  message(STATUS "python3 not found: architecture_layers is not registered")
endif()
