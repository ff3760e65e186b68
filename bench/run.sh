#!/usr/bin/env bash
# Runs every benchmark of bench/ and prints one markdown table per section (bench/README.md):
# inference (template runtime, generated headers, floor; counted FLOPs and FLOP/s), cost per
# control step in the comparison scenario (hion-sim), training (Jacobian per collocation point,
# seconds per LM iteration against width and points, the shipped controllers' training times),
# the issue's goals as ratios, and the machine.
#
#   bench/run.sh [OUTDIR]                         default OUTDIR: out/bench
#
# Environment (defaults in brackets):
#   BUILD_DIR   build folder, configured Release with Ninja if it has no CMakeCache.txt
#               [build-bench; build-bench-native with ARCH_FLAGS]
#   ARCH_FLAGS  extra compiler flags for a new build folder, e.g. -march=native (CMAKE_CXX_FLAGS;
#               valgrind cannot run AVX-512 code, so callgrind is skipped with -march=native)
#   REPS        Google Benchmark repetitions; medians are reported [10]
#   MIN_TIME    --benchmark_min_time per repetition, seconds [0.2]
#   SECTIONS    any of: inference callgrind jacobian lm comparison cortex-m [all; callgrind
#               only with valgrind installed, cortex-m only with arm-none-eabi-g++ and
#               qemu-system-arm (scripts/install-deps.sh --cross): bench/cortex-m/run.sh]
#   WIDTHS      widths of the LM sweep [16,20,32,48]     POINTS   point counts [250,500,1000,2000]
#   LM_ITERATIONS  LM iterations per sweep entry [3]
#   DURATION    seconds of the comparison scenario simulated [20, the full scenario]
#   QUICK=1     a smoke run: REPS=3, MIN_TIME=0.05, WIDTHS=16,20,32, POINTS=250,500,1000,
#               LM_ITERATIONS=2, DURATION=5 (unless set), Jet oracle at width 48 skipped
#   PIN         a CPU number: run the single-threaded benchmarks under `taskset -c PIN`
#
# Outputs in OUTDIR: machine.md, *.json (raw; callgrind.json: instructions per evaluation),
# inference.md, comparison.md, training.md,
# goals.md, and BENCH.md (all of them, also printed), each written through
# examples/experiments/atomic_write.py (scripts/lib/atomic_write.sh: a link planted in OUTDIR is
# replaced, never followed). Nothing here passes or fails on a time.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/.." && pwd)
. "$repo/scripts/lib/atomic_write.sh"
out=${1:-$repo/out/bench}
arch_flags=${ARCH_FLAGS:-}
if [ -n "$arch_flags" ]; then build=${BUILD_DIR:-$repo/build-bench-native}; else build=${BUILD_DIR:-$repo/build-bench}; fi
quick=${QUICK:-0}
if [ "$quick" = 1 ]; then
  : "${REPS:=3}" "${MIN_TIME:=0.05}" "${WIDTHS:=16,20,32}" "${POINTS:=250,500,1000}"
  : "${LM_ITERATIONS:=2}" "${DURATION:=5}"
fi
reps=${REPS:-10}
min_time=${MIN_TIME:-0.2}
default_sections="inference jacobian lm comparison"
if command -v valgrind >/dev/null && [[ "$arch_flags" != *native* && "$arch_flags" != *avx512* ]]; then
  default_sections="inference callgrind jacobian lm comparison"
fi
if command -v arm-none-eabi-g++ >/dev/null && command -v qemu-system-arm >/dev/null; then
  default_sections="$default_sections cortex-m"
fi
sections=${SECTIONS:-$default_sections}
widths=${WIDTHS:-16,20,32,48}
points=${POINTS:-250,500,1000,2000}
lm_iterations=${LM_ITERATIONS:-3}
duration=${DURATION:-20}
pin=()
[ -n "${PIN:-}" ] && pin=(taskset -c "$PIN")
has() { case " $sections " in *" $1 "*) return 0 ;; *) return 1 ;; esac; }

mkdir -p "$out"
scratch=$(mktemp -d)  # what Google Benchmark writes itself, before it goes to OUTDIR
trap 'rm -rf "$scratch"' EXIT
if [ ! -f "$build/CMakeCache.txt" ]; then
  echo "run.sh: configuring $build (Release)" >&2
  generator=()
  command -v ninja >/dev/null && generator=(-G Ninja)
  cmake -S "$repo" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
    ${arch_flags:+"-DCMAKE_CXX_FLAGS=$arch_flags"} >/dev/null
elif [ -n "$arch_flags" ] && ! grep -q -- "^CMAKE_CXX_FLAGS:STRING=$arch_flags\$" "$build/CMakeCache.txt"; then
  echo "run.sh: warning: ARCH_FLAGS='$arch_flags' differs from the CMAKE_CXX_FLAGS of $build (kept)" >&2
fi
build_type=$(sed -n 's/^CMAKE_BUILD_TYPE:STRING=//p' "$build/CMakeCache.txt")
[ "$build_type" = Release ] || echo "run.sh: warning: $build is a '$build_type' build, not Release" >&2
echo "run.sh: building the bench targets in $build" >&2
cmake --build "$build" -j2 --target hion_bench hion-sim >&2

# ---- the machine ----------------------------------------------------------------------------
cxx=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")
machine() {
  echo "## Machine"
  echo
  echo "| | |"
  echo "|---|---|"
  echo "| date | $(date -u '+%Y-%m-%d %H:%M UTC') |"
  echo "| CPU | $(lscpu | sed -n 's/^Model name: *//p' | head -1) |"
  echo "| cores / threads | $(lscpu | sed -n 's/^Core(s) per socket: *//p' | head -1) per socket × $(lscpu | sed -n 's/^Socket(s): *//p' | head -1) sockets; $(nproc) CPUs online |"
  echo "| load average at start | $(cut -d' ' -f1-3 /proc/loadavg) |"
  echo "| compiler | $("$cxx" --version | head -1) |"
  echo "| flags (Release) | \`$(sed -n 's/^CMAKE_CXX_FLAGS_RELEASE:[A-Z]*=//p' "$build/CMakeCache.txt") $(sed -n 's/^CMAKE_CXX_FLAGS:[A-Z]*=//p' "$build/CMakeCache.txt")\` |"
  echo "| Google Benchmark | $(dpkg-query -W -f '${Version}' libbenchmark-dev 2>/dev/null || echo '?') ; repetitions $reps, min time ${min_time} s, medians |"
  echo "| commit | $(git -C "$repo" rev-parse --short HEAD 2>/dev/null || echo '?')$(git -C "$repo" diff --quiet 2>/dev/null || echo ' + local changes') |"
}
write_output "$out/machine.md" machine

gbench() {  # gbench NAME BINARY [flags]: JSON to OUTDIR/NAME.json, console to stderr
  local name=$1 bin=$2
  shift 2
  echo "run.sh: $name" >&2
  "${pin[@]}" "$bin" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
    --benchmark_min_time="$min_time" --benchmark_out="$scratch/$name.json" --benchmark_out_format=json \
    "$@" >&2
  write_file "$out/$name.json" < "$scratch/$name.json"
}

# ---- FLOP counts (always: cheap, and the inference table needs them) ------------------------
write_output "$out/flops.json" "$build/bench/hion-flop-count" --json --weights "$repo/weights/vdp-compare.json"

if has inference; then
  gbench inference "$build/bench/inference_bench" --weights "$repo/weights/vdp-compare.json"
fi
if has callgrind; then
  echo "run.sh: instructions per evaluation (callgrind)" >&2
  BUILD_DIR=$build "$here/callgrind.sh" "$out/callgrind.json" 1000
fi
if has jacobian; then
  # The Jet oracle at width 48 takes seconds per point: 2 iterations, and fewer repetitions.
  gbench jacobian "$build/bench/jacobian_bench" \
    --benchmark_filter='^(BM_FastJacobian/[0-9]+|BM_ResidualsOnly/[0-9]+|BM_JetJacobian<32>/(16|20|32)|BM_JetJacobian<64>/20)$'
  if [ "$quick" != 1 ]; then
    echo "run.sh: jacobian (Jet oracle, width 48)" >&2
    "${pin[@]}" "$build/bench/jacobian_bench" --benchmark_filter='^BM_JetJacobian<32>/48/iterations:2$' \
      --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
      --benchmark_out="$scratch/jacobian48.json" --benchmark_out_format=json >&2
    write_file "$out/jacobian48.json" < "$scratch/jacobian48.json"
  fi
fi
if has lm; then
  echo "run.sh: LM iterations (widths $widths at 1000 points; points $points at width 20)" >&2
  show_and_write "$out/lm.jsonl" "$build/bench/hion-lm-iteration" \
    --config "$repo/weights/vdp-compare.config.json" --widths "$widths" --points "$points" \
    --iterations "$lm_iterations" >&2
  echo "run.sh: the normal equations alone (2413 weights)" >&2
  show_and_write "$out/normal.jsonl" "$build/bench/hion-normal-equations" --params 2413 \
    --residuals 5000,15000 >&2
fi
if has comparison; then
  echo "run.sh: comparison scenario, $duration s simulated" >&2
  scenario=$out/fig11-comparison-bench.json
  python3 - "$repo/examples/experiments" "$repo/examples/experiments/scenarios/fig11-comparison.json" \
    "$scenario" "$duration" <<'EOF'
import json, sys
sys.dont_write_bytecode = True
sys.path.insert(0, sys.argv[1])
from atomic_write import write_atomically
s = json.load(open(sys.argv[2]))
d = float(sys.argv[4])
if d < s["duration"]:
    s["duration"] = d
    s["references"] = [r for r in s["references"] if r[0] < d]  # keeps table1.py's J_limit right
    s["name"] += f"-{d:g}s"
write_atomically(sys.argv[3], json.dumps(s, indent=1).encode())
EOF
  "$build/experiments/hion-sim" "$scenario" -o "$out/comparison" --repo "$repo" >&2
  write_output "$out/TABLE1.md" python3 "$repo/examples/experiments/table1.py" "$out/comparison/metrics.json"
fi

if has cortex-m; then
  echo "run.sh: Cortex-M4F/M7 under QEMU (bench/cortex-m/run.sh)" >&2
  "$here/cortex-m/run.sh" --host-build "$build" --output "$out/cortex-m.md" >&2
  write_file "$out/cortex-m.txt" < "$build/bench/cortex-m/results.txt"
fi

python3 "$here/format.py" "$out" --repo "$repo"
