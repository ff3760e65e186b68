if(NOT HION_WITH_CERES)
  message(FATAL_ERROR "the tests use ceres::Jet as an oracle: configure with -DHION_WITH_CERES=ON "
                      "or -DHION_BUILD_TESTS=OFF")
endif()
find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per area; every test is registered with CTest.
function(hion_add_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE hion::runtime GTest::gtest_main ${ARGN})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

hion_add_test(taylor_test Ceres::ceres)
hion_add_test(tmano_test Ceres::ceres)
hion_add_test(mlp_test Ceres::ceres)
hion_add_test(hamiltonian_test hion::ocp)
hion_add_test(receding_controller_test)
hion_add_test(rk4_test)
hion_add_test(pmp_cost_test hion::trainer)
hion_add_test(direct_transcription_test hion::ocp)
hion_add_test(json_io_test hion::model GTest::gmock)
hion_add_test(trainer_test hion::trainer)
hion_add_test(schedule_test hion::trainer)
hion_add_test(evaluation_test hion::trainer)
add_test(NAME hion_train_cli_same_bytes
         COMMAND ${CMAKE_COMMAND} -DTRAIN=$<TARGET_FILE:hion-train>
                 -DEVALUATE=$<TARGET_FILE:hion-evaluate>
                 -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-double-integrator.config.json
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_train_twice
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_train_twice.cmake)
hion_add_test(shipped_weights_test hion::trainer)
hion_add_test(hil_test hion::model)
target_link_libraries(hil_test PRIVATE hion::sim)
hion_add_controller(hil_vdp_compare_controller WEIGHTS ${PROJECT_SOURCE_DIR}/weights/vdp-compare.json
                    SCALAR float NAMESPACE vdp_compare HEADER vdp_compare_controller.hpp)
target_link_libraries(hil_test PRIVATE hil_vdp_compare_controller)
foreach(t hil_test shipped_weights_test)
  target_compile_definitions(${t} PRIVATE HION_WEIGHTS_DIR="${PROJECT_SOURCE_DIR}/weights")
endforeach()
# RecedingController under adversarial input (issue #14): template and generated planners.
hion_add_test(controller_adversarial_test hion::model)
foreach(_scalar float double)
  hion_add_controller(adversarial_vdp_${_scalar} WEIGHTS ${PROJECT_SOURCE_DIR}/weights/vdp-compare.json
                      SCALAR ${_scalar})
  target_link_libraries(controller_adversarial_test PRIVATE adversarial_vdp_${_scalar})
endforeach()
target_compile_definitions(controller_adversarial_test PRIVATE
                           HION_WEIGHTS_DIR="${PROJECT_SOURCE_DIR}/weights")
hion_add_test(no_heap_test hion::ocp)
# The benchmarks' FLOP counter (header-only; bench/ itself is not built by default).
hion_add_test(flop_counter_test)
target_include_directories(flop_counter_test PRIVATE ${PROJECT_SOURCE_DIR}/bench/include)
target_link_options(no_heap_test PRIVATE
  -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)

# The runtime headers compile as firmware compiles them: no exceptions, no RTTI, warnings are
# errors. Part of the build, so a violation fails it.
set(HION_STRICT_FLAGS -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic -Werror)
add_library(runtime_headers_strict OBJECT runtime_headers_strict.cpp)
target_link_libraries(runtime_headers_strict PRIVATE hion::runtime)
target_compile_options(runtime_headers_strict PRIVATE ${HION_STRICT_FLAGS})

# The same translation unit through clang++, when installed (Debian's clang package).
find_program(HION_CLANGXX NAMES clang++ clang++-14)
if(HION_CLANGXX)
  get_target_property(_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  set(_clang_args -std=c++17 -fsyntax-only ${HION_STRICT_FLAGS}
      -I${PROJECT_SOURCE_DIR}/runtime/include -isystem ${_eigen_inc})
  add_test(NAME runtime_headers_strict_clang
           COMMAND ${HION_CLANGXX} ${_clang_args} ${CMAKE_CURRENT_SOURCE_DIR}/runtime_headers_strict.cpp)
else()
  message(STATUS "clang++ not found: runtime_headers_strict_clang is not registered")
endif()

# Firmware without Eigen: a generated header (default hion-codegen flags) and
# hion/receding_controller.h compile with only runtime/include on the include path, with the
# firmware flags, for the host compiler and, when installed, arm-none-eabi-g++. The canary
# compiles the same TU with the Eigen-based hion/tmano.h added and passes only if that fails for
# want of Eigen, so the check is known to bite.
hion_add_controller(fw_vdp_compare WEIGHTS ${PROJECT_SOURCE_DIR}/weights/vdp-compare.json
                    SCALAR float)
add_custom_target(firmware_without_eigen_header ALL)
add_dependencies(firmware_without_eigen_header fw_vdp_compare_generate)
get_target_property(_fw_header fw_vdp_compare HION_CONTROLLER_HEADER)
get_filename_component(_fw_header_dir ${_fw_header} DIRECTORY)
set(_fw_args -std=c++17 -O2 -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic -Werror
    -I${PROJECT_SOURCE_DIR}/runtime/include -I${_fw_header_dir}
    -c ${CMAKE_CURRENT_SOURCE_DIR}/firmware_without_eigen.cpp)
add_test(NAME firmware_without_eigen_host
         COMMAND ${CMAKE_CXX_COMPILER} ${_fw_args} -o ${CMAKE_CURRENT_BINARY_DIR}/fw_noeigen_host.o)
add_test(NAME firmware_without_eigen_canary
         COMMAND ${CMAKE_CXX_COMPILER} ${_fw_args} -DHION_CANARY_INCLUDE_TMANO
                 -o ${CMAKE_CURRENT_BINARY_DIR}/fw_noeigen_canary.o)
set_tests_properties(firmware_without_eigen_canary PROPERTIES
                     PASS_REGULAR_EXPRESSION "Eigen/Core: No such file|Eigen was included")
find_program(HION_FW_ARM_CXX arm-none-eabi-g++)
if(HION_FW_ARM_CXX)
  add_test(NAME firmware_without_eigen_arm_m4
           COMMAND ${HION_FW_ARM_CXX} -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
                   ${_fw_args} -o ${CMAKE_CURRENT_BINARY_DIR}/fw_noeigen_arm.o)
else()
  add_test(NAME firmware_without_eigen_arm_m4
           COMMAND ${CMAKE_COMMAND} -E echo
                   "SKIPPED: arm-none-eabi-g++ not found (scripts/install-deps.sh --cross installs it)")
  set_tests_properties(firmware_without_eigen_arm_m4 PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED")
endif()
set_tests_properties(firmware_without_eigen_host firmware_without_eigen_canary
                     firmware_without_eigen_arm_m4 PROPERTIES LABELS firmware)

# Firmware: cross sub-builds for Cortex-M4F/M7 run under QEMU (toolchains/README.md).
if(HION_BUILD_FIRMWARE_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/toolchains/tests ${CMAKE_CURRENT_BINARY_DIR}/toolchain-tests)
  add_subdirectory(${PROJECT_SOURCE_DIR}/examples/firmware-smoke ${CMAKE_CURRENT_BINARY_DIR}/firmware-smoke)
endif()

# Code generator (codegen/, docs/codegen.md): generated headers against the template model.
add_subdirectory(codegen)

# --namespace (issue #14 class 7): the messages of the rejected names; every accepted class of
# name compiled into a header next to the standard headers and the runtime.
hion_add_test(codegen_namespace_test hion::codegen_library GTest::gmock)
add_test(NAME codegen_namespace_compile
         COMMAND ${CMAKE_COMMAND} -DCODEGEN=$<TARGET_FILE:hion-codegen> -DCXX=${CMAKE_CXX_COMPILER}
                 -DWEIGHTS=${CMAKE_CURRENT_SOURCE_DIR}/rejected/inputs/good.weights.json
                 -DRUNTIME_INCLUDE=${PROJECT_SOURCE_DIR}/runtime/include
                 -DEIGEN_INCLUDE=$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>
                 -DCLANGXX=${HION_CLANGXX}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/codegen_namespace_compile
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/codegen_namespace_compile.cmake)
set_tests_properties(codegen_namespace_compile PROPERTIES TIMEOUT 600)

# Issue #14 classes 2, 5 and 8 in the readers and writers: counts and indices made of real
# input range-checked where read, NUL and trailing bytes after a document, outputs written
# all or none without following planted links.
hion_add_test(input_ranges_test hion::experiments GTest::gmock)
target_compile_definitions(input_ranges_test PRIVATE
  HION_REJECTED_INPUTS="${CMAKE_CURRENT_SOURCE_DIR}/rejected/inputs"
  HION_WEIGHTS_DIR="${PROJECT_SOURCE_DIR}/weights"
  HION_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")
hion_add_test(trailing_bytes_test hion::experiments hion::trainer GTest::gmock)
target_compile_definitions(trailing_bytes_test PRIVATE
  HION_REJECTED_INPUTS="${CMAKE_CURRENT_SOURCE_DIR}/rejected/inputs"
  HION_WEIGHTS_DIR="${PROJECT_SOURCE_DIR}/weights"
  HION_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")
hion_add_test(atomic_outputs_test hion::model GTest::gmock)
target_compile_definitions(atomic_outputs_test PRIVATE HION_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")

# PINC baseline (baselines/pinc.cmake): network, trainer and MPC against Jet, RK4 and
# closed-loop oracles; reads weights/pinc-vdp.json.
hion_add_test(pinc_test hion::pinc hion::sim)
target_compile_definitions(pinc_test PRIVATE HION_WEIGHTS_DIR="${PROJECT_SOURCE_DIR}/weights")

# Baselines of the paper's Table 1 (baselines/): ideal NMPC and SLMPC against their oracles.
hion_add_test(baselines_test hion::baselines hion::sim hion::model)
target_compile_definitions(baselines_test PRIVATE HION_WEIGHTS_DIR="${PROJECT_SOURCE_DIR}/weights")

# hion-sim (sim/, docs/experiments.md): the scenario reader's rejections, the tool's outputs
# against independent checks (trapezoid J from the CSV, the double integrator's closed form).
if(TARGET hion-sim)
  hion_add_test(hion_sim_test hion::experiments)
  add_dependencies(hion_sim_test hion-sim)
  target_compile_definitions(hion_sim_test PRIVATE
    HION_SIM_EXE="$<TARGET_FILE:hion-sim>"
    HION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HION_SCENARIO_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/scenarios"
    HION_SIM_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/hion_sim_test_out")
  add_test(NAME hion_sim_outputs
           COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:hion-sim>
                   -DINPUTS=${CMAKE_CURRENT_SOURCE_DIR}/rejected/inputs
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/hion_sim_outputs
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/hion_sim_outputs.cmake)
endif()

# The comparison of Table 1, shortened (tests/data/scenarios/comparison-short.json).
if(TARGET hion::experiments)
  hion_add_test(comparison_test hion::experiments)
  target_compile_definitions(comparison_test PRIVATE
    HION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HION_SCENARIO_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/scenarios")
endif()

# Fault-injection HIL (issue #6; sim/include/hion/sim/faults.h): the comparison scenario under
# sensor noise, delay, dropouts, jitter, actuator saturation and NaN bursts; the sensor model
# against a coasting plant; the "faults" scenario block; the training box of the "hion" kind.
if(TARGET hion::experiments)
  hion_add_test(fault_hil_test hion::experiments)
  target_compile_definitions(fault_hil_test PRIVATE
    HION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HION_SCENARIO_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/scenarios")
endif()

# The command line every tool shares (tools/, hion::cli): the parser and the generated help and
# version; then each tool's --help (every flag its documentation lists), --version and run
# without arguments. The flag lists come from the documentation, not from the tools'
# declarations: docs/codegen.md (the flag table), docs/experiments.md and the usage comments at
# the top of each tool's source (trainer/tools/, baselines/tools/, experiments/tools/, examples/plan/).
hion_add_test(cli_test hion::cli)
target_compile_definitions(cli_test PRIVATE HION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
function(hion_cli_tool_test tool no_arguments_exit)
  if(NOT TARGET ${tool})
    return()
  endif()
  add_test(NAME cli_tool.${tool}
           COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:${tool}> -DNAME=${tool}
                   "-DFLAGS=${ARGN}" -DVERSION=${PROJECT_VERSION}
                   -DNO_ARGUMENTS_EXIT=${no_arguments_exit}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_tool.cmake)
endfunction()
hion_cli_tool_test(hion-train 2 -o --output --init --resume --checkpoint --quiet)
hion_cli_tool_test(hion-evaluate 2 --samples --seed --oracle-intervals --json)
hion_cli_tool_test(hion-codegen 2 -o --output --scalar --namespace --derivatives --costate --target)
hion_cli_tool_test(hion-train-pinc 2 -o --output --held-out --quiet)
hion_cli_tool_test(hion-sim 2 -o --output --repo --check --quiet)
hion_cli_tool_test(hion-plan 0 --x0 --v0 --ref --steps)  # no arguments: the default weights' plan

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
else()
  message(STATUS "python3 not found: architecture_layers is not registered")
endif()
