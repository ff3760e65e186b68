# hion_add_system(): Hion's tools for a project's own system (docs/own-plant.md).
#
#   hion_add_system(<name> HEADER <file.h>... TYPE <C++ type>... [NO_CHECKS])
#
# For the system structs TYPE (each following hion/system.h, declared in the HEADER files),
# builds in the calling directory:
#
#   <name>-train, <name>-evaluate, <name>-sim, <name>-codegen, <name>-train-pinc
#       Hion's tools, knowing these systems besides the shipped ones (a config, weights file or
#       scenario names a system by its kName). Those that need Ceres only when Hion was
#       configured with HION_WITH_CERES=ON; <name>-codegen always. <name>-sim --plot runs
#       plot.py of the Hion tree it is built from (recorded relative to it).
#   <name>-system-checks
#       the checks every system gets (hion/checks/system_checks.h: the control definition
#       against the dynamics, declared invariances, T-mano's plan against the ODE, Taylor series
#       and ∂H against finite differences, the trainer's Jacobian against Jets), registered with
#       CTest when the project calls enable_testing(). Needs Ceres and GoogleTest; NO_CHECKS
#       leaves it out.
#   <name>_hion_model, <name>_hion_codegen, <name>_hion_trainer, ...
#       the libraries behind them, for a project's own programs (link <name>_hion_trainer to
#       train from C++ with these systems known).
#
# Hion's libraries are compiled again for this (a few minutes on two cores): the systems a build
# knows are a compile-time list (model/include/hion/model/systems.h), and the copies see the
# project's systems through HION_EXTRA_SYSTEMS_HEADER. Hion's own targets stay as they are.
# hion_add_controller(<target> WEIGHTS <file> SYSTEM <name>) generates a header with
# <name>-codegen. Needs Hion's source tree (add_subdirectory); in a cross build (firmware) it
# does nothing: there, hion_add_controller runs the host's <name>-codegen named by
# HION_CODEGEN_EXECUTABLE.
include_guard(GLOBAL)
include(${CMAKE_CURRENT_LIST_DIR}/HionLocations.cmake)  # hion_record_locations()

# The real name of a target (through an ALIAS).
function(_hion_real_target item out)
  set(real "${item}")
  if(TARGET "${item}")
    get_target_property(aliased "${item}" ALIASED_TARGET)
    if(aliased)
      set(real "${aliased}")
    endif()
  endif()
  set(${out} "${real}" PARENT_SCOPE)
endfunction()

# Replaces every item of the list <var> that is one of Hion's system-dependent targets by its
# copy for <name>.
function(_hion_map_links name var)
  set(mapped)
  foreach(item IN LISTS ${var})
    _hion_real_target("${item}" real)
    if(real IN_LIST _HION_SYSTEM_LIBRARIES)
      list(APPEND mapped "${name}_${real}")
    else()
      list(APPEND mapped "${item}")
    endif()
  endforeach()
  set(${var} "${mapped}" PARENT_SCOPE)
endfunction()

# <clone>: <original> compiled again from the same sources, with the same include directories,
# options and definitions, linking the copies of Hion's system-dependent libraries, and seeing
# the project's systems (HION_EXTRA_SYSTEMS_HEADER, also for whatever links a library copy).
function(_hion_copy_target name original clone extras_header)
  get_target_property(type ${original} TYPE)
  get_target_property(source_dir ${original} SOURCE_DIR)
  get_target_property(sources ${original} SOURCES)
  # The original's recorded locations are relative to its own directory: the clone records its own.
  get_target_property(locations ${original} HION_RECORDED_LOCATIONS_SOURCE)
  set(absolute)
  foreach(source IN LISTS sources)
    if(NOT IS_ABSOLUTE "${source}")
      set(source "${source_dir}/${source}")
    endif()
    if(NOT "${source}" STREQUAL "${locations}")
      list(APPEND absolute "${source}")
    endif()
  endforeach()
  if(type STREQUAL "EXECUTABLE")
    add_executable(${clone} ${absolute})
  else()
    add_library(${clone} STATIC ${absolute})
  endif()
  foreach(property INCLUDE_DIRECTORIES COMPILE_OPTIONS COMPILE_DEFINITIONS COMPILE_FEATURES
                   LINK_OPTIONS INTERFACE_INCLUDE_DIRECTORIES INTERFACE_COMPILE_OPTIONS
                   INTERFACE_COMPILE_DEFINITIONS INTERFACE_COMPILE_FEATURES
                   CXX_STANDARD CXX_STANDARD_REQUIRED CXX_EXTENSIONS)
    get_target_property(value ${original} ${property})
    if(NOT value STREQUAL "value-NOTFOUND")
      set_property(TARGET ${clone} PROPERTY ${property} "${value}")
    endif()
  endforeach()
  foreach(property LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
    get_target_property(links ${original} ${property})
    if(NOT links STREQUAL "links-NOTFOUND")
      _hion_map_links(${name} links)
      set_property(TARGET ${clone} PROPERTY ${property} "${links}")
    endif()
  endforeach()
  target_compile_definitions(${clone} PUBLIC "HION_EXTRA_SYSTEMS_HEADER=\"${extras_header}\"")
  if(locations)
    hion_record_locations(${clone})
  endif()
endfunction()

function(hion_add_system name)
  # Hion's targets that depend on the systems list (libraries first: their copies are linked by
  # the rest). Set here, not at file scope: this file is included in Hion's directory, and the
  # function is called from the project's. _hion_map_links sees them as the caller's variables.
  set(_HION_SYSTEM_LIBRARIES hion_model hion_codegen hion_trainer hion_pinc hion_experiments)
  set(_HION_SYSTEM_TOOLS hion-codegen hion-train hion-evaluate hion-sim hion-train-pinc)
  cmake_parse_arguments(PARSE_ARGV 1 arg "NO_CHECKS" "" "HEADER;TYPE")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "hion_add_system(${name}): unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT name MATCHES "^[A-Za-z][A-Za-z0-9_-]*$")
    message(FATAL_ERROR "hion_add_system(${name}): the name prefixes the tools' names (<name>-train, ...): "
                        "letters, digits, '_' and '-', starting with a letter")
  endif()
  if(NOT arg_HEADER)
    message(FATAL_ERROR "hion_add_system(${name}): HEADER <file.h> is required (the system's header)")
  endif()
  if(NOT arg_TYPE)
    message(FATAL_ERROR "hion_add_system(${name}): TYPE <C++ type> is required (the system struct, "
                        "e.g. TYPE Duffing or TYPE my_plant::Duffing)")
  endif()
  if(CMAKE_CROSSCOMPILING)
    message(STATUS "hion_add_system(${name}): cross build, no tools built (hion_add_controller uses "
                   "HION_CODEGEN_EXECUTABLE, the host's ${name}-codegen)")
    return()
  endif()
  if(NOT TARGET hion_model OR NOT TARGET hion_codegen)
    message(FATAL_ERROR "hion_add_system(${name}) needs Hion's source tree: add_subdirectory(<hion>) "
                        "before calling it (an installed Hion has no sources to build the tools from)")
  endif()

  set(includes)
  foreach(header IN LISTS arg_HEADER)
    get_filename_component(header "${header}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    if(NOT EXISTS "${header}")
      message(FATAL_ERROR "hion_add_system(${name}): HEADER ${header} does not exist")
    endif()
    string(APPEND includes "#include \"${header}\"\n")
  endforeach()
  set(types)
  set(type_list)
  foreach(type IN LISTS arg_TYPE)
    if(NOT type MATCHES "^(::)?[A-Za-z_][A-Za-z0-9_]*(::[A-Za-z_][A-Za-z0-9_]*)*$")
      message(FATAL_ERROR "hion_add_system(${name}): TYPE '${type}' is not a C++ type name")
    endif()
    if(NOT type MATCHES "^::")
      set(type "::${type}")
    endif()
    string(APPEND types ", ${type}")
    list(APPEND type_list "${type}")
  endforeach()
  string(REPLACE ";" ", " type_args "${type_list}")

  set(dir "${CMAKE_CURRENT_BINARY_DIR}/hion_systems/${name}")
  set(extras_header "${dir}/hion_extra_systems.h")
  file(CONFIGURE OUTPUT "${extras_header}" @ONLY CONTENT
"// Generated by hion_add_system(${name}): the project's systems, known to Hion's libraries and
// tools built with HION_EXTRA_SYSTEMS_HEADER naming this file (model/include/hion/model/systems.h).
#ifndef HION_EXTRA_SYSTEMS_HEADER_INCLUDED_
#define HION_EXTRA_SYSTEMS_HEADER_INCLUDED_
${includes}#define HION_EXTRA_SYSTEMS ${types}
#endif
")

  foreach(original IN LISTS _HION_SYSTEM_LIBRARIES)
    if(TARGET ${original})
      _hion_copy_target(${name} ${original} ${name}_${original} "${extras_header}")
    endif()
  endforeach()
  foreach(original IN LISTS _HION_SYSTEM_TOOLS)
    if(TARGET ${original})
      string(REGEX REPLACE "^hion-" "${name}-" clone "${original}")
      _hion_copy_target(${name} ${original} ${clone} "${extras_header}")
    endif()
  endforeach()
  if(arg_NO_CHECKS)
    return()
  endif()
  if(NOT TARGET hion_system_checks)
    message(STATUS "hion_add_system(${name}): Hion without Ceres (HION_WITH_CERES=OFF): no ${name}-system-checks")
    return()
  endif()
  find_package(GTest QUIET)
  if(NOT TARGET GTest::gtest_main)
    message(STATUS "hion_add_system(${name}): GoogleTest not found (libgtest-dev): no ${name}-system-checks")
    return()
  endif()
  set(checks_source "${dir}/system_checks.cpp")
  file(CONFIGURE OUTPUT "${checks_source}" @ONLY CONTENT
"// Generated by hion_add_system(${name}): the checks every system gets, on this project's.
#include \"hion/checks/system_checks.h\"
${includes}
namespace hion::checks {  // the suite's namespace: GoogleTest names it unqualified
INSTANTIATE_TYPED_TEST_SUITE_P(${name}, SystemChecks, ::testing::Types<${type_args}>, SystemName);
}  // namespace hion::checks
")
  add_executable(${name}-system-checks "${checks_source}")
  get_target_property(checks_includes hion_system_checks INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(${name}-system-checks PRIVATE ${checks_includes})
  target_link_libraries(${name}-system-checks PRIVATE ${name}_hion_trainer GTest::gtest_main)
  include(GoogleTest)
  gtest_discover_tests(${name}-system-checks DISCOVERY_TIMEOUT 60)
endfunction()
