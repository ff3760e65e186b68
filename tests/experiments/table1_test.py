#!/usr/bin/env python3
"""examples/experiments/table1.py on made-up metrics: the limit of the unbounded table against the
Euler–Lagrange formula evaluated here, the bounded table's ratios to the bounded ideal NMPC at
each sampling period, the cost and the command jumps from the metrics, and its bars met or missed
as the numbers say.

    table1_test.py REPO
"""
import math
import os
import sys

from script_check import Checks, run_script

repo = sys.argv[1]
script = os.path.join(repo, "examples", "experiments", "table1.py")


def run(label, kind, period, j, saturation=None, jump=None):
    r = {"label": label, "J": j, "tracking": j / 2, "max_abs_u": 20.0, "sampling_period": period,
         "controller": {"kind": kind, "horizon": 2.5},
         "cost": {"error_weight": [1.0], "state_weight": [0.0, 0.1]},
         "initial_state": [1.0, 0.0], "references": [[0.0, 0.0], [5.0, -0.5]],
         "compute": {"per_tick_median_s": 1e-6, "per_tick_max_s": 2e-6,
                     "per_observation_or_replan_median_s": 0.1,
                     "per_observation_or_replan_max_s": 0.2, "per_second_of_operation": 0.01}}
    if saturation is not None:
        r["faults"] = {"saturation": saturation}
        r["cost"]["control_weight"] = [0.01]
    if jump is not None:
        r["observation_jump"] = {"count": 37, "p99": jump / 2, "max": jump}
    return r


def table(runs):
    return run_script(script, {"runs": runs})


checks = Checks()
expect = checks.expect


# Unbounded: J_limit = Σ e² √(w_e w_v) coth(√(w_e/w_v) T) over the steps 1 and 0.5.
out = table([run("hion-0.5", "hion", 0.5, 1.0), run("ideal-nmpc-0.5", "ideal-nmpc", 0.5, 0.95)])
limit = (1.0 + 0.25) * math.sqrt(0.1) / math.tanh(math.sqrt(10.0) * 2.5)
expect(f"J_limit (calculus of variations, unbounded u) = {limit:.4f}" in out, "unbounded limit")
expect("| hion-0.5 | 0.5 s | 1.0000 | " + f"{1.0 / limit:.3f}" in out, "unbounded ratio")

# Bounded: each run against the bounded ideal NMPC of its period; the bars as the numbers say.
runs = [run("ideal-nmpc-0.5", "ideal-nmpc", 0.5, 1.0, 20), run("ideal-nmpc-2.5", "ideal-nmpc", 2.5, 1.1, 20),
        run("clamped-hion-0.5", "hion", 0.5, 1.015, 20), run("hion-0.5", "hion", 0.5, 1.01, 20, jump=0.15),
        run("hion-2.5", "hion", 2.5, 1.2, 20, jump=0.5), run("slmpc-0.5", "slmpc", 0.5, 1.5, 20)]
out = table(runs)
expect("Table 1, bounded: the comparison scenario with |u| ≤ 20" in out, "bounded title")
expect("L = (x₀ − x_r)² + x₁²/10 + u²/100" in out, "the cost from the metrics")
expect("| hion-0.5 | 0.5 s | 1.01000 | 1.0100 |" in out, "ratio at 0.5 s")
expect("| 0.075 / 0.15 (0.38 % / 0.75 %) |" in out, "jump column as % of the bound")
expect("| hion-2.5 | 2.5 s | 1.20000 | 1.0909 |" in out, "ratio at 2.5 s against the 2.5 s NMPC")
expect("- met: J_Hion(0.5) = 1.01000 ≤ 1.02 × J_NMPC,bounded(0.5) = 1.02000" in out, "bar met")
expect("- MISSED: J_Hion(2.5) = 1.20000 ≤ 1.02 × J_NMPC,bounded(2.5) = 1.12200" in out, "bar missed")
expect("- met: J_Hion(0.5) = 1.01000 < J_clamped(0.5) = 1.01500" in out, "clamped bar")
expect("- met: J_Hion(0.5) = 1.01000 < J_slmpc-0.5 = 1.50000" in out, "slmpc bar")
expect("- met: hion-0.5: max command jump at observations 0.15 ≤ 1 % of the bound = 0.2" in out, "jump bar")
expect("- MISSED: hion-2.5: max command jump at observations 0.5 ≤ 1 % of the bound = 0.2" in out,
       "jump bar missed")
out = table([r for r in runs if not r["label"].startswith("hion")])
expect("No bounded Hion run in this scenario yet" in out, "no Hion row")

checks.finish("table1_test", out)
