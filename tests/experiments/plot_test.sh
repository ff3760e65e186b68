#!/bin/sh
# hion-sim --plot (examples/experiments/plot.sh) on a short run of the comparison scenario: every trajectory and the overview
# become PNGs; titles name the scenario (from metrics.json), not the output folder; the control
# axis of the Hion run, whose opening commands are spikes of hundreds, is clipped to its steady
# command and says so, while SLMPC's (no spikes) is not; the overview's co-state panel lists only
# the runs that have co-states. Exit 77 (skipped) without gnuplot's pngcairo.
#
#   plot_test.sh HION_SIM SOURCE_DIR SCENARIO.json
set -eu
sim=$1 src=$2 scenario=$3
command -v gnuplot > /dev/null 2>&1 || { echo "no gnuplot: skipped"; exit 77; }
gnuplot -e 'set terminal' 2>&1 | grep -q pngcairo || { echo "no pngcairo: skipped"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
out=$tmp/some-folder
# hion-sim --plot runs plot.sh (found above the executable) on its outputs; the environment
# passes through, so PLOT_KEEP_SCRIPTS keeps the gnuplot scripts for the checks below.
PLOT_KEEP_SCRIPTS=1 "$sim" "$scenario" -o "$out" --repo "$src" --quiet --plot > /dev/null ||
  fail "hion-sim --plot failed"
name=$(basename "$scenario" .json)
for run in hion slmpc pinc ideal-nmpc; do
  png=$out/trajectory-$run.png
  [ -s "$png" ] || fail "no $png"
  head -c 8 "$png" | od -An -c | grep -q "P   N   G" || fail "$png is not a PNG"
  grep -q "title \"$name: $run" "$png.gp" || fail "the title of $run does not name the scenario $name"
done
[ -s "$out/overview.png" ] || fail "no overview.png"
# The axes name the system's variables (Van der Pol: q, q' and u, from metrics.json).
grep -q "set ylabel \"q, q'\"" "$out/trajectory-hion.png.gp" || fail "the state axis does not name q, q'"
grep -q "set ylabel \"u\"" "$out/trajectory-hion.png.gp" || fail "the control axis does not name u"
grep -q "set yrange" "$out/trajectory-hion.png.gp" || fail "Hion's control axis is not clipped"
grep -q "clipped: |u| up to" "$out/trajectory-hion.png.gp" || fail "the clipped peak is not labelled"
if grep -q "set yrange" "$out/trajectory-slmpc.png.gp"; then fail "SLMPC's control axis was clipped"; fi
# The overview's last plot command is the co-state panel: Hion's run in it, SLMPC's and PINC's not.
costate=$(grep "^plot " "$out/overview.png.gp" | tail -n 1)
echo "$costate" | grep -q "lambda_0" || fail "the overview has no co-state panel"
echo "$costate" | grep -q "trajectory-hion.csv" || fail "Hion is not in the co-state panel"
for run in slmpc pinc; do
  if echo "$costate" | grep -q "trajectory-$run.csv"; then fail "$run (no co-states) is in the co-state panel"; fi
done
echo "plot.sh: ok"
