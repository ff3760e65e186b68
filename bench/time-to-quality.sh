#!/usr/bin/env bash
# Time to quality: the trainer before lm_blas and the trainer now, side by side in one run, on
# the comparison controller's problem (vdp-compare), from the same seed.
#
#   bench/time-to-quality.sh [OUTDIR]        default OUTDIR: out/time-to-quality
#
#   old  bench/time-to-quality/vdp-compare-ceres.config.json: the schedule vdp-compare was
#        trained with before (Ceres L-BFGS 3000 iterations, then Ceres LM; its base and its
#        fine-tune as one run from scratch);
#   new  weights/vdp-compare.config.json: the shipped controller's config, the same problem
#        from scratch with lm_blas only (8×15 iterations at 1000 points, 12×8 at 3000 with t̂
#        power 2, 28×8 at 3000 with t̂ power 3).
#
# Each run is `hion-train --snapshots`: after every round, 64 held-out samples (hion-evaluate's
# default seed, no oracle, 1000 quadrature intervals) give the terminal error and J_h / J_lim
# against wall time (the check's own time is recorded and subtracted). The old run is stopped
# after OLD_BUDGET seconds (default 2400: on a quiet 2-core machine the whole old schedule takes
# about 31 minutes; weights/training-times.txt's 108 were measured on a loaded one), the new
# after NEW_BUDGET (default 1200). Writes OUTDIR/{old,new}/ (rounds.tsv, the round-NNNN.json
# snapshots), OUTDIR/time-to-quality.md (table: every round, and the first time each run meets
# the bars) and, with gnuplot, OUTDIR/time-to-quality.png (each through
# examples/experiments/atomic_write.py: a link planted in OUTDIR is replaced, never followed;
# hion-train writes its own files the same way). BUILD_DIR (default build) gives
# hion-train, built if missing. RUNS (default "old new") names the runs to train; a run left out
# is read from OUTDIR/NAME/rounds.tsv of an earlier call (e.g. RUNS=new after a change to the
# new trainer, keeping the 30-minute old run).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/.." && pwd)
. "$repo/scripts/lib/atomic_write.sh"
out=${1:-$repo/out/time-to-quality}
build=${BUILD_DIR:-$repo/build}
train=$build/trainer/hion-train
if [ ! -x "$train" ]; then
  [ -f "$build/CMakeCache.txt" ] || cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j2 --target hion-train >/dev/null
fi
mkdir -p "$out"

run() {  # name config budget
  local name=$1 config=$2 budget=$3
  rm -rf "${out:?}/$name"
  mkdir -p "$out/$name"
  echo "time-to-quality.sh: $name ($config), at most $budget s" >&2
  local status=0
  timeout --signal=TERM "$budget" "$train" "$config" -o "$out/$name/final.json" \
    --checkpoint "$out/$name/checkpoint.json" --snapshots "$out/$name" --quiet || status=$?
  # 124: stopped at the budget, which is expected of the old trainer.
  if [ "$status" -ne 0 ] && [ "$status" -ne 124 ]; then
    echo "time-to-quality.sh: $name: hion-train failed ($status)" >&2
    exit 1
  fi
}
runs=" ${RUNS:-old new} "
for name in old new; do
  if [[ "$runs" != *" $name "* ]] && [ ! -f "$out/$name/rounds.tsv" ]; then
    echo "time-to-quality.sh: RUNS leaves out '$name' but $out/$name/rounds.tsv does not exist" >&2
    exit 2
  fi
done
[[ "$runs" == *" old "* ]] && run old "$here/time-to-quality/vdp-compare-ceres.config.json" "${OLD_BUDGET:-2400}"
[[ "$runs" == *" new "* ]] && run new "$repo/weights/vdp-compare.config.json" "${NEW_BUDGET:-1200}"

python3 - "$out" "$repo/examples/experiments" <<'PY'
import csv, math, os, sys
sys.dont_write_bytecode = True
sys.path.insert(0, sys.argv[2])
from atomic_write import write_atomically
out = sys.argv[1]
bars = {"terminal": 1e-3, "ratio": 1.02}  # RESULTS.md: terminal error median, J_h / J_lim median
runs = {}
for name in ("old", "new"):
    rows, spent = [], 0.0
    with open(os.path.join(out, name, "rounds.tsv")) as f:
        for r in csv.DictReader(f, delimiter="\t"):
            spent += float(r["check_s"])
            # Wall time of training alone: the checks of this and earlier rounds taken out.
            rows.append({"round": int(r["round"]), "stage": int(r["stage"]),
                         "minutes": (float(r["elapsed_s"]) - spent + float(r["check_s"])) / 60,
                         "terminal": float(r["terminal_median"]),
                         "ratio": float(r["limit_ratio_median"])})
    runs[name] = rows
    write_atomically(os.path.join(out, f"{name}.dat"),
                     "".join(f"{r['minutes']:.4f} {r['terminal']:.6g} {r['ratio']:.6g}\n"
                             for r in rows).encode())

def first_meeting(rows):
    for r in rows:
        if r["terminal"] <= bars["terminal"] and r["ratio"] <= bars["ratio"]:
            return r
    return None

lines = ["# Time to quality: the trainer before and after lm_blas", "",
         "vdp-compare's problem from the same seed; after every round, 64 held-out samples "
         "(no oracle, 1000 quadrature intervals; RESULTS.md uses 200 samples and 8000). "
         "Minutes of training (the held-out checks' own time taken out). Bars: terminal error "
         "median ≤ 1e-3 and J_h / J_lim median ≤ 1.02.", "",
         "| trainer | rounds run | minutes run | first round meeting both bars | at minute | "
         "last terminal error | last J_h / J_lim |", "|---|---|---|---|---|---|---|"]
for name, label in (("old", "old (Ceres L-BFGS + LM)"), ("new", "new (lm_blas)")):
    rows = runs[name]
    if not rows:
        lines.append(f"| {label} | 0 | — | none | — | — | — |")
        continue
    hit, last = first_meeting(rows), rows[-1]
    hit_round = str(hit["round"]) if hit else "none"
    hit_minute = f"{hit['minutes']:.1f}" if hit else "—"
    lines.append(f"| {label} | {len(rows)} | {last['minutes']:.1f} | {hit_round} | {hit_minute} | "
                 f"{last['terminal']:.3g} | {last['ratio']:.4f} |")
old_hit, new_hit = first_meeting(runs["old"]), first_meeting(runs["new"])
if old_hit and new_hit:
    lines += ["", f"Speed-up to the bars: {old_hit['minutes'] / new_hit['minutes']:.1f}×."]
elif new_hit:
    lines += ["", f"The old trainer did not meet the bars within its budget "
                  f"({runs['old'][-1]['minutes']:.0f} min); the new one did at "
                  f"{new_hit['minutes']:.1f} min."]
for name in ("old", "new"):
    lines += ["", f"## {name}", "", "| round | stage | minute | terminal error median | J_h / J_lim median |",
              "|---|---|---|---|---|"]
    for r in runs[name]:
        lines.append(f"| {r['round']} | {r['stage']} | {r['minutes']:.2f} | {r['terminal']:.3g} | {r['ratio']:.4f} |")
write_atomically(os.path.join(out, "time-to-quality.md"), ("\n".join(lines) + "\n").encode("utf-8"))
print("\n".join(lines[:12]))
PY

if command -v gnuplot > /dev/null; then
  # The PNG comes back on gnuplot's stdout (`set output` without a name), as plot.py takes it.
  write_output "$out/time-to-quality.png" gnuplot <<EOF
set terminal pngcairo size 1100,450 font ",10"
set output
set multiplot layout 1,2 title "Time to quality, vdp-compare's problem (64 held-out samples after every round)"
set xlabel "training time [min]"
set grid
set key top right
set logscale y
set ylabel "terminal error, median"
set format y "10^{%L}"
plot "$out/old.dat" using 1:2 with linespoints title "old: Ceres L-BFGS + LM", \
     "$out/new.dat" using 1:2 with linespoints title 'new: lm\_blas', \
     1e-3 with lines dashtype 2 lc rgb "gray" title "bar 1e-3"
unset logscale y
set format y "%g"
set ylabel "J_h / J_{lim}, median"
set yrange [1:1.2]
plot "$out/old.dat" using 1:3 with linespoints title "old: Ceres L-BFGS + LM", \
     "$out/new.dat" using 1:3 with linespoints title 'new: lm\_blas', \
     1.02 with lines dashtype 2 lc rgb "gray" title "bar 1.02"
unset multiplot
EOF
  echo "time-to-quality.sh: wrote $out/time-to-quality.md and time-to-quality.png" >&2
else
  echo "time-to-quality.sh: wrote $out/time-to-quality.md (no gnuplot: no plot)" >&2
fi
