# hion::runtime (runtime/): Taylor arithmetic, the networks, T-mano, RK4, the receding-horizon
# controller, no heap, the headers under firmware flags and without Eigen; the benchmarks' FLOP
# counter.
set_property(DIRECTORY PROPERTY LABELS runtime)  # ctest -L runtime (tests/README.md)
hion_add_test(taylor_test Ceres::ceres)
hion_add_test(tmano_test Ceres::ceres)
hion_add_test(mlp_test Ceres::ceres)
hion_add_test(receding_controller_test)
hion_add_test(controller_clock_test)
hion_add_test(rk4_test)
hion_add_test(systems_test)
hion_add_test(rate_limited_test)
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

# RecedingController under adversarial input (issue #14: time, state, reference and limit
# sequences): the template planner and generated headers, float and double, every call counted.
hion_add_test(controller_adversarial_test hion::model)
foreach(_scalar float double)
  hion_add_controller(adversarial_vdp_${_scalar} WEIGHTS ${PROJECT_SOURCE_DIR}/weights/vdp-compare.json
                      SCALAR ${_scalar})
  target_link_libraries(controller_adversarial_test PRIVATE adversarial_vdp_${_scalar})
endforeach()
target_compile_definitions(controller_adversarial_test PRIVATE
                           HION_WEIGHTS_DIR="${PROJECT_SOURCE_DIR}/weights")

# The firmware example's loop after 1, 30 and 365 days of uptime (issue #27): the tick clock the
# same as at boot, bit for bit; float seconds since boot flagged (kStatusCoarseClock).
hion_add_controller(uptime_vdp_compare WEIGHTS ${PROJECT_SOURCE_DIR}/weights/vdp-compare.json
                    SCALAR float)
hion_add_test(firmware_uptime_test uptime_vdp_compare)
target_include_directories(firmware_uptime_test PRIVATE ${PROJECT_SOURCE_DIR}/examples/firmware)
