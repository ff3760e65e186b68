#!/usr/bin/env bash
# Hion — Cortex-M benchmark (issue #7): builds bench/cortex-m for Cortex-M4F and Cortex-M7 at
# -O3 (Release), -O2 (build type O2) and -Os (MinSizeRel), runs every image under QEMU with
# -icount shift=0 (toolchains/qemu-run.sh), reads the size and stack reports, takes the FLOP
# counts from hion-flop-count and prints a markdown table (bench/README.md, "Cortex-M").
#
#   bench/cortex-m/run.sh --host-build DIR [options]
#
#   --host-build DIR   a host build of Hion (configured with Ceres): hion-codegen and
#                      hion-flop-count-cortex-m (FLOPs of the form the target runs) are taken
#                      from it, and built there if missing
#   --codegen PATH     the host hion-codegen to use instead (e.g. another version, to compare)
#   --flop-count PATH  the host hion-flop-count-cortex-m to use instead
#   --build-root DIR   where the cross builds go, one per core and level (default:
#                      <host build>/bench/cortex-m)
#   --cores LIST       default "m4f m7"
#   --levels LIST      default "O3 O2 Os"
#   --evaluations N    evaluations timed per image (default 1000)
#   --weights FILE     the controller measured (default weights/vdp-compare.json; any Van der
#                      Pol controller of width 20, depth 2, 1 block, e.g. a bounded one)
#   --jobs N           parallel build jobs (default 2)
#   --output FILE      also write the table there (default <build root>/results.md)
# Raw figures: <build root>/results.txt (`core level variant key value` lines), and each image's
# output next to it (<build root>/<core>-<level>/<image>.out). Every file it writes goes through
# examples/experiments/atomic_write.py (scripts/lib/atomic_write.sh: a link planted at the name is
# replaced, never followed); the cross builds write their own folders.
#
# Exit status: 0 when every image built and ran; 1 on a failure; 2 on a usage error;
# 77 when the cross toolchain or QEMU is missing (nothing measured).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
me=bench/cortex-m/run.sh
. "$root/scripts/lib/atomic_write.sh"

host_build= codegen= flop_count= build_root= output= weights=
cores="m4f m7" levels="O3 O2 Os" evaluations=1000 jobs=2

usage() {  # usage [STATUS]: the comment above, on stderr for an error
  if [ "${1:-2}" = 0 ]; then
    sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'
  else
    sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//' >&2
  fi
  exit "${1:-2}"
}
while [ $# -gt 0 ]; do
  case "$1" in
    --host-build|--codegen|--flop-count|--build-root|--cores|--levels|--evaluations|--jobs|--output|--weights)
      [ $# -ge 2 ] || { echo "$me: $1 needs a value" >&2; usage; } ;;&
    --host-build) host_build=$2; shift 2 ;;
    --codegen) codegen=$2; shift 2 ;;
    --flop-count) flop_count=$2; shift 2 ;;
    --build-root) build_root=$2; shift 2 ;;
    --cores) cores=$2; shift 2 ;;
    --levels) levels=$2; shift 2 ;;
    --evaluations) evaluations=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --output) output=$2; shift 2 ;;
    --weights) weights=$(cd "$(dirname "$2")" && pwd)/$(basename "$2"); shift 2 ;;
    -h|--help) usage 0 ;;
    *) echo "$me: unknown argument '$1'" >&2; usage ;;
  esac
done

for tool in arm-none-eabi-g++ arm-none-eabi-size; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "$me: $tool not found: nothing measured (scripts/install-deps.sh --cross installs it)" >&2
    exit 77
  fi
done
if ! command -v qemu-system-arm >/dev/null 2>&1; then
  echo "$me: qemu-system-arm not found: nothing measured" >&2
  exit 77
fi

if [ -n "$host_build" ]; then
  host_build=$(cd "$host_build" && pwd)
  if [ -z "$codegen" ]; then
    codegen=$host_build/codegen/hion-codegen
    [ -x "$codegen" ] || cmake --build "$host_build" --target hion-codegen -j "$jobs" >&2
  fi
  if [ -z "$flop_count" ]; then
    flop_count=$host_build/bench/hion-flop-count-cortex-m  # counts the form the target runs
    [ -x "$flop_count" ] || cmake --build "$host_build" --target hion-flop-count-cortex-m -j "$jobs" >&2 ||
      echo "$me: warning: could not build hion-flop-count: no per-FLOP figures" >&2
  fi
  [ -n "$build_root" ] || build_root=$host_build/bench/cortex-m
fi
if [ -z "$codegen" ] || [ ! -x "$codegen" ]; then
  echo "$me: no host hion-codegen (give --host-build DIR or --codegen PATH)" >&2
  exit 2
fi
[ -n "$build_root" ] || { echo "$me: give --build-root DIR (or --host-build DIR)" >&2; exit 2; }
codegen=$(cd "$(dirname "$codegen")" && pwd)/$(basename "$codegen")
mkdir -p "$build_root"
build_root=$(cd "$build_root" && pwd)
[ -n "$output" ] || output=$build_root/results.md
[ -n "$weights" ] || weights=$root/weights/vdp-compare.json
[ -f "$weights" ] || { echo "$me: no weights file $weights" >&2; exit 2; }

variants="none generated_tick generated_full template_tick template_full"
raw=$build_root/results.txt
raw_lines=""  # results.txt, written when every image has run
scratch=$(mktemp -d)  # each image's output and stack report, before they go next to it
trap 'rm -rf "$scratch"' EXIT

build_type() {
  case "$1" in
    O3) echo Release ;;
    O2) echo O2 ;;
    Os) echo MinSizeRel ;;
    *) echo "$me: unknown level '$1' (O3, O2, Os)" >&2; exit 2 ;;
  esac
}

# ---- FLOP counts (host) --------------------------------------------------------------------------
declare -A flops=() flops_exp_call=()
if [ -n "$flop_count" ] && [ -x "$flop_count" ]; then
  flop_out=$("$flop_count" --weights "$weights")
  echo "$flop_out" | write_file "$build_root/flop-count.txt"
  get_flops() { echo "$flop_out" | awk -v k="$1.flops" '$1 == k { print $2 }'; }
  # Counted on the code as it is: the float header's own exp (ExpOfNegative) is arithmetic too.
  flops[generated_tick]=$(get_flops generated_float.k2)
  flops[generated_full]=$(get_flops generated_float.k3_costate)
  flops[template_tick]=$(get_flops template.k2)
  flops[template_full]=$(get_flops template.k3_costate)
  # The network's arithmetic with exp as one call (not in flops), as for a libm exp: the double
  # header, the same code but std::exp.
  flops_exp_call[generated_tick]=$(get_flops generated.k2)
  flops_exp_call[generated_full]=$(get_flops generated.k3_costate)
  flops_exp_call[template_tick]=${flops[template_tick]}
  flops_exp_call[template_full]=${flops[template_full]}
fi

# ---- build, run, collect -----------------------------------------------------------------------
declare -A value=()
status=0
for core in $cores; do
  case "$core" in m4f|m7) ;; *) echo "$me: unknown core '$core' (m4f, m7)" >&2; exit 2 ;; esac
  for level in $levels; do
    dir=$build_root/$core-$level
    type=$(build_type "$level")
    echo "== $core $level ($type): $dir" >&2
    write_log "$dir.configure.log" cmake -S "$here" -B "$dir" -G Ninja \
      -DCMAKE_TOOLCHAIN_FILE="$root/toolchains/arm-cortex-$core.cmake" \
      -DCMAKE_BUILD_TYPE="$type" -DHION_CODEGEN_EXECUTABLE="$codegen" \
      -DHION_BENCH_EVALUATIONS="$evaluations" -DHION_BENCH_WEIGHTS="$weights" ||
      { echo "$me: configure failed: $dir.configure.log" >&2; status=1; continue; }
    write_log "$dir.build.log" cmake --build "$dir" -j "$jobs" ||
      { echo "$me: build failed: $dir.build.log" >&2; status=1; continue; }
    for v in $variants; do
      image=$dir/bench_$v.elf
      ran=0
      "$root/toolchains/qemu-run.sh" --timeout 600 "$image" > "$scratch/out" 2> "$scratch/err" || ran=$?
      write_file "$dir/bench_$v.out" < "$scratch/out"
      write_file "$dir/bench_$v.err" < "$scratch/err"
      if [ "$ran" -ne 0 ]; then
        echo "$me: $image failed (see $dir/bench_$v.err)" >&2
        status=1
        continue
      fi
      # Stack of one evaluation, static: the deepest chain from hion_bench_evaluate.
      rm -f "$scratch/stack.txt"
      cmake -DOBJECT_DIRS="$dir/CMakeFiles/bench_$v.dir" -DROOTS=hion_bench_evaluate \
            -DOUTPUT="$scratch/stack.txt" \
            -P "$root/toolchains/cmake/HionStackReport.cmake" > /dev/null 2>&1 || true
      [ ! -f "$scratch/stack.txt" ] ||
        write_file "$dir/bench_$v.evaluation-stack.txt" < "$scratch/stack.txt"
      key() { value[$core,$level,$v,$1]=$2; raw_lines+="$core $level $v $1 $2"$'\n'; }
      while read -r hash k val; do
        [ "$hash" = "#" ] || continue
        case "$k" in evaluations|ticks|instructions|stack_evaluation|stack_high_water) key "$k" "$val" ;; esac
      done < "$dir/bench_$v.out"
      size=$(head -1 "$dir/bench_$v.size.txt")
      key flash "$(echo "$size" | sed -n 's/.*: flash \([0-9]*\) bytes.*/\1/p')"
      key static_ram "$(echo "$size" | sed -n 's/.*static data \([0-9]*\)).*/\1/p')"
      key stack_static "$(sed -n 's/^hion_bench_evaluate: \([0-9]*\) bytes.*/\1/p' "$dir/bench_$v.evaluation-stack.txt" 2>/dev/null)"
      key stack_main "$(sed -n 's/^main: \([0-9]*\) bytes.*/\1/p' "$dir/bench_$v.stack.txt")"
    done
  done
done
printf '%s' "$raw_lines" | write_file "$raw"

# ---- table ---------------------------------------------------------------------------------------
compiler=$(arm-none-eabi-g++ --version | head -1)
qemu=$(qemu-system-arm --version | head -1)
per() {  # a / b to one decimal (integers)
  awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0 && a != "") printf "%.1f", a / b; else printf "–" }'
}
ratio() {
  awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0 && a != "") printf "%.2f", a / b; else printf "–" }'
}
diff_or_dash() {
  if [ -n "$1" ] && [ -n "$2" ]; then echo $(( $1 - $2 )); else echo "–"; fi
}
label() {
  case "$1" in
    generated_tick) echo "generated, x_h u_h (K=2)" ;;
    generated_full) echo "generated, + x_h''' u_h' λ_h (K=3, co-state)" ;;
    template_tick) echo "template, Evaluate<2, false>" ;;
    template_full) echo "template, Evaluate<3, true>" ;;
  esac
}
core_name() { case "$1" in m4f) echo "M4F" ;; m7) echo "M7" ;; esac; }
table() {
  echo "$(basename "$weights" .json) in float; $compiler; $qemu, -icount shift=0 (instructions, not cycles);"
  echo "$evaluations evaluations per image. Controller = image − the same harness without it (\`none\`)."
  echo "FLOPs: hion-flop-count, add + sub + mul + div of one evaluation; \"FLOPs\" counts the code as it"
  echo "is (the generated float header's exp is its own arithmetic), \"exp = 1 call\" counts exp as a call"
  echo "outside the FLOPs, as the template's libm exp (for the generated header: its double twin)."
  echo
  echo "| core | -O | evaluation | instructions / eval | FLOPs | instr / FLOP | FLOPs, exp = 1 call | instr / FLOP | controller flash | controller RAM | image flash | image RAM | eval stack (measured / static) | image stack (static, from main) |"
  echo "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
  for core in $cores; do
    for level in $levels; do
      base_flash=${value[$core,$level,none,flash]:-}
      base_ram=${value[$core,$level,none,static_ram]:-}
      for v in generated_tick generated_full template_tick template_full; do
        instr=$(per "${value[$core,$level,$v,instructions]:-}" "${value[$core,$level,$v,evaluations]:-0}")
        f=${flops[$v]:-}
        fc=${flops_exp_call[$v]:-}
        echo "| $(core_name "$core") | $level | $(label "$v") | $instr | ${f:-–} | $(ratio "$instr" "${f:-0}") |" \
             "${fc:-–} | $(ratio "$instr" "${fc:-0}") |" \
             "$(diff_or_dash "${value[$core,$level,$v,flash]:-}" "$base_flash") |" \
             "$(diff_or_dash "${value[$core,$level,$v,static_ram]:-}" "$base_ram") |" \
             "${value[$core,$level,$v,flash]:-–} | ${value[$core,$level,$v,static_ram]:-–} |" \
             "${value[$core,$level,$v,stack_evaluation]:-–} / ${value[$core,$level,$v,stack_static]:-–} |" \
             "${value[$core,$level,$v,stack_main]:-–} |"
      done
    done
  done
  echo
  echo "Loop and call overhead (the \`none\` image, included above):" \
    "$(for core in $cores; do for level in $levels; do
         printf '%s %s %s; ' "$(core_name "$core")" "$level" \
           "$(per "${value[$core,$level,none,instructions]:-}" "${value[$core,$level,none,evaluations]:-0}")"
       done; done | sed 's/; $//') instructions per evaluation." \
    "Sizes in bytes; RAM is static data (.data + .bss without the reserved stack and heap)."
}
show_and_write "$output" table
exit $status
