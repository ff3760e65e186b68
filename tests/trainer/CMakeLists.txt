# hion::trainer (trainer/): the PMP residuals' Jacobian, training (same bytes, resume), the
# schedule runner, the held-out evaluation, the shipped weights against their bars.
set_property(DIRECTORY PROPERTY LABELS trainer)  # ctest -L trainer (tests/README.md)
hion_add_test(pmp_cost_test hion::trainer)
hion_add_test(trainer_test hion::trainer)
hion_add_test(schedule_test hion::trainer)
hion_add_test(levenberg_marquardt_test hion::trainer)
hion_add_test(evaluation_test hion::trainer)
hion_add_test(pmp_residuals_test hion::trainer)
hion_add_test(optimality_test hion::trainer)
target_compile_definitions(optimality_test PRIVATE HION_TEST_DATA_DIR="${HION_TEST_DATA_DIR}")
add_test(NAME hion_train_cli_same_bytes
         COMMAND ${CMAKE_COMMAND} -DTRAIN=$<TARGET_FILE:hion-train>
                 -DEVALUATE=$<TARGET_FILE:hion-evaluate>
                 -DCONFIG=${HION_TEST_DATA_DIR}/tiny-double-integrator.config.json
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_train_twice
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_train_twice.cmake)
add_test(NAME hion_train_cli_snapshots
         COMMAND ${CMAKE_COMMAND} -DTRAIN=$<TARGET_FILE:hion-train>
                 -DEVALUATE=$<TARGET_FILE:hion-evaluate>
                 -DCONFIG=${HION_TEST_DATA_DIR}/small-double-integrator.config.json
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_snapshots
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_snapshots.cmake)
add_test(NAME hion_evaluate_cli_progress
         COMMAND ${CMAKE_COMMAND} -DEVALUATE=$<TARGET_FILE:hion-evaluate>
                 -DWEIGHTS=${PROJECT_SOURCE_DIR}/weights/double-integrator.json
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_evaluate_progress.cmake)
hion_add_test(shipped_weights_test hion::trainer)
target_compile_definitions(shipped_weights_test PRIVATE HION_WEIGHTS_DIR="${PROJECT_SOURCE_DIR}/weights")
