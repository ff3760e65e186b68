#!/usr/bin/env python3
"""Every file Hion's shell and Python scripts write goes through the one atomic writer (issue #27):
examples/experiments/atomic_write.py, an exclusive temporary file renamed over the name, so that
a link planted at the name is replaced, never followed, and a planted file lends neither its mode
nor its owner. `>`, `>>`, `tee`, `cp`, `open(..., "w")` and the like on a final name follow a
link planted there.

    script_writes_test.py SOURCE_DIR

Scans every shell script (*.sh, *.bash, or a `#!` line naming sh or bash) and Python script
(*.py, or `#!` naming python) of the tree, and the Python and gnuplot programs they run from
here-documents; build*/, out/, .git/ and tests/ (test programs write into their own temporary
folders; tests/rejected/make-table.sh, which writes docs/, is scanned) are left out. A write is
allowed when it goes to /dev/null, /dev/stderr, /dev/stdout or a descriptor, or into a file or
folder the same script made with mktemp (created exclusively, mode 0600/0700: nothing can be
planted there); everything else must be on ALLOWED below with its reason. Exit 1 with
FILE:LINE: what, for each write that is neither, and for each entry of ALLOWED that no longer
matches anything (remove it); 0 otherwise. The rules are first checked on the snippets of
SELF_CHECKS (each flagged write found at its line, each allowed one not). Not seen: commands in
quoted strings (`sh -c '... > f'`, `python3 -c "..."`), the CMake scripts a script runs with
`cmake -P`, and what a program writes by a flag of its own other than OUTPUT_OPTIONS.
"""
import ast
import os
import re
import sys

WRITER = "examples/experiments/atomic_write.py"

# (file, text on the flagged line or None for every write of the file, why it is allowed).
ALLOWED = [
    (WRITER, "os.open(temp", "the atomic writer itself: its exclusive temporary file"),
    ("scripts/mutants.sh", None,
     "PENDING: being rewritten on another branch; its logs, the copy of the tree it mutates "
     "(cp, tar -x, perl -pi) and its backup of the mutated file still write in place. Remove "
     "this entry when that branch lands"),
]

# Under tests/ only these are scripts of the repository rather than test programs.
SCANNED_UNDER_TESTS = {"tests/rejected/make-table.sh"}
PRUNED = {".git", "out", "third_party", "third-party", "external", "__pycache__", "node_modules"}
DEVICES = re.compile(r"^/dev/(null|stdout|stderr|tty|fd/\d+)$")
# Third-party programs that write a file named by an option themselves (not atomically).
OUTPUT_OPTIONS = ("--benchmark_out", "--callgrind-out-file", "--log-file")


# ---- shell -------------------------------------------------------------------------------------

def _skip_arithmetic(text, i, out):
    """text[i:] starts with '((' (after an optional '$'); masks up to the matching '))'."""
    depth, j = 0, i
    while j < len(text):
        if text[j] == "(":
            depth += 1
        elif text[j] == ")":
            depth -= 1
            if depth == 0:
                break
        if text[j] != "\n" and depth > 0 and j > i + 1:
            out[j] = "_"
        j += 1
    return j + 1


def _skip_parameter(text, i, out):
    """text[i:] starts with '${'; masks the operators inside up to the matching '}'."""
    depth, j = 0, i + 1
    while j < len(text):
        if text[j] == "{":
            depth += 1
        elif text[j] == "}":
            depth -= 1
            if depth == 0:
                return j + 1
        elif text[j] in "<>|;&#()'\"":
            out[j] = "_"
        j += 1
    return j


def mask_shell(text):
    """(masked, heredocs). masked has text's length and lines, with comments blanked and every
    '>', '|', ';', '&', '(', ')', '#' that is not shell syntax (quoted, escaped, arithmetic,
    inside ${...}) replaced by '_'; here-document bodies are blanked and returned as heredocs:
    (line of the command, the command's masked line, first body line, body)."""
    out = list(text)
    stack = ["cmd"]  # "cmd" (top level), ")" ($( ... ) or ( ... )), "`", '"'
    pending, heredocs = [], []
    word_start, i, n = True, 0, len(text)
    while i < n:
        c, nxt = text[i], text[i + 1] if i + 1 < n else ""
        top = stack[-1]
        if c == "\\":
            if nxt and nxt != "\n":
                out[i + 1] = "_"
            i += 2
            word_start = False
            continue
        if top == '"':
            if c == '"':
                stack.pop()
            elif c == "$" and text.startswith("((", i + 1):
                i = _skip_arithmetic(text, i + 1, out)
                continue
            elif c == "$" and nxt == "(":
                stack.append(")")
                i += 2
                word_start = True
                continue
            elif c == "$" and nxt == "{":
                i = _skip_parameter(text, i, out)
                continue
            elif c == "`":
                stack.append("`")
            elif c in "<>|;&()#":
                out[i] = "_"
            i += 1
            continue
        # command context
        if c == "#" and word_start:
            while i < n and text[i] != "\n":
                out[i] = " "
                i += 1
            continue
        if c == "'":
            j = text.find("'", i + 1)
            j = n if j < 0 else j
            for k in range(i + 1, j):
                if text[k] != "\n":
                    out[k] = "_"
            i = j + 1
            word_start = False
            continue
        if c == '"':
            stack.append('"')
            i += 1
            word_start = False
            continue
        if c == "$" and text.startswith("((", i + 1):
            i = _skip_arithmetic(text, i + 1, out)
            continue
        if c == "$" and nxt == "(":
            stack.append(")")
            i += 2
            word_start = True
            continue
        if c == "$" and nxt == "{":
            i = _skip_parameter(text, i, out)
            word_start = False
            continue
        if c == "(" and nxt == "(" and word_start:
            i = _skip_arithmetic(text, i, out)
            continue
        if c == "(":
            stack.append(")")
        elif c == ")" and top == ")":
            stack.pop()
        elif c == "`":
            if top == "`":
                stack.pop()
            else:
                stack.append("`")
        elif c == "<" and nxt == "<" and not text.startswith("<<<", i):
            m = re.compile(r"<<(-?)\s*(['\"]?)([\w.-]+)\2").match(text, i)
            if m:
                pending.append((m.group(3), m.group(1) == "-", text.count("\n", 0, i) + 1))
                i = m.end()
                word_start = False
                continue
        elif c == "\n" and pending:
            i = _read_heredocs(text, i, out, pending, heredocs)
            pending = []
            word_start = True
            continue
        word_start = c in " \t\n;&|(){}"
        i += 1
    return "".join(out), heredocs


def _read_heredocs(text, i, out, pending, heredocs):
    """At the newline that ends a command with here-documents: blanks and records their bodies;
    returns the index of the newline that ends the last delimiter line."""
    masked_line = "".join(out[text.rfind("\n", 0, i) + 1:i])
    for delimiter, strip_tabs, line in pending:
        body_start = i + 1
        j = body_start
        while j < len(text):
            end = text.find("\n", j)
            end = len(text) if end < 0 else end
            candidate = text[j:end].lstrip("\t") if strip_tabs else text[j:end]
            if candidate == delimiter:
                break
            j = end + 1
        heredocs.append((line, masked_line, line + 1, text[body_start:j]))
        for k in range(body_start, min(j, len(text))):
            if text[k] != "\n":
                out[k] = " "
        i = text.find("\n", j)
        i = len(text) if i < 0 else i
    return i


# `>`, `>>`, `>|`, `>&`, `&>`, `&>>`, with a descriptor number when it stands alone before them
# (in `a2>b` the 2 is part of the word a2); not `>(`, a process substitution.
REDIRECTION = re.compile(r"(?<![<>&|])(&>>|&>|(?:(?<!\w)\d+)?(?:>>|>\||>&|>))(?!\()")
WORD = re.compile(r"""(?:"[^"]*"|'[^']*'|[^\s"';|&<>()])+""")
MKTEMP = re.compile(r"(?:^|[\s;(])(?:local\s+)?(\w+)=\$\(\s*mktemp\b")
COMMAND_SEPARATOR = re.compile(r"&&|\|\||[;|&()]|(?<!\S)[{}!](?!\S)|"
                               r"(?<!\S)(?:then|do|else|elif|if|while|until|exec|time)(?!\S)")


def unquote(word):
    return word.replace('"', "").replace("'", "")


def is_private(word, private_vars):
    """A word naming /dev/null and the like, or a path under a variable holding a mktemp name."""
    if DEVICES.match(unquote(word)):
        return True
    m = re.match(r'^"?\$\{?(\w+)\}?(?:"?$|/|"/)', word)
    return bool(m and m.group(1) in private_vars)


def _strip_redirections(line):
    """line without its redirections and their targets (what is left are commands' words)."""
    return re.sub(REDIRECTION.pattern + r"\s*(?:" + WORD.pattern + ")?", " ", line)


def _command_writes(words, private_vars):
    """What a simple command (its words) writes: [(target, how)]."""
    while words and re.match(r"^\w+=", words[0]):
        words = words[1:]
    if not words:
        return []
    name, args = os.path.basename(unquote(words[0])), words[1:]
    found = []
    if name == "tee":
        found += [(a, "tee") for a in args if not a.startswith("-")]
    elif name in ("cp", "install") and len([a for a in args if not a.startswith("-")]) >= 2:
        found.append(([a for a in args if not a.startswith("-")][-1], name))
    elif name == "dd":
        found += [(a[3:], "dd of=") for a in args if a.startswith("of=")]
    elif name in ("sed", "perl") and any(re.match(r"^-[a-zA-Z0-9]*i", a) for a in args):
        found.append((args[-1] if args else "?", f"{name} -i (in place)"))
    elif name == "tar" and args and re.match(r"^-?[a-zA-Z]*x", args[0]):
        found.append(("the files of an archive", "tar -x"))
    elif name == "touch":
        found += [(a, "touch") for a in args if not a.startswith("-")]
    return [(t, how) for t, how in found if not is_private(t, private_vars)]


def shell_writes(text):
    """[(line, what)] of every write of a shell script not through the atomic writer."""
    masked, heredocs = mask_shell(text)
    private_vars = set(MKTEMP.findall(masked))
    found = []
    for number, line in enumerate(masked.split("\n"), 1):
        for m in REDIRECTION.finditer(line):
            op, rest = m.group(1), line[m.end():].lstrip()
            target = WORD.match(rest).group(0) if WORD.match(rest) else rest[:1]
            if op.endswith(">&") and re.match(r"^(\d+|-)$", target):
                continue  # a descriptor duplicated or closed
            if rest.startswith(">(") or is_private(target, private_vars):
                continue
            found.append((number, f"writes {unquote(target) or '?'} with `{op}`"))
        for option in OUTPUT_OPTIONS:
            for m in re.finditer(re.escape(option) + r"=(\S+)", line):
                if not is_private(m.group(1), private_vars):
                    found.append((number, f"{option} makes the program write {unquote(m.group(1))} itself"))
        for segment in COMMAND_SEPARATOR.split(_strip_redirections(line)):
            for target, how in _command_writes(WORD.findall(segment or ""), private_vars):
                found.append((number, f"writes {unquote(target)} with {how}"))
    for line, command, body_line, body in heredocs:
        words = WORD.findall(command)
        if re.search(r"\bpython3?\s+-(\s|$)", command):
            found += [(body_line - 1 + n, what) for n, what in python_writes(body)]
        elif any(os.path.basename(w) == "gnuplot" for w in words):
            for n, body_text in enumerate(body.split("\n")):
                m = re.match(r"\s*set\s+o(?:ut(?:put)?)?\s+(\S+)", body_text)
                if m and not is_private(m.group(1), private_vars):
                    found.append((body_line + n, f"gnuplot writes {unquote(m.group(1))} itself "
                                                 "(`set output`)"))
    return sorted(found)


# ---- Python ------------------------------------------------------------------------------------

def _dotted(node):
    if isinstance(node, ast.Name):
        return node.id
    if isinstance(node, ast.Attribute):
        inner = _dotted(node.value)
        return f"{inner}.{node.attr}" if inner else f"?.{node.attr}"
    return ""


def _may_write(mode):
    """An open() mode expression that may write: any string in it with w, a, x or +; a mode
    built of no string at all is taken as one that may."""
    strings = [n.value for n in ast.walk(mode) if isinstance(n, ast.Constant) and isinstance(n.value, str)]
    return not strings or any(set(s) & set("wax+") for s in strings)


def _argument(call, position, keyword):
    for k in call.keywords:
        if k.arg == keyword:
            return k.value
    return call.args[position] if len(call.args) > position else None


def python_writes(source):
    """[(line, what)] of every write of a Python program not through the atomic writer."""
    try:
        tree = ast.parse(source)
    except SyntaxError as e:
        return [(e.lineno or 1, f"not Python this test can read ({e.msg})")]
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        name = _dotted(node.func)
        last = name.rsplit(".", 1)[-1]
        if name in ("open", "io.open", "builtins.open", "codecs.open"):
            mode = _argument(node, 1, "mode")
            if mode is not None and _may_write(mode):
                found.append((node.lineno, f"{name}() in a writing mode"))
        elif name == "os.open":
            flags = {n.attr if isinstance(n, ast.Attribute) else getattr(n, "id", "")
                     for n in ast.walk(node.args[1])} if len(node.args) > 1 else set()
            if flags & {"O_WRONLY", "O_RDWR", "O_CREAT", "O_APPEND", "O_TRUNC"}:
                found.append((node.lineno, "os.open() for writing"))
        elif last in ("write_text", "write_bytes"):
            found.append((node.lineno, f"{last}()"))
        elif last == "open" and name != "os.open":  # pathlib's Path.open(mode)
            mode = _argument(node, 0, "mode")
            if mode is not None and _may_write(mode):
                found.append((node.lineno, f"{name}() in a writing mode"))
        elif name in ("shutil.copy", "shutil.copy2", "shutil.copyfile", "shutil.copytree",
                      "shutil.move", "os.link"):
            found.append((node.lineno, f"{name}()"))
    return sorted(found)


# ---- the tree ----------------------------------------------------------------------------------

def kind_of(path):
    """'sh', 'py' or None."""
    base = os.path.basename(path)
    if base.endswith((".sh", ".bash")):
        return "sh"
    if base.endswith(".py"):
        return "py"
    if "." in base:
        return None
    try:
        with open(path, "rb") as f:
            first = f.readline(200)
    except OSError:
        return None
    if first.startswith(b"#!"):
        if b"python" in first:
            return "py"
        if re.search(rb"\b(ba)?sh\b", first):
            return "sh"
    return None


def scripts(source):
    """(relative path, kind) of every script the rule covers."""
    found = []
    for root, dirs, files in os.walk(source):
        rel_root = os.path.relpath(root, source)
        dirs[:] = sorted(d for d in dirs if d not in PRUNED and not (rel_root == "." and d.startswith("build")))
        for f in sorted(files):
            rel = os.path.normpath(os.path.join(rel_root, f))
            if rel.startswith("tests" + os.sep) and rel not in SCANNED_UNDER_TESTS:
                continue
            kind = kind_of(os.path.join(root, f))
            if kind:
                found.append((rel, kind))
    return found


def violations(source):
    """([file:line: what] not allowed, [stale ALLOWED entries], number of scripts scanned)."""
    used, problems = set(), []
    listed = scripts(source)
    for rel, kind in listed:
        with open(os.path.join(source, rel), encoding="utf-8", errors="replace") as f:
            text = f.read()
        lines = text.split("\n")
        for number, what in (shell_writes(text) if kind == "sh" else python_writes(text)):
            line = lines[number - 1] if number <= len(lines) else ""
            allowed = [k for k, (file, on, _) in enumerate(ALLOWED)
                       if file == rel and (on is None or on in line)]
            if allowed:
                used.update(allowed)
            else:
                problems.append(f"{rel}:{number}: {what}, not through {WRITER}")
    stale = [f"ALLOWED entry for {f}{' (' + on + ')' if on else ''} matches no write: remove it"
             for k, (f, on, _) in enumerate(ALLOWED) if k not in used]
    return problems, stale, len(listed)


# ---- the rules on known snippets ---------------------------------------------------------------

# (kind, snippet, lines that must be flagged)
SELF_CHECKS = [
    ("sh", 'echo x > "$out/f"\necho y >> log.txt\n: > "$raw"\nprintf a >| b\n', [1, 2, 3, 4]),
    ("sh", 'cmd > /dev/null 2>&1\ncmd >&2\ncmd 2> /dev/null\nexec 4>&-\ncmd 1>&2\n', []),
    ("sh", "echo \"a > b\" 'c > d'\nawk '$1 > 2 { print }' f\n# cmd > file\necho $((a > b))\n"
           "if (( a > b )); then :; fi\necho \\> x\n", []),
    ("sh", 'tmp=$(mktemp -d)\necho x > "$tmp/a"\ncmd | tee "$tmp/b" >&2\nlog=$(mktemp)\n'
           'exec 4> >(tee "$log" >&2)\ncmd 2> "$log"\n', []),
    ("sh", 'cmd | tee results.txt\ncmd | tee -a "$dir/times.txt" >&2\ncp a "$out/b"\n'
           'perl -0pi -e s/a/b/ f\nsed -n 1p f\nX=1 sed -i s/a/b/ f\n', [1, 2, 3, 4, 6]),
    ("sh", 'x=$(cmd > "$out/inner")\ny="$(cat <<EOF\nbody > not-a-write\nEOF\n)"\n', [1]),
    ("sh", 'python3 - "$a" <<\'PY\'\nimport json\njson.dump(1, open("x", "w"))\nPY\necho done > f\n', [3, 5]),
    ("sh", 'gnuplot <<EOF\nset terminal pngcairo\nset output "$out/p.png"\nEOF\n'
           'gnuplot > "$tmp/p" <<EOF\nset output\nEOF\n', [3, 5]),
    ("sh", 'bench --benchmark_out="$out/x.json"\ncase $k in a) echo a > "$f" ;; esac\n', [1, 2]),
    ("py", 'open(p)\nopen(p, "rb")\nopen(p, "a" if x else "w")\nPath(p).write_text(s)\n'
           'shutil.copy(a, b)\nos.open(p, os.O_WRONLY | os.O_CREAT)\nos.open(p, os.O_RDONLY)\n'
           'with open(p, mode="w") as f: pass\nPath(p).open("w")\n', [3, 4, 5, 6, 8, 9]),
]


def self_check():
    problems = []
    for kind, snippet, expected in SELF_CHECKS:
        got = sorted({line for line, _ in (shell_writes if kind == "sh" else python_writes)(snippet)})
        if got != expected:
            problems.append(f"the rules flag lines {got} of this {kind} snippet, not {expected}:\n{snippet}")
    return problems


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    problems = self_check()
    if problems:
        print("\n".join(problems))
        return 1
    found, stale, count = violations(sys.argv[1])
    for p in found + stale:
        print(p)
    pending = [f for f, _, why in ALLOWED if why.startswith("PENDING")]
    if pending:
        print(f"note: still allowed while pending: {', '.join(pending)}")
    if found or stale:
        print(f"{len(found)} writes of {count} scripts not through {WRITER}; {len(stale)} stale entries")
        return 1
    print(f"{count} scripts: every write through {WRITER} (or a mktemp folder, or on ALLOWED)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
