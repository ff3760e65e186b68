# A consumer's Cortex-M firmware built against an installed Hion alone: the installed toolchain
# file and HionFirmware.cmake, the runtime and hion_add_controller() from find_package(hion)
# (the installed host hion-codegen writes the cortex-m form). Built and run under QEMU by
# tests/codegen/consumer_test.cmake (MODE=package), with
#   -DCMAKE_TOOLCHAIN_FILE=<prefix>/share/hion/toolchains/arm-cortex-m4f.cmake
#   -DHION_PREFIX=<prefix> -DWEIGHTS=<file.json> -DCONSUMER_MAIN=<consumer/main.cpp>
cmake_minimum_required(VERSION 3.25)
project(hion_consumer_firmware C CXX)
include(${HION_PREFIX}/share/hion/toolchains/HionFirmware.cmake)
hion_firmware_project("a consumer's firmware against an installed Hion")
hion_firmware_import_runtime()
hion_add_controller(plant_controller WEIGHTS ${WEIGHTS} SCALAR float NAMESPACE consumer::plant)
hion_add_controller(plant_planner WEIGHTS ${WEIGHTS} DERIVATIVES 3 COSTATE)
hion_add_firmware(consumer_firmware SOURCES ${CONSUMER_MAIN} PRINTF_FLOAT
                  LINK_LIBRARIES plant_controller plant_planner hion::runtime
                  OUTPUT_REGEX "u=[-0-9.e]+ jerk=")
