# Hion — CMake support for Cortex-M firmware (see toolchains/README.md).
#
#   include(<hion>/toolchains/HionFirmware.cmake)
#
# In a CROSS build (configured with -DCMAKE_TOOLCHAIN_FILE=<hion>/toolchains/arm-cortex-m4f.cmake
# or arm-cortex-m7.cmake):
#
#   hion_firmware_project("<what this build is>")   # after project(): refuses a host build,
#                                       # Release by default, C++17 without extensions, CTest
#   hion_firmware_import_runtime()      # defines hion::runtime (header-only runtime + Eigen):
#                                       # from the source tree, or (installed under
#                                       # <prefix>/share/hion/toolchains) find_package(hion); and
#                                       # hion_add_controller() (codegen/HionCodegen.cmake)
#   hion_add_firmware(<name> SOURCES <src>...
#       [TARGETS m4f m7]                # build only for these cores (default: any)
#       [LINK_LIBRARIES <lib>...] [INCLUDE_DIRECTORIES <dir>...]
#       [COMPILE_OPTIONS <opt>...] [COMPILE_DEFINITIONS <def>...]
#       [LINKER_SCRIPT <file.ld>]       # default: the toolchain's (mps2-an386.ld / mps2-an500.ld)
#       [STACK_SIZE <bytes>] [HEAP_SIZE <bytes>]   # defaults 32768 / 16384
#       [PRINTF_FLOAT]                  # let newlib-nano's printf format floats (+~10 KB flash)
#       [TIMEOUT <seconds>]             # for the CTest test `<name>` and target `run-<name>`
#       [EXIT_CODE <n>] [OUTPUT_REGEX <re>])   # what the CTest test `<name>` expects (default 0)
#   -> <name>.elf in the build directory's top level, with <name>.map, <name>.size.txt
#      (arm-none-eabi-size) and <name>.stack.txt (worst-case stack from -fcallgraph-info/
#      -fstack-usage); a CTest test <name> that runs it under QEMU, a target run-<name>.
#
# In the HOST build (CTest fixtures that configure, build and run a cross sub-build):
#
#   hion_add_cross_build(<build> SOURCE_DIR <dir> [TARGETS m4f m7] [CMAKE_ARGS <arg>...])
#       test  firmware_build_<build>_<t>  (fixture setup): cmake -S <dir> -B <bin>/firmware/<build>-<t>
#             -DCMAKE_TOOLCHAIN_FILE=... then cmake --build
#       target firmware-<build>-<t> (and `firmware` for all): the same from the build system
#   hion_add_firmware_test(<test> BUILD <build> FIRMWARE <name>
#       [HOST_COMMAND <exe-or-target> [<arg>...]]  # compare the firmware's output with this
#       [RTOL <r>] [ATOL <a>]           # tolerances of the comparison, default 1e-4 / 1e-6
#       [EXIT_CODE <n>]                 # expected exit code of the firmware, default 0
#       [OUTPUT_REGEX <re>]             # must match the firmware's stdout + stderr
#       [TIMEOUT <seconds>])            # QEMU wall-clock limit, default 60
#       test <test>_<t> for every core of the build
# Without arm-none-eabi-g++ (or qemu-system-arm for the run tests) the tests are still
# registered, print "arm-none-eabi-g++ not found: firmware tests skipped" (or the QEMU
# equivalent) and CTest reports them as skipped.
#
# Including it more than once (e.g. from sibling directories) is fine: it sets its variables in
# each including directory and defines its targets once.

set(HION_TOOLCHAINS_DIR "${CMAKE_CURRENT_LIST_DIR}")
get_filename_component(HION_SOURCE_ROOT "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
set(HION_QEMU_RUN "${HION_TOOLCHAINS_DIR}/qemu-run.sh")
set(HION_FIRMWARE_SKIP_REGEX "firmware tests skipped")

# Core -> toolchain file and QEMU machine (the toolchain files set the same machine).
set(HION_FIRMWARE_TARGETS m4f m7)
set(HION_TOOLCHAIN_FILE_m4f "${HION_TOOLCHAINS_DIR}/arm-cortex-m4f.cmake")
set(HION_TOOLCHAIN_FILE_m7 "${HION_TOOLCHAINS_DIR}/arm-cortex-m7.cmake")
set(HION_QEMU_MACHINE_m4f mps2-an386)
set(HION_QEMU_MACHINE_m7 mps2-an500)

# The board headers (hion_target.h): real on the target, stubs on the host.
if(NOT TARGET hion_target_headers)
  add_library(hion_target_headers INTERFACE)
  target_include_directories(hion_target_headers INTERFACE "${HION_TOOLCHAINS_DIR}/cortex-m/include")
  add_library(hion::target_headers ALIAS hion_target_headers)
endif()

# ================================================================================================
# Cross side
# ================================================================================================

# hion::runtime for a cross build: runtime/CMakeLists.txt itself, with Eigen (header-only) found
# on the host even though the toolchain restricts packages to the target's prefix.
# The settings every cross project of Hion's starts with (see the file comment).
macro(hion_firmware_project what)
  if(NOT CMAKE_CROSSCOMPILING)
    message(FATAL_ERROR "this is ${what}: configure with "
      "-DCMAKE_TOOLCHAIN_FILE=<hion>/toolchains/arm-cortex-m4f.cmake (or arm-cortex-m7.cmake)")
  endif()
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  enable_testing()
endmacro()

macro(hion_firmware_import_runtime)
  if(NOT TARGET hion::runtime)
    find_package(Eigen3 3.3 REQUIRED NO_MODULE NO_CMAKE_FIND_ROOT_PATH)
    if(EXISTS "${HION_SOURCE_ROOT}/runtime/CMakeLists.txt")  # the source tree
      include(GNUInstallDirs)
      add_subdirectory("${HION_SOURCE_ROOT}/runtime" "${CMAKE_BINARY_DIR}/hion-runtime")
      # hion_add_controller(), as the installed package gives it (the generator: the host's
      # hion-codegen or <system>-codegen, named by HION_CODEGEN_EXECUTABLE).
      include("${HION_SOURCE_ROOT}/codegen/HionCodegen.cmake")
    else()
      # An installed Hion (<prefix>/share/hion/toolchains/): its package, which also gives
      # hion_add_controller() with the installed host generator.
      get_filename_component(_hion_prefix "${HION_TOOLCHAINS_DIR}/../../.." ABSOLUTE)
      find_package(hion REQUIRED CONFIG PATHS "${_hion_prefix}" NO_DEFAULT_PATH
                   NO_CMAKE_FIND_ROOT_PATH)
    endif()
  endif()
endmacro()

function(hion_add_firmware name)
  cmake_parse_arguments(PARSE_ARGV 1 FW "PRINTF_FLOAT"
    "LINKER_SCRIPT;STACK_SIZE;HEAP_SIZE;TIMEOUT;EXIT_CODE;OUTPUT_REGEX"
    "SOURCES;TARGETS;LINK_LIBRARIES;INCLUDE_DIRECTORIES;COMPILE_OPTIONS;COMPILE_DEFINITIONS")
  if(FW_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "hion_add_firmware(${name}): unknown arguments ${FW_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT CMAKE_CROSSCOMPILING OR NOT DEFINED HION_FIRMWARE_TARGET)
    message(FATAL_ERROR "hion_add_firmware(${name}) needs a cross build: configure with "
      "-DCMAKE_TOOLCHAIN_FILE=${HION_TOOLCHAINS_DIR}/arm-cortex-m4f.cmake (or arm-cortex-m7.cmake)")
  endif()
  if(FW_TARGETS AND NOT HION_FIRMWARE_TARGET IN_LIST FW_TARGETS)
    message(STATUS "hion_add_firmware(${name}): not built for ${HION_FIRMWARE_TARGET} (TARGETS ${FW_TARGETS})")
    return()
  endif()
  if(NOT FW_SOURCES)
    message(FATAL_ERROR "hion_add_firmware(${name}): SOURCES is empty")
  endif()
  if(NOT CMAKE_C_COMPILER_LOADED)
    message(FATAL_ERROR "hion_add_firmware(${name}): the startup code is C: enable it with "
      "project(<name> C CXX)")
  endif()
  foreach(opt STACK_SIZE HEAP_SIZE TIMEOUT EXIT_CODE)
    if(DEFINED FW_${opt} AND NOT FW_${opt} MATCHES "^[0-9]+$")
      message(FATAL_ERROR "hion_add_firmware(${name}): ${opt} must be a number, got '${FW_${opt}}'")
    endif()
  endforeach()
  if(NOT FW_LINKER_SCRIPT)
    set(FW_LINKER_SCRIPT "${HION_LINKER_SCRIPT}")
  endif()
  get_filename_component(FW_LINKER_SCRIPT "${FW_LINKER_SCRIPT}" ABSOLUTE)
  if(NOT FW_TIMEOUT)
    set(FW_TIMEOUT 60)
  endif()

  # The startup code, compiled once per cross build and linked as objects (a static library
  # would lose the vector table, which nothing references).
  if(NOT TARGET hion_cortex_m_startup)
    add_library(hion_cortex_m_startup OBJECT "${HION_TOOLCHAINS_DIR}/cortex-m/startup.c")
    target_include_directories(hion_cortex_m_startup PUBLIC "${HION_TOOLCHAINS_DIR}/cortex-m/include")
    target_compile_options(hion_cortex_m_startup PRIVATE -Wall -Wextra -Werror)
  endif()

  add_executable(${name} ${FW_SOURCES})
  target_link_libraries(${name} PRIVATE hion_cortex_m_startup ${FW_LINK_LIBRARIES})
  target_include_directories(${name} PRIVATE ${FW_INCLUDE_DIRECTORIES})
  target_compile_options(${name} PRIVATE ${FW_COMPILE_OPTIONS})
  target_compile_definitions(${name} PRIVATE ${FW_COMPILE_DEFINITIONS})
  set_target_properties(${name} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}"
    LINK_DEPENDS "${FW_LINKER_SCRIPT};${HION_TOOLCHAINS_DIR}/cortex-m/hion-cortex-m-sections.ld")
  # Per-function stack frames (.su) and the call graph with them (.ci, GCC >= 10), for the
  # worst-case stack report.
  target_compile_options(${name} PRIVATE -fstack-usage)
  target_compile_options(hion_cortex_m_startup PRIVATE -fstack-usage)
  set(_callgraph FALSE)
  if(CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 10 OR CMAKE_C_COMPILER_VERSION VERSION_GREATER_EQUAL 10)
    set(_callgraph TRUE)
    target_compile_options(${name} PRIVATE -fcallgraph-info=su)
    target_compile_options(hion_cortex_m_startup PRIVATE -fcallgraph-info=su)
  endif()

  set(_link -T "${FW_LINKER_SCRIPT}" "-L${HION_TOOLCHAINS_DIR}/cortex-m"
            "-Wl,-Map=${CMAKE_BINARY_DIR}/${name}.map")
  if(FW_STACK_SIZE)
    list(APPEND _link "-Wl,--defsym=__stack_size=${FW_STACK_SIZE}")
  endif()
  if(FW_HEAP_SIZE)
    list(APPEND _link "-Wl,--defsym=__heap_size=${FW_HEAP_SIZE}")
  endif()
  if(FW_PRINTF_FLOAT)
    list(APPEND _link "-Wl,-u,_printf_float")
  endif()
  target_link_options(${name} PRIVATE ${_link})

  # Reports after each link: sizes, worst-case stack.
  set(_size_cmd)
  if(CMAKE_SIZE)
    set(_size_cmd COMMAND "${CMAKE_SIZE}" "$<TARGET_FILE:${name}>"
                  COMMAND "${CMAKE_COMMAND}" -DSIZE=${CMAKE_SIZE} -DIMAGE=$<TARGET_FILE:${name}>
                          -DOUTPUT=${CMAKE_BINARY_DIR}/${name}.size.txt
                          -P "${HION_TOOLCHAINS_DIR}/cmake/HionSizeReport.cmake")
  endif()
  set(_stack_cmd)
  if(_callgraph)
    set(_stack_cmd COMMAND "${CMAKE_COMMAND}"
      "-DOBJECT_DIRS=$<TARGET_PROPERTY:${name},BINARY_DIR>/CMakeFiles/${name}.dir|$<TARGET_PROPERTY:hion_cortex_m_startup,BINARY_DIR>/CMakeFiles/hion_cortex_m_startup.dir"
      -DROOTS=hion_start|main|hion_fault_report
      -DOUTPUT=${CMAKE_BINARY_DIR}/${name}.stack.txt
      -P "${HION_TOOLCHAINS_DIR}/cmake/HionStackReport.cmake")
  endif()
  add_custom_command(TARGET ${name} POST_BUILD ${_size_cmd} ${_stack_cmd} VERBATIM)

  if(NOT DEFINED FW_EXIT_CODE)
    set(FW_EXIT_CODE 0)
  endif()
  add_test(NAME ${name} COMMAND "${CMAKE_COMMAND}"
    "-DRUNNER=${HION_QEMU_RUN}" "-DIMAGE=$<TARGET_FILE:${name}>" "-DMACHINE=${HION_QEMU_MACHINE}"
    "-DTIMEOUT=${FW_TIMEOUT}" "-DEXIT_CODE=${FW_EXIT_CODE}" "-DOUTPUT_REGEX=${FW_OUTPUT_REGEX}"
    "-DWORK_DIR=${CMAKE_BINARY_DIR}/test-output/${name}"
    -P "${HION_TOOLCHAINS_DIR}/cmake/HionRunFirmwareTest.cmake")
  set_tests_properties(${name} PROPERTIES SKIP_REGULAR_EXPRESSION "${HION_FIRMWARE_SKIP_REGEX}")
  add_custom_target(run-${name}
    COMMAND "${HION_QEMU_RUN}" --timeout ${FW_TIMEOUT} "$<TARGET_FILE:${name}>" ${HION_QEMU_MACHINE}
    DEPENDS ${name} USES_TERMINAL VERBATIM)
endfunction()

# ================================================================================================
# Host side
# ================================================================================================

# HION_ARM_GXX / HION_QEMU_SYSTEM_ARM (cache): searched again while not found; a path that does not
# exist counts as missing (e.g. -DHION_ARM_GXX=/none to see the skipped tests).
function(_hion_find_cross_tools)
  find_program(HION_ARM_GXX NAMES arm-none-eabi-g++
    DOC "arm-none-eabi-g++ for the firmware cross builds (tests are skipped without it)")
  find_program(HION_QEMU_SYSTEM_ARM NAMES qemu-system-arm
    DOC "qemu-system-arm to run the firmware tests (skipped without it)")
  foreach(v HION_ARM_GXX HION_QEMU_SYSTEM_ARM)
    if(${v} AND NOT EXISTS "${${v}}")
      set(${v} "" PARENT_SCOPE)
      set(${v} "")
    endif()
  endforeach()
  get_property(_told GLOBAL PROPERTY HION_FIRMWARE_TOLD)
  if(NOT _told)
    set_property(GLOBAL PROPERTY HION_FIRMWARE_TOLD TRUE)
    if(NOT HION_ARM_GXX)
      message(STATUS "arm-none-eabi-g++ not found: firmware tests skipped "
                     "(scripts/install-deps.sh --cross installs it)")
    elseif(NOT HION_QEMU_SYSTEM_ARM)
      message(STATUS "qemu-system-arm not found: firmware run tests skipped, firmware builds tested")
    else()
      message(STATUS "Firmware tests: ${HION_ARM_GXX}, ${HION_QEMU_SYSTEM_ARM}")
    endif()
  endif()
endfunction()

# The comparison tool (host): numbers of two outputs, line by line, with tolerances.
function(_hion_add_compare_tool)
  if(NOT TARGET hion_compare_outputs)
    add_executable(hion_compare_outputs "${HION_TOOLCHAINS_DIR}/tools/compare_outputs.cpp")
    target_compile_features(hion_compare_outputs PRIVATE cxx_std_17)
    set_target_properties(hion_compare_outputs PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/toolchains")
  endif()
endfunction()

function(hion_add_cross_build build)
  cmake_parse_arguments(PARSE_ARGV 1 CB "" "SOURCE_DIR;JOBS" "TARGETS;CMAKE_ARGS")
  if(CB_UNPARSED_ARGUMENTS OR NOT CB_SOURCE_DIR)
    message(FATAL_ERROR "usage: hion_add_cross_build(<build> SOURCE_DIR <dir> [TARGETS m4f m7] "
                        "[CMAKE_ARGS ...] [JOBS n])")
  endif()
  if(CMAKE_CROSSCOMPILING)
    message(FATAL_ERROR "hion_add_cross_build(${build}) belongs in the host build")
  endif()
  get_filename_component(CB_SOURCE_DIR "${CB_SOURCE_DIR}" ABSOLUTE)
  if(NOT CB_TARGETS)
    set(CB_TARGETS ${HION_FIRMWARE_TARGETS})
  endif()
  if(NOT CB_JOBS)
    set(CB_JOBS 2)
  endif()
  _hion_find_cross_tools()
  set_property(GLOBAL PROPERTY HION_CROSS_BUILD_${build}_TARGETS ${CB_TARGETS})
  if(NOT TARGET firmware)
    add_custom_target(firmware)
  endif()
  # CMAKE_ARGS travel as one '|'-separated argument.
  string(REPLACE ";" "|" _args "${CB_CMAKE_ARGS}")
  set(_eigen)
  if(Eigen3_DIR)
    set(_eigen "-DEigen3_DIR=${Eigen3_DIR}")
  endif()
  foreach(t IN LISTS CB_TARGETS)
    if(NOT t IN_LIST HION_FIRMWARE_TARGETS)
      message(FATAL_ERROR "hion_add_cross_build(${build}): unknown target '${t}' (m4f, m7)")
    endif()
    set(_bin "${CMAKE_BINARY_DIR}/firmware/${build}-${t}")
    set_property(GLOBAL PROPERTY HION_CROSS_BUILD_${build}_${t}_DIR "${_bin}")
    set(_test firmware_build_${build}_${t})
    if(NOT HION_ARM_GXX)
      add_test(NAME ${_test} COMMAND "${CMAKE_COMMAND}" -E echo
               "arm-none-eabi-g++ not found: firmware tests skipped")
    else()
      get_filename_component(_gxx_dir "${HION_ARM_GXX}" DIRECTORY)
      get_filename_component(_gxx_name "${HION_ARM_GXX}" NAME)
      string(REGEX REPLACE "g\\+\\+$" "" _prefix "${_gxx_name}")
      set(_cmd "${CMAKE_COMMAND}"
        "-DSOURCE_DIR=${CB_SOURCE_DIR}" "-DBINARY_DIR=${_bin}"
        "-DTOOLCHAIN_FILE=${HION_TOOLCHAIN_FILE_${t}}"
        "-DGENERATOR=${CMAKE_GENERATOR}" "-DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}"
        "-DBUILD_TYPE=Release" "-DJOBS=${CB_JOBS}"
        "-DCMAKE_ARGS=-DHION_ARM_TOOLCHAIN_PREFIX=${_gxx_dir}/${_prefix}|${_eigen}|${_args}"
        -P "${HION_TOOLCHAINS_DIR}/cmake/HionCrossBuild.cmake")
      add_test(NAME ${_test} COMMAND ${_cmd})
      add_custom_target(firmware-${build}-${t} COMMAND ${_cmd} USES_TERMINAL VERBATIM)
      add_dependencies(firmware firmware-${build}-${t})
    endif()
    set_tests_properties(${_test} PROPERTIES
      FIXTURES_SETUP hion_cross_${build}_${t}
      SKIP_REGULAR_EXPRESSION "${HION_FIRMWARE_SKIP_REGEX}"
      TIMEOUT 900
      LABELS firmware)
  endforeach()
endfunction()

function(hion_add_firmware_test test)
  cmake_parse_arguments(PARSE_ARGV 1 FT "" "BUILD;FIRMWARE;RTOL;ATOL;EXIT_CODE;OUTPUT_REGEX;TIMEOUT"
                        "HOST_COMMAND;TARGETS")
  if(FT_UNPARSED_ARGUMENTS OR NOT FT_BUILD OR NOT FT_FIRMWARE)
    message(FATAL_ERROR "usage: hion_add_firmware_test(<test> BUILD <build> FIRMWARE <name> "
                        "[HOST_COMMAND <exe> ...] [RTOL r] [ATOL a] [EXIT_CODE n] "
                        "[OUTPUT_REGEX re] [TIMEOUT s] [TARGETS ...])")
  endif()
  get_property(_targets GLOBAL PROPERTY HION_CROSS_BUILD_${FT_BUILD}_TARGETS)
  if(NOT _targets)
    message(FATAL_ERROR "hion_add_firmware_test(${test}): call hion_add_cross_build(${FT_BUILD} ...) first")
  endif()
  if(FT_TARGETS)
    set(_wanted ${FT_TARGETS})
  else()
    set(_wanted ${_targets})
  endif()
  foreach(v RTOL ATOL EXIT_CODE TIMEOUT)
    set(_default_RTOL 1e-4)
    set(_default_ATOL 1e-6)
    set(_default_EXIT_CODE 0)
    set(_default_TIMEOUT 60)
    if(NOT DEFINED FT_${v})
      set(FT_${v} ${_default_${v}})
    endif()
  endforeach()
  _hion_find_cross_tools()
  set(_host)
  if(FT_HOST_COMMAND)
    _hion_add_compare_tool()
    list(POP_FRONT FT_HOST_COMMAND _exe)
    if(TARGET ${_exe})
      set(_exe "$<TARGET_FILE:${_exe}>")
    endif()
    string(REPLACE ";" "|" _host_args "${FT_HOST_COMMAND}")
    set(_host "-DHOST_COMMAND=${_exe}" "-DHOST_ARGS=${_host_args}"
              "-DCOMPARE=$<TARGET_FILE:hion_compare_outputs>")
  endif()
  math(EXPR _ctest_timeout "${FT_TIMEOUT} * 2 + 30")
  foreach(t IN LISTS _wanted)
    if(NOT t IN_LIST _targets)
      continue()
    endif()
    get_property(_bin GLOBAL PROPERTY HION_CROSS_BUILD_${FT_BUILD}_${t}_DIR)
    set(_name ${test}_${t})
    if(NOT HION_ARM_GXX)
      add_test(NAME ${_name} COMMAND "${CMAKE_COMMAND}" -E echo
               "arm-none-eabi-g++ not found: firmware tests skipped")
    elseif(NOT HION_QEMU_SYSTEM_ARM)
      add_test(NAME ${_name} COMMAND "${CMAKE_COMMAND}" -E echo
               "qemu-system-arm not found: firmware tests skipped")
    else()
      add_test(NAME ${_name} COMMAND "${CMAKE_COMMAND}"
        "-DRUNNER=${HION_QEMU_RUN}" "-DIMAGE=${_bin}/${FT_FIRMWARE}.elf"
        "-DMACHINE=${HION_QEMU_MACHINE_${t}}" "-DTIMEOUT=${FT_TIMEOUT}"
        "-DEXIT_CODE=${FT_EXIT_CODE}" "-DOUTPUT_REGEX=${FT_OUTPUT_REGEX}"
        "-DRTOL=${FT_RTOL}" "-DATOL=${FT_ATOL}"
        "-DWORK_DIR=${_bin}/test-output/${test}"
        "-DQEMU=${HION_QEMU_SYSTEM_ARM}"
        ${_host}
        -P "${HION_TOOLCHAINS_DIR}/cmake/HionRunFirmwareTest.cmake")
    endif()
    set_tests_properties(${_name} PROPERTIES
      FIXTURES_REQUIRED hion_cross_${FT_BUILD}_${t}
      SKIP_REGULAR_EXPRESSION "${HION_FIRMWARE_SKIP_REGEX}"
      TIMEOUT ${_ctest_timeout}
      LABELS firmware)
  endforeach()
endfunction()
