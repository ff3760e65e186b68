# Tests of the code generator (codegen/, docs/codegen.md): generated headers against the
# template T-mano model, hygiene under strict warnings on three compilers, the CLI's errors, and
# hion_add_controller() from a consumer project.

# ---- weights fixtures: random weights written by the trainer's own writer ----------------------
add_executable(codegen_make_fixture make_fixture.cpp)
target_link_libraries(codegen_make_fixture PRIVATE hion::model)
add_executable(codegen_make_exotic make_exotic.cpp)
target_link_libraries(codegen_make_exotic PRIVATE hion::codegen_library)

set(CODEGEN_FIXTURES ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
# name system seed state(width depth blocks) costate(width depth blocks)
set(_fixtures
  "di double_integrator 11 20 2 1 20 2 1"
  "di_b double_integrator 12 20 2 1 20 2 1"
  "vdp van_der_pol 21 7 1 2 5 3 0"
  "pend damped_pendulum 31 20 2 1 6 2 1")
foreach(spec IN LISTS _fixtures)
  separate_arguments(args UNIX_COMMAND "${spec}")
  list(POP_FRONT args name)
  add_custom_command(
    OUTPUT ${CODEGEN_FIXTURES}/${name}.json
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CODEGEN_FIXTURES}
    COMMAND codegen_make_fixture ${CODEGEN_FIXTURES}/${name}.json ${args}
    DEPENDS codegen_make_fixture
    COMMENT "codegen test fixture ${name}.json" VERBATIM)
endforeach()

# ---- generated controllers: through hion_add_controller(), as a user would ----------------------
hion_add_controller(cg_di_k2 WEIGHTS ${CODEGEN_FIXTURES}/di.json)
hion_add_controller(cg_di_k4_costate WEIGHTS ${CODEGEN_FIXTURES}/di.json DERIVATIVES 4 COSTATE)
hion_add_controller(cg_vdp_k2_costate WEIGHTS ${CODEGEN_FIXTURES}/vdp.json COSTATE)
hion_add_controller(cg_vdp_k3 WEIGHTS ${CODEGEN_FIXTURES}/vdp.json DERIVATIVES 3
                    NAMESPACE hion_test::vdp_k3 HEADER vdp_k3.h)
hion_add_controller(cg_pend_k2_costate WEIGHTS ${CODEGEN_FIXTURES}/pend.json COSTATE SCALAR double)
hion_add_controller(cg_pend_k5 WEIGHTS ${CODEGEN_FIXTURES}/pend.json DERIVATIVES 5)
hion_add_controller(cg_di_k3_costate_f WEIGHTS ${CODEGEN_FIXTURES}/di.json SCALAR float
                    DERIVATIVES 3 COSTATE)
hion_add_controller(cg_vdp_k2_costate_f WEIGHTS ${CODEGEN_FIXTURES}/vdp.json SCALAR float COSTATE)
hion_add_controller(cg_pend_k2_f WEIGHTS ${CODEGEN_FIXTURES}/pend.json SCALAR float)
set(_controllers cg_di_k2 cg_di_k4_costate cg_vdp_k2_costate cg_vdp_k3 cg_pend_k2_costate
    cg_pend_k5 cg_di_k3_costate_f cg_vdp_k2_costate_f cg_pend_k2_f)
# A trained controller too, when it is in the tree: the firmware's configuration (float, u and
# x_h only) and a double one with everything.
set(_shipped ${PROJECT_SOURCE_DIR}/weights/vdp-compare.json)
if(EXISTS ${_shipped})
  hion_add_controller(cg_shipped_vdp_compare_f WEIGHTS ${_shipped} SCALAR float)
  hion_add_controller(cg_shipped_vdp_compare WEIGHTS ${_shipped} DERIVATIVES 3 COSTATE)
  list(APPEND _controllers cg_shipped_vdp_compare_f cg_shipped_vdp_compare)
endif()

# The test-only systems, through the library API (exotic_systems.h).
set(_exotic_dir ${CMAKE_CURRENT_BINARY_DIR}/hion_generated/exotic)
# header system namespace scalar degree costate
set(_exotic
  "cg_jerk_k5_costate jerk_test cg_jerk_k5_costate double 5 1"
  "cg_jerk_k8_costate jerk_test cg_jerk_k8_costate double 8 1"
  "cg_jerk_k3_costate_f jerk_test cg_jerk_k3_costate_f float 3 1"
  "cg_planar_k3_costate planar_test cg_planar_k3_costate double 3 1"
  "cg_planar_k2_costate_f planar_test cg_planar_k2_costate_f float 2 1")
set(_exotic_headers)
foreach(spec IN LISTS _exotic)
  separate_arguments(args UNIX_COMMAND "${spec}")
  list(GET args 0 name)
  list(GET args 1 system)
  list(SUBLIST args 2 -1 rest)
  add_custom_command(
    OUTPUT ${_exotic_dir}/${name}.hpp
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_exotic_dir}
    COMMAND codegen_make_exotic ${system} ${_exotic_dir}/${name}.hpp ${rest}
    DEPENDS codegen_make_exotic
    COMMENT "codegen test header ${name}.hpp" VERBATIM)
  list(APPEND _exotic_headers ${_exotic_dir}/${name}.hpp)
endforeach()
add_custom_target(cg_exotic_generate DEPENDS ${_exotic_headers})
add_library(cg_exotic INTERFACE)
target_include_directories(cg_exotic INTERFACE ${_exotic_dir})
add_dependencies(cg_exotic cg_exotic_generate)

# ---- equivalence, metadata, CLI errors -----------------------------------------------------------
add_executable(codegen_test ${PROJECT_SOURCE_DIR}/tests/codegen_test.cpp)
target_include_directories(codegen_test PRIVATE ${PROJECT_SOURCE_DIR}/tests
                                                ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(codegen_test PRIVATE hion::codegen_library hion::trainer GTest::gtest_main GTest::gmock
                                           ${_controllers} cg_exotic)
target_compile_options(codegen_test PRIVATE -Wall -Wextra)
target_compile_definitions(codegen_test PRIVATE
  HION_CODEGEN_EXE="$<TARGET_FILE:hion-codegen>"
  HION_CODEGEN_FIXTURES="${CODEGEN_FIXTURES}"
  HION_CODEGEN_SHIPPED="${_shipped}"
  HION_CODEGEN_DI_K2_HEADER="$<TARGET_PROPERTY:cg_di_k2,HION_CONTROLLER_HEADER>")
add_custom_target(codegen_fixtures DEPENDS ${CODEGEN_FIXTURES}/di.json ${CODEGEN_FIXTURES}/di_b.json
                  ${CODEGEN_FIXTURES}/vdp.json ${CODEGEN_FIXTURES}/pend.json)
add_dependencies(codegen_test codegen_fixtures hion-codegen)
gtest_discover_tests(codegen_test DISCOVERY_TIMEOUT 60)

# ---- hygiene: the generated headers alone, strict warnings, firmware flags ----------------------
set(_strict_flags -std=c++17 -O2 -Wall -Wextra -Wpedantic -Werror -Wconversion
    -Wdouble-promotion -Wshadow -Wsign-conversion -fno-exceptions -fno-rtti)
set(_strict_includes)
foreach(c IN LISTS _controllers)
  list(APPEND _strict_includes -I${CMAKE_CURRENT_BINARY_DIR}/hion_generated/${c})
endforeach()
list(APPEND _strict_includes -I${_exotic_dir})
set(_strict_tu ${CMAKE_CURRENT_SOURCE_DIR}/strict_tu.cpp)

add_test(NAME codegen_strict_gcc
         COMMAND ${CMAKE_CXX_COMPILER} ${_strict_flags} ${_strict_includes} -c ${_strict_tu}
                 -o ${CMAKE_CURRENT_BINARY_DIR}/strict_gcc.o)
find_program(HION_CODEGEN_CLANGXX NAMES clang++ clang++-14)
if(HION_CODEGEN_CLANGXX)
  add_test(NAME codegen_strict_clang
           COMMAND ${HION_CODEGEN_CLANGXX} ${_strict_flags} ${_strict_includes} -c ${_strict_tu}
                   -o ${CMAKE_CURRENT_BINARY_DIR}/strict_clang.o)
else()
  add_test(NAME codegen_strict_clang
           COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: clang++ not found")
  set_tests_properties(codegen_strict_clang PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED")
endif()
find_program(HION_CODEGEN_ARM_CXX arm-none-eabi-g++)
find_program(HION_CODEGEN_ARM_SIZE arm-none-eabi-size)
if(HION_CODEGEN_ARM_CXX AND HION_CODEGEN_ARM_SIZE)
  set(_m4 -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
  # The strict TU; then one float controller alone (-Os), whose flash (text: code + weights)
  # and stack use (-fstack-usage) the test prints.
  add_test(NAME codegen_strict_arm_m4
           COMMAND sh -c "\"$0\" \"$@\" -c '${_strict_tu}' -o strict_arm.o && \"$0\" \"$@\" -DHION_SIZE_ONLY -Os -fstack-usage -c '${_strict_tu}' -o size_arm.o && '${HION_CODEGEN_ARM_SIZE}' size_arm.o && cat size_arm.su"
                   ${HION_CODEGEN_ARM_CXX} ${_m4} ${_strict_flags} ${_strict_includes}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
else()
  add_test(NAME codegen_strict_arm_m4
           COMMAND ${CMAKE_COMMAND} -E echo
                   "SKIPPED: arm-none-eabi-g++ not found (scripts/install-deps.sh --cross installs it)")
  set_tests_properties(codegen_strict_arm_m4 PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED")
endif()

# ---- hion_add_controller() from a consumer project ----------------------------------------------
set(_consumer_args
  -DHION_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DHION_BINARY_DIR=${PROJECT_BINARY_DIR}
  -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
  -DWEIGHTS_A=${CODEGEN_FIXTURES}/vdp.json -DWEIGHTS_B=${CODEGEN_FIXTURES}/pend.json
  -DCMAKE_GENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER})
add_test(NAME codegen_consumer_package
         COMMAND ${CMAKE_COMMAND} ${_consumer_args} -DMODE=package
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_package
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
add_test(NAME codegen_consumer_subdirectory
         COMMAND ${CMAKE_COMMAND} ${_consumer_args} -DMODE=subdirectory
                 -DGENERATOR=$<TARGET_FILE:hion-codegen>
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_subdirectory
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(codegen_consumer_package codegen_consumer_subdirectory PROPERTIES
                     TIMEOUT 600 RESOURCE_LOCK codegen_consumer)
# Ceres hidden from CMake and from the compiler (consumer_test.cmake, WITHOUT_CERES): Hion built
# with HION_WITH_CERES=OFF (runtime, model, codegen, sim, the firmware loop on the host), run and
# installed, then used through find_package(hion); and a consumer that builds hion-codegen from
# add_subdirectory(hion).
add_test(NAME codegen_consumer_package_without_ceres
         COMMAND ${CMAKE_COMMAND} ${_consumer_args} -DMODE=package -DWITHOUT_CERES=ON
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_package_without_ceres
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
add_test(NAME codegen_consumer_subdirectory_without_ceres
         COMMAND ${CMAKE_COMMAND} ${_consumer_args} -DMODE=subdirectory -DWITHOUT_CERES=ON
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_subdirectory_without_ceres
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(codegen_consumer_package_without_ceres
                     codegen_consumer_subdirectory_without_ceres PROPERTIES
                     TIMEOUT 1200 RESOURCE_LOCK codegen_consumer)
# The same through add_subdirectory with the generator built inside the consumer's tree, with
# Ceres present (the default configuration of Hion), only on request.
option(HION_CODEGEN_FULL_CONSUMER_TEST
       "Register codegen_consumer_subdirectory_build (builds hion-codegen inside a consumer)" OFF)
if(HION_CODEGEN_FULL_CONSUMER_TEST)
  add_test(NAME codegen_consumer_subdirectory_build
           COMMAND ${CMAKE_COMMAND} ${_consumer_args} -DMODE=subdirectory
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_subdirectory_build
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
  set_tests_properties(codegen_consumer_subdirectory_build PROPERTIES TIMEOUT 1800
                       RESOURCE_LOCK codegen_consumer)
endif()
