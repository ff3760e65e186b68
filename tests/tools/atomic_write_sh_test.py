#!/usr/bin/env python3
"""scripts/lib/atomic_write.sh, the writer of Hion's bash scripts (issue #27), against what each
of its functions promises: a link planted at the name is replaced and its target left alone; the
bytes written are the command's, trailing newlines and all; write_output and show_and_write write
nothing when the command fails and return its status; show_and_write shows what it writes;
write_log writes both streams whatever the status; no file of theirs is left in $TMPDIR.

    atomic_write_sh_test.py SOURCE_DIR
"""
import os
import subprocess
import sys
import tempfile

# (name, bash body run in a fresh folder with the library sourced and `set -euo pipefail`;
#  expected status, stdout, {file: contents or None for absent})
CASES = [
    ("write_file through a planted link",
     "printf 'a\\nb' | write_file out", 0, "", {"out": "a\nb"}),
    ("write_output keeps trailing newlines",
     "write_output out printf 'x\\n\\n\\n'", 0, "", {"out": "x\n\n\n"}),
    ("write_output on failure: nothing written, the command's status",
     "printf old > kept; write_output kept sh -c 'echo partial; exit 3' || echo \"status $?\"", 0,
     "status 3\n", {"kept": "old"}),
    ("show_and_write shows and writes",
     "show_and_write out sh -c 'echo one; printf two'", 0, "one\ntwo", {"out": "one\ntwo"}),
    ("show_and_write on failure: shown, not written, the command's status",
     "show_and_write out sh -c 'echo shown; exit 4' || echo \"status $?\"", 0,
     "shown\nstatus 4\n", {"out": None}),
    ("write_log writes both streams of a failing command",
     "write_log out sh -c 'echo to-out; echo to-err >&2; exit 5' || echo \"status $?\"", 0,
     "status 5\n", {"out": "to-out\nto-err\n"}),
    ("a failing write_output stops a set -e script",
     "write_output out false; echo not-reached", 1, "", {"out": None}),
    ("a write into a missing folder fails",
     "write_output missing/out echo hi || echo \"status $?\"", 0, "status 1\n", {}),
]


def run_case(lib, body, work):
    os.mkdir(os.path.join(work, "tmp"))
    victim = os.path.join(work, "victim")
    with open(victim, "w") as f:
        f.write("precious\n")
    folder = os.path.join(work, "folder")
    os.mkdir(folder)
    os.symlink(victim, os.path.join(folder, "out"))
    done = subprocess.run(["bash", "-c", f'set -euo pipefail\n. "{lib}"\n{body}\n'], cwd=folder,
                          env=dict(os.environ, TMPDIR=os.path.join(work, "tmp")),
                          capture_output=True, text=True)
    return done, folder, victim


def main():
    lib = os.path.abspath(os.path.join(sys.argv[1], "scripts", "lib", "atomic_write.sh"))
    failures = []
    for name, body, status, stdout, files in CASES:
        with tempfile.TemporaryDirectory() as work:
            done, folder, victim = run_case(lib, body, work)
            problems = []
            if done.returncode != status:
                problems.append(f"exit {done.returncode}, not {status}")
            if done.stdout != stdout:
                problems.append(f"stdout {done.stdout!r}, not {stdout!r}")
            with open(victim) as f:
                if f.read() != "precious\n":
                    problems.append("wrote through the link planted at out")
            for file, contents in files.items():
                path = os.path.join(folder, file)
                if contents is None:
                    if os.path.islink(path) and file == "out":
                        continue  # the planted link, left as it was: nothing written
                    if os.path.lexists(path):
                        problems.append(f"{file} exists")
                elif os.path.islink(path) or not os.path.isfile(path):
                    problems.append(f"{file} is not a regular file")
                else:
                    with open(path) as f:
                        got = f.read()
                    if got != contents:
                        problems.append(f"{file} holds {got!r}, not {contents!r}")
            left = os.listdir(os.path.join(work, "tmp"))
            if left:
                problems.append(f"left in $TMPDIR: {left}")
            left = [f for f in os.listdir(folder) if f.startswith(".")]
            if left:
                problems.append(f"temporary files left next to the output: {left}")
            if problems:
                failures.append(f"{name}: {'; '.join(problems)} (stderr: {done.stderr.strip()[-300:]!r})")
    for f in failures:
        print(f"FAIL {f}")
    if failures:
        return 1
    print(f"atomic_write.sh: {len(CASES)} cases as promised")
    return 0


if __name__ == "__main__":
    sys.exit(main())
