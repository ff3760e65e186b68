#!/usr/bin/env python3
"""Plots hion-sim outputs as PNG with gnuplot (pngcairo), in the style of the paper's figures.

    examples/experiments/plot.py DIR...      DIR: an output directory of hion-sim

For every DIR/trajectory*.csv it writes DIR/<same name>.png:
  closed loop: states (plant solid, controller's prediction x_h dashed, reference x_r black), the
               control u, the co-states λ (where the controller has them); light vertical lines
               mark the observations (left out when there are more than 200);
  open loop:   the Hion plan x_h, u_h, λ_h (solid) against the direct-transcription optimum
               (dashed).
With several closed-loop runs in DIR it also writes DIR/overview.png: x_0, u and λ_0 of every run
on shared axes (dash types and widths per run, so that none hides another; λ_0 only of the runs
that have co-states). Titles name the scenario (DIR/metrics.json), the axes the system's
variables and units (its "variables"). Where the largest |u| is more than four times its 99th
percentile (the opening spikes of an impulsive optimum), the control axis shows ±1.5 × that
percentile, the steady command, and a label gives the clipped peak. Needs gnuplot with the
pngcairo terminal (Debian: gnuplot-nox; scripts/install-deps.sh installs it).
PLOT_KEEP_SCRIPTS=1 keeps each PNG's gnuplot script next to it (PNG.gp).

What is found in DIR is data, never code: every text that reaches gnuplot (the scenario's name,
the folder's and the CSVs' names, the variables' names and units) goes through gp_string(), a
gnuplot single-quoted string (in which gnuplot substitutes nothing: no backquoted commands, no
@macros, no backslash escapes), with control characters and invalid UTF-8 replaced by U+FFFD;
the CSVs are read here and their numbers handed to gnuplot inline (datablocks), so gnuplot opens
no file by a name from DIR. The script goes to gnuplot's stdin and the PNG comes back on its
stdout; every file is written by atomic_write.write_atomically (an exclusive temporary file
renamed over the name: a link planted at DIR/trajectory.png is replaced, never followed).
"""
import json
import math
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from atomic_write import write_atomically  # noqa: E402  (next to this file, installed with it)

PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"]
MAX_OBSERVATION_LINES = 200


def text_of(value):
    """VALUE (str, possibly with undecodable bytes of a file name, or bytes) as valid text:
    invalid UTF-8 and every control, format or separator character (newlines first) replaced by
    U+FFFD; the space kept."""
    if isinstance(value, bytes):
        value = value.decode("utf-8", "replace")
    else:
        value = str(value).encode("utf-8", "surrogateescape").decode("utf-8", "replace")
    return "".join(c if c.isprintable() else "\ufffd" for c in value)


def gp_string(value):
    """The one way text enters a gnuplot script: a single-quoted gnuplot string of text_of(VALUE).
    Inside single quotes gnuplot runs no backquoted command, expands no @macro and no backslash
    escape; a quote is written twice. Without control characters the string cannot end the line,
    so nothing after it can become a command."""
    return "'" + text_of(value).replace("'", "''") + "'"


q = gp_string


ENHANCED_MARKUP = re.compile(r"([\\^_@&~{}])")


def literal(value):
    """VALUE for a place gnuplot reads as enhanced text (legends, axis labels): its markup
    characters (^ _ @ & ~ { } and the backslash) escaped, so that it shows as written. Still to be
    quoted by gp_string()."""
    return ENHANCED_MARKUP.sub(r"\\\1", text_of(value))


def pretty(name):
    """A column name as enhanced text: x_h_0 -> x_{h,0}, x_dt_0 -> x^*_{0}, lambda_1 -> λ_{1}."""
    base, _, index = name.rpartition("_")
    kind = ""
    for suffix in ("_h", "_dt", "_r"):
        if base.endswith(suffix):
            kind, base = suffix[1:], base[: -len(suffix)]
            break
    base, index = ("λ" if base == "lambda" else literal(base)), literal(index)
    if kind in ("h", "r"):
        return f"{base}_{{{kind},{index}}}"
    if kind == "dt":
        return f"{base}^*_{{{index}}}"
    return f"{base}_{{{index}}}"


class Trajectory:
    """One CSV of hion-sim: its header and columns of floats (NaN where a value is missing), read
    here so that gnuplot is given numbers, not a file name."""

    def __init__(self, path):
        self.path = path
        self.name = os.path.basename(path)
        with open(path, "rb") as f:
            lines = f.read().decode("utf-8", "replace").splitlines()
        if not lines:
            raise ValueError(f"{text_of(path)}: empty")
        self.header = lines[0].split(",")
        self.columns = [[] for _ in self.header]
        for number, line in enumerate(lines[1:], start=2):
            if not line:
                continue
            cells = line.split(",")
            if len(cells) != len(self.header):
                raise ValueError(f"{text_of(path)}: line {number}: {len(cells)} values, "
                                 f"the header has {len(self.header)}")
            for column, cell in zip(self.columns, cells):
                column.append(number_of(cell, path, number))

    def has(self, name):
        return name in self.header

    def column(self, name):
        return self.columns[self.header.index(name)]

    def like(self, pattern):
        """The header's names that match the regex PATTERN whole, in order."""
        return [c for c in self.header if re.fullmatch(pattern, c)]

    def has_values(self, name):
        return self.has(name) and any(not math.isnan(v) for v in self.column(name))


def number_of(cell, path, line):
    if cell in ("", "nan", "-nan"):
        return math.nan
    try:
        return float(cell)
    except ValueError:
        raise ValueError(f"{text_of(path)}: line {line}: not a number: {text_of(cell[:40])}") from None


class Script:
    """A gnuplot script under construction: commands, and the datablocks they plot from (only the
    columns used, written as numbers ahead of the commands)."""

    def __init__(self):
        self.commands = []
        self.blocks = {}  # (id(trajectory)) -> (name, trajectory, [columns])

    def add(self, *commands):
        self.commands.extend(commands)

    def source(self, trajectory, column):
        """'$dN using 1:K' for COLUMN of TRAJECTORY (t is column 1)."""
        key = id(trajectory)
        if key not in self.blocks:
            self.blocks[key] = (f"$d{len(self.blocks)}", trajectory, ["t"])
        name, _, columns = self.blocks[key]
        if column not in columns:
            columns.append(column)
        return f"{name} using 1:{columns.index(column) + 1}"

    def text(self):
        out = [TERMINAL, *COMMON]
        for name, trajectory, columns in self.blocks.values():
            values = [trajectory.column(c) for c in columns]
            out.append(f"{name} << EOD")
            out.extend(",".join(number_text(v) for v in row) for row in zip(*values))
            out.append("EOD")
        return "\n".join(out + self.commands) + "\n"


def number_text(v):
    return repr(v) if math.isfinite(v) else "NaN"


TERMINAL = f"set terminal pngcairo size 1200,1000 enhanced font {q('Sans,11')} linewidth 1.5"
COMMON = [
    "set datafile separator comma",
    f"set grid lc rgb {q('#e6e6e6')}",
    "set key outside right top",
    "set lmargin 10",
    "set rmargin 22",
]


def variables(directory, csv_name):
    """The system's names and units of a run's columns ({column: (name, unit)}) from
    DIR/metrics.json ("variables" of the run whose trajectory is CSV_NAME); {} without them."""
    run = run_metrics(directory, csv_name)
    out = {}
    for column, v in (run.get("variables") or {}).items():
        if isinstance(v, dict):
            out[column] = (str(v.get("name", column)), str(v.get("unit") or ""))
    return out


def metrics_of(directory):
    try:
        with open(os.path.join(directory, "metrics.json"), "rb") as f:
            document = json.loads(f.read().decode("utf-8", "replace"))
        return document if isinstance(document, dict) else {}
    except (OSError, ValueError):
        return {}


def run_metrics(directory, csv_name):
    runs = metrics_of(directory).get("runs")
    for run in runs if isinstance(runs, list) else []:
        if isinstance(run, dict) and run.get("trajectory") == os.fsdecode(csv_name):
            return run
    return {}


def axis_label(labels, columns):
    """The system's names and units where metrics.json has them ("θ [rad], θ' [rad/s]"), else
    the column names ("x_{0}, x_{1}"), as enhanced text."""
    parts = []
    for c in columns:
        if c in labels:
            name, unit = labels[c]
            parts.append(literal(name + (f" [{unit}]" if unit else "")))
        else:
            parts.append(pretty(c))
    return ", ".join(parts)


def legend_name(labels, column):
    return literal(labels[column][0]) if column in labels else pretty(column)


def control_range(trajectories):
    """Commands that clip the control axis to ±1.5 × the 99th percentile of |u| when the largest
    |u| is more than four times it (the opening spikes of an impulsive optimum), with a label
    giving the clipped peak and its time; none otherwise. Columns: every u_<i>."""
    values = []
    for tr in trajectories:
        t = tr.column("t") if tr.has("t") else tr.columns[0]
        for c in tr.like(r"u_[0-9]+"):
            values.extend((abs(v), when) for v, when in zip(tr.column(c), t) if not math.isnan(v))
    if not values:
        return []
    values.sort(key=lambda pair: pair[0])
    p = values[int(0.99 * (len(values) - 1))][0]
    peak, at = values[-1]
    if not (p > 0 and peak > 4 * p):
        return []
    note = f"clipped: |u| up to {peak:.4g} (at t = {at:.4g} s); axis: ±1.5 × its 99th percentile"
    return [f"set yrange [{-1.5 * p:g}:{1.5 * p:g}]",
            f"set label 1 {gp_string(note)} at graph 0.01, graph 0.92 left front font {q(',10')} noenhanced"]


def bound_marks(directory, trajectories):
    """Dashed red lines at the control bounds of the runs behind TRAJECTORIES: the plant's
    saturation (faults.saturation), else the controller's limits (control_bounds,
    actuator_limits); none for unbounded runs or without metrics.json."""
    levels = set()
    for tr in trajectories:
        run = run_metrics(directory, tr.name)
        if not run:
            continue
        sat = (run.get("faults") or {}).get("saturation")
        if is_number(sat) and sat:
            levels.update({-sat, sat})
            continue
        c = run.get("controller") or {}
        box = c.get("control_bounds") or {}
        lim = c.get("actuator_limits") or {}
        for key, block in (("min", box), ("max", box), ("u_min", lim), ("u_max", lim)):
            v = block.get(key) if isinstance(block, dict) else None
            levels.update(x for x in (v if isinstance(v, list) else []) if is_number(x))
    out = []
    for i, v in enumerate(sorted(levels)):
        out.append(f'set arrow {20 + i} from graph 0, first {v:.17g} to graph 1, first {v:.17g} '
                   f"nohead dt 4 lc rgb {q('#c00000')} front")
    if levels:
        out.append("set offsets 0, 0, graph 0.06, graph 0.06")  # the bound off the frame
        text = "bound: " + ", ".join(f"{v:g}" for v in sorted(levels))
        out.append(f"set label 2 {gp_string(text)} at graph 0.99, graph 0.03 right front "
                   f"textcolor rgb {q('#c00000')} font {q(',10')} noenhanced")
    return out


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def observations(tr):
    """(commands drawing a light vertical line at every observation, the title's note); no lines
    above MAX_OBSERVATION_LINES."""
    if not tr.has("observed"):
        return [], ""
    times = [t for t, o in zip(tr.columns[0], tr.column("observed")) if o == 1]
    rows = len(tr.columns[0])
    if len(times) <= MAX_OBSERVATION_LINES:
        lines = [f'set arrow from {t!r}, graph 0 to {t!r}, graph 1 nohead lc rgb {q("#bbbbbb")} lw 0.7 back'
                 for t in times]
        return lines, "vertical lines: observations"
    return [], "observed every tick" if len(times) >= rows else f"{len(times)} observations"


def end_panel(script):
    script.add("set autoscale y", "unset label 1; unset label 2; unset arrow; set offsets 0, 0, 0, 0")


def closed_loop(directory, tr, title):
    labels = variables(directory, tr.name)
    states, costates = tr.like(r"x_[0-9]+"), tr.like(r"lambda_[0-9]+")
    controls = tr.like(r"u_[0-9]+")
    has_costate = bool(costates) and tr.has_values(costates[0])
    s = Script()
    lines, note = observations(tr)
    s.add(*lines)
    s.add(f"set multiplot layout {2 + has_costate},1 title {gp_string(f'{title} ({note})')} "
          f"font {q(',13')} noenhanced")
    plot = []
    for i, x in enumerate(states):
        colour, name = PALETTE[i % 8], legend_name(labels, x)
        plot.append(f"{s.source(tr, x)} with lines lc rgb {q(colour)} title {gp_string(name)}")
        predicted = x.replace("x_", "x_h_", 1)
        if tr.has(predicted):
            plot.append(f"{s.source(tr, predicted)} with lines dt 2 lc rgb {q(colour)} "
                        f"title {gp_string(name + ' (prediction)')}")
    for r in tr.like(r"x_r_[0-9]+"):
        plot.append(f"{s.source(tr, r)} with steps lc rgb {q('black')} dt 3 "
                    f"title {gp_string(pretty(r) + ' (reference)')}")
    s.add(f"set ylabel {gp_string(axis_label(labels, states))}", "plot " + ", ".join(plot))
    plot = [f"{s.source(tr, u)} with steps lc rgb {q(PALETTE[i % 8])} "
            f"title {gp_string(legend_name(labels, u))}" for i, u in enumerate(controls)]
    s.add(f"set ylabel {gp_string(axis_label(labels, controls))}")
    s.add(*control_range([tr]), *bound_marks(directory, [tr]))
    if not has_costate:
        s.add(f"set xlabel {q('t [s]')}")
    s.add("plot " + ", ".join(plot))
    end_panel(s)
    if has_costate:
        plot = [f"{s.source(tr, c)} with lines lc rgb {q(PALETTE[i % 8])} title {gp_string(pretty(c))}"
                for i, c in enumerate(costates)]
        s.add(f"set ylabel {gp_string('co-state ' + ', '.join(pretty(c) for c in costates))}",
              f"set xlabel {q('t [s]')}", "plot " + ", ".join(plot))
    s.add("unset multiplot")
    return s


def open_loop(tr, title):
    s = Script()
    s.add(f"set multiplot layout 3,1 title "
          f"{gp_string(title + ' (solid: Hion plan, dashed: direct-transcription optimum)')} "
          f"font {q(',13')} noenhanced")
    for prefix, label in (("x", "state"), ("u", "control"), ("lambda", "co-state")):
        plot = []
        for i, c in enumerate(tr.like(prefix + r"_h_[0-9]+")):
            colour, optimum = PALETTE[i % 8], f"{prefix}_dt_{c.rpartition('_')[2]}"
            plot.append(f"{s.source(tr, c)} with lines lc rgb {q(colour)} "
                        f"title {gp_string(pretty(c) + ' (Hion)')}")
            if tr.has(optimum):
                style = "steps" if prefix == "u" else "lines"
                plot.append(f"{s.source(tr, optimum)} with {style} dt 2 lw 2 lc rgb {q(colour)} "
                            f"title {gp_string(pretty(optimum) + ' (optimum)')}")
        if prefix == "x" and tr.has("x_r_0"):
            plot.append(f"{s.source(tr, 'x_r_0')} with lines lc rgb {q('black')} dt 3 title {q('x_{r,0}')}")
        s.add(f"set ylabel {gp_string(label)}")
        if prefix == "lambda":
            s.add(f"set xlabel {gp_string('t̂ [s]')}")
        if plot:
            s.add("plot " + ", ".join(plot))
    s.add("unset multiplot")
    return s


def overview(directory, title, trajectories):
    s = Script()
    with_costate = [tr for tr in trajectories if tr.has_values("lambda_0")]
    groups = [("x_0", "x_0 (plant)"), ("u_0", "control u_0")]
    if with_costate:
        groups.append(("lambda_0", "co-state λ_0"))
    s.add(f"set multiplot layout {len(groups)},1 title {gp_string(title + ': all runs')} "
          f"font {q(',13')} noenhanced")
    for column, label in groups:
        shown = with_costate if column == "lambda_0" else trajectories
        style = "steps" if column == "u_0" else "lines"
        plot = []
        for i, tr in enumerate(shown):
            if not tr.has(column):
                continue
            run = re.sub(r"^trajectory-", "", tr.name[:-4] if tr.name.endswith(".csv") else tr.name)
            # Dash types and widths differ by run, so that a run under another stays visible.
            plot.append(f"{s.source(tr, column)} with {style} lc rgb {q(PALETTE[i % 8])} "
                        f"dt {i % 5 + 1} lw {i % 3 + 1} title {gp_string(run)} noenhanced")
        if column == "x_0" and trajectories[0].has("x_r_0"):
            plot.append(f"{s.source(trajectories[0], 'x_r_0')} with steps lc rgb {q('black')} dt 3 "
                        f"title {q('x_r')}")
        s.add(f"set ylabel {gp_string(label)}")
        if column == "u_0":
            s.add(*control_range(trajectories), *bound_marks(directory, trajectories))
        if column == groups[-1][0]:
            s.add(f"set xlabel {q('t [s]')}")
        if plot:
            s.add("plot " + ", ".join(plot))
        end_panel(s)
    s.add("unset multiplot")
    return s


def render(script, png):
    """Runs gnuplot on SCRIPT (on its stdin) and writes the PNG it prints to PNG (and the script
    to PNG.gp with PLOT_KEEP_SCRIPTS), each atomically."""
    text = script.text().encode("utf-8")
    if os.environ.get("PLOT_KEEP_SCRIPTS"):
        write_atomically(png + ".gp", text)
    done = subprocess.run(["gnuplot"], input=text, capture_output=True)
    sys.stderr.buffer.write(done.stderr)
    if done.returncode != 0 or not done.stdout.startswith(b"\x89PNG\r\n\x1a\n"):
        raise RuntimeError(f"gnuplot failed on the plot of {text_of(png)} (exit {done.returncode})")
    write_atomically(png, done.stdout)
    print(f"plot.py: {text_of(png)}", flush=True)


def scenario_name(directory):
    """The scenario's name from DIR/metrics.json (what hion-sim ran), else the folder's name."""
    name = metrics_of(directory).get("scenario")
    if isinstance(name, str) and name:
        return name
    return os.path.basename(os.path.normpath(directory))


def plot_directory(directory):
    name = scenario_name(directory)
    csvs = sorted(f for f in os.listdir(directory)
                  if f.startswith("trajectory") and f.endswith(".csv")
                  and os.path.isfile(os.path.join(directory, f)))
    closed = []
    for csv in csvs:
        path = os.path.join(directory, csv)
        tr = Trajectory(path)
        run = csv[len("trajectory"):-len(".csv")].removeprefix("-")
        title = name + (f": {run}" if run else "")
        png = path[: -len(".csv")] + ".png"
        if tr.has("u_h_0"):
            render(open_loop(tr, title), png)
        else:
            render(closed_loop(directory, tr, title), png)
            closed.append(tr)
    if len(closed) > 1:
        render(overview(directory, name, closed), os.path.join(directory, "overview.png"))


def check_gnuplot():
    try:
        terminals = subprocess.run(["gnuplot", "-e", "set terminal"], capture_output=True)
    except FileNotFoundError:
        sys.exit("plot.py: gnuplot is not installed; install it (Debian: apt-get install "
                 "--no-install-recommends gnuplot-nox, or scripts/install-deps.sh) and rerun")
    if b"pngcairo" not in terminals.stdout + terminals.stderr:
        sys.exit("plot.py: this gnuplot has no pngcairo terminal; install gnuplot-nox (Debian) "
                 "and rerun")


def main():
    if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__.strip().split("\n\n")[1] if len(sys.argv) >= 2 else "usage: plot.py DIR...",
              file=sys.stderr if len(sys.argv) < 2 else sys.stdout)
        sys.exit(2 if len(sys.argv) < 2 else 0)
    check_gnuplot()
    for directory in sys.argv[1:]:
        if not os.path.isdir(directory):
            sys.exit(f"plot.py: {text_of(directory)}: not a directory")
        try:
            plot_directory(directory)
        except (OSError, ValueError, RuntimeError) as e:
            sys.exit(f"plot.py: {text_of(str(e))}")


if __name__ == "__main__":
    main()
