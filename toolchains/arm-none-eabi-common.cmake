# Hion — shared part of the Cortex-M toolchain files (arm-cortex-m4f.cmake, arm-cortex-m7.cmake).
#
# The including file sets, before include():
#   HION_CPU_FLAGS      -mcpu/-mfpu/-mfloat-abi flags of the core
#   HION_FIRMWARE_TARGET  short target name: m4f | m7
#   HION_QEMU_MACHINE     QEMU machine that emulates a board with this core (qemu-system-arm -M)
#   HION_LINKER_SCRIPT    default linker script for that machine
#
# What it sets up: arm-none-eabi-gcc/g++ (from PATH, or from HION_ARM_TOOLCHAIN_PREFIX), newlib
# nano with semihosting (rdimon), section garbage collection, C++ without exceptions and RTTI.
# Startup code and linker script are added per executable by hion_add_firmware()
# (HionFirmware.cmake), so that plain libraries and try_compile() need neither.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

# try_compile() builds a static library: a bare-metal executable cannot link without startup
# code and a linker script.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
# Make the variables below visible inside try_compile() projects, which re-read this file.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES HION_ARM_TOOLCHAIN_PREFIX)

set(HION_TOOLCHAIN_DIR "${CMAKE_CURRENT_LIST_DIR}")

# HION_ARM_TOOLCHAIN_PREFIX: e.g. /opt/gcc-arm-none-eabi/bin/arm-none-eabi- ; default: from PATH.
if(NOT DEFINED HION_ARM_TOOLCHAIN_PREFIX)
  if(DEFINED ENV{HION_ARM_TOOLCHAIN_PREFIX})
    set(HION_ARM_TOOLCHAIN_PREFIX "$ENV{HION_ARM_TOOLCHAIN_PREFIX}")
  else()
    set(HION_ARM_TOOLCHAIN_PREFIX "arm-none-eabi-")
  endif()
endif()
set(CMAKE_C_COMPILER "${HION_ARM_TOOLCHAIN_PREFIX}gcc")
set(CMAKE_CXX_COMPILER "${HION_ARM_TOOLCHAIN_PREFIX}g++")
set(CMAKE_ASM_COMPILER "${HION_ARM_TOOLCHAIN_PREFIX}gcc")
find_program(CMAKE_OBJCOPY "${HION_ARM_TOOLCHAIN_PREFIX}objcopy")
find_program(CMAKE_OBJDUMP "${HION_ARM_TOOLCHAIN_PREFIX}objdump")
find_program(CMAKE_SIZE "${HION_ARM_TOOLCHAIN_PREFIX}size")
set(CMAKE_EXECUTABLE_SUFFIX_C ".elf")
set(CMAKE_EXECUTABLE_SUFFIX_CXX ".elf")
set(CMAKE_EXECUTABLE_SUFFIX_ASM ".elf")

# -ffunction-sections/-fdata-sections + --gc-sections drop everything unreferenced.
set(_hion_common "${HION_CPU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_C_FLAGS_INIT "${_hion_common}")
set(CMAKE_ASM_FLAGS_INIT "${_hion_common}")
# No exceptions, no RTTI; single-threaded, so function-local statics need no guard.
set(CMAKE_CXX_FLAGS_INIT "${_hion_common} -fno-exceptions -fno-rtti -fno-threadsafe-statics")
# newlib-nano + librdimon (semihosting syscalls). Our own startup code replaces crt0
# (-nostartfiles); it provides _init/_fini for __libc_init_array.
set(CMAKE_EXE_LINKER_FLAGS_INIT
    "${HION_CPU_FLAGS} --specs=nano.specs --specs=rdimon.specs -nostartfiles -Wl,--gc-sections")

# Look for libraries and headers of the target only in the target's prefix; programs on the host.
# Header-only host packages (Eigen) are found by HionFirmware.cmake with NO_CMAKE_FIND_ROOT_PATH.
get_filename_component(_hion_gcc_path "${CMAKE_C_COMPILER}" PROGRAM)
if(_hion_gcc_path)
  get_filename_component(_hion_gcc_bin "${_hion_gcc_path}" DIRECTORY)
  get_filename_component(_hion_prefix "${_hion_gcc_bin}/.." ABSOLUTE)
  set(CMAKE_FIND_ROOT_PATH "${_hion_prefix}/arm-none-eabi" "${_hion_prefix}/lib/arm-none-eabi")
endif()
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
