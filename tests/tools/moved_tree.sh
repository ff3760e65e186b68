#!/bin/sh
# A built tree that moves keeps working: no tool has the source tree's path built in, and the
# tools that find files by default find them in the tree they were built in, as recorded
# relative to the executable — hion-plan its default weights, hion-sim a scenario's relative
# paths and its plot script — and nowhere else: files planted in the directories above the
# tree, the executable or the scenario (issue #27) are never taken, nor run.
#
#   moved_tree.sh SOURCE_DIR HION_SIM HION_PLAN [TOOL...]   (TOOL: more binaries to scan)
set -eu
src=$1 sim=$2 plan=$3
shift 3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# 1. No binary holds the source directory as a string of its own, or a path to its data.
#    (Paths of source files, as assert messages carry them in a debug build, are not defaults.)
for tool in "$sim" "$plan" "$@"; do
  if tr '\000' '\n' < "$tool" | grep -q -x -F "$src"; then fail "$tool holds the string '$src'"; fi
  for data in weights examples; do
    if grep -q -a -F "$src/$data" "$tool"; then fail "$tool holds a path into $src/$data"; fi
  done
done

# 2. The tools and their data moved elsewhere, run from yet another directory.
tree=$tmp/moved
mkdir -p "$tree/build/experiments" "$tree/build/examples/plan" "$tree/weights" \
         "$tree/examples/experiments/scenarios"
cp "$sim" "$tree/build/experiments/hion-sim"
cp "$plan" "$tree/build/examples/plan/hion-plan"
cp "$src/weights/double-integrator.json" "$tree/weights/"
cp "$src/examples/experiments/scenarios/fig05-double-integrator.json" "$tree/examples/experiments/scenarios/"
cd /

out=$("$tree/build/examples/plan/hion-plan" --steps 2) || fail "hion-plan without arguments failed in the moved tree"
echo "$out" | head -n 1
echo "$out" | head -n 1 | grep -q -F "# $tree/weights/double-integrator.json:" ||
  fail "hion-plan did not take the moved tree's weights"
"$tree/build/examples/plan/hion-plan" --help | grep -q -F "$tree/weights/double-integrator.json" ||
  fail "hion-plan --help does not name the default it found"

"$tree/build/experiments/hion-sim" --check "$tree/examples/experiments/scenarios/fig05-double-integrator.json" ||
  fail "hion-sim --check failed in the moved tree"
"$tree/build/experiments/hion-sim" "$tree/examples/experiments/scenarios/fig05-double-integrator.json" \
  -o "$tmp/out" --quiet || fail "hion-sim failed in the moved tree"
grep -q -F "$tree/weights/double-integrator.json" "$tmp/out/metrics.json" ||
  fail "hion-sim's metrics do not name the moved tree's weights"

# Files planted above: a plot script above the tree (where a search upward from the executable
# found one first), weights above the scenario nearer than the tree's own. Neither is taken.
mkdir -p "$tmp/examples/experiments" "$tree/examples/weights"
for script in plot.sh plot.py; do
  printf '#!/bin/sh\ntouch "%s/planted-script-ran"\n' "$tmp" > "$tmp/examples/experiments/$script"
  chmod +x "$tmp/examples/experiments/$script"
done
echo "not the weights" > "$tree/examples/weights/double-integrator.json"
"$tree/build/experiments/hion-sim" "$tree/examples/experiments/scenarios/fig05-double-integrator.json" \
  -o "$tmp/out-planted" --quiet || fail "hion-sim took the weights planted above the scenario"
grep -q -F "$tree/weights/double-integrator.json" "$tmp/out-planted/metrics.json" ||
  fail "hion-sim's metrics do not name the tree's weights"
rm -r "$tree/examples/weights"

# --plot needs examples/experiments/plot.py in the tree, which the moved tree does not have: the
# outputs are written, it says why there are no plots, and nothing above the tree is run.
status=0
msg=$("$tree/build/experiments/hion-sim" "$tree/examples/experiments/scenarios/fig05-double-integrator.json" \
  -o "$tmp/out-plot" --quiet --plot 2>&1) || status=$?
[ "$status" -eq 1 ] || fail "hion-sim --plot without plot.py exited $status, not 1"
echo "$msg" | grep -q "no examples/experiments/plot.py in the source tree this hion-sim was built from" ||
  fail "hion-sim --plot: $msg"
[ -f "$tmp/out-plot/metrics.json" ] || fail "hion-sim --plot without plot.py did not write its outputs"
[ ! -e "$tmp/planted-script-ran" ] || fail "hion-sim --plot ran a script planted above the tree"

# 3. Without the data: a clear error, no guessing from where the tools were built.
rm -r "$tree/weights"
status=0
msg=$("$tree/build/examples/plan/hion-plan" 2>&1) || status=$?
[ "$status" -eq 2 ] || fail "hion-plan without weights exited $status, not 2"
echo "$msg" | grep -q "no weights file given" || fail "hion-plan's message: $msg"
status=0
msg=$("$tree/build/experiments/hion-sim" --check "$tree/examples/experiments/scenarios/fig05-double-integrator.json" 2>&1) || status=$?
[ "$status" -eq 1 ] || fail "hion-sim without weights exited $status, not 1"
echo "$msg" | grep -q "file not found" || fail "hion-sim's message: $msg"
echo "moved tree: ok"
