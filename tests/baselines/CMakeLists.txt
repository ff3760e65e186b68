# hion::baselines, hion::pinc (baselines/).
set_property(DIRECTORY PROPERTY LABELS baselines)  # ctest -L baselines (tests/README.md)
# PINC baseline (baselines/pinc.cmake): network, trainer and MPC against Jet, RK4 and
# closed-loop oracles; reads weights/pinc-vdp.json.
hion_add_test(pinc_test hion::pinc hion::sim)
target_compile_definitions(pinc_test PRIVATE HION_WEIGHTS_DIR="${PROJECT_SOURCE_DIR}/weights")

# Baselines of the paper's Table 1 (baselines/): ideal NMPC and SLMPC against their oracles.
hion_add_test(baselines_test hion::baselines hion::sim hion::model)
target_compile_definitions(baselines_test PRIVATE HION_WEIGHTS_DIR="${PROJECT_SOURCE_DIR}/weights")

# The baselines' objectives (PINC's, SLMPC's predicted cost) against an independent fine
# quadrature of L along their own rollouts, the control term measured from the equilibrium input.
hion_add_test(baseline_objectives_test hion::pinc hion::baselines)
target_compile_definitions(baseline_objectives_test PRIVATE HION_WEIGHTS_DIR="${PROJECT_SOURCE_DIR}/weights")
