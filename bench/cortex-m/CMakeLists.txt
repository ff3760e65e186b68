# Hion — Cortex-M benchmark (issue #7): the vdp-compare controller on Cortex-M4F and Cortex-M7
# under QEMU, as the generated float header (hion_add_controller, what examples/firmware links)
# and as the template runtime in float. bench.cpp times HION_BENCH_EVALUATIONS evaluations with
# the SysTick counter (hion_target.h) and prints `key value` lines; run.sh builds every image at
# -O3 / -O2 / -Os for both cores, runs them and prints the table of bench/README.md.
#
# Two roles, like examples/firmware-smoke:
#  - cross build (a project of its own; what run.sh configures), with a host hion-codegen:
#      cmake -S bench/cortex-m -B build-bench-m4f -G Ninja \
#            -DCMAKE_TOOLCHAIN_FILE=$PWD/toolchains/arm-cortex-m4f.cmake \
#            -DHION_CODEGEN_EXECUTABLE=$PWD/build/codegen/hion-codegen [-DCMAKE_BUILD_TYPE=O2]
#      cmake --build build-bench-m4f && toolchains/qemu-run.sh build-bench-m4f/bench_generated_tick.elf
#    Build types: Release (-O3, the default), O2 (-O2, defined here), MinSizeRel (-Os).
#  - inside the host build (bench/CMakeLists.txt adds it), with -DHION_BENCH_CORTEX_M_TESTS=ON:
#    the same source as host programs, and the cross sub-build as CTest fixtures (label
#    firmware) whose outputs are compared with the host's (the benchmark evaluates what the
#    host evaluates, to 1e-4).
#
# Images, one per variant (VARIANTS below): what each evaluation computes
#   none             the harness alone (an empty evaluation): the baseline of the size differences
#   generated_tick   generated header, K = 2, no co-state: x_h, u_h (what a controller needs per tick)
#   generated_full   generated header, --derivatives 3 --costate: + x_h''', u_h', lambda_h
#   template_tick    hion::TMano<VanDerPol> in float, Evaluate<2, false>
#   template_full    hion::TMano<VanDerPol> in float, Evaluate<3, true>
set(HION_BENCH_VARIANTS none generated_tick generated_full template_tick template_full)

if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.20)
  # A build type for -O2 (CMake has none: Release is -O3, RelWithDebInfo adds -g). Before
  # project(), which would otherwise create these cache entries empty for a custom build type.
  foreach(lang C CXX)
    if(NOT CMAKE_${lang}_FLAGS_O2)
      set(CMAKE_${lang}_FLAGS_O2 "-O2 -DNDEBUG" CACHE STRING "${lang} flags of the O2 build type" FORCE)
    endif()
  endforeach()
  project(hion_bench_cortex_m C CXX)
  include(../../toolchains/HionFirmware.cmake)
  hion_firmware_project("the cross build of the Cortex-M benchmark (build types: Release -O3, O2, MinSizeRel -Os)")
  if(NOT HION_CODEGEN_EXECUTABLE OR NOT EXISTS "${HION_CODEGEN_EXECUTABLE}")
    message(FATAL_ERROR "HION_CODEGEN_EXECUTABLE must name a host hion-codegen "
      "(e.g. -DHION_CODEGEN_EXECUTABLE=<host build>/codegen/hion-codegen)")
  endif()
  set(HION_BENCH_EVALUATIONS 1000 CACHE STRING "Evaluations timed per variant")
  set(HION_BENCH_WEIGHTS "${CMAKE_CURRENT_SOURCE_DIR}/../../weights/vdp-compare.json" CACHE FILEPATH
      "Weights file of the benchmarked controller (van_der_pol, width 20, depth 2, 1 block)")
  include(../../codegen/HionCodegen.cmake)
  hion_firmware_import_runtime()

  # Generated controllers: the tick variant exactly as examples/firmware generates it.
  hion_add_controller(bench_tick WEIGHTS "${HION_BENCH_WEIGHTS}" SCALAR float NAMESPACE bench_tick)
  hion_add_controller(bench_full WEIGHTS "${HION_BENCH_WEIGHTS}" SCALAR float NAMESPACE bench_full
                      DERIVATIVES 3 COSTATE)
  # No TARGET_FORM: the form follows this cross build's flags (-mcpu=cortex-m*), as in a user's
  # firmware project; it must come out as the Cortex-M form.
  foreach(controller bench_tick bench_full)
    get_target_property(form ${controller} HION_CONTROLLER_TARGET_FORM)
    if(NOT form STREQUAL "cortex-m")
      message(FATAL_ERROR "hion_add_controller(${controller}) chose the ${form} form in a Cortex-M "
        "build (CMAKE_SYSTEM_PROCESSOR ${CMAKE_SYSTEM_PROCESSOR}, CMAKE_CXX_FLAGS ${CMAKE_CXX_FLAGS})")
    endif()
  endforeach()
  foreach(variant IN LISTS HION_BENCH_VARIANTS)
    string(TOUPPER "${variant}" upper)
    set(libs)
    if(variant MATCHES "tick$")
      set(libs bench_tick)  # template_tick reads its weights from the header's arrays
    elseif(variant MATCHES "full$")
      set(libs bench_full)
    endif()
    if(variant MATCHES "^template")
      list(APPEND libs hion::runtime)
    endif()
    hion_add_firmware(bench_${variant} SOURCES bench.cpp LINK_LIBRARIES ${libs}
                      COMPILE_DEFINITIONS HION_BENCH_${upper}=1
                                          HION_BENCH_EVALUATIONS=${HION_BENCH_EVALUATIONS}
                      COMPILE_OPTIONS -Wall -Wextra -Werror -Wdouble-promotion
                      TIMEOUT 300)
  endforeach()
else()
  # Host side: nothing is built by default. With -DHION_BENCH_CORTEX_M_TESTS=ON (and the tests),
  # CTest cross-builds this folder for both cores (hion_add_cross_build: firmware_build_
  # bench_cortex_m_<core>, also the targets firmware-bench_cortex_m-<core>) and runs every image
  # against the same source built for the host (bench_cortex_m_<variant>_<core>, label firmware):
  # the benchmark evaluates what the host evaluates. The measurements themselves: run.sh.
  option(HION_BENCH_CORTEX_M_TESTS
         "Test the Cortex-M benchmark's images against the host (two more cross builds)" OFF)
  if(HION_BENCH_CORTEX_M_TESTS AND HION_BUILD_TESTS AND HION_BUILD_FIRMWARE_TESTS
     AND TARGET hion::codegen)
    include(${PROJECT_SOURCE_DIR}/toolchains/HionFirmware.cmake)
    set(_weights ${PROJECT_SOURCE_DIR}/weights/vdp-compare.json)
    # The form the images run (and template_tick reads its row-major weights), on the host too.
    hion_add_controller(bench_cortex_m_tick WEIGHTS ${_weights} SCALAR float NAMESPACE bench_tick
                        HEADER bench_tick.hpp TARGET_FORM cortex-m)
    hion_add_controller(bench_cortex_m_full WEIGHTS ${_weights} SCALAR float NAMESPACE bench_full
                        HEADER bench_full.hpp DERIVATIVES 3 COSTATE TARGET_FORM cortex-m)
    set(_evaluations 50)
    foreach(variant IN LISTS HION_BENCH_VARIANTS)
      string(TOUPPER "${variant}" upper)
      set(libs hion::target_headers)
      if(variant MATCHES "tick$")
        list(APPEND libs bench_cortex_m_tick)
      elseif(variant MATCHES "full$")
        list(APPEND libs bench_cortex_m_full)
      endif()
      if(variant MATCHES "^template")
        list(APPEND libs hion::runtime)
      endif()
      add_executable(hion-bench-cortex-m-host-${variant} bench.cpp)
      target_link_libraries(hion-bench-cortex-m-host-${variant} PRIVATE ${libs})
      target_compile_definitions(hion-bench-cortex-m-host-${variant} PRIVATE
        HION_BENCH_${upper}=1 HION_BENCH_EVALUATIONS=${_evaluations})
      target_compile_options(hion-bench-cortex-m-host-${variant} PRIVATE -Wall -Wextra -Werror)
    endforeach()
    hion_add_cross_build(bench_cortex_m SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
      CMAKE_ARGS -DHION_CODEGEN_EXECUTABLE=$<TARGET_FILE:hion::codegen>
                 -DHION_BENCH_EVALUATIONS=${_evaluations})
    foreach(t IN ITEMS m4f m7)
      if(TARGET firmware-bench_cortex_m-${t})
        add_dependencies(firmware-bench_cortex_m-${t} hion-codegen)
      endif()
    endforeach()
    # Host and target differ in the last bits (expf in the template, FMA contraction on the
    # target), hence the absolute tolerance besides the relative one.
    foreach(variant IN LISTS HION_BENCH_VARIANTS)
      hion_add_firmware_test(bench_cortex_m_${variant} BUILD bench_cortex_m
                             FIRMWARE bench_${variant}
                             HOST_COMMAND hion-bench-cortex-m-host-${variant} RTOL 1e-4 ATOL 1e-5)
    endforeach()
  endif()
endif()
