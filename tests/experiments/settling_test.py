#!/usr/bin/env python3
"""examples/experiments/settling.py on made-up metrics: each Hion run against the ideal NMPC at
its own period, the every-tick run against the shortest period the NMPC ran at, the unbounded
tracker beside, and the bars met or missed as the numbers say.

    settling_test.py REPO
"""
import os
import sys

from script_check import Checks, run_script

repo = sys.argv[1]
script = os.path.join(repo, "examples", "experiments", "settling.py")


def run(label, kind, period, j, final_error=1e-3):
    controller = {"kind": kind, "horizon": 5.0}
    if kind == "hion":
        controller.update(weights="w.json", actuator_limits={"u_min": [-20.0], "u_max": [20.0]})
    return {"label": label, "J": j, "tracking": j / 2, "max_abs_u": 13.0, "final_error": final_error,
            "sampling_period": period, "controller": controller,
            "cost": {"referenced": [0], "error_weight": [1.0], "state_weight": [0.0, 0.0],
                     "control_weight": [0.01]},
            "initial_state": [0.0, 0.0], "duration": 30.0,
            "plant": {"system": "van_der_pol", "constants": {"mu": 1.0}},
            "references": [[0.0, 1.0], [10.0, -0.5]]}


def table(*metrics):
    return run_script(script, *metrics)


checks = Checks()
expect = checks.expect


bounded = {"scenario": "made-up", "runs": [
    run("every-tick", "hion", "every tick", 2.02, final_error=5e-4),
    run("0.5", "hion", 0.5, 2.1, final_error=2e-3),
    run("ideal-nmpc-0.1", "ideal-nmpc", 0.1, 2.0),
    run("ideal-nmpc-0.5", "ideal-nmpc", 0.5, 2.0)]}
unbounded = {"runs": [run("every-tick", "hion", "every tick", 7.6, final_error=0.4)]}
out = table(bounded, unbounded)
expect("L = (x₀ − x_r)² + u²/100, |u| ≤ 20, horizon 5 s" in out, "the problem from the metrics")
expect("| 1 tick | 2.02000 | 2.00000 (at 0.1 s) | 1.0100 | 0.0005 |" in out, "every tick vs 0.1 s")
expect("| 7.6000 / 0.4 / 13 |" in out, "the unbounded tracker beside")
expect("| 0.5 s | 2.10000 | 2.00000 | 1.0500 |" in out, "0.5 s vs its own period")
expect("- met: Δ = 1 tick: J / J_NMPC = 1.0100 ≤ 1.02" in out, "J bar met")
expect("- met: every tick: final error 0.0005 ≤ 1e-3" in out, "final error bar met")
expect("- MISSED: Δ = 0.5 s: J / J_NMPC = 1.0500 ≤ 1.02" in out, "J bar missed")

expect("van_der_pol (mu = 1) from (0.0, 0.0), 30 s" in out, "the plant from the metrics")
expect("turnpike" in out and "removes the offset" in out, "the offset of w u² explained")

# Measured from the equilibrium input: the cost says so, and the table says why it settles.
for r in bounded["runs"]:
    r["cost"]["control_origin"] = "equilibrium"
out = table(bounded, unbounded)
expect("L = (x₀ − x_r)² + (u − u_eq)²/100, |u| ≤ 20" in out, "the origin in L")
expect("L vanishes on the reference" in out and "removes the offset" not in out,
       "the equilibrium origin's paragraph instead")

checks.finish("settling_test", out)
