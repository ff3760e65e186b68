# Hion — tests of the Cortex-M infrastructure itself (startup code, linker scripts, runner).
# A cross project (configured with a toolchain file) when top level; in the host build
# (tests/CMakeLists.txt) it registers the CTest fixtures that cross-build it and run each
# program under QEMU for m4f and m7.
# What each program must print and return (both roles use it).
set(basics_expect EXIT_CODE 42 OUTPUT_REGEX "counter: 40 instructions per tick")
set(overflow_expect EXIT_CODE 99 OUTPUT_REGEX "MemManage fault.*stack overflow")
set(tick_expect OUTPUT_REGEX "100 ticks of 1 ms" TIMEOUT 30)

if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.20)
  project(hion_toolchain_tests C CXX)
  include(../HionFirmware.cmake)
  hion_firmware_project("the cross build of the toolchain's own tests")
  set(strict -Wall -Wextra -Werror)
  hion_add_firmware(fw_basics SOURCES basics.cpp COMPILE_OPTIONS ${strict} PRINTF_FLOAT
                    ${basics_expect})
  hion_add_firmware(fw_overflow SOURCES overflow.c COMPILE_OPTIONS ${strict} STACK_SIZE 4096
                    ${overflow_expect})
  hion_add_firmware(fw_tick SOURCES tick.c COMPILE_OPTIONS ${strict} ${tick_expect})
else()
  include(${PROJECT_SOURCE_DIR}/toolchains/HionFirmware.cmake)
  hion_add_cross_build(toolchain_tests SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  # .data/.bss/static constructors, FPU, printf of floats, exit code 42 reaching the host, and
  # the SysTick counter = instructions x 1/40 under -icount shift=0.
  hion_add_firmware_test(firmware_basics BUILD toolchain_tests FIRMWARE fw_basics ${basics_expect})
  # Stack overflow into the MPU guard: the fault handler reports it and exits 99.
  hion_add_firmware_test(firmware_stack_overflow BUILD toolchain_tests FIRMWARE fw_overflow
                         ${overflow_expect})
  # A 1 kHz SysTick interrupt and WFI (a firmware loop's tick): 100 ticks, quickly with
  # -icount sleep=off.
  hion_add_firmware_test(firmware_tick BUILD toolchain_tests FIRMWARE fw_tick ${tick_expect})
endif()
