#!/usr/bin/env python3
"""Runs a tutorial of docs/ as written: its files are written, its commands run, in order.

  run-tutorial.py TUTORIAL.md WORKDIR [--hion HION_SOURCE] [--only WORD]

In the Markdown, a fenced block whose info string names a file (```cpp file=duffing.h) is
written to WORKDIR/<project>/duffing.h, <project> being the `project=` of the tutorial's
`<!-- tutorial project=duffing -->` line (```cmake file=CMakeLists.txt append adds to the end of
it instead); a ```sh block is run with bash (-e -u -o pipefail) in
that folder; every other block (```text output, say) is only shown. WORKDIR/hion is made a
symbolic link to Hion's source (default: the tree this script is in), where the tutorial asks
for "../hion". With `project=hion` the commands run in Hion's tree itself (the README's quick
start) and no file block is allowed. --only WORD takes only the blocks whose info string has
WORD (```sh quickstart). Exit 0 when every command block succeeded, else 1 with the block that
failed. Each file is written (an appended one with its old contents and the block) through
examples/experiments/atomic_write.py: a link planted at its name is replaced, never followed.
"""
import argparse
import os
import re
import subprocess
import sys
import time

sys.dont_write_bytecode = True  # importing atomic_write.py must not leave __pycache__ in the tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "examples", "experiments"))
from atomic_write import write_atomically  # noqa: E402

FENCE = re.compile(r"^```(\S*)(.*)$")
PROJECT = re.compile(r"<!--\s*tutorial\s+project=(\S+)\s*-->")


def blocks(path):
    """(line, language, words, attributes, text) of every fenced block, in order: the words of
    its info string after the language, and those of them that are key=value."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    out, i = [], 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        start, language = i + 1, m.group(1)
        words = m.group(2).split()
        attributes = dict(a.split("=", 1) for a in words if "=" in a)
        body = []
        i += 1
        while i < len(lines) and not lines[i].startswith("```"):
            body.append(lines[i])
            i += 1
        if i == len(lines):
            sys.exit(f"{path}:{start}: a fenced block is not closed")
        out.append((start, language, words, attributes, "\n".join(body) + "\n"))
        i += 1
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("tutorial")
    parser.add_argument("workdir")
    parser.add_argument("--hion", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    parser.add_argument("--only", help="only the blocks whose info string has this word")
    args = parser.parse_args()

    with open(args.tutorial, encoding="utf-8") as f:
        m = PROJECT.search(f.read())
    if not m:
        sys.exit(f"{args.tutorial}: no <!-- tutorial project=NAME --> line")
    workdir = os.path.abspath(args.workdir)
    os.makedirs(workdir, exist_ok=True)
    link = os.path.join(workdir, "hion")
    if os.path.lexists(link):
        os.remove(link)
    os.symlink(os.path.abspath(args.hion), link)
    in_hion = m.group(1) == "hion"
    # Hion's own tree by its real path, so that a build folder its commands configure is the
    # one that later commands (and other scripts) configure again.
    project = os.path.realpath(args.hion) if in_hion else os.path.join(workdir, m.group(1))
    os.makedirs(project, exist_ok=True)
    ran = 0

    for line, language, words, attributes, text in blocks(args.tutorial):
        where = f"{args.tutorial}:{line}"
        if args.only and args.only not in words:
            continue
        if "file" in attributes and in_hion:
            sys.exit(f"{where}: a file block in a tutorial that runs in Hion's own tree")
        if "file" in attributes:
            target = os.path.normpath(os.path.join(project, attributes["file"]))
            if not target.startswith(project + os.sep):
                sys.exit(f"{where}: file={attributes['file']} is outside the project")
            os.makedirs(os.path.dirname(target), exist_ok=True)
            append = "append" in words
            old = b""
            if append and os.path.exists(target):
                with open(target, "rb") as f:
                    old = f.read()
            write_atomically(target, old + text.encode("utf-8"))
            print(f"== {where}: {'appended to' if append else 'wrote'} {attributes['file']}", flush=True)
        elif language == "sh":
            print(f"== {where}: running\n{text}", end="", flush=True)
            begin = time.monotonic()
            status = subprocess.run(["bash", "-euo", "pipefail", "-c", text], cwd=project).returncode
            print(f"== {where}: exit {status} after {time.monotonic() - begin:.0f} s", flush=True)
            ran += 1
            if status != 0:
                print(f"run-tutorial: the commands at {where} failed (exit {status})", file=sys.stderr)
                return 1
    if ran == 0:
        print(f"run-tutorial: {args.tutorial}: no command block to run", file=sys.stderr)
        return 1
    print(f"run-tutorial: {args.tutorial}: every command block succeeded ({ran})", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
