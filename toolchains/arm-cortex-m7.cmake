# Hion — CMake toolchain file: Arm Cortex-M7 with the double-precision FPU (FPv5-D16), hard-float
# ABI, newlib-nano with semihosting. Emulated by QEMU's mps2-an500 board.
#
#   cmake -S <firmware project> -B build-m7 -DCMAKE_TOOLCHAIN_FILE=<hion>/toolchains/arm-cortex-m7.cmake
set(HION_FIRMWARE_TARGET m7)
set(HION_CPU_FLAGS "-mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-d16")
set(HION_QEMU_MACHINE mps2-an500)
set(HION_LINKER_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/cortex-m/mps2-an500.ld")
include("${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake")
