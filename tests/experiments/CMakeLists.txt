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
