"""What table1_test.py and settling_test.py share: run a table script of examples/experiments on
made-up metrics documents, and collect the expectations that fail."""
import json
import os
import subprocess
import sys
import tempfile


def run_script(script, *documents):
    """The stdout of `python3 SCRIPT DOC...`, each document written to a temporary JSON file."""
    names = []
    try:
        for document in documents:
            with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
                json.dump(document, f)
                names.append(f.name)
        return subprocess.run([sys.executable, script, *names], check=True, capture_output=True,
                              text=True).stdout
    finally:
        for name in names:
            os.unlink(name)


class Checks:
    """expect(condition, what) collects failures; finish(name, out) exits non-zero with them."""

    def __init__(self):
        self.failures = []

    def expect(self, condition, what):
        if not condition:
            self.failures.append(what)

    def finish(self, name, out):
        if self.failures:
            sys.exit(f"{name}: failed: " + ", ".join(self.failures) + "\n" + out)
        print(f"{name}: ok")
