#!/usr/bin/env python3
"""Every name that breaks a generated header as its namespace is refused by --namespace (issue
#27): `hion-codegen --namespace main` was accepted and broke every program including the header.

    namespace_globals_test.py HION_CODEGEN WEIGHTS RUNTIME_INCLUDE COMPILER...

The oracle is the compilers, not the generator's lists: the prelude is the generated header's
own #include lines (from a header hion-codegen writes) and the runtime a firmware loop includes
with it (hion/receding_controller.h and the systems). Every identifier of that prelude as the
compiler preprocesses it is tried as `namespace NAME { ... }` after it, all in one translation
unit (one line each: an error on a line marks its name), and so is every object-like macro it
defines (expanded, the namespace would not be called NAME); `main` breaks every program. Each
breaking name must be refused by hion-codegen (exit 2). Names reserved to the implementation
(leading underscore, double underscore) and keywords are refused by their own rules and not
tried. Compilers that are not installed are skipped (at least one must run); arm-none-eabi-g++
brings newlib's names.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

KEYWORDS = set("""alignas alignof and and_eq asm auto bitand bitor bool break case catch char char8_t
char16_t char32_t class compl concept const consteval constexpr constinit const_cast continue
co_await co_return co_yield decltype default delete do double dynamic_cast else enum explicit
export extern false float for friend goto if inline int long mutable namespace new noexcept not
not_eq nullptr operator or or_eq private protected public register reinterpret_cast requires
return short signed sizeof static static_assert static_cast struct switch template this
thread_local throw true try typedef typeid typename union unsigned using virtual void volatile
wchar_t while xor xor_eq""".split())
CROSS_FLAGS = {"arm-none-eabi-g++": ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard",
                                     "-mfpu=fpv4-sp-d16", "-specs=nosys.specs"]}


def prelude(codegen, weights, runtime_include, work):
    header = os.path.join(work, "probe.hpp")
    subprocess.run([codegen, weights, "-o", header, "--namespace", "probe"], check=True,
                   capture_output=True)
    with open(header, encoding="utf-8") as f:
        includes = [line for line in f.read().splitlines() if line.startswith("#include <")]
    assert includes, "the generated header includes nothing: the test would try no name"
    systems = sorted(os.listdir(os.path.join(runtime_include, "hion", "systems")))
    runtime = ['#include "hion/receding_controller.h"'] + \
              [f'#include "hion/systems/{h}"' for h in systems if h.endswith(".h")]
    return "\n".join(includes + runtime) + "\n"


def compile_text(compiler, flags, text):
    return subprocess.run([compiler, "-std=gnu++17", *flags, "-x", "c++", "-"], input=text,
                          capture_output=True, text=True)


def plain(name):
    return not name.startswith("_") and "__" not in name and name not in KEYWORDS


def breaking_names(compiler, flags, text):
    """The names that break `namespace NAME` after TEXT for COMPILER (and its macros)."""
    expanded = compile_text(compiler, ["-E", *flags], text)
    defines = compile_text(compiler, ["-E", "-dM", *flags], text)
    if expanded.returncode != 0 or defines.returncode != 0:
        sys.exit(f"{compiler}: the prelude does not compile:\n{expanded.stderr}{defines.stderr}")
    macros = {m for m in re.findall(r"^#define ([A-Za-z_]\w*)(?: |$)", defines.stdout, re.M) if plain(m)}
    code = re.sub(r"^#.*$", "", expanded.stdout, flags=re.M)
    names = sorted({t for t in re.findall(r"\b[A-Za-z_]\w*\b", code) if plain(t)} - macros)
    body = text + "".join(f"namespace {n} {{ int hion_probe_; }}\n" for n in names) + \
        "int main() { return 0; }\n"
    limit = "-ferror-limit=0" if "clang" in compiler else "-fmax-errors=0"
    result = compile_text(compiler, ["-fsyntax-only", "-w", limit, *flags], body)
    first = text.count("\n") + 1  # the line of names[0]
    broken = set()
    for m in re.finditer(r"^<stdin>:(\d+):\d+: (?:fatal )?error", result.stderr, re.M):
        index = int(m.group(1)) - first
        if 0 <= index < len(names):
            broken.add(names[index])
    # `main` breaks every program: shown, not assumed.
    main = compile_text(compiler, ["-fsyntax-only", *flags],
                        text + "namespace main { int hion_probe_; }\nint main() { return 0; }\n")
    if main.returncode == 0:
        sys.exit(f"{compiler}: namespace main compiles next to int main(): the test is wrong")
    return broken | macros | {"main"}, len(names)


def accepted(codegen, weights, work, name):
    out = os.path.join(work, f"h-{name}.hpp")
    result = subprocess.run([codegen, weights, "-o", out, "--namespace", name],
                            capture_output=True, text=True)
    if os.path.exists(out):
        os.remove(out)
    return result.returncode != 2 or "--namespace" not in result.stderr


def main():
    codegen, weights, runtime_include, *compilers = sys.argv[1:]
    with tempfile.TemporaryDirectory() as work:
        text = prelude(codegen, weights, runtime_include, work)
        broken, ran = set(), []
        for compiler in compilers:
            if shutil.which(compiler) is None:
                print(f"{compiler}: not installed, skipped")
                continue
            flags = ["-I", runtime_include, *CROSS_FLAGS.get(os.path.basename(compiler), [])]
            names, tried = breaking_names(compiler, flags, text)
            print(f"{compiler}: {len(names)} of {tried} names (and the macros) break the header")
            broken |= names
            ran.append(compiler)
        if not ran:
            sys.exit("no compiler to ask")
        with ThreadPoolExecutor(max_workers=2) as pool:
            wrong = sorted(n for n, ok in zip(sorted(broken), pool.map(
                lambda n: accepted(codegen, weights, work, n), sorted(broken))) if ok)
    if wrong:
        sys.exit(f"FAIL: hion-codegen accepts {len(wrong)} names that break the header "
                 f"({', '.join(ran)}): {' '.join(wrong)}")
    print(f"namespace_globals: all {len(broken)} breaking names are refused")


if __name__ == "__main__":
    main()
