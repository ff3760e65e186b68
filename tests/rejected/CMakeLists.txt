# Inputs the tools must reject cleanly (issue #6), at the command-line level.
#
#   rejected.<tool>.<case>      one test per row of docs/rejected-inputs.md (cases.cmake, lib.cmake)
#   rejected.table              the table lists every case, no more (make-table.sh rewrites it)
#   hion_train_cli_diverges     training that diverges: exit 1, no weights, last checkpoint intact
#   hion_train_cli_interrupted  SIGKILL during training: every file left loads; resuming gives the
#                               bytes of an uninterrupted run
#   hion_train_cli_terminated   SIGTERM/SIGINT: the printed resume command gives those bytes
# All labelled `rejected`: ctest -L rejected.
foreach(tool hion-train hion-evaluate hion-codegen hion-sim hion-train-pinc)
  if(NOT TARGET ${tool})
    message(STATUS "tests/rejected: no target ${tool}; the rejected-input tests are not registered")
    return()
  endif()
endforeach()

# Tools run under an address-space limit, so an input that made one allocate its absurd size
# fails its case instead of swapping the machine. Not under the sanitizers, which reserve
# terabytes of address space.
find_program(HION_PRLIMIT prlimit)
set(_rejected_memory_limit 0)
if(HION_PRLIMIT AND NOT HION_SANITIZE)
  math(EXPR _rejected_memory_limit "512 * 1024 * 1024")
endif()

set(_rejected_common
  -DREJ_REPO=${PROJECT_SOURCE_DIR}
  -DREJ_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}
  -DREJ_WORK=${CMAKE_CURRENT_BINARY_DIR}/work
  "-DREJ_TOOL_PATH=$<TARGET_FILE_DIR:hion-train>:$<TARGET_FILE_DIR:hion-codegen>:$<TARGET_FILE_DIR:hion-sim>:$<TARGET_FILE_DIR:hion-train-pinc>"
  -DREJ_MEMORY_LIMIT=${_rejected_memory_limit}
  -DREJ_TABLE=${PROJECT_SOURCE_DIR}/docs/rejected-inputs.md)

# One test per case: cases.cmake read with rejected_case() registering instead of running.
function(rejected_case name)
  add_test(NAME rejected.${name}
           COMMAND ${CMAKE_COMMAND} -DCASE=${name} ${_rejected_common}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_case.cmake)
  set_tests_properties(rejected.${name} PROPERTIES LABELS rejected TIMEOUT 60
                       SKIP_REGULAR_EXPRESSION "REJECTED-CASE-SKIPPED")
endfunction()
include(cases.cmake)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS cases.cmake)

add_test(NAME rejected.table
         COMMAND ${CMAKE_COMMAND} -DMODE=check-list ${_rejected_common}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/make_table.cmake)

add_test(NAME hion_train_cli_diverges
         COMMAND ${CMAKE_COMMAND} -DTRAIN=$<TARGET_FILE:hion-train>
                 -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/inputs/diverges-mid-run.config.json
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/diverges
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/train_diverges.cmake)

add_test(NAME hion_train_cli_interrupted
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/train_interrupted.sh $<TARGET_FILE:hion-train>
                 ${CMAKE_CURRENT_SOURCE_DIR}/inputs/interrupted.config.json
                 ${CMAKE_CURRENT_BINARY_DIR}/interrupted)
add_test(NAME hion_train_cli_terminated
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/train_terminated.sh $<TARGET_FILE:hion-train>
                 ${CMAKE_CURRENT_SOURCE_DIR}/inputs/interrupted.config.json
                 ${CMAKE_CURRENT_BINARY_DIR}/terminated)
add_test(NAME hion_train_cli_unwritable
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/train_unwritable.sh $<TARGET_FILE:hion-train>
                 ${CMAKE_CURRENT_SOURCE_DIR}/inputs/interrupted.config.json
                 ${CMAKE_CURRENT_BINARY_DIR}/unwritable)
set_tests_properties(hion_train_cli_diverges hion_train_cli_interrupted hion_train_cli_terminated
                     hion_train_cli_unwritable
                     rejected.table
                     PROPERTIES LABELS rejected TIMEOUT 120)
