# Hion — CMake toolchain file: Arm Cortex-M4F (single-precision FPU), hard-float ABI, newlib-nano
# with semihosting. Emulated by QEMU's mps2-an386 board.
#
#   cmake -S <firmware project> -B build-m4f -DCMAKE_TOOLCHAIN_FILE=<hion>/toolchains/arm-cortex-m4f.cmake
#
# Only `float` has hardware support on this core; `double` arithmetic is software-emulated.
set(HION_FIRMWARE_TARGET m4f)
set(HION_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
set(HION_QEMU_MACHINE mps2-an386)
set(HION_LINKER_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/cortex-m/mps2-an386.ld")
include("${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake")
