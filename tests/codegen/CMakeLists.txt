# Tests of the code generator (codegen/, docs/codegen.md): generated headers against the
# template T-mano model, hygiene under strict warnings on three compilers, the CLI's errors, and
# hion_add_controller() from a consumer project.
set_property(DIRECTORY PROPERTY LABELS codegen)  # ctest -L codegen (tests/README.md)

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
  "pend damped_pendulum 31 20 2 1 6 2 1"
  "di_box double_integrator 13 8 1 1 8 1 1 --bounded")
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
# Every controller in both forms, with the same namespace and header name: the host form as
# <name> (hion_generated/<name>/), the cortex-m form as <name>_cortex_m. The same test sources
# compile against either set (codegen_test, codegen_cortex_m_test; the strict TUs), so each form
# is checked against the template model; the cortex-m form is portable C++ and runs on the host.
set(_controllers)
set(_controllers_cortex_m)
# name [hion_add_controller arguments...]
function(cg_controller name)
  set(args ${ARGN})
  if(NOT "NAMESPACE" IN_LIST args)
    list(APPEND args NAMESPACE ${name})
  endif()
  if(NOT "HEADER" IN_LIST args)
    list(APPEND args HEADER ${name}.hpp)
  endif()
  hion_add_controller(${name} ${args} TARGET_FORM host)
  hion_add_controller(${name}_cortex_m ${args} TARGET_FORM cortex-m)
  set(_controllers ${_controllers} ${name} PARENT_SCOPE)
  set(_controllers_cortex_m ${_controllers_cortex_m} ${name}_cortex_m PARENT_SCOPE)
endfunction()
cg_controller(cg_di_k2 WEIGHTS ${CODEGEN_FIXTURES}/di.json)
cg_controller(cg_di_k4_costate WEIGHTS ${CODEGEN_FIXTURES}/di.json DERIVATIVES 4 COSTATE)
cg_controller(cg_vdp_k2_costate WEIGHTS ${CODEGEN_FIXTURES}/vdp.json COSTATE)
cg_controller(cg_vdp_k3 WEIGHTS ${CODEGEN_FIXTURES}/vdp.json DERIVATIVES 3
              NAMESPACE hion_test::vdp_k3 HEADER vdp_k3.h)
cg_controller(cg_pend_k2_costate WEIGHTS ${CODEGEN_FIXTURES}/pend.json COSTATE SCALAR double)
cg_controller(cg_pend_k5 WEIGHTS ${CODEGEN_FIXTURES}/pend.json DERIVATIVES 5)
cg_controller(cg_di_k3_costate_f WEIGHTS ${CODEGEN_FIXTURES}/di.json SCALAR float
              DERIVATIVES 3 COSTATE)
cg_controller(cg_vdp_k2_costate_f WEIGHTS ${CODEGEN_FIXTURES}/vdp.json SCALAR float COSTATE)
cg_controller(cg_pend_k2_f WEIGHTS ${CODEGEN_FIXTURES}/pend.json SCALAR float)
cg_controller(cg_di_box_f WEIGHTS ${CODEGEN_FIXTURES}/di_box.json SCALAR float)
# A trained controller too, when it is in the tree: the firmware's configuration (float, u and
# x_h only) and a double one with everything.
set(_shipped ${PROJECT_SOURCE_DIR}/weights/vdp-compare.json)
if(EXISTS ${_shipped})
  cg_controller(cg_shipped_vdp_compare_f WEIGHTS ${_shipped} SCALAR float)
  cg_controller(cg_shipped_vdp_compare WEIGHTS ${_shipped} DERIVATIVES 3 COSTATE)
endif()
# Without TARGET_FORM, a host build chooses the host form.
hion_add_controller(cg_di_k2_default_form WEIGHTS ${CODEGEN_FIXTURES}/di.json NAMESPACE cg_di_k2)
get_target_property(_default_form cg_di_k2_default_form HION_CONTROLLER_TARGET_FORM)
if(NOT _default_form STREQUAL "host")
  message(FATAL_ERROR "hion_add_controller() chose the ${_default_form} form in a host build")
endif()

# The test-only systems, through the library API (exotic_systems.h), in both forms.
set(_exotic_dir ${CMAKE_CURRENT_BINARY_DIR}/hion_generated/exotic)
set(_exotic_dir_cortex_m ${CMAKE_CURRENT_BINARY_DIR}/hion_generated/exotic_cortex_m)
# header system namespace scalar degree costate
set(_exotic
  "cg_jerk_k5_costate jerk_test cg_jerk_k5_costate double 5 1"
  "cg_jerk_k8_costate jerk_test cg_jerk_k8_costate double 8 1"
  "cg_jerk_k3_costate_f jerk_test cg_jerk_k3_costate_f float 3 1"
  "cg_planar_k3_costate planar_test cg_planar_k3_costate double 3 1"
  "cg_planar_k2_costate_f planar_test cg_planar_k2_costate_f float 2 1")
set(_exotic_headers)
foreach(form IN ITEMS host cortex-m)
  set(dir ${_exotic_dir})
  if(form STREQUAL "cortex-m")
    set(dir ${_exotic_dir_cortex_m})
  endif()
  foreach(spec IN LISTS _exotic)
    separate_arguments(args UNIX_COMMAND "${spec}")
    list(GET args 0 name)
    list(GET args 1 system)
    list(SUBLIST args 2 -1 rest)
    add_custom_command(
      OUTPUT ${dir}/${name}.hpp
      COMMAND ${CMAKE_COMMAND} -E make_directory ${dir}
      COMMAND codegen_make_exotic ${system} ${dir}/${name}.hpp ${rest} ${form}
      DEPENDS codegen_make_exotic
      COMMENT "codegen test header ${name}.hpp (${form})" VERBATIM)
    list(APPEND _exotic_headers ${dir}/${name}.hpp)
  endforeach()
endforeach()
add_custom_target(cg_exotic_generate DEPENDS ${_exotic_headers})
add_library(cg_exotic INTERFACE)
target_include_directories(cg_exotic INTERFACE ${_exotic_dir})
add_dependencies(cg_exotic cg_exotic_generate)
add_library(cg_exotic_cortex_m INTERFACE)
target_include_directories(cg_exotic_cortex_m INTERFACE ${_exotic_dir_cortex_m})
add_dependencies(cg_exotic_cortex_m cg_exotic_generate)

# ---- equivalence, metadata, CLI errors -----------------------------------------------------------
add_custom_target(codegen_fixtures DEPENDS ${CODEGEN_FIXTURES}/di.json ${CODEGEN_FIXTURES}/di_b.json
                  ${CODEGEN_FIXTURES}/vdp.json ${CODEGEN_FIXTURES}/pend.json)
# codegen_test: the host form; codegen_cortex_m_test: the same tests on the cortex-m form. Each
# is made of the same three sources (codegen_support.h: what they share): the generated headers
# against the template model (generated_model_test.cpp), the generator's library parts
# (generator_test.cpp) and hion-codegen's command line (codegen_cli_test.cpp).
foreach(form IN ITEMS host cortex-m)
  if(form STREQUAL "host")
    set(exe codegen_test)
    set(libs ${_controllers} cg_exotic)
    set(prefix "")
    set(di_k2 cg_di_k2)
  else()
    set(exe codegen_cortex_m_test)
    set(libs ${_controllers_cortex_m} cg_exotic_cortex_m)
    set(prefix "cortex_m.")
    set(di_k2 cg_di_k2_cortex_m)
  endif()
  add_executable(${exe} generated_model_test.cpp generator_test.cpp codegen_cli_test.cpp)
  target_include_directories(${exe} PRIVATE ${HION_TEST_SUPPORT_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${exe} PRIVATE hion::codegen_library hion::trainer GTest::gtest_main GTest::gmock
                                       ${libs})
  target_compile_options(${exe} PRIVATE -Wall -Wextra)
  target_compile_definitions(${exe} PRIVATE
    HION_CODEGEN_EXE="$<TARGET_FILE:hion-codegen>"
    HION_CODEGEN_FIXTURES="${CODEGEN_FIXTURES}"
    HION_CODEGEN_SHIPPED="${_shipped}"
    HION_CODEGEN_TARGET_FORM="${form}"
    HION_CODEGEN_DI_K2_HEADER="$<TARGET_PROPERTY:${di_k2},HION_CONTROLLER_HEADER>"
    HION_CODEGEN_DI_K2_DEFAULT_FORM_HEADER="$<TARGET_PROPERTY:cg_di_k2_default_form,HION_CONTROLLER_HEADER>")
  add_dependencies(${exe} codegen_fixtures hion-codegen cg_di_k2_default_form)
  gtest_discover_tests(${exe} TEST_PREFIX "${prefix}" DISCOVERY_TIMEOUT 60)
endforeach()

# The two forms of one header against each other, bit for bit (in one program: two namespaces).
set(_forms_libs)
foreach(spec IN ITEMS "di_k4_costate di.json DERIVATIVES 4 COSTATE"
                      "pend_k5_costate pend.json DERIVATIVES 5 COSTATE"
                      "vdp_k3_costate_f vdp.json SCALAR float DERIVATIVES 3 COSTATE"
                      "vdp_k2_f vdp.json SCALAR float")
  separate_arguments(args UNIX_COMMAND "${spec}")
  list(POP_FRONT args name weights)
  foreach(form IN ITEMS host cortex-m)
    string(MAKE_C_IDENTIFIER "cgf_${name}_${form}" target)
    hion_add_controller(${target} WEIGHTS ${CODEGEN_FIXTURES}/${weights} ${args}
                        TARGET_FORM ${form})
    list(APPEND _forms_libs ${target})
  endforeach()
endforeach()
add_executable(codegen_forms_agree_test forms_agree_test.cpp)
target_link_libraries(codegen_forms_agree_test PRIVATE GTest::gtest_main ${_forms_libs})
# No multiply-add contraction (on by default on AArch64), which may fuse differently per form.
target_compile_options(codegen_forms_agree_test PRIVATE -Wall -Wextra -ffp-contract=off)
add_dependencies(codegen_forms_agree_test codegen_fixtures)
gtest_discover_tests(codegen_forms_agree_test DISCOVERY_TIMEOUT 60)

# ---- hygiene: the generated headers alone, strict warnings, firmware flags ----------------------
set(_strict_flags -std=c++17 -O2 -Wall -Wextra -Wpedantic -Werror -Wconversion
    -Wdouble-promotion -Wshadow -Wsign-conversion -fno-exceptions -fno-rtti)
set(_strict_includes)
foreach(c IN LISTS _controllers)
  list(APPEND _strict_includes -I${CMAKE_CURRENT_BINARY_DIR}/hion_generated/${c})
endforeach()
list(APPEND _strict_includes -I${_exotic_dir})
set(_strict_includes_cortex_m)
foreach(c IN LISTS _controllers_cortex_m)
  list(APPEND _strict_includes_cortex_m -I${CMAKE_CURRENT_BINARY_DIR}/hion_generated/${c})
endforeach()
list(APPEND _strict_includes_cortex_m -I${_exotic_dir_cortex_m})
set(_strict_tu ${CMAKE_CURRENT_SOURCE_DIR}/strict_tu.cpp)

# Host compilers: both forms (the cortex-m form is portable C++ too).
add_test(NAME codegen_strict_gcc
         COMMAND ${CMAKE_CXX_COMPILER} ${_strict_flags} ${_strict_includes} -c ${_strict_tu}
                 -o ${CMAKE_CURRENT_BINARY_DIR}/strict_gcc.o)
add_test(NAME codegen_strict_gcc_cortex_m
         COMMAND ${CMAKE_CXX_COMPILER} ${_strict_flags} ${_strict_includes_cortex_m} -c ${_strict_tu}
                 -o ${CMAKE_CURRENT_BINARY_DIR}/strict_gcc_cortex_m.o)
find_program(HION_CODEGEN_CLANGXX NAMES clang++ clang++-14)
if(HION_CODEGEN_CLANGXX)
  add_test(NAME codegen_strict_clang
           COMMAND ${HION_CODEGEN_CLANGXX} ${_strict_flags} ${_strict_includes} -c ${_strict_tu}
                   -o ${CMAKE_CURRENT_BINARY_DIR}/strict_clang.o)
  add_test(NAME codegen_strict_clang_cortex_m
           COMMAND ${HION_CODEGEN_CLANGXX} ${_strict_flags} ${_strict_includes_cortex_m} -c
                   ${_strict_tu} -o ${CMAKE_CURRENT_BINARY_DIR}/strict_clang_cortex_m.o)
else()
  foreach(t codegen_strict_clang codegen_strict_clang_cortex_m)
    add_test(NAME ${t} COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: clang++ not found")
    set_tests_properties(${t} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED")
  endforeach()
endif()
find_program(HION_CODEGEN_ARM_CXX arm-none-eabi-g++)
find_program(HION_CODEGEN_ARM_SIZE arm-none-eabi-size)
if(HION_CODEGEN_ARM_CXX AND HION_CODEGEN_ARM_SIZE)
  set(_m4 -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
  # The strict TU on the cortex-m form, what firmware compiles; then one float controller alone
  # (-Os), whose flash (text: code + weights) and stack use (-fstack-usage) the test prints.
  add_test(NAME codegen_strict_arm_m4
           COMMAND sh -c "\"$0\" \"$@\" -c '${_strict_tu}' -o strict_arm.o && \"$0\" \"$@\" -DHION_SIZE_ONLY -Os -fstack-usage -c '${_strict_tu}' -o size_arm.o && '${HION_CODEGEN_ARM_SIZE}' size_arm.o && cat size_arm.su"
                   ${HION_CODEGEN_ARM_CXX} ${_m4} ${_strict_flags} ${_strict_includes_cortex_m}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
else()
  add_test(NAME codegen_strict_arm_m4
           COMMAND ${CMAKE_COMMAND} -E echo
                   "SKIPPED: arm-none-eabi-g++ not found (scripts/install-deps.sh --cross installs it)")
  set_tests_properties(codegen_strict_arm_m4 PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED")
endif()

# hion_add_controller()'s choice of form from the consumer's toolchain.
add_test(NAME codegen_default_target_form
         COMMAND ${CMAKE_COMMAND} -DHION_CODEGEN_CMAKE=${PROJECT_SOURCE_DIR}/codegen/HionCodegen.cmake
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/default_target_form_test.cmake)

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
# add_subdirectory(hion) as a user writes it: the consumer's build type untouched, no Ceres, only
# the runtime and the generator in its `all`.
add_test(NAME codegen_consumer_plain_subdirectory
         COMMAND ${CMAKE_COMMAND} ${_consumer_args} -DMODE=plain
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_plain
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(codegen_consumer_package codegen_consumer_subdirectory
                     codegen_consumer_plain_subdirectory PROPERTIES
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
# The same through add_subdirectory(... EXCLUDE_FROM_ALL) with the generator built inside the
# consumer's tree, only on request (codegen_consumer_plain_subdirectory builds it there too).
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

# --namespace (issue #14 class 7): the messages of the refused names; every accepted class of
# name compiled into a header next to the standard headers and the runtime.
hion_add_test(codegen_namespace_test hion::codegen_library GTest::gmock)
# A bounded problem's header carries its control bounds; RecedingController takes them as its
# default actuator limits; an unbounded header has none.
hion_add_test(codegen_control_box_test hion::model cg_di_box_f cg_di_k2)
target_compile_definitions(codegen_control_box_test PRIVATE
  HION_DI_BOX_WEIGHTS="${CODEGEN_FIXTURES}/di_box.json")
add_test(NAME codegen_namespace_compile
         COMMAND ${CMAKE_COMMAND} -DCODEGEN=$<TARGET_FILE:hion-codegen> -DCXX=${CMAKE_CXX_COMPILER}
                 -DWEIGHTS=${PROJECT_SOURCE_DIR}/tests/rejected/inputs/good.weights.json
                 -DRUNTIME_INCLUDE=${PROJECT_SOURCE_DIR}/runtime/include
                 -DEIGEN_INCLUDE=$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>
                 -DCLANGXX=${HION_CLANGXX}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/codegen_namespace_compile
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/codegen_namespace_compile.cmake)
set_tests_properties(codegen_namespace_compile PROPERTIES TIMEOUT 600)
# Issue #27: every name the compilers show to break a header (its own includes and the runtime's,
# glibc through g++ and clang++, newlib through arm-none-eabi-g++) is refused by --namespace.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME codegen_namespace_globals
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/namespace_globals_test.py
                   $<TARGET_FILE:hion-codegen> ${PROJECT_SOURCE_DIR}/tests/rejected/inputs/good.weights.json
                   ${PROJECT_SOURCE_DIR}/runtime/include ${CMAKE_CXX_COMPILER} clang++ arm-none-eabi-g++)
  set_tests_properties(codegen_namespace_globals PROPERTIES TIMEOUT 600)
endif()
