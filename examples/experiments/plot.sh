#!/usr/bin/env bash
# Plots hion-sim outputs as PNG with gnuplot (pngcairo), in the style of the paper's figures.
#
#   examples/experiments/plot.sh DIR...      DIR: an output directory of hion-sim
#
# For every DIR/trajectory*.csv it writes DIR/<same name>.png:
#   closed loop: states (plant solid, controller's prediction x_h dashed, reference x_r black),
#                the control u, the co-states λ (where the controller has them); light vertical
#                lines mark the observations (left out when there are more than 200);
#   open loop:   the Hion plan x_h, u_h, λ_h (solid) against the direct-transcription optimum
#                (dashed).
# With several closed-loop runs in DIR it also writes DIR/overview.png: x_0, u and λ_0 of every run
# on shared axes (dash types and widths per run, so that none hides another; λ_0 only of the runs
# that have co-states). Titles name the scenario (DIR/metrics.json). Where the largest |u| is more
# than four times its 99th percentile (the opening spikes of an impulsive optimum), the control
# axis shows ±1.5 × that percentile, the steady command, and a label gives the clipped peak. Needs gnuplot with the pngcairo terminal (Debian: gnuplot-nox;
# scripts/install-deps.sh installs it). PLOT_KEEP_SCRIPTS=1 keeps each PNG's gnuplot script
# next to it (PNG.gp).
set -euo pipefail

if ! command -v gnuplot >/dev/null 2>&1; then
  echo "plot.sh: gnuplot is not installed; install it (Debian: apt-get install --no-install-recommends gnuplot-nox, or scripts/install-deps.sh) and rerun" >&2
  exit 1
fi
if ! gnuplot -e 'set terminal' 2>&1 | grep -q pngcairo; then
  echo "plot.sh: this gnuplot has no pngcairo terminal; install gnuplot-nox (Debian) and rerun" >&2
  exit 1
fi
[ $# -ge 1 ] || { echo "usage: plot.sh DIR..." >&2; exit 2; }

# Column number of `name` in the header of CSV `file` (0 if absent).
column_of() { head -n 1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1 || echo 0; }
# Names of the header columns of `file` matching the regex `pattern`, in order.
columns_like() { head -n 1 "$1" | tr ',' '\n' | grep -E "^$2\$" || true; }

# A column name as gnuplot enhanced text: x_h_0 -> x_{h,0}, x_dt_0 -> x^*_0, lambda_1 -> λ_1.
pretty() {
  local name=$1 base index kind=""
  index=${name##*_}
  base=${name%_*}
  case "$base" in
    *_h) kind=h; base=${base%_h} ;;
    *_dt) kind=dt; base=${base%_dt} ;;
    *_r) kind=r; base=${base%_r} ;;
  esac
  [ "$base" = lambda ] && base="λ"
  case "$kind" in
    h|r) echo "${base}_{${kind},${index}}" ;;
    dt) echo "${base}^*_{${index}}" ;;
    *) echo "${base}_{${index}}" ;;
  esac
}

# The labels of a trajectory's variables ("column<TAB>name [unit]" lines) from metrics.json next to
# it, by labels.py; empty without python3 or without "variables".
variable_labels() {
  local csv=$1 metrics
  metrics="$(dirname "$csv")/metrics.json"
  command -v python3 > /dev/null 2>&1 && [ -f "$metrics" ] || return 0
  python3 "$(dirname "$0")/labels.py" "$metrics" "$(basename "$csv")" 2> /dev/null || true
}

# An axis label for columns of `csv`: the system's names and units where metrics.json has them
# ("θ [rad], θ' [rad/s]"), else the column names ("x_{0}, x_{1}").
axis_label() {
  local csv=$1 out="" c label labels
  shift
  labels=$(variable_labels "$csv")
  for c in "$@"; do
    label=$(printf '%s\n' "$labels" | awk -F'\t' -v c="$c" '$1 == c { print $2; exit }')
    out+="${out:+, }${label:-$(pretty "$c")}"
  done
  echo "$out"
}

# A legend entry for column `c` of `csv`: the system's name of it (no unit) where metrics.json
# has one ("θ'"), else the column name ("x_{1}").
legend_name() {
  local csv=$1 c=$2 label
  label=$(variable_labels "$csv" | awk -F'\t' -v c="$c" '$1 == c { print $2; exit }')
  label=${label% \[*\]}
  echo "${label:-$(pretty "$c")}"
}

# Column names as one enhanced-text list: "x_{0}, x_{1}".
pretty_list() {
  local out="" c
  for c in "$@"; do out+="${out:+, }$(pretty "$c")"; done
  echo "$out"
}

palette=("#1f77b4" "#d62728" "#2ca02c" "#9467bd" "#ff7f0e" "#8c564b" "#e377c2" "#17becf")

# The scenario's name from DIR/metrics.json (what hion-sim ran), else the folder's name.
scenario_name() {
  local dir=$1 name=""
  if [ -f "$dir/metrics.json" ]; then
    name=$(grep -o '"scenario": *"[^"]*"' "$dir/metrics.json" | head -n 1 | sed 's/.*: *"//; s/"$//')
  fi
  echo "${name:-$(basename "$dir")}"
}

# gnuplot commands for the control panel of the files given: when the largest |u| is more than
# four times the 99th percentile of |u| (the opening spikes of an impulsive optimum), the axis
# shows ±1.5 × that percentile — the steady command — and a label gives the clipped peak and
# when it happened; otherwise nothing (autoscale). Columns: every u_<i> (not u_h/u_dt).
control_range() {
  awk -F, '
    FNR == 1 { n = 0; for (i = 1; i <= NF; ++i) if ($i ~ /^u_[0-9]+$/) col[++n] = i; next }
    { for (k = 1; k <= n; ++k) { v = $(col[k]); if (v == "nan" || v == "") continue;
        print (v < 0 ? -v : v), $1 } }' "$@" | sort -g | awk '
    { v[NR] = $1; at = $2 }
    END {
      if (NR == 0) exit;
      p = v[int(0.99 * (NR - 1)) + 1]; peak = v[NR];
      if (p > 0 && peak > 4 * p) {
        printf "set yrange [%g:%g]\n", -1.5 * p, 1.5 * p;
        printf "set label 1 \"clipped: |u| up to %.4g (at t = %.4g s); axis: ±1.5 × its 99th percentile\" at graph 0.01, graph 0.92 left front font \",10\" noenhanced\n", peak, at;
      }
    }'
}

# gnuplot commands that draw the control bounds of the runs behind the trajectory CSVs given, as
# dashed red lines across the control panel: the plant's saturation (faults.saturation), else the
# controller's limits (control_bounds, actuator_limits); nothing for unbounded runs or without
# metrics.json. Runs with different bounds each get theirs.
bound_marks() {
  local metrics
  metrics="$(dirname "$1")/metrics.json"
  [ -f "$metrics" ] || return 0
  python3 - "$metrics" "$@" <<'PY'
import json, math, os, sys
try:
    runs = json.load(open(sys.argv[1])).get("runs", [])
except (OSError, ValueError):
    sys.exit(0)
by_csv = {r.get("trajectory"): r for r in runs}
levels = set()
for path in sys.argv[2:]:
    r = by_csv.get(os.path.basename(path))
    if not r:
        continue
    sat = (r.get("faults") or {}).get("saturation")
    if sat:
        levels.update({-sat, sat})
        continue
    c = r.get("controller", {})
    box = c.get("control_bounds") or {}
    lim = c.get("actuator_limits") or {}
    for v in (box.get("min", []) + box.get("max", []) + lim.get("u_min", []) + lim.get("u_max", [])):
        if isinstance(v, (int, float)) and math.isfinite(v):
            levels.add(v)
for i, v in enumerate(sorted(levels)):
    print(f'set arrow {20 + i} from graph 0, first {v:.17g} to graph 1, first {v:.17g} nohead dt 4 lc rgb "#c00000" front')
if levels:
    print("set offsets 0, 0, graph 0.06, graph 0.06")  # the bound off the frame when autoscaled
    print(f'set label 2 "bound: {", ".join(f"{v:g}" for v in sorted(levels))}" at graph 0.99, graph 0.03 right front textcolor rgb "#c00000" font ",10" noenhanced')
PY
}

common_header() {
  cat <<GP
set terminal pngcairo size 1200,1000 enhanced font "Sans,11" linewidth 1.5
set datafile separator comma
set datafile columnheaders
set grid lc rgb "#e6e6e6"
set key outside right top
set lmargin 10
set rmargin 22
GP
}

# gnuplot commands drawing a light vertical line at every observation of `file` (none when more
# than 200).
observation_lines() {
  local file=$1 col count
  col=$(column_of "$file" observed)
  [ "$col" -gt 0 ] || return 0
  count=$(awk -F, -v c="$col" 'NR > 1 && $c == 1' "$file" | wc -l)
  if [ "$count" -le 200 ]; then
    awk -F, -v c="$col" 'NR > 1 && $c == 1 { printf "set arrow from %s, graph 0 to %s, graph 1 nohead lc rgb \"#bbbbbb\" lw 0.7 back\n", $1, $1 }' "$file"
  fi
}

observation_note() {
  local file=$1 col count rows
  col=$(column_of "$file" observed)
  [ "$col" -gt 0 ] || return 0
  count=$(awk -F, -v c="$col" 'NR > 1 && $c == 1' "$file" | wc -l)
  rows=$(awk 'NR > 1' "$file" | wc -l)
  if [ "$count" -le 200 ]; then echo "vertical lines: observations"
  elif [ "$count" -ge "$rows" ]; then echo "observed every tick"
  else echo "$count observations"; fi
}

plot_closed_loop() {
  local file=$1 png=$2 title=$3
  local states costates
  states=$(columns_like "$file" 'x_[0-9]+')
  costates=$(columns_like "$file" 'lambda_[0-9]+')
  local has_costate=0
  if [ -n "$costates" ] && awk -F, -v c="$(column_of "$file" "$(echo "$costates" | head -n 1)")" \
       'NR > 1 && $c != "nan" { found = 1; exit } END { exit !found }' "$file"; then
    has_costate=1
  fi
  local panels=$((2 + has_costate))
  {
    common_header
    observation_lines "$file"
    echo "set multiplot layout $panels,1 title \"$title ($(observation_note "$file"))\" font \",13\" noenhanced"
    local plot="" i=0
    for s in $states; do
      local name
      name=$(legend_name "$file" "$s")
      plot+="${plot:+, }'$file' using 1:(column(\"$s\")) with lines lc rgb \"${palette[$i]}\" title \"$name\""
      plot+=", '$file' using 1:(column(\"${s/x_/x_h_}\")) with lines dt 2 lc rgb \"${palette[$i]}\" title \"$name (prediction)\""
      i=$((i + 1))
    done
    for r in $(columns_like "$file" 'x_r_[0-9]+'); do
      plot+=", '$file' using 1:(column(\"$r\")) with steps lc rgb \"black\" dt 3 title \"$(pretty "$r") (reference)\""
    done
    echo "set ylabel \"$(axis_label "$file" $states)\""
    echo "plot $plot"
    plot="" i=0
    for u in $(columns_like "$file" 'u_[0-9]+'); do
      plot+="${plot:+, }'$file' using 1:(column(\"$u\")) with steps lc rgb \"${palette[$i]}\" title \"$(legend_name "$file" "$u")\""
      i=$((i + 1))
    done
    echo "set ylabel \"$(axis_label "$file" $(columns_like "$file" 'u_[0-9]+'))\""
    control_range "$file"
    bound_marks "$file"
    [ "$has_costate" -eq 1 ] || echo "set xlabel \"t [s]\""
    echo "plot $plot"
    echo "set autoscale y"
    echo "unset label 1; unset label 2; unset arrow; set offsets 0, 0, 0, 0"
    if [ "$has_costate" -eq 1 ]; then
      plot="" i=0
      for l in $costates; do
        plot+="${plot:+, }'$file' using 1:(column(\"$l\")) with lines lc rgb \"${palette[$i]}\" title \"$(pretty "$l")\""
        i=$((i + 1))
      done
      echo "set ylabel \"co-state $(pretty_list $costates)\""
      echo "set xlabel \"t [s]\""
      echo "plot $plot"
    fi
    echo "unset multiplot"
  } > "$png.gp"
  gnuplot "$png.gp" > "$png"
  [ -n "${PLOT_KEEP_SCRIPTS:-}" ] || rm -f "$png.gp"
}

plot_open_loop() {
  local file=$1 png=$2 title=$3
  {
    common_header
    echo "set multiplot layout 3,1 title \"$title (solid: Hion plan, dashed: direct-transcription optimum)\" font \",13\" noenhanced"
    local group
    for group in "x:state" "u:control" "lambda:co-state"; do
      local prefix=${group%%:*} label=${group#*:} plot="" i=0
      for c in $(columns_like "$file" "${prefix}_h_[0-9]+"); do
        local k=${c##*_}
        local style="lines"
        [ "$prefix" = "u" ] && style="steps"
        plot+="${plot:+, }'$file' using 1:(column(\"$c\")) with lines lc rgb \"${palette[$i]}\" title \"$(pretty "$c") (Hion)\""
        plot+=", '$file' using 1:(column(\"${prefix}_dt_$k\")) with $style dt 2 lw 2 lc rgb \"${palette[$i]}\" title \"$(pretty "${prefix}_dt_$k") (optimum)\""
        i=$((i + 1))
      done
      if [ "$prefix" = "x" ]; then
        plot+=", '$file' using 1:(column(\"x_r_0\")) with lines lc rgb \"black\" dt 3 title \"x_{r,0}\""
      fi
      echo "set ylabel \"$label\""
      [ "$prefix" = "lambda" ] && echo "set xlabel \"t̂ [s]\""
      echo "plot $plot"
    done
    echo "unset multiplot"
  } > "$png.gp"
  gnuplot "$png.gp" > "$png"
  [ -n "${PLOT_KEEP_SCRIPTS:-}" ] || rm -f "$png.gp"
}

plot_overview() {
  local dir=$1 title=$2
  shift 2
  local files=("$@") png="$dir/overview.png"
  {
    common_header
    # Runs with co-states (the Hion controllers); the co-state panel shows only these, and is
    # left out when there are none.
    local with_costate=() f
    for f in "${files[@]}"; do
      if awk -F, 'FNR == 1 { for (i = 1; i <= NF; ++i) if ($i == "lambda_0") c = i; next }
                  c && $c != "nan" && $c != "" { found = 1; exit } END { exit !found }' "$f"; then
        with_costate+=("$f")
      fi
    done
    local groups=("x_0:x_0 (plant)" "u_0:control u_0")
    [ ${#with_costate[@]} -gt 0 ] && groups+=("lambda_0:co-state λ_0")
    echo "set multiplot layout ${#groups[@]},1 title \"$title: all runs\" font \",13\" noenhanced"
    local group last=${groups[-1]}
    for group in "${groups[@]}"; do
      local col=${group%%:*} label=${group#*:} plot="" i=0
      local shown=("${files[@]}")
      [ "$col" = "lambda_0" ] && shown=("${with_costate[@]}")
      for f in "${shown[@]}"; do
        local run
        run=$(basename "$f" .csv)
        run=${run#trajectory-}
        local style="lines"
        [ "$col" = "u_0" ] && style="steps"
        # Dash types and widths differ by run, so that a run under another stays visible.
        plot+="${plot:+, }'$f' using 1:(column(\"$col\")) with $style lc rgb \"${palette[$((i % 8))]}\" dt $((i % 5 + 1)) lw $(( (i % 3) + 1 )) noenhanced title \"$run\""
        i=$((i + 1))
      done
      if [ "$col" = "x_0" ]; then
        plot+=", '${files[0]}' using 1:(column(\"x_r_0\")) with steps lc rgb \"black\" dt 3 title \"x_r\""
      fi
      echo "set ylabel \"$label\""
      if [ "$col" = "u_0" ]; then
        control_range "${files[@]}"
        bound_marks "${files[@]}"
      fi
      [ "$group" = "$last" ] && echo "set xlabel \"t [s]\""
      echo "plot $plot"
      echo "set autoscale y"
      echo "unset label 1; unset label 2; unset arrow; set offsets 0, 0, 0, 0"
    done
    echo "unset multiplot"
  } > "$png.gp"
  gnuplot "$png.gp" > "$png"
  [ -n "${PLOT_KEEP_SCRIPTS:-}" ] || rm -f "$png.gp"
}

for dir in "$@"; do
  [ -d "$dir" ] || { echo "plot.sh: $dir: not a directory" >&2; exit 1; }
  name=$(scenario_name "$dir")
  closed=()
  shopt -s nullglob
  for csv in "$dir"/trajectory*.csv; do
    run=$(basename "$csv" .csv)
    run=${run#trajectory}
    run=${run#-}
    title="$name${run:+: $run}"
    if [ "$(column_of "$csv" u_h_0)" -gt 0 ]; then
      plot_open_loop "$csv" "${csv%.csv}.png" "$title"
    else
      plot_closed_loop "$csv" "${csv%.csv}.png" "$title"
      closed+=("$csv")
    fi
    echo "plot.sh: ${csv%.csv}.png"
  done
  if [ ${#closed[@]} -gt 1 ]; then
    plot_overview "$dir" "$name" "${closed[@]}"
    echo "plot.sh: $dir/overview.png"
  fi
done
