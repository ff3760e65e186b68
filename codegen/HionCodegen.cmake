# hion_add_controller(): generate a controller header from a weights file at build time.
#
#   hion_add_controller(<target> WEIGHTS <file.json>
#                       [SCALAR float|double] [NAMESPACE <ns>] [DERIVATIVES <K>] [COSTATE]
#                       [TARGET_FORM host|cortex-m] [HEADER <name.hpp>] [SYSTEM <name>])
#
# Runs hion-codegen when the build needs the header and again whenever the weights file (or
# the generator) changes, and defines <target>, an INTERFACE library: link it and
# `#include "<name.hpp>"` (default <target>.hpp). The header lives in
# ${CMAKE_CURRENT_BINARY_DIR}/hion_generated/<target>/, which is on <target>'s include path.
#
#   SCALAR       float or double (default double)
#   NAMESPACE    C++ namespace of the generated code (default: <target> with every character
#                that cannot appear in an identifier replaced by _)
#   DERIVATIVES  degree K of the state series (default: the system's order k)
#   COSTATE      also generate the co-state lambda_h
#   TARGET_FORM  the form of the networks (hion-codegen --target): cortex-m (rows in blocks, no
#                SIMD) or host (SIMD loops). Both give the same results. Default: cortex-m when
#                the project compiles for ARM's M profile (hion_codegen_default_target_form()),
#                else host. Set it when the header is compiled by another build than this one
#                (e.g. a host build that generates the header a cross build includes).
#   SYSTEM       the weights are for a project's own system: generate with <name>-codegen, the
#                generator hion_add_system(<name> ...) built (cmake/HionSystem.cmake).
#
# The generator is, in this order: the HION_CODEGEN_EXECUTABLE variable (a path; set it when
# cross-compiling firmware, where a generator built by the cross toolchain could not run on
# the build machine), else <name>-codegen for SYSTEM <name>, else the hion::codegen target (built in the same tree, or imported by
# find_package(hion)). See docs/codegen.md.
include_guard(GLOBAL)

# hion_codegen_default_target_form(<var>): cortex-m if this project compiles for ARM's M profile
# (Cortex-M: a -mcpu=cortex-m* or -march=armv*-m* flag, or a processor name that says so), else
# host.
function(hion_codegen_default_target_form var)
  set(form host)
  string(TOLOWER "${CMAKE_SYSTEM_PROCESSOR}" processor)
  set(flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_INIT} ${CMAKE_CXX_COMPILER_TARGET}")
  if(processor MATCHES "^(cortex-?m|armv[678](\\.[0-9])?(e)?-?m|thumbv[678])"
     OR flags MATCHES "-mcpu=cortex-m|-march=armv[678](\\.[0-9])?(e)?-m|thumbv[678](\\.[0-9])?(e)?m")
    set(form cortex-m)
  endif()
  set(${var} ${form} PARENT_SCOPE)
endfunction()

function(hion_add_controller target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "COSTATE" "WEIGHTS;SCALAR;NAMESPACE;DERIVATIVES;HEADER;TARGET_FORM;SYSTEM" "")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "hion_add_controller(${target}): unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT arg_WEIGHTS)
    message(FATAL_ERROR "hion_add_controller(${target}): WEIGHTS <file.json> is required")
  endif()
  if(arg_SCALAR AND NOT arg_SCALAR MATCHES "^(float|double)$")
    message(FATAL_ERROR "hion_add_controller(${target}): SCALAR must be float or double, not '${arg_SCALAR}'")
  endif()
  if(DEFINED arg_DERIVATIVES AND NOT arg_DERIVATIVES MATCHES "^[0-9]+$")
    message(FATAL_ERROR "hion_add_controller(${target}): DERIVATIVES must be an integer, not '${arg_DERIVATIVES}'")
  endif()
  if(DEFINED arg_TARGET_FORM)
    if(NOT arg_TARGET_FORM MATCHES "^(host|cortex-m)$")
      message(FATAL_ERROR "hion_add_controller(${target}): TARGET_FORM must be host or cortex-m, not '${arg_TARGET_FORM}'")
    endif()
    set(target_form ${arg_TARGET_FORM})
  else()
    hion_codegen_default_target_form(target_form)
  endif()

  if(DEFINED HION_CODEGEN_EXECUTABLE AND NOT HION_CODEGEN_EXECUTABLE STREQUAL "")
    set(generator "${HION_CODEGEN_EXECUTABLE}")
    set(generator_depends "${HION_CODEGEN_EXECUTABLE}")
  elseif(arg_SYSTEM)
    if(CMAKE_CROSSCOMPILING)
      message(FATAL_ERROR "hion_add_controller(${target}): SYSTEM ${arg_SYSTEM} in a cross build: set "
                          "HION_CODEGEN_EXECUTABLE to the host build's ${arg_SYSTEM}-codegen")
    elseif(NOT TARGET ${arg_SYSTEM}-codegen)
      message(FATAL_ERROR "hion_add_controller(${target}): SYSTEM ${arg_SYSTEM}: no target "
                          "${arg_SYSTEM}-codegen; call hion_add_system(${arg_SYSTEM} ...) first")
    endif()
    set(generator "$<TARGET_FILE:${arg_SYSTEM}-codegen>")
    set(generator_depends ${arg_SYSTEM}-codegen)
  elseif(TARGET hion::codegen)
    set(generator "$<TARGET_FILE:hion::codegen>")
    set(generator_depends hion::codegen)
  else()
    message(FATAL_ERROR "hion_add_controller(${target}): no generator: build Hion with "
                        "HION_WITH_CERES=ON, use find_package(hion), or set HION_CODEGEN_EXECUTABLE")
  endif()

  get_filename_component(weights "${arg_WEIGHTS}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  if(arg_HEADER)
    if(arg_HEADER MATCHES "[/\\]")
      message(FATAL_ERROR "hion_add_controller(${target}): HEADER must be a file name, not a path: '${arg_HEADER}'")
    endif()
    set(header_name "${arg_HEADER}")
  else()
    set(header_name "${target}.hpp")
  endif()
  if(arg_NAMESPACE)
    set(namespace "${arg_NAMESPACE}")
  else()
    string(MAKE_C_IDENTIFIER "${target}" namespace)
  endif()
  set(dir "${CMAKE_CURRENT_BINARY_DIR}/hion_generated/${target}")
  set(header "${dir}/${header_name}")

  set(flags --namespace "${namespace}" --target ${target_form})
  if(arg_SCALAR)
    list(APPEND flags --scalar "${arg_SCALAR}")
  endif()
  if(DEFINED arg_DERIVATIVES)
    list(APPEND flags --derivatives "${arg_DERIVATIVES}")
  endif()
  if(arg_COSTATE)
    list(APPEND flags --costate)
  endif()

  add_custom_command(
    OUTPUT "${header}"
    COMMAND "${CMAKE_COMMAND}" -E make_directory "${dir}"
    COMMAND "${generator}" "${weights}" -o "${header}" ${flags}
    DEPENDS "${weights}" ${generator_depends}
    COMMENT "hion-codegen: ${header_name} (${target_form}) from ${arg_WEIGHTS}"
    VERBATIM)
  add_custom_target(${target}_generate DEPENDS "${header}")
  add_library(${target} INTERFACE)
  target_include_directories(${target} INTERFACE "$<BUILD_INTERFACE:${dir}>")
  target_compile_features(${target} INTERFACE cxx_std_17)
  # Dependencies of an INTERFACE library are followed by every target that links it, so the
  # header exists before anything that includes it compiles.
  add_dependencies(${target} ${target}_generate)
  set_target_properties(${target} PROPERTIES HION_CONTROLLER_HEADER "${header}"
                                             HION_CONTROLLER_TARGET_FORM ${target_form})
endfunction()
