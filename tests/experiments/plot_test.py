#!/usr/bin/env python3
"""examples/experiments/plot.py, through the real gnuplot. Exit 77 (skipped) without pngcairo.

    plot_test.py HION_SIM SOURCE_DIR SCENARIO.json

1. hion-sim --plot on a short run of the comparison scenario (plot.py found in the source tree
   hion-sim was built from): every trajectory and the overview become PNGs; titles name the
   scenario (from metrics.json), not the output folder; the axes name the system's variables; the
   control axis of the Hion run, whose opening commands are spikes of hundreds, is clipped to its
   steady command and says so, while SLMPC's (no spikes) is not; the overview's co-state panel
   lists only the runs that have co-states.
2. Issue #27, what is found in an output folder is data: a scenario name, a folder name, CSV
   names and variable names with backquotes, quotes of both kinds, backslashes, newlines, `$`,
   `@`, `;`, gnuplot's system() and enhanced-text markup, and bytes that are not UTF-8, run no
   command (a marker file that each would create stays absent), and each title and label
   survives as text: gnuplot itself, given the very script plot.py fed it with an SVG terminal
   in place of the PNG one, renders them (control characters and invalid UTF-8 as U+FFFD).
3. Links planted at the outputs (trajectory.png, its kept script, the writer's first temporary
   names) are replaced, never followed, and (as root) a planted file of another user's lends its
   mode to nothing.
"""
import html
import json
import os
import re
import shutil
import stat
import subprocess
import sys
import tempfile

FAILURES = []


def expect(condition, what):
    if not condition:
        FAILURES.append(what)
    return condition


def plot_script(src):
    return os.path.join(src, "examples", "experiments", "plot.py")


def real_run(sim, scenario, tmp):
    out = os.path.join(tmp, "some-folder")
    env = dict(os.environ, PLOT_KEEP_SCRIPTS="1")
    done = subprocess.run([sim, scenario, "-o", out, "--quiet", "--plot"], env=env,
                          capture_output=True, text=True)
    if not expect(done.returncode == 0, f"hion-sim --plot failed: {done.stderr}"):
        return
    name = os.path.splitext(os.path.basename(scenario))[0]
    scripts = {}
    for run in ("hion", "slmpc", "pinc", "ideal-nmpc"):
        png = os.path.join(out, f"trajectory-{run}.png")
        with open(png, "rb") as f:
            expect(f.read(8) == b"\x89PNG\r\n\x1a\n", f"{png} is not a PNG")
        with open(png + ".gp", encoding="utf-8") as f:
            scripts[run] = f.read()
        expect(f"title '{name}: {run} (" in scripts[run], f"the title of {run} does not name {name}")
    hion = scripts["hion"]
    expect("set ylabel 'q, q'''" in hion, "the state axis does not name q, q'")
    expect("set ylabel 'u'" in hion, "the control axis does not name u")
    expect("set yrange" in hion, "Hion's control axis is not clipped")
    expect("clipped: |u| up to" in hion, "the clipped peak is not labelled")
    expect("set yrange" not in scripts["slmpc"], "SLMPC's control axis was clipped")
    with open(os.path.join(out, "overview.png.gp"), encoding="utf-8") as f:
        overview = f.read()
    expect(os.path.getsize(os.path.join(out, "overview.png")) > 0, "no overview.png")
    panels = overview.split("set ylabel ")
    costate = panels[-1]
    expect(costate.startswith("'co-state λ_0'"), "the overview has no co-state panel last")
    expect("title 'hion'" in costate, "Hion is not in the co-state panel")
    for run in ("slmpc", "pinc"):
        expect(f"title '{run}'" not in costate, f"{run} (no co-states) is in the co-state panel")


# Each of these would create MARK in the working directory if gnuplot (or a shell) ran it.
HOSTILE = ("a`touch MARK`b $(touch MARK) ${x} @m ; \"q\"; system(\"touch MARK\"); "
           "'s'; system('touch MARK'); \\ \\\\ \\' end\\")
HOSTILE_LINES = "line1\nsystem(\"touch MARK\")\n`touch MARK`"
MARKUP = "θ_1^2 {x} @y &z ~w \\101"


def shown(text):
    """What a title must show: invalid UTF-8 and control characters as U+FFFD."""
    if isinstance(text, bytes):
        text = text.decode("utf-8", "replace")
    return "".join(c if c.isprintable() else "\ufffd" for c in text)


def closed_loop_csv(rows=50):
    header = "t,x_0,x_1,x_h_0,x_h_1,u_0,x_r_0,lambda_0,lambda_1,observed,replanned,status"
    lines = [header]
    for i in range(rows):
        t = i * 0.01
        lines.append(f"{t},{1 - t},{-t},{1 - t},{-t},{(-1) ** i * 0.5},0.5,{t},{-t},"
                     f"{int(i % 10 == 0)},0,0")
    return "\n".join(lines) + "\n"


def make_hostile_folder(tmp):
    folder = os.path.join(os.fsencode(tmp), b"folder " + os.fsencode(HOSTILE) + b" \xff\xfe\n`touch MARK`")
    os.mkdir(folder)
    runs = [os.fsencode(HOSTILE) + b"\xc3\x28",  # invalid UTF-8 in the name
            os.fsencode(HOSTILE_LINES)]
    metrics = {"format": "hion-metrics", "version": 1, "scenario": HOSTILE + "\n" + HOSTILE_LINES,
               "runs": []}
    for run in runs:
        csv = b"trajectory-" + run + b".csv"
        with open(os.path.join(folder, csv), "w") as f:
            f.write(closed_loop_csv())
        # JSON holds text: a name that is not UTF-8 cannot be named there, and that run's
        # plots fall back to the column names.
        metrics["runs"].append({"trajectory": csv.decode("utf-8", "replace"),
                                "variables": {"x_0": {"name": MARKUP, "unit": HOSTILE},
                                              "x_1": {"name": "v'", "unit": "m/s"},
                                              "u_0": {"name": HOSTILE_LINES, "unit": ""}}})
    with open(os.path.join(folder, b"metrics.json"), "w", encoding="utf-8") as f:
        json.dump(metrics, f, ensure_ascii=False)
    return folder, runs, metrics["scenario"]


def svg_texts(script, cwd):
    """The texts gnuplot renders for SCRIPT (run in CWD, where a command it ran would leave its
    marker), with its PNG terminal swapped for SVG."""
    lines = script.split("\n")
    if not expect(lines[0].startswith("set terminal pngcairo"), f"the script starts {lines[0]!r}"):
        return []
    lines[0] = "set terminal svg size 1200,1000 enhanced"
    done = subprocess.run(["gnuplot"], input="\n".join(lines).encode("utf-8"), cwd=cwd,
                          capture_output=True)
    expect(done.returncode == 0, f"gnuplot failed on the kept script: {done.stderr[-300:]!r}")
    svg = done.stdout.decode("utf-8")
    return [html.unescape(re.sub(r"<[^>]*>", "", t)) for t in re.findall(r"<text\b.*?</text>", svg, re.S)]


def hostile_names(src, tmp):
    folder, runs, scenario = make_hostile_folder(tmp)
    env = dict(os.environ, PLOT_KEEP_SCRIPTS="1")
    done = subprocess.run([sys.executable, plot_script(src), folder], cwd=tmp, env=env,
                          capture_output=True)
    expect(done.returncode == 0, f"plot.py failed on hostile names: {done.stderr[-500:]!r}")
    for where in (tmp, os.fsdecode(folder)):
        expect(not os.path.exists(os.path.join(where, "MARK")), f"a command ran: MARK in {where!r}")
    for run in runs:
        png = os.path.join(folder, b"trajectory-" + run + b".png")
        if not expect(os.path.isfile(png), f"no PNG for run {run!r}"):
            continue
        with open(png + b".gp", encoding="utf-8", errors="replace") as f:
            script = f.read()
        texts = svg_texts(script, tmp)
        title = shown(scenario) + ": " + shown(run)
        expect(any(t.startswith(title + " (") for t in texts),
               f"the title {title!r} did not survive; gnuplot shows {texts[-6:]!r}")
        try:
            run.decode("utf-8")
        except UnicodeDecodeError:
            expect(any(t == "x0 (prediction)" for t in texts), "no column names without variables")
            continue
        expect(any(t == shown(MARKUP) + " (prediction)" for t in texts),
               f"the legend {shown(MARKUP)!r} did not survive ({[t for t in texts if 'θ' in t]!r})")
        expect(any(shown(MARKUP) + " [" + shown(HOSTILE) + "]" in t for t in texts),
               "the state axis' name and unit did not survive")
        expect(any(t == shown(HOSTILE_LINES) for t in texts), "the control's name did not survive")
    overview = os.path.join(folder, b"overview.png.gp")
    if expect(os.path.isfile(overview), "no overview for two hostile runs"):
        with open(overview, encoding="utf-8", errors="replace") as f:
            texts = svg_texts(f.read(), tmp)
        for run in runs:
            expect(shown(run) in texts, f"the overview's legend lost the run {run!r}")
    for where in (tmp, os.fsdecode(folder)):
        expect(not os.path.exists(os.path.join(where, "MARK")), f"a command ran: MARK in {where!r}")


def planted_links(src, tmp):
    folder = os.path.join(tmp, "shared")
    os.mkdir(folder)
    with open(os.path.join(folder, "trajectory.csv"), "w") as f:
        f.write(closed_loop_csv())
    victims = {}
    for name in ("trajectory.png", "trajectory.png.gp"):
        victim = os.path.join(tmp, "victim-" + name)
        with open(victim, "w") as f:
            f.write("precious\n")
        os.symlink(victim, os.path.join(folder, name))
        victims[name] = victim
    # The names the writer tries first for this very process: `exec` keeps the shell's PID.
    plant = " && ".join(f"ln -s ../victim-trajectory.png shared/.trajectory.png.tmp-$$-{n}"
                        for n in range(3))
    env = dict(os.environ, PLOT_KEEP_SCRIPTS="1")
    done = subprocess.run(["sh", "-c", f'{plant} && exec "$0" "$1" shared', sys.executable,
                           plot_script(src)], cwd=tmp, env=env, capture_output=True, text=True)
    expect(done.returncode == 0, f"plot.py failed with planted links: {done.stderr}")
    for name, victim in victims.items():
        with open(victim, "rb") as f:
            expect(f.read() == b"precious\n", f"plot.py wrote through a link planted at {name}")
        path = os.path.join(folder, name)
        expect(os.path.isfile(path) and not os.path.islink(path), f"{name} is not plot.py's own file")
    if os.geteuid() == 0:  # a planted file of another user's: neither its mode nor its owner
        png = os.path.join(folder, "trajectory.png")
        os.unlink(png)
        with open(png, "w") as f:
            f.write("planted\n")
        os.chown(png, 65534, 65534)
        os.chmod(png, 0o666)
        mask = os.umask(0o022)
        done = subprocess.run([sys.executable, plot_script(src), folder], capture_output=True)
        os.umask(mask)
        st = os.lstat(png)
        expect(done.returncode == 0 and st.st_uid == 0 and stat.S_IMODE(st.st_mode) == 0o644,
               f"a planted 0666 file of uid 65534 gave trajectory.png mode "
               f"{stat.S_IMODE(st.st_mode):o}, owner {st.st_uid}")


def main():
    sim, src, scenario = sys.argv[1], os.path.abspath(sys.argv[2]), sys.argv[3]
    if shutil.which("gnuplot") is None:
        print("no gnuplot: skipped")
        sys.exit(77)
    terminals = subprocess.run(["gnuplot", "-e", "set terminal"], capture_output=True)
    if b"pngcairo" not in terminals.stdout + terminals.stderr:
        print("no pngcairo: skipped")
        sys.exit(77)
    with tempfile.TemporaryDirectory() as tmp:
        real_run(sim, scenario, tmp)
        hostile_names(src, tmp)
        planted_links(src, tmp)
    if FAILURES:
        sys.exit("FAIL:\n  " + "\n  ".join(FAILURES))
    print("plot.py: ok")


if __name__ == "__main__":
    main()
