# Hion firmware example: the comparison scenario as a firmware loop (main.cpp), with the
# generated float controller for weights/vdp-compare.json (or HION_FIRMWARE_WEIGHTS), and the
# same loop with the bounded weights/vdp-compare-u20.json (the "bounded" programs and tests).
#
# Two roles, like examples/firmware-smoke:
#  - cross build (a project of its own), given the generated header's folder:
#      cmake -S examples/firmware -B <dir> -G Ninja \
#            -DCMAKE_TOOLCHAIN_FILE=$PWD/toolchains/arm-cortex-m4f.cmake \
#            -DHION_CONTROLLER_INCLUDE_DIR=<host build>/examples/firmware/hion_generated/vdp_compare_controller_cortex_m
#      cmake --build <dir> && toolchains/qemu-run.sh <dir>/hion_firmware_500.elf
#  - inside the host build: generates the header twice (hion_add_controller): in the host form
#    for the host program hion-firmware-host, in the cortex-m form for the cross build; and
#    registers CTest fixtures that cross-build this folder for m4f and m7, run it under QEMU and
#    compare its trajectory with the host's (1e-4 relative).
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.20)
  project(hion_firmware C CXX)
  include(../../toolchains/HionFirmware.cmake)
  hion_firmware_project("the cross build of the firmware example")
  if(NOT HION_CONTROLLER_INCLUDE_DIR OR NOT EXISTS "${HION_CONTROLLER_INCLUDE_DIR}/vdp_compare_controller.hpp")
    message(FATAL_ERROR "HION_CONTROLLER_INCLUDE_DIR must name the folder of the generated "
      "vdp_compare_controller.hpp (hion-codegen weights/vdp-compare.json --scalar float "
      "--namespace vdp_compare --target cortex-m -o DIR/vdp_compare_controller.hpp)")
  endif()
  hion_firmware_import_runtime()
  foreach(period 500 2500)
    hion_add_firmware(hion_firmware_${period} SOURCES main.cpp LINK_LIBRARIES hion::runtime
                      INCLUDE_DIRECTORIES ${HION_CONTROLLER_INCLUDE_DIR}
                      COMPILE_DEFINITIONS HION_SAMPLE_TICKS=${period}
                      COMPILE_OPTIONS -Wall -Wextra -Werror PRINTF_FLOAT TIMEOUT 300)
  endforeach()
else()
  include(${PROJECT_SOURCE_DIR}/toolchains/HionFirmware.cmake)
  # Any Van der Pol controller with one reference runs in this loop (the README's quick start
  # puts its own here); the tests' expectations are those of the default.
  set(HION_FIRMWARE_WEIGHTS "${PROJECT_SOURCE_DIR}/weights/vdp-compare.json" CACHE FILEPATH
      "weights of the firmware example's controller (van_der_pol, one reference)")
  hion_add_controller(vdp_compare_controller WEIGHTS ${HION_FIRMWARE_WEIGHTS}
                      SCALAR float NAMESPACE vdp_compare)
  # The same controller for the Cortex-M images, which the cross build includes: generated here
  # (the cross build has no generator), built with everything else.
  hion_add_controller(vdp_compare_controller_cortex_m
                      WEIGHTS ${HION_FIRMWARE_WEIGHTS} SCALAR float
                      NAMESPACE vdp_compare HEADER vdp_compare_controller.hpp TARGET_FORM cortex-m)
  add_custom_target(vdp_compare_controller_cortex_m_header ALL)
  add_dependencies(vdp_compare_controller_cortex_m_header vdp_compare_controller_cortex_m_generate)
  # The bounded comparison controller (|u| <= 20 in its header, which RecedingController takes
  # as its limits) in the same loop: the Cortex-M runs of issue #16.
  hion_add_controller(vdp_compare_u20_firmware_controller
                      WEIGHTS ${PROJECT_SOURCE_DIR}/weights/vdp-compare-u20.json SCALAR float
                      NAMESPACE vdp_compare HEADER vdp_compare_controller.hpp)
  hion_add_controller(vdp_compare_u20_controller_cortex_m
                      WEIGHTS ${PROJECT_SOURCE_DIR}/weights/vdp-compare-u20.json SCALAR float
                      NAMESPACE vdp_compare HEADER vdp_compare_controller.hpp TARGET_FORM cortex-m)
  add_dependencies(vdp_compare_controller_cortex_m_header vdp_compare_u20_controller_cortex_m_generate)
  foreach(period 500 2500)
    foreach(variant "" bounded-)
      set(_exe hion-firmware-host-${variant}${period})
      add_executable(${_exe} main.cpp)
      if(variant STREQUAL "")
        set(_controller vdp_compare_controller)
      else()
        set(_controller vdp_compare_u20_firmware_controller)
      endif()
      target_link_libraries(${_exe} PRIVATE hion::runtime hion::target_headers ${_controller}
                            hion::cli)
      target_compile_definitions(${_exe} PRIVATE HION_SAMPLE_TICKS=${period}
                                 HION_PROGRAM_NAME="${_exe}")
      target_compile_options(${_exe} PRIVATE -Wall -Wextra -Werror)
    endforeach()
  endforeach()
  if(HION_BUILD_TESTS AND HION_BUILD_FIRMWARE_TESTS)
    foreach(period 500 2500)
      add_test(NAME firmware_loop_host_${period} COMMAND hion-firmware-host-${period})
      add_test(NAME firmware_loop_host_bounded_${period} COMMAND hion-firmware-host-bounded-${period})
    endforeach()
    hion_add_cross_build(control_loop SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
      CMAKE_ARGS -DHION_CONTROLLER_INCLUDE_DIR=${CMAKE_CURRENT_BINARY_DIR}/hion_generated/vdp_compare_controller_cortex_m)
    hion_add_cross_build(control_loop_bounded SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
      CMAKE_ARGS -DHION_CONTROLLER_INCLUDE_DIR=${CMAKE_CURRENT_BINARY_DIR}/hion_generated/vdp_compare_u20_controller_cortex_m)
    foreach(t m4f m7)
      if(TARGET firmware-control_loop-${t})
        add_dependencies(firmware-control_loop-${t} vdp_compare_controller_cortex_m_generate)
        add_dependencies(firmware-control_loop_bounded-${t} vdp_compare_u20_controller_cortex_m_generate)
      endif()
    endforeach()
    # Host and target round differently (the target fuses multiply-adds; float throughout). The
    # states agree to 4e-6 (measured); the command right after an observation — the steepest part
    # of a plan, |u| up to 334 within the first millisecond — to 6.5e-4, 2e-6 of the largest
    # command. Hence an absolute 1e-3 besides the relative 1e-4 (one tolerance for all columns).
    foreach(period 500 2500)
      hion_add_firmware_test(firmware_loop_${period} BUILD control_loop
                             FIRMWARE hion_firmware_${period}
                             HOST_COMMAND hion-firmware-host-${period} RTOL 1e-4 ATOL 1e-3
                             TIMEOUT 300)
      hion_add_firmware_test(firmware_loop_bounded_${period} BUILD control_loop_bounded
                             FIRMWARE hion_firmware_${period}
                             HOST_COMMAND hion-firmware-host-bounded-${period} RTOL 1e-4 ATOL 1e-3
                             TIMEOUT 300)
    endforeach()
  endif()
endif()
