#!/usr/bin/env python3
"""examples/experiments/run-all.sh writes only through atomic_write.py (issue #27): links planted
in its output folder — at summary.txt, the tables, and the .tmp names it once wrote through with
`>` — are replaced or left alone, never followed, and summary.txt holds the runs' lines. hion-sim
is replaced by a stand-in ($HION_SIM) that prints one line per scenario, so no scenario runs.

    run_all_test.py SOURCE_DIR
"""
import os
import subprocess
import sys
import tempfile

FAKE_SIM = """#!/bin/sh
# the stand-in for hion-sim: SCENARIO -o OUTDIR --repo DIR
mkdir -p "$3" && echo "ran $(basename "$1")"
"""


def main():
    src = sys.argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        sim = os.path.join(tmp, "fake-sim")
        with open(sim, "w") as f:
            f.write(FAKE_SIM)
        os.chmod(sim, 0o755)
        out = os.path.join(tmp, "out")
        os.mkdir(out)
        victim = os.path.join(tmp, "victim")
        with open(victim, "w") as f:
            f.write("precious\n")
        planted = ["summary.txt", "summary.txt.tmp", "TABLE1.md", "TABLE1.md.tmp", "FAULTS.md.tmp",
                   "SETTLING.md.tmp"]
        for name in planted:
            os.symlink(victim, os.path.join(out, name))
        done = subprocess.run(["bash", os.path.join(src, "examples/experiments/run-all.sh"), out],
                              env=dict(os.environ, HION_SIM=sim), capture_output=True, text=True)
        failures = []
        with open(victim) as f:
            if f.read() != "precious\n":
                failures.append("run-all.sh wrote through a planted link")
        summary = os.path.join(out, "summary.txt")
        if os.path.islink(summary) or not os.path.isfile(summary):
            failures.append("summary.txt is not run-all.sh's own file")
        else:
            with open(summary) as f:
                text = f.read()
            if "ran fig11-comparison.json\n\n" not in text:
                failures.append(f"summary.txt lacks the runs' lines: {text[:200]!r}")
        for name in planted[1:]:
            if not os.path.islink(os.path.join(out, name)) and name.endswith(".tmp"):
                failures.append(f"run-all.sh replaced or removed {name}")
        if failures:
            sys.exit("FAIL: " + "; ".join(failures) + f"\nstderr: {done.stderr[-2000:]}")
        print("run-all.sh: no write through 6 planted links")


if __name__ == "__main__":
    main()
