# Hion — firmware smoke test: the runtime evaluated in float on Cortex-M4F/M7 under QEMU and on
# the host, outputs compared (see smoke.cpp and toolchains/README.md).
#
# Two roles:
#  - cross build (a project of its own):
#      cmake -S examples/firmware-smoke -B build-smoke-m4f -G Ninja \
#            -DCMAKE_TOOLCHAIN_FILE=$PWD/toolchains/arm-cortex-m4f.cmake
#      cmake --build build-smoke-m4f && ctest --test-dir build-smoke-m4f
#  - inside the host build (tests/CMakeLists.txt adds it): the host program firmware_smoke_host
#    and the CTest fixtures that cross-build this directory for m4f and m7 and compare.
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.20)
  project(hion_firmware_smoke C CXX)
  include(../../toolchains/HionFirmware.cmake)
  hion_firmware_project("the cross build of the smoke test (the host side is part of the Hion build)")
  hion_firmware_import_runtime()
  hion_add_firmware(firmware_smoke SOURCES smoke.cpp LINK_LIBRARIES hion::runtime
                    COMPILE_OPTIONS -Wall -Wextra -Werror)
else()
  include(${PROJECT_SOURCE_DIR}/toolchains/HionFirmware.cmake)
  add_executable(firmware_smoke_host smoke.cpp)
  target_link_libraries(firmware_smoke_host PRIVATE hion::runtime hion::target_headers)
  target_compile_options(firmware_smoke_host PRIVATE -Wall -Wextra -Werror)
  hion_add_cross_build(smoke SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  hion_add_firmware_test(firmware_smoke BUILD smoke FIRMWARE firmware_smoke
                         HOST_COMMAND firmware_smoke_host RTOL 1e-4 ATOL 1e-6)
endif()
