#!/usr/bin/env bash
# Reproduces the paper's §4 experiments with the shipped weights: runs every scenario in
# examples/experiments/scenarios/ with hion-sim, then plots them (plot.sh).
#
#   examples/experiments/run-all.sh [OUTDIR]        default OUTDIR: out/experiments
#
# Each scenario writes OUTDIR/<scenario>/ (trajectory*.csv, metrics.json, *.png); the runs'
# one-line summaries are collected in OUTDIR/summary.txt. hion-sim is taken from $HION_SIM, else
# from $BUILD_DIR/sim/hion-sim (BUILD_DIR default: build), which is built if missing. Without
# gnuplot the simulations still run and the plots are skipped with a message.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
out=${1:-$repo/out/experiments}
build=${BUILD_DIR:-$repo/build}

sim=${HION_SIM:-}
if [ -z "$sim" ]; then
  sim=$build/sim/hion-sim
  if [ ! -x "$sim" ]; then
    echo "run-all.sh: building hion-sim in $build" >&2
    [ -f "$build/CMakeCache.txt" ] || cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build "$build" -j2 --target hion-sim >/dev/null
  fi
fi
[ -x "$sim" ] || { echo "run-all.sh: no hion-sim at $sim" >&2; exit 1; }

mkdir -p "$out"
summary=$out/summary.txt
: > "$summary.tmp"
start=$(date +%s)
status=0
for scenario in "$here"/scenarios/*.json; do
  name=$(basename "$scenario" .json)
  if "$sim" "$scenario" -o "$out/$name" --repo "$repo" >> "$summary.tmp"; then
    echo >> "$summary.tmp"
  else
    echo "run-all.sh: $name failed" >&2
    status=1
  fi
done
simulated=$(date +%s)
mv "$summary.tmp" "$summary"
cat "$summary"
echo "run-all.sh: simulations took $((simulated - start)) s; outputs in $out"

if command -v gnuplot >/dev/null 2>&1; then
  dirs=()
  for scenario in "$here"/scenarios/*.json; do
    d=$out/$(basename "$scenario" .json)
    [ -d "$d" ] && dirs+=("$d")
  done
  "$here/plot.sh" "${dirs[@]}" > /dev/null
  echo "run-all.sh: plots took $(($(date +%s) - simulated)) s (PNG next to each CSV, overview.png per multi-run scenario)"
else
  echo "run-all.sh: gnuplot not found: no plots (install gnuplot-nox, e.g. scripts/install-deps.sh, then run plot.sh $out/*)" >&2
fi
exit $status
