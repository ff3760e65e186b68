#!/usr/bin/env bash
# Reproduces the paper's §4 experiments with the shipped weights: runs every scenario in
# examples/experiments/scenarios/ with hion-sim, then plots them (plot.py).
#
#   examples/experiments/run-all.sh [OUTDIR]        default OUTDIR: out/experiments
#
# Each scenario writes OUTDIR/<scenario>/ (trajectory*.csv, metrics.json, *.png); the runs'
# one-line summaries are collected in OUTDIR/summary.txt. hion-sim is taken from $HION_SIM, else
# from $BUILD_DIR/experiments/hion-sim (BUILD_DIR default: build), which is built if missing. Without
# gnuplot the simulations still run and the plots are skipped with a message. The fault scenarios
# (faults-*.json) give OUTDIR/FAULTS.md (faults_table.py) and are plotted only with PLOT_FAULTS=1;
# the comparison scenario gives OUTDIR/TABLE1.md (table1.py), also printed, the bounded
# comparison OUTDIR/TABLE1-bounded.md, and the bounded tracker on Fig. 9's schedule
# OUTDIR/SETTLING.md (settling.py). Every file it writes goes through atomic_write.py (an exclusive
# temporary file renamed over the name: a link planted in OUTDIR is replaced, never followed).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
out=${1:-$repo/out/experiments}
build=${BUILD_DIR:-$repo/build}

sim=${HION_SIM:-}
if [ -z "$sim" ]; then
  sim=$build/experiments/hion-sim
  if [ ! -x "$sim" ]; then
    echo "run-all.sh: building hion-sim in $build" >&2
    [ -f "$build/CMakeCache.txt" ] || cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build "$build" -j2 --target hion-sim >/dev/null
  fi
fi
[ -x "$sim" ] || { echo "run-all.sh: no hion-sim at $sim" >&2; exit 1; }

# write_file FILE: standard input into FILE, atomically (atomic_write.py).
write_file() { python3 "$here/atomic_write.py" "$1"; }

mkdir -p "$out"
summary=$out/summary.txt
summary_text=""
start=$(date +%s)
status=0
for scenario in "$here"/scenarios/*.json; do
  name=$(basename "$scenario" .json)
  if lines=$("$sim" "$scenario" -o "$out/$name" --repo "$repo"); then
    summary_text+="$lines"$'\n\n'
  else
    echo "run-all.sh: $name failed" >&2
    status=1
  fi
done
simulated=$(date +%s)
printf '%s' "$summary_text" | write_file "$summary"
cat "$summary"
echo "run-all.sh: simulations took $((simulated - start)) s; outputs in $out"

# write_table OUT SCRIPT ARG...: python3 SCRIPT ARG... into OUTDIR/OUT, atomically (nothing on
# failure).
write_table() {
  local name=$1 script=$2 input=$3 text
  if text=$(python3 "$here/$script" "${@:3}") && printf '%s\n' "$text" | write_file "$out/$name"; then
    echo "run-all.sh: wrote $out/$name"
  else
    echo "run-all.sh: $script failed on $input" >&2
    status=1
    return 1
  fi
}

# Table 1 from the comparison scenario, printed (examples/experiments/TABLE1.md is this file,
# committed: python3 examples/experiments/table1.py OUTDIR/fig11-comparison/metrics.json), and
# the bounded Tables 1 of issue #16 from the bounded comparisons (TABLE1-bounded.md at
# |u| <= 20, TABLE1-bounded-u10.md at |u| <= 10).
for table in fig11-comparison:TABLE1.md fig11-comparison-bounded:TABLE1-bounded.md \
             fig11-comparison-bounded-u10:TABLE1-bounded-u10.md; do
  scenario=${table%%:*} name=${table#*:}
  if [ -f "$out/$scenario/metrics.json" ]; then
    if write_table "$name" table1.py "$out/$scenario/metrics.json"; then cat "$out/$name"; fi
  fi
done

# The every-tick settling table (issue #16, part 3): the bounded tracker on Fig. 9's schedule
# against the bounded ideal NMPC, the unbounded tracker of Fig. 9 beside it (SETTLING.md).
bounded_tracker=$out/fig09-vdp-tracker-bounded/metrics.json
if [ -f "$bounded_tracker" ]; then
  unbounded_tracker=()
  [ -f "$out/fig09-vdp-tracker-sampling/metrics.json" ] &&
    unbounded_tracker=("$out/fig09-vdp-tracker-sampling/metrics.json")
  if write_table SETTLING.md settling.py "$bounded_tracker" "${unbounded_tracker[@]}"; then
    cat "$out/SETTLING.md"
  fi
fi

# The degradation table of the faults-*.json scenarios (examples/experiments/FAULTS.md is this
# file, committed: python3 examples/experiments/faults_table.py OUTDIR > examples/experiments/FAULTS.md).
if ls -d "$out"/faults-*/ >/dev/null 2>&1; then
  write_table FAULTS.md faults_table.py "$out" || true
fi

if command -v gnuplot >/dev/null 2>&1; then
  dirs=()
  for scenario in "$here"/scenarios/*.json; do
    name=$(basename "$scenario" .json)
    # The fault scenarios (~90 runs) are tabulated, not plotted, unless PLOT_FAULTS=1.
    case $name in faults-*) [ "${PLOT_FAULTS:-0}" = 1 ] || continue ;; esac
    d=$out/$name
    [ -d "$d" ] && dirs+=("$d")
  done
  python3 "$here/plot.py" "${dirs[@]}" > /dev/null
  echo "run-all.sh: plots took $(($(date +%s) - simulated)) s (PNG next to each CSV, overview.png per multi-run scenario)"
else
  echo "run-all.sh: gnuplot not found: no plots (install gnuplot-nox, e.g. scripts/install-deps.sh, then run plot.py $out/*)" >&2
fi
exit $status
