# Builds tests/codegen/consumer/ against Hion and checks that hion_add_controller() works:
# the generated headers compile and run, and a changed weights file regenerates them.
#
#   cmake -DMODE=package|subdirectory -DWORK_DIR=... -DHION_SOURCE_DIR=... -DHION_BINARY_DIR=...
#         -DCONSUMER_SOURCE_DIR=... -DWEIGHTS_A=... -DWEIGHTS_B=... -DCMAKE_GENERATOR=...
#         -DCXX=... [-DGENERATOR=<hion-codegen>] -P consumer_test.cmake
#
# MODE=package installs the Hion build tree (HION_BINARY_DIR, already built) into a prefix and
# uses find_package(hion). MODE=subdirectory uses add_subdirectory(HION_SOURCE_DIR); with
# GENERATOR it runs that hion-codegen (HION_CODEGEN_EXECUTABLE, as a cross build would),
# without it the consumer builds hion-codegen itself.
cmake_minimum_required(VERSION 3.25)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "failed (${rc}): ${command}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(weights "${WORK_DIR}/weights.json")
file(COPY_FILE "${WEIGHTS_A}" "${weights}")

set(configure "${CMAKE_COMMAND}" -S "${CONSUMER_SOURCE_DIR}" -B "${WORK_DIR}/build"
    -G "${CMAKE_GENERATOR}" -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release
    -DHION_CONSUMER_MODE=${MODE} "-DWEIGHTS=${weights}")
if(MODE STREQUAL "package")
  run("${CMAKE_COMMAND}" --install "${HION_BINARY_DIR}" --prefix "${WORK_DIR}/prefix")
  if(NOT EXISTS "${WORK_DIR}/prefix/bin/hion-codegen")
    message(FATAL_ERROR "cmake --install did not install bin/hion-codegen")
  endif()
  list(APPEND configure "-DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix")
else()
  list(APPEND configure "-DHION_SOURCE_DIR=${HION_SOURCE_DIR}")
  if(GENERATOR)
    list(APPEND configure "-DHION_CODEGEN_EXECUTABLE=${GENERATOR}")
  endif()
endif()
run(${configure})
run("${CMAKE_COMMAND}" --build "${WORK_DIR}/build" -j2)
run("${WORK_DIR}/build/consumer")
set(first "${run_output}")
message(STATUS "consumer (${MODE}), first weights: ${first}")
set(header "${WORK_DIR}/build/hion_generated/plant_planner/plant_planner.hpp")
file(SHA256 "${header}" first_hash)

# Another model in the same file: the build must regenerate both headers and relink.
file(COPY_FILE "${WEIGHTS_B}" "${weights}")
run("${CMAKE_COMMAND}" --build "${WORK_DIR}/build" -j2)
run("${WORK_DIR}/build/consumer")
set(second "${run_output}")
message(STATUS "consumer (${MODE}), second weights: ${second}")
file(SHA256 "${header}" second_hash)
if(first_hash STREQUAL second_hash OR first STREQUAL second)
  message(FATAL_ERROR "changing the weights file did not regenerate the controller")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
message(STATUS "consumer (${MODE}): OK")
