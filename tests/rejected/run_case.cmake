# One rejected-input test: runs case CASE of cases.cmake (lib.cmake says how) and checks that
# docs/rejected-inputs.md (REJ_TABLE) holds exactly the row this run gives.
#   cmake -DCASE=<tool>.<case> -DREJ_REPO=... -DREJ_SOURCE=... -DREJ_WORK=... -DREJ_TOOL_PATH=...
#         -DREJ_MEMORY_LIMIT=... -DREJ_TABLE=... -P run_case.cmake
cmake_minimum_required(VERSION 3.25)
include("${REJ_SOURCE}/lib.cmake")

function(rejected_case name)
  if(NOT name STREQUAL CASE)
    return()
  endif()
  rejected_parse_case()
  _rej_run("${name}")
  set_property(GLOBAL PROPERTY REJ_FOUND TRUE)
  if(REJ_SKIPPED)
    message("REJECTED-CASE-SKIPPED: ${REJ_SKIPPED}")
    return()
  endif()
  if(REJ_FAILURES)
    message(FATAL_ERROR "rejected.${name} failed")
  endif()
  _rej_table_row("${REJ_TABLE}" "${name}" committed)
  if(committed STREQUAL REJ_ROW_UNRECORDED)
    message("rejected.${name}: its row was not recorded (the table was made as root); this run "
            "could do the case: regenerate the table as this user to record it\n  now: ${REJ_ROW}")
    return()
  endif()
  if(NOT committed STREQUAL REJ_ROW)
    message(FATAL_ERROR "rejected.${name}: the row of ${REJ_TABLE} is not what the tool does now; "
            "regenerate it with tests/rejected/make-table.sh\n  table: ${committed}\n  now:   ${REJ_ROW}")
  endif()
  message("rejected.${name}: ${REJ_ROW}")
endfunction()

include("${REJ_SOURCE}/cases.cmake")
get_property(found GLOBAL PROPERTY REJ_FOUND)
if(NOT found)
  message(FATAL_ERROR "no case ${CASE} in cases.cmake")
endif()
