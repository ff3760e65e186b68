# hion::experiments (experiments/): hion-sim, the Table 1 comparison, fault injection.
set_property(DIRECTORY PROPERTY LABELS experiments)  # ctest -L experiments (tests/README.md)
# hion-sim (sim/, docs/experiments.md): the scenario reader's rejections, the tool's outputs
# against independent checks (trapezoid J from the CSV, the double integrator's closed form).
if(TARGET hion-sim)
  hion_add_test(hion_sim_test hion::experiments)
  add_dependencies(hion_sim_test hion-sim)
  target_compile_definitions(hion_sim_test PRIVATE
    HION_SIM_EXE="$<TARGET_FILE:hion-sim>"
    HION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HION_SCENARIO_DATA_DIR="${HION_TEST_DATA_DIR}/scenarios"
    HION_SIM_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/hion_sim_test_out")
endif()

# Issue #27: a scenario's relative paths tried next to it, in --repo and in the tool's shipped
# directory only (files no other user controls), NUL refused; a run that is not finite fails
# hion-sim.
if(TARGET hion-sim)
  hion_add_test(input_lookup_test hion::experiments GTest::gmock)
  add_dependencies(input_lookup_test hion-sim)
  target_compile_definitions(input_lookup_test PRIVATE
    HION_SIM_EXE="$<TARGET_FILE:hion-sim>"
    HION_REJECTED_INPUTS="${PROJECT_SOURCE_DIR}/tests/rejected/inputs"
    HION_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")
endif()

# The comparison of Table 1, shortened (tests/data/scenarios/comparison-short.json).
if(TARGET hion::experiments)
  hion_add_test(comparison_test hion::experiments)
  target_compile_definitions(comparison_test PRIVATE
    HION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HION_SCENARIO_DATA_DIR="${HION_TEST_DATA_DIR}/scenarios")
endif()

# Fault-injection HIL (issue #6; sim/include/hion/sim/faults.h): the comparison scenario under
# sensor noise, delay, dropouts, jitter, actuator saturation and NaN bursts; the sensor model
# against a coasting plant; the "faults" scenario block; the training box of the "hion" kind.
if(TARGET hion::experiments)
  hion_add_test(fault_hil_test hion::experiments)
  target_compile_definitions(fault_hil_test PRIVATE
    HION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HION_SCENARIO_DATA_DIR="${HION_TEST_DATA_DIR}/scenarios")
endif()

# Issue #14 in every reader: counts and indices made of real input range-checked where read
# (configs, weights, scenarios, PINC), NUL and trailing bytes after a document.
if(TARGET hion::experiments)
  hion_add_test(input_ranges_test hion::experiments GTest::gmock)
  hion_add_test(trailing_bytes_test hion::experiments hion::trainer GTest::gmock)
  foreach(t input_ranges_test trailing_bytes_test)
    target_compile_definitions(${t} PRIVATE
      HION_REJECTED_INPUTS="${PROJECT_SOURCE_DIR}/tests/rejected/inputs"
      HION_WEIGHTS_DIR="${PROJECT_SOURCE_DIR}/weights"
      HION_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")
  endforeach()
endif()

# hion-sim's outputs: links planted under its temporary files' names are never followed.
if(TARGET hion-sim)
  add_test(NAME hion_sim_outputs
           COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:hion-sim>
                   -DINPUTS=${PROJECT_SOURCE_DIR}/tests/rejected/inputs
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/hion_sim_outputs
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/hion_sim_outputs.cmake)
endif()

# examples/experiments/table1.py (Table 1 and the bounded Table 1) and settling.py (the
# every-tick settling table) on made-up metrics; plot.py on a short comparison run, on hostile
# names and planted links (skipped without gnuplot's pngcairo); run-all.sh's own writes.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND AND TARGET hion-sim)
  add_test(NAME experiments_plot
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.py
                   $<TARGET_FILE:hion-sim> ${PROJECT_SOURCE_DIR}
                   ${HION_TEST_DATA_DIR}/scenarios/comparison-short.json)
  set_tests_properties(experiments_plot PROPERTIES SKIP_RETURN_CODE 77)
endif()
if(Python3_Interpreter_FOUND)
  add_test(NAME experiments_run_all_writes
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_all_test.py ${PROJECT_SOURCE_DIR})
  add_test(NAME experiments_table1
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/table1_test.py ${PROJECT_SOURCE_DIR})
  add_test(NAME experiments_settling
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/settling_test.py ${PROJECT_SOURCE_DIR})
endif()

# The baselines of Table 1 bounded from both sides through hion-sim's controller kinds: a linear
# problem's known answer, and Van der Pol against the ideal NMPC with the same moves.
if(TARGET hion::experiments)
  hion_add_test(baseline_bounds_test hion::experiments)
  target_compile_definitions(baseline_bounds_test PRIVATE HION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
