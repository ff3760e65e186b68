#!/usr/bin/env python3
"""Markdown tables from bench/run.sh's raw outputs (stdlib only).

    bench/format.py OUTDIR [--repo REPO]

Reads OUTDIR/{machine.md, flops.json, inference.json, jacobian.json, jacobian48.json, lm.jsonl,
comparison/metrics.json} (whichever exist) and the repository's weights/ (training times and
schedules), writes OUTDIR/{inference,comparison,training,goals}.md and OUTDIR/BENCH.md (all of
them with the machine; through examples/experiments/atomic_write.py), and prints BENCH.md. Times
are Google Benchmark medians over the repetitions; FLOPs are counted (hion-flop-count), not
estimated.
"""
import glob
import importlib.util
import json
import os
import sys

sys.dont_write_bytecode = True  # importing table1.py must not leave __pycache__ in the tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "examples", "experiments"))
from atomic_write import write_atomically  # noqa: E402  (every file written as Hion's tools do)

VARIANTS = [
    ("k2", "K = 2: x_h, x_h', x_h'', u_h (the controller)"),
    ("k2_costate", "K = 2 + co-state λ_h"),
    ("k3", "K = 3: + x_h''', u̇_h"),
    ("k3_costate", "K = 3 + λ_h, λ̇_h (what training evaluates)"),
]


def load_json(path):
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def medians(gbench):
    """{run_name: {"real": s, "cpu": s, "cv": fraction or None, "counters": {...}}} (seconds)."""
    if not gbench:
        return {}
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    rows = {}
    for b in gbench["benchmarks"]:
        name = b.get("run_name", b["name"])
        kind = b.get("aggregate_name")
        if kind not in (None, "median", "cv"):
            continue
        row = rows.setdefault(name, {"real": None, "cpu": None, "cv": None, "counters": {}})
        if kind == "cv":
            row["cv"] = b["cpu_time"]  # a fraction, not a time
            continue
        if kind is None and row["real"] is not None:
            continue  # a single run without aggregates: keep the first
        u = scale[b.get("time_unit", "ns")]
        row["real"] = b["real_time"] * u
        row["cpu"] = b["cpu_time"] * u
        for k, v in b.items():
            if k in ("flops", "special", "FLOP/s", "params"):
                row["counters"][k] = v
    return rows


def fmt_time(s):
    if s is None:
        return "—"
    if s >= 1.0:
        return f"{s:.3g} s"
    if s >= 1e-3:
        return f"{s * 1e3:.3g} ms"
    if s >= 1e-6:
        return f"{s * 1e6:.3g} µs"
    return f"{s * 1e9:.3g} ns"


def fmt_us(s):
    return "—" if s is None else f"{s * 1e6:.3f}"


def fmt_rate(x):
    if x is None:
        return "—"
    for unit, f in (("G", 1e9), ("M", 1e6), ("k", 1e3)):
        if x >= f:
            return f"{x / f:.3g} {unit}"
    return f"{x:.3g}"


def inference_table(out):
    flops = load_json(os.path.join(out, "flops.json"))
    counts = flops["counts"] if flops else {}
    rows = medians(load_json(os.path.join(out, "inference.json")))
    instructions = load_json(os.path.join(out, "callgrind.json")) or {}
    if not rows and not counts:
        return None, {}
    lines = ["## Inference: one evaluation of vdp-compare on the host", "",
             "Per evaluation at (t̂, x_o, x_r) drawn from the training distribution (1024 inputs, "
             "cycled). Time: median over repetitions of the mean per evaluation (CPU time; real in "
             "brackets when it differs by > 5 %). FLOPs: counted with `hion-flop-count` "
             "(add + sub + mul + div; exp calls separately). FLOP/s = FLOPs / time. "
             "× floor: time over the plain forward pass of the same networks in the same scalar "
             "(state generator; both generators for the co-state variants). Instructions: "
             "executed per evaluation under callgrind (`bench/callgrind.sh`, libm included; "
             "deterministic, so comparable across runs on a busy machine).", "",
             "| variant | implementation | scalar | time (µs) | CV | FLOPs | exp | FLOP/s | × floor | instructions |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    summary = {}

    def row(variant_label, impl, scalar, bench_name, count_name, floor_name):
        r = rows.get(bench_name)
        c = counts.get(count_name)
        t = r["cpu"] if r else None
        shown = fmt_us(t)
        if r and r["real"] and t and abs(r["real"] / t - 1) > 0.05:
            shown += f" ({fmt_us(r['real'])})"
        cv = f"{100 * r['cv']:.1f} %" if r and r["cv"] is not None else "—"
        f = c["flops"] if c else None
        rate = f / t if (f and t) else None
        floor = rows.get(floor_name)
        ratio = f"{t / floor['cpu']:.2f}" if (t and floor and floor["cpu"]) else "—"
        lines.append(f"| {variant_label} | {impl} | {scalar} | {shown} | {cv} | "
                     f"{f if f is not None else '—'} | {c['exp'] if c else '—'} | {fmt_rate(rate)} | {ratio} | "
                     f"{'%.0f' % instructions[bench_name] if bench_name in instructions else '—'} |")
        summary[bench_name] = {"seconds": t, "flops": f, "instructions": instructions.get(bench_name)}

    for variant, label in VARIANTS:
        floor = "state_costate" if "costate" in variant else "state"
        for impl, count_prefix in (("template", "template"), ("generated", "generated")):
            for scalar in ("double", "float"):
                cp = "generated_float" if (impl == "generated" and scalar == "float") else count_prefix
                row(f"{variant}: {label}" if (impl == "template" and scalar == "double") else variant,
                    impl, scalar, f"{impl}/{scalar}/{variant}", f"{cp}.{variant}", f"plain/{scalar}/{floor}")
    for floor, label in (("state", "floor: plain forward pass, state generator"),
                         ("state_costate", "floor: plain forward pass, both generators")):
        for scalar in ("double", "float"):
            row(label, "plain loops", scalar, f"plain/{scalar}/{floor}", f"plain.{floor}", None)
    lines.append("")
    lines.append("FLOPs are what each implementation executes: the template model multiplies the "
                 "Taylor coefficients it knows to be zero too (its entry layer sees (t̂ + e, x_o, x_r)), "
                 "the generated code skips them. A float header whose exp is written out in float "
                 "(no libm) has that polynomial counted in its FLOPs (exp column 0); libm's exp "
                 "counts as one call. Instruction counts include libm.")
    return "\n".join(lines) + "\n", summary


def jacobian_table(out):
    rows = medians(load_json(os.path.join(out, "jacobian.json")))
    rows.update(medians(load_json(os.path.join(out, "jacobian48.json"))))
    if not rows:
        return None, {}
    by_width = {}
    for name, r in rows.items():
        parts = name.split("/")
        if len(parts) < 2 or not parts[1].isdigit():
            continue
        by_width.setdefault(int(parts[1]), {})[parts[0]] = r
    lines = ["## Training: Jacobian of the PMP residuals per collocation point", "",
             "Van der Pol, depth 2, one block, both generators of the given width (`jacobian_bench`; "
             "median CPU time per point; the Jet oracle is `ceres::DynamicAutoDiffCostFunction` over "
             "all weights, stride 32).", "",
             "| width | weights | fast path (µs) | residuals only (µs) | Jet oracle (ms) | Jet / fast |",
             "|---|---|---|---|---|---|"]
    summary = {}
    for w in sorted(by_width):
        d = by_width[w]
        fast = d.get("BM_FastJacobian")
        res = d.get("BM_ResidualsOnly")
        jet = d.get("BM_JetJacobian<32>")
        params = next((x["counters"].get("params") for x in d.values() if x["counters"].get("params")), None)
        ratio = jet["cpu"] / fast["cpu"] if (jet and fast) else None
        jet_ms = "%.1f" % (jet["cpu"] * 1e3) if jet else "—"
        ratio_text = "%.0f×" % ratio if ratio else "—"
        lines.append(f"| {w} | {int(params) if params else '—'} | {fmt_us(fast['cpu']) if fast else '—'} | "
                     f"{fmt_us(res['cpu']) if res else '—'} | {jet_ms} | {ratio_text} |")
        summary[w] = ratio
    jet64 = by_width.get(20, {}).get("BM_JetJacobian<64>")
    if jet64:
        lines.append("")
        lines.append(f"Jet oracle with stride 64 at width 20: {jet64['cpu'] * 1e3:.1f} ms.")
    return "\n".join(lines) + "\n", summary


def lm_table(out):
    path = os.path.join(out, "lm.jsonl")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        runs = [json.loads(l) for l in f if l.strip()]
    if not runs:
        return None
    lines = ["## Training: seconds per Levenberg–Marquardt iteration", "",
             "One LM stage of `hion::train::Train` (vdp-compare's problem, "
             f"{runs[0]['threads']} threads) from fresh weights (`hion-lm-iteration`), by each "
             "solver: `lm` (Ceres, dense normal Cholesky in Eigen), `lm_blas` (the trainer's own, "
             "normal equations on OpenBLAS), `lm_blas:mixed` (its single-precision normal "
             "equations). Wall time of the whole call over the iterations, and the solver's split: "
             "residual & Jacobian evaluation, linear solver (forming and factoring JᵀJ, solves). "
             "× lm: the `lm` row's time per iteration over this row's.", "",
             "| solver | width | points | weights | s / iteration | Jacobian s / it. | "
             "linear solver s / it. | × lm |",
             "|---|---|---|---|---|---|---|---|"]
    ceres = {(r['width'], r['points']): r['seconds_per_iteration'] for r in runs
             if r.get('solver', 'lm') == 'lm'}
    for r in runs:
        base = ceres.get((r['width'], r['points']))
        ratio = f"{base / r['seconds_per_iteration']:.2f}" if base else "—"
        lines.append(f"| {r.get('solver', 'lm')} | {r['width']} | {r['points']} | {r['params']} | "
                     f"{r['seconds_per_iteration']:.3g} | {r['jacobian_seconds_per_iteration']:.3g} | "
                     f"{r['linear_solver_seconds_per_iteration']:.3g} | {ratio} |")
    normal = os.path.join(out, "normal.jsonl")
    if os.path.exists(normal):
        with open(normal) as f:
            rows = [json.loads(l) for l in f if l.strip()]
        lines += ["", "### The normal equations alone", "",
                  "`hion-normal-equations`: JᵀJ of a random row-major J (residuals × weights) and "
                  "its Cholesky, median of 3: `eigen` as Ceres runs it (Eigen `rankUpdate` and "
                  "`LLT`, one thread), `blas64`/`blas32` the trainer's (OpenBLAS over column panels "
                  "on the given threads; Cholesky on one; blas32 includes casting J to float). "
                  "GFLOP/s of the product counted as residuals × weights².", "",
                  "| candidate | threads | residuals | weights | JᵀJ (s) | GFLOP/s | Cholesky (s) | "
                  "max rel. diff. |",
                  "|---|---|---|---|---|---|---|---|"]
        for r in rows:
            diff = f"{r['max_rel_diff']:.2g}" if 'max_rel_diff' in r else "—"
            lines.append(f"| {r['candidate']} | {r['threads']} | {r['residuals']} | {r['params']} | "
                         f"{r['product_s']:.3g} | {r['product_gflops']:.3g} | {r['cholesky_s']:.3g} | "
                         f"{diff} |")
    return "\n".join(lines) + "\n"


def schedule_text(schedule):
    parts = []
    for s in schedule:
        t = f", t̂ power {s['time_power']:g}" if s.get("time_power", 1) != 1 else ""
        parts.append(f"{s['solver']} {s['rounds']}×{s['iterations']} it. @ {s['points']} pts{t}")
    return "; ".join(parts)


def training_times_table(repo):
    path = os.path.join(repo, "weights", "training-times.txt")
    if not os.path.exists(path):
        return None
    lines = ["## Training: time to train each shipped controller", "",
             "From `weights/training-times.txt` (wall time of `weights/train-all.sh` when the "
             "controllers were trained, on this 2-core machine — not re-measured by this run); "
             "solver iterations and schedule from each weights file's provenance. Rows marked "
             "`--init` are fine-tunes of the named parent (their time is the fine-tune's only).", "",
             "| controller | time | iterations | s / iteration (mean) | weights | schedule |",
             "|---|---|---|---|---|---|"]
    with open(path) as f:
        for line in f:
            if ":" not in line:
                continue
            name, t = line.split(":", 1)
            name = name.strip()
            seconds = float(t.strip().split()[0])
            w = load_json(os.path.join(repo, "weights", name + ".json"))
            iters, sched, params, parent = None, "", None, ""
            if w:
                p = w.get("provenance", {})
                iters = p.get("iterations")
                sched = schedule_text(p.get("config", {}).get("schedule", []))
                if "state_generator" in w:
                    params = len(w["state_generator"]["params"]) + len(w["costate_generator"]["params"])
                elif "params" in w:
                    params = len(w["params"])
                if p.get("parent"):
                    parent = " (`--init` " + os.path.basename(p["parent"]) + ")"
            per = f"{seconds / iters:.3g}" if iters else "—"
            lines.append(f"| {name}{parent} | {seconds:.0f} s | {iters or '—'} | {per} | {params or '—'} | {sched} |")
    return "\n".join(lines) + "\n"


def comparison_table(out, repo, inference):
    metrics = load_json(os.path.join(out, "comparison", "metrics.json"))
    if not metrics:
        return None, {}
    spec = importlib.util.spec_from_file_location(
        "table1", os.path.join(repo, "examples", "experiments", "table1.py"))
    table1 = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(table1)
    runs = {r["label"]: r for r in metrics["runs"] if "compute" in r}
    hion = runs.get("hion-0.5")
    duration = next(iter(runs.values()))["duration"] if runs and "duration" in next(iter(runs.values())) else None
    lines = ["## Cost per control step in the comparison scenario", "",
             "hion-sim on `examples/experiments/scenarios/fig11-comparison.json`"
             + (f" ({duration:g} s simulated)" if duration else "") +
             "; per control step as in Table 1 (`table1.py`'s `compute_per_step`): an MPC's solve "
             "per observation or re-plan, Hion's plan evaluation per tick (template runtime, double, "
             "wall clock inside the simulation). Ratio: median per step over Hion's (hion-0.5).", "",
             "| controller | compute per control step (median / max) | per re-plan (median) | × Hion per step | × Hion per re-plan |",
             "|---|---|---|---|---|"]
    summary = {}
    order = ["slmpc-0.5", "pinc-0.5", "ideal-nmpc-0.5", "ideal-nmpc-2.5", "hion-every-tick", "hion-0.5", "hion-2.5"]
    labels = [l for l in order if l in runs] + [l for l in runs if l not in order]
    h_step = table1.compute_per_step(hion)[0] if hion else None
    h_replan = hion["compute"].get("per_observation_or_replan_median_s") if hion else None
    for label in labels:
        r = runs[label]
        med, mx = table1.compute_per_step(r)
        replan = r["compute"].get("per_observation_or_replan_median_s")
        ratio = f"{med / h_step:.3g}" if h_step else "—"
        ratio_r = f"{replan / h_replan:.3g}" if (h_replan and replan) else "—"
        lines.append(f"| {label} | {fmt_time(med)} / {fmt_time(mx)} | {fmt_time(replan)} | {ratio} | {ratio_r} |")
        summary[label] = med
    bench = inference.get("template/double/k2", {}).get("seconds")
    if bench:
        ratio = f"{bench / h_step:.3g}" if h_step else "—"
        lines.append(f"| Hion, `inference_bench` template/double/k2 | {fmt_time(bench)} | — | {ratio} | — |")
        summary["bench"] = bench
    lines.append("")
    lines.append("The full Table 1 of this run (J, tracking, |u|) is in `TABLE1.md` next to this file.")
    return "\n".join(lines) + "\n", summary


def cortex_m_section(out):
    """OUTDIR/cortex-m.md (bench/cortex-m/run.sh's table) and the M4F -O3 generated K = 2
    instructions per FLOP (exp as one call) read from it, or ("", None)."""
    path = os.path.join(out, "cortex-m.md")
    if not os.path.exists(path):
        return "", None
    with open(path) as f:
        text = f.read()
    per_flop = None
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) > 7 and cells[0] == "M4F" and cells[1] == "O3" and cells[2].startswith("generated, x_h u_h"):
            try:
                per_flop = float(cells[7])
            except ValueError:
                pass
    return "## Cortex-M (QEMU -icount; bench/cortex-m/run.sh)\n\n" + text, per_flop


def goals_table(inference, jacobian, comparison, m4f_per_flop=None):
    lines = ["## Goals (issue #7)", "",
             "| goal | measured | bar | ratio | |", "|---|---|---|---|---|"]
    g = inference.get("generated/float/k2", {}).get("seconds")
    if g:
        lines.append(f"| generated float evaluation (k2) ≤ 0.5 µs | {g * 1e6:.3f} µs | 0.5 µs | "
                     f"{g / 0.5e-6:.2f} of the bar | {'met' if g <= 0.5e-6 else 'MISSED'} |")
    if m4f_per_flop is not None:
        lines.append(f"| ≤ 1.3 Cortex-M4F instructions per FLOP (generated float, K = 2, -O3; exp as one call) | "
                     f"{m4f_per_flop:.2f} | 1.3 | {m4f_per_flop / 1.3:.2f} of the bar | "
                     f"{'met' if m4f_per_flop <= 1.3 else 'MISSED'} |")
    nmpc = comparison.get("ideal-nmpc-0.5")
    hion = comparison.get("hion-0.5")
    if nmpc and hion:
        r = nmpc / hion
        lines.append(f"| Hion ≥ 1000× cheaper per control step than ideal NMPC (hion-sim, Δ = 0.5 s) | "
                     f"{r:.3g}× | 1000× | {r / 1000:.3g} × the bar | {'met' if r >= 1000 else 'MISSED'} |")
    if nmpc and comparison.get("bench"):
        r = nmpc / comparison["bench"]
        lines.append(f"| the same against `inference_bench` template/double/k2 | {r:.3g}× | 1000× | "
                     f"{r / 1000:.3g} × the bar | {'met' if r >= 1000 else 'MISSED'} |")
    j = jacobian.get(20)
    if j:
        lines.append(f"| Jacobian fast path ≥ 30× the Jet path (width 20) | {j:.0f}× | 30× | "
                     f"{j / 30:.3g} × the bar | {'met' if j >= 30 else 'MISSED'} |")
    return "\n".join(lines) + "\n"


def main():
    args = sys.argv[1:]
    if not args:
        sys.exit("usage: format.py OUTDIR [--repo REPO]")
    out = args[0]
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    if "--repo" in args:
        repo = args[args.index("--repo") + 1]
    sections = []
    machine = os.path.join(out, "machine.md")
    if os.path.exists(machine):
        with open(machine) as f:
            sections.append(("machine", f.read()))
    inf_md, inference = inference_table(out)
    jac_md, jacobian = jacobian_table(out)
    lm_md = lm_table(out)
    times_md = training_times_table(repo)
    cmp_md, comparison = comparison_table(out, repo, inference)
    cortex_m_md, m4f_per_flop = cortex_m_section(out)
    goals_md = goals_table(inference, jacobian, comparison, m4f_per_flop)
    with open("/proc/loadavg") as f:
        load_end = " ".join(f.read().split()[:3])
    goals_md += f"\nLoad average at the end of the run: {load_end}.\n"
    training_md = "\n".join(x for x in (jac_md, lm_md, times_md) if x)
    for name, md in (("goals", goals_md), ("inference", inf_md), ("comparison", cmp_md),
                     ("training", training_md)):
        if md:
            write_atomically(os.path.join(out, name + ".md"), md.encode("utf-8"))
            sections.append((name, md))
    if cortex_m_md:
        sections.append(("cortex-m", cortex_m_md))
    # machine first, then goals, the rest in the order above
    text = "# Hion benchmarks\n\n" + "\n".join(md for _, md in sections)
    write_atomically(os.path.join(out, "BENCH.md"), text.encode("utf-8"))
    print(text)


if __name__ == "__main__":
    main()
