#!/usr/bin/env python3
"""Every command the README shows is run by CI as written.

  readme_commands_test.py README.md .ci/run

Each ```sh block of the README must carry a word after the language (```sh quickstart) that
.ci/run passes to scripts/run-tutorial.py with the README (`run-tutorial.py README.md DIR --only
WORD`), so that CI runs the block as it is written; a block without one, or with one CI does not
run, fails the test with its line. Exit 0 when all are run, 1 otherwise.
"""
import re
import sys


def sh_blocks(path):
    """(line, words) of every ```sh block: the words of its info string after the language."""
    out = []
    with open(path, encoding="utf-8") as f:
        in_block = False
        for number, line in enumerate(f, 1):
            if not line.startswith("```"):
                continue
            if in_block:
                in_block = False
                continue
            in_block = True
            info = line[3:].split()
            if info and info[0] == "sh":
                out.append((number, info[1:]))
    return out


def words_run_by_ci(ci_script, readme_name):
    """The WORDs of `run-tutorial.py <readme> DIR --only WORD` lines in the CI script."""
    pattern = re.compile(r"run-tutorial\.py\s+" + re.escape(readme_name) + r"\s+\S+\s+--only\s+(\S+)")
    with open(ci_script, encoding="utf-8") as f:
        return {m.group(1) for m in pattern.finditer(f.read())}


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    readme, ci = sys.argv[1], sys.argv[2]
    run = words_run_by_ci(ci, "README.md")
    problems = []
    blocks = sh_blocks(readme)
    for line, words in blocks:
        if not words:
            problems.append(f"{readme}:{line}: a ```sh block with no word naming it, so CI cannot run it "
                            "(```sh WORD, and `run-tutorial.py README.md DIR --only WORD` in .ci/run)")
        elif not run.intersection(words):
            problems.append(f"{readme}:{line}: ```sh {' '.join(words)}: {ci} runs none of these words "
                            f"(it runs: {', '.join(sorted(run)) or 'none'})")
    for p in problems:
        print(p)
    if not blocks:
        print(f"{readme}: no ```sh block found")
        return 1
    print(f"{len(blocks)} ```sh blocks, {len(blocks) - len(problems)} run by {ci}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
