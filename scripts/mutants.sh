#!/usr/bin/env bash
# Mutation testing: applies each mutation of tests/mutants/mutations.txt, one at a time, to a
# scratch copy of the repository, builds the targets it names, runs the tests it names and says
# whether they caught it (killed) or not (survived). Exit status 1 if any mutation survived, did
# not apply (its text is not in the file exactly once) or did not compile; 0 when every one was
# killed.
#
#   scripts/mutants.sh                 # every mutation
#   scripts/mutants.sh costate-sign    # only those named
#   scripts/mutants.sh --quick         # the short form CI runs: the mutations with a quick form
#
# --quick runs each mutation that has a quick_tests line with those tests (a CTest regex of
# tests that take seconds and kill it) and builds its quick_build targets (default: build);
# names after --quick pick among those.
#
# WORK_DIR (default build-mutants) holds the copy (src/) and its build (src/build/); it is
# reused, so a second run rebuilds only what the mutations touch. With ccache (when installed)
# a restored file is a cache hit, and so is every file of a clean WORK_DIR that the repository's
# own build/ compiled: the copy's build sits at the same place relative to its sources, and
# CCACHE_BASEDIR (default: the directory holding the repository and WORK_DIR) makes the paths
# ccache hashes relative. The copy is of the files git tracks or would track (not ignored), as
# they are in the working tree.
# Each mutation costs one incremental build of its targets and one run of its tests: minutes,
# not seconds, for a header that much includes. JOBS (default 2) is the build's parallelism.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
list=$repo/tests/mutants/mutations.txt
work=${WORK_DIR:-$repo/build-mutants}
mkdir -p "$work"
work=$(cd "$work" && pwd)
jobs=${JOBS:-2}
src=$work/src
build_dir=$src/build
quick=
if [ "${1:-}" = --quick ]; then quick=1; shift; fi
started=$(date +%s)
# The longest directory both paths start with, for ccache's relative paths (none if only /).
common=$repo
while [ "${work#"$common"/}" = "$work" ] && [ "$common" != / ]; do common=$(dirname "$common"); done
if [ -z "${CCACHE_BASEDIR:-}" ] && [ "$common" != / ]; then export CCACHE_BASEDIR=$common; fi

# ---- the list ----------------------------------------------------------------------------------
names=() files=() froms=() tos=() builds=() regexes=() whys=() quick_builds=() quick_regexes=()
flush() {
  [ -n "${name:-}" ] || return 0
  for field in file from to build tests why; do
    if [ -z "${!field:-}" ]; then echo "mutants: $list: mutation '$name' has no '$field:' line" >&2; exit 2; fi
  done
  if [ -n "$quick_build" ] && [ -z "$quick_tests" ]; then
    echo "mutants: $list: mutation '$name' has quick_build but no quick_tests" >&2; exit 2
  fi
  names+=("$name") files+=("$file") froms+=("$from") tos+=("$to") builds+=("$build")
  regexes+=("$tests") whys+=("$why") quick_builds+=("${quick_build:-$build}")
  quick_regexes+=("$quick_tests")
  name= file= from= to= build= tests= why= quick_build= quick_tests=
}
name= file= from= to= build= tests= why= quick_build= quick_tests=
while IFS= read -r line || [ -n "$line" ]; do
  case "$line" in
    '#'*) continue ;;
    '') flush; continue ;;
  esac
  key=${line%%:*}
  value=${line#*: }
  case "$key" in
    name|file|from|to|build|tests|why|quick_build|quick_tests) printf -v "$key" '%s' "$value" ;;
    *) echo "mutants: $list: unknown key '$key' in: $line" >&2; exit 2 ;;
  esac
done < "$list"
flush

if [ -n "$quick" ]; then  # the quick form's targets and tests in place of the full ones
  for i in "${!names[@]}"; do
    [ -n "${quick_regexes[$i]}" ] || continue
    builds[$i]=${quick_builds[$i]}
    regexes[$i]=${quick_regexes[$i]}
  done
fi
selected=()
if [ $# -eq 0 ]; then
  for i in "${!names[@]}"; do
    [ -z "$quick" ] || [ -n "${quick_regexes[$i]}" ] && selected+=("$i")
  done
else
  for wanted in "$@"; do
    found=
    for i in "${!names[@]}"; do [ "${names[$i]}" = "$wanted" ] && selected+=("$i") && found=1; done
    [ -n "$found" ] || { echo "mutants: no mutation named '$wanted' in $list" >&2; exit 2; }
    if [ -n "$quick" ] && [ -z "${quick_regexes[${selected[-1]}]}" ]; then
      echo "mutants: mutation '$wanted' has no quick form (quick_tests)" >&2; exit 2
    fi
  done
fi

# ---- the scratch copy and its build --------------------------------------------------------------
# The copy is refreshed file by file, and only a file whose content changed is written (with a
# new time stamp): extracting with the repository's time stamps could make a source older than
# an object built from a mutated version of it, which the build would then keep.
mkdir -p "$src"
rm -rf "$work/incoming"
mkdir -p "$work/incoming"
(cd "$repo" && git ls-files -z --cached --others --exclude-standard |
   tar --null --ignore-failed-read -T - -cf - 2> /dev/null) | tar -xf - -C "$work/incoming"
(cd "$work/incoming" && find . -type f -print0) | while IFS= read -r -d '' f; do
  if ! cmp -s "$work/incoming/$f" "$src/$f"; then
    mkdir -p "$(dirname "$src/$f")"
    cp "$work/incoming/$f" "$src/$f"
  fi
done
rm -rf "$work/incoming"
launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$src" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DHION_BUILD_FIRMWARE_TESTS=OFF \
      -DHION_BUILD_BENCHMARKS=OFF "${launcher[@]}" > "$work/configure.log" \
  || { echo "mutants: configure failed ($work/configure.log)" >&2; exit 2; }

count() {  # occurrences of $FROM in file $1
  FROM=$2 perl -0ne 'print scalar(() = /\Q$ENV{FROM}\E/g)' "$1"
}

# The unmutated copy must pass what each mutation runs, or a "killed" would mean nothing.
all_targets=() all_tests=()
for i in "${selected[@]}"; do
  read -ra t <<< "${builds[$i]}"
  all_targets+=("${t[@]}")
  all_tests+=("${regexes[$i]}")
done
echo "mutants: building ${#all_targets[@]} targets of the unmutated copy in $build_dir"
cmake --build "$build_dir" -j"$jobs" --target $(printf '%s\n' "${all_targets[@]}" | sort -u) \
  > "$work/baseline-build.log" 2>&1 \
  || { echo "mutants: the unmutated copy does not build ($work/baseline-build.log)" >&2; exit 2; }
for i in "${selected[@]}"; do  # a regex that selects nothing would count every mutation killed
  if ctest --test-dir "$build_dir" -N -R "${regexes[$i]}" | grep -q '^Total Tests: 0$'; then
    echo "mutants: the tests of '${names[$i]}' (${regexes[$i]}) select no test" >&2
    exit 2
  fi
done
regex=$(IFS='|'; echo "${all_tests[*]}")
ctest --test-dir "$build_dir" -R "$regex" -j"$jobs" > "$work/baseline-tests.log" 2>&1 \
  || { echo "mutants: the unmutated copy fails its tests ($work/baseline-tests.log)" >&2; exit 2; }

# ---- one mutation at a time --------------------------------------------------------------------
killed=0 survived=0 broken=0
for i in "${selected[@]}"; do
  n=${names[$i]} f=$src/${files[$i]}
  log=$work/$n.log
  if [ ! -f "$f" ] || [ "$(count "$f" "${froms[$i]}")" != 1 ]; then
    printf '%-32s NOT APPLIED  its text is not in %s exactly once\n' "$n" "${files[$i]}"
    broken=$((broken + 1))
    continue
  fi
  cp -p "$f" "$work/original"
  FROM=${froms[$i]} TO=${tos[$i]} perl -0pi -e 's/\Q$ENV{FROM}\E/$ENV{TO}/' "$f"
  read -ra t <<< "${builds[$i]}"
  start=$(date +%s)
  if ! cmake --build "$build_dir" -j"$jobs" --target "${t[@]}" > "$log" 2>&1; then
    verdict="NOT COMPILED (see $log)"
    broken=$((broken + 1))
  elif ctest --test-dir "$build_dir" -R "${regexes[$i]}" -j"$jobs" >> "$log" 2>&1; then
    verdict="SURVIVED     (${regexes[$i]} all passed; $log)"
    survived=$((survived + 1))
  else
    failed=$(grep -c '\*\*\*Failed\|\*\*\*Exception\|\*\*\*Timeout' "$log" || true)
    verdict="killed       ($failed failing tests)"
    killed=$((killed + 1))
  fi
  cp "$work/original" "$f"  # a new time stamp: the next build replaces the mutated objects
  printf '%-32s %s, %ds — %s\n' "$n" "$verdict" $(( $(date +%s) - start )) "${whys[$i]}"
done
echo "mutants: ${#selected[@]} mutations${quick:+ (quick form)}: $killed killed, $survived survived, $broken not applied or not compiled; $(( $(date +%s) - started ))s"
[ $survived -eq 0 ] && [ $broken -eq 0 ]
