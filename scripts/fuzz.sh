#!/usr/bin/env bash
# Runs the libFuzzer targets of fuzz/ (fuzz/README.md), each for a given time.
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]     SECONDS per target (default 600); TARGET is weights,
#                                             config, codegen, scenario, pinc or controller
#                                             (default: all)
#
# Installs clang and its sanitizer/libFuzzer runtime from Debian's archive when missing
# (apt-get install --no-install-recommends, as root or through sudo, like install-deps.sh),
# configures a clang build with -DHION_FUZZ=ON in BUILD_DIR (default build-fuzz/; the tests are
# not needed there, and of Ceres only its headers, for pinc: libceres-dev is installed when pinc
# is asked for), builds the fuzz targets and runs each with -max_total_time=SECONDS,
# its dictionary (fuzz/dict/), -rss_limit_mb=2048 and -timeout=10 on a copy of its seed corpus in
# WORK_DIR/<target>/corpus (default BUILD_DIR/fuzz-work; new corpus entries never go into the
# repository). Crash inputs go to WORK_DIR/<target>/artifacts/, the fuzzer's output to
# WORK_DIR/<target>/log when it ends (kept in a private temporary file while it runs, and written
# through scripts/lib/atomic_write.sh, as the seed copies are). Then one line per target:
# executions, exec/s, coverage, crashes.
#
# Environment: BUILD_DIR, WORK_DIR, JOBS (build parallelism, 2), PARALLEL (fuzzers at a time, 1;
# at most 2 on a shared machine), FUZZ_ARGS (extra libFuzzer flags, e.g. "-seed=1").
# Exit status: 0 when no target found anything; 1 when any did (or a fuzzer failed); 2 on a usage
# error. A crash input belongs in fuzz/regressions/<target>/ once fixed (fuzz/README.md).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
. "$repo/scripts/lib/atomic_write.sh"
all_targets=(weights config codegen scenario pinc controller)

usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d'; }
seconds=600
if [ $# -gt 0 ]; then
  case "$1" in
    -h|--help) usage; exit 0 ;;
    ''|*[!0-9]*) ;;  # not a number: a target
    *) seconds=$1; shift ;;
  esac
fi
if [ "$seconds" -lt 1 ]; then echo "fuzz.sh: SECONDS must be >= 1" >&2; exit 2; fi
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all_targets[@]}")
for t in "${targets[@]}"; do
  case " ${all_targets[*]} " in
    *" $t "*) ;;
    *) echo "fuzz.sh: unknown target '$t' (known: ${all_targets[*]})" >&2; exit 2 ;;
  esac
done

build=${BUILD_DIR:-$repo/build-fuzz}
work=${WORK_DIR:-$build/fuzz-work}
jobs=${JOBS:-2}
parallel=${PARALLEL:-1}

# ---- clang with libFuzzer -------------------------------------------------------------------
as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"
  elif command -v sudo >/dev/null 2>&1; then sudo "$@"
  else echo "fuzz.sh: need to install packages ($*) but not root and no sudo" >&2; exit 1
  fi
}
install_missing() {
  local missing=() pkg
  for pkg in "$@"; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed' || missing+=("$pkg")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "fuzz.sh: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  as_root apt-get update -qq
  as_root apt-get install -y -qq --no-install-recommends "${missing[@]}"
}
install_missing clang cmake ninja-build libeigen3-dev nlohmann-json3-dev
# pinc_io.cpp includes Ceres (through pinc.h) but calls nothing of it: headers for fuzz_pinc.
case " ${targets[*]} " in *" pinc "*) install_missing libceres-dev ;; esac
cxx=$(command -v clang++ || true)
[ -n "$cxx" ] || { echo "fuzz.sh: clang++ not found after installing clang" >&2; exit 1; }
# The libFuzzer and sanitizer runtimes are a separate package (not a dependency of clang).
probe=$(mktemp -d)
trap 'rm -rf "$probe"' EXIT
echo 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }' \
  > "$probe/probe.cpp"
if ! "$cxx" -fsanitize=fuzzer,address,undefined "$probe/probe.cpp" -o "$probe/probe" 2>/dev/null; then
  major=$("$cxx" -dumpversion | cut -d. -f1)
  install_missing "libclang-rt-$major-dev"
  "$cxx" -fsanitize=fuzzer,address,undefined "$probe/probe.cpp" -o "$probe/probe" ||
    { echo "fuzz.sh: $cxx cannot link -fsanitize=fuzzer" >&2; exit 1; }
fi

# ---- build ----------------------------------------------------------------------------------
cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DHION_FUZZ=ON -DHION_WITH_CERES=OFF -DHION_BUILD_TESTS=OFF -DHION_BUILD_EXAMPLES=OFF \
      -DHION_BUILD_BENCHMARKS=OFF -DHION_BUILD_FIRMWARE_TESTS=OFF >/dev/null
cmake --build "$build" -j"$jobs" --target "${targets[@]/#/fuzz_}"

# ---- run ------------------------------------------------------------------------------------
fuzz_in() {  # dir target: the fuzzer, run in dir
  # shellcheck disable=SC2086  # FUZZ_ARGS is a list of flags
  (cd "$1" && exec "$build/fuzz/fuzz_$2" -max_total_time="$seconds" -dict="$repo/fuzz/dict/$2.dict" \
      -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 -artifact_prefix="$1/artifacts/" \
      ${FUZZ_ARGS:-} "$1/corpus")
}
run_one() {  # target -> WORK_DIR/target/{corpus,artifacts,log}
  local t=$1 dir=$work/$1
  rm -rf "$dir"
  mkdir -p "$dir/corpus" "$dir/artifacts"
  local seed status=0 start
  for seed in "$repo/fuzz/corpus/$t/"*; do
    write_file "$dir/corpus/$(basename "$seed")" < "$seed"
  done
  start=$(date +%s)
  write_log "$dir/log" fuzz_in "$dir" "$t" || status=$?
  echo "$status" | write_file "$dir/status"
  echo $(($(date +%s) - start)) | write_file "$dir/seconds"
}

echo "fuzz.sh: ${targets[*]} for $seconds s each, $parallel at a time; logs in $work/<target>/log when each ends" >&2
running=0
for t in "${targets[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$parallel" ]; then wait -n || true; running=$((running - 1)); fi
done
wait || true

# ---- summary --------------------------------------------------------------------------------
found=0
for t in "${targets[@]}"; do
  dir=$work/$t
  log=$dir/log
  final_stat() { sed -n "s/^stat::$1: *//p" "$log" | tail -1; }
  execs=$(final_stat number_of_executed_units)
  rate=$(final_stat average_exec_per_sec)
  rss=$(final_stat peak_rss_mb)
  cov=$(grep -E '^#[0-9]+' "$log" | sed -n 's/.* cov: \([0-9]*\) ft: \([0-9]*\).*/\1 edges, \2 features/p' | tail -1)
  corpus=$(find "$dir/corpus" -type f | wc -l)
  # slow-unit-* are only slow inputs, not findings.
  mapfile -t artifacts < <(find "$dir/artifacts" -type f ! -name 'slow-unit-*' | sort)
  status=$(cat "$dir/status" 2>/dev/null || echo "?")
  elapsed=$(cat "$dir/seconds" 2>/dev/null || echo "?")
  if [ ${#artifacts[@]} -gt 0 ] || [ "$status" != 0 ]; then
    found=1
    findings="FOUND ${#artifacts[@]} (exit $status): ${artifacts[*]:-see $log}"
  else
    findings="none"
  fi
  printf 'fuzz_%s: %s executions in %s s (%s exec/s), coverage %s, corpus %s inputs, peak RSS %s MB, crashes: %s\n' \
    "$t" "${execs:-?}" "$elapsed" "${rate:-?}" "${cov:-?}" "$corpus" "${rss:-?}" "$findings"
done
if [ "$found" -ne 0 ]; then
  echo "fuzz.sh: findings above; each log's tail shows the report. Fix, then add the input to" \
       "fuzz/regressions/<target>/ (fuzz/README.md)." >&2
fi
exit "$found"
