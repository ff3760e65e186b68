#!/usr/bin/env bash
# Mutation testing: applies each mutation of tests/mutants/mutations.txt, one at a time, to a
# scratch copy of the repository, builds the targets it names, runs the tests it names and says
# whether they caught it (killed) or not (survived). Exit status 1 if any mutation survived, did
# not apply (its text is not in the file exactly once) or did not compile; 0 when every one was
# killed.
#
#   scripts/mutants.sh                 # every mutation
#   scripts/mutants.sh costate-sign    # only those named
#
# WORK_DIR (default build-mutants) holds the copy (src/) and its build (build/); it is reused, so
# a second run rebuilds only what the mutations touch (with ccache, when installed, a restored
# file is a cache hit). The copy is of the files git tracks or would track (not ignored), as
# they are in the working tree.
# Each mutation costs one incremental build of its targets and one run of its tests: minutes,
# not seconds, for a header that much includes. JOBS (default 2) is the build's parallelism.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
list=$repo/tests/mutants/mutations.txt
work=${WORK_DIR:-$repo/build-mutants}
jobs=${JOBS:-2}
src=$work/src
build_dir=$work/build

# ---- the list ----------------------------------------------------------------------------------
names=() files=() froms=() tos=() builds=() regexes=() whys=()
flush() {
  [ -n "${name:-}" ] || return 0
  for field in file from to build tests why; do
    if [ -z "${!field:-}" ]; then echo "mutants: $list: mutation '$name' has no '$field:' line" >&2; exit 2; fi
  done
  names+=("$name") files+=("$file") froms+=("$from") tos+=("$to") builds+=("$build")
  regexes+=("$tests") whys+=("$why")
  name= file= from= to= build= tests= why=
}
name= file= from= to= build= tests= why=
while IFS= read -r line || [ -n "$line" ]; do
  case "$line" in
    '#'*) continue ;;
    '') flush; continue ;;
  esac
  key=${line%%:*}
  value=${line#*: }
  case "$key" in
    name|file|from|to|build|tests|why) printf -v "$key" '%s' "$value" ;;
    *) echo "mutants: $list: unknown key '$key' in: $line" >&2; exit 2 ;;
  esac
done < "$list"
flush

selected=()
if [ $# -eq 0 ]; then
  selected=("${!names[@]}")
else
  for wanted in "$@"; do
    found=
    for i in "${!names[@]}"; do [ "${names[$i]}" = "$wanted" ] && selected+=("$i") && found=1; done
    [ -n "$found" ] || { echo "mutants: no mutation named '$wanted' in $list" >&2; exit 2; }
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
echo "mutants: ${#selected[@]} mutations: $killed killed, $survived survived, $broken not applied or not compiled"
[ $survived -eq 0 ] && [ $broken -eq 0 ]
