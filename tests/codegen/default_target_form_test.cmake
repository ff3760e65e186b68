# codegen_default_target_form: hion_codegen_default_target_form() (codegen/HionCodegen.cmake)
# picks the cortex-m form exactly for ARM's M profile, from CMAKE_SYSTEM_PROCESSOR and the
# compiler flags a toolchain file sets.
#
#   cmake -DHION_CODEGEN_CMAKE=<hion>/codegen/HionCodegen.cmake -P default_target_form_test.cmake
cmake_minimum_required(VERSION 3.20)
include("${HION_CODEGEN_CMAKE}")
# processor | flags | expected form
set(cases
  "x86_64||host"
  "AMD64||host"
  "aarch64|-march=armv8-a|host"
  "arm|-mcpu=cortex-a7 -mfpu=neon|host"
  "arm|-mcpu=cortex-r5|host"
  "arm||host"
  "arm|-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16|cortex-m"
  "arm|-mcpu=cortex-m7 -mthumb|cortex-m"
  "arm|-mcpu=cortex-m0plus|cortex-m"
  "arm|-march=armv7e-m -mthumb|cortex-m"
  "arm|-march=armv8.1-m.main+mve|cortex-m"
  "cortex-m33||cortex-m"
  "armv7-m||cortex-m"
  "armv7e-m||cortex-m")
foreach(case IN LISTS cases)
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 CMAKE_SYSTEM_PROCESSOR)
  list(GET parts 1 CMAKE_CXX_FLAGS)
  list(GET parts 2 expected)
  hion_codegen_default_target_form(form)
  if(NOT form STREQUAL expected)
    message(SEND_ERROR "processor '${CMAKE_SYSTEM_PROCESSOR}', flags '${CMAKE_CXX_FLAGS}': "
                       "got ${form}, expected ${expected}")
  else()
    message(STATUS "processor '${CMAKE_SYSTEM_PROCESSOR}', flags '${CMAKE_CXX_FLAGS}': ${form}")
  endif()
endforeach()
