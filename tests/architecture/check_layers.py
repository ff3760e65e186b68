#!/usr/bin/env python3
"""The library layering of docs/architecture.md, checked on the sources.

For every library folder: each #include of a Hion header or of a third-party library must be one
that the library may use (its own headers, those of the libraries below it, the packages it
declares), and no file names another library's `internal::` entities. Exit 1 with one line per
violation (file:line: what), 0 when the tree keeps the layering.

  check_layers.py SOURCE_DIR
"""
import os
import re
import sys

# library folder -> (Hion include areas it may use, third-party prefixes it may use). "cli" is
# tools/' command-line library, which the programs in codegen/, trainer/, ... use.
RUNTIME = ("hion/",)  # the runtime's own headers sit directly under hion/ (see is_runtime_header)
LAYERS = {
    "runtime":     ({"runtime"}, {"Eigen/"}),
    "model":       ({"runtime", "model"}, {"Eigen/", "nlohmann/"}),
    "codegen":     ({"runtime", "model", "codegen", "cli"}, {"Eigen/", "nlohmann/"}),
    "sim":         ({"runtime", "sim"}, set()),
    "ocp":         ({"runtime", "ocp"}, {"Eigen/", "ceres/"}),
    "trainer":     ({"runtime", "model", "ocp", "train", "cli"}, {"Eigen/", "ceres/", "nlohmann/"}),
    "checks":      ({"runtime", "model", "ocp", "train", "checks"},
                    {"Eigen/", "ceres/", "nlohmann/", "gtest/"}),
    "baselines":   ({"runtime", "model", "ocp", "train", "baselines", "cli"},
                    {"Eigen/", "unsupported/Eigen/", "ceres/", "nlohmann/"}),
    "experiments": ({"runtime", "model", "ocp", "train", "baselines", "sim", "experiments", "cli"},
                    {"Eigen/", "ceres/", "nlohmann/"}),
    "tools":       ({"cli"}, set()),
}
# the folder under include/hion/ that each library's headers live in
SUBDIR = {"model": "model", "codegen": "codegen", "sim": "sim", "ocp": "ocp", "trainer": "train", "checks": "checks",
          "baselines": "baselines", "experiments": "experiments", "tools": "cli"}
THIRD_PARTY = ("Eigen/", "unsupported/Eigen/", "ceres/", "nlohmann/", "gtest/", "gmock/",
               "benchmark/")
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')
INTERNAL_USE = re.compile(r"\b(?:hion::)?(\w+)::internal::(\w+)|(?<![\w:])internal::(\w+)")
INTERNAL_BLOCK = re.compile(r"namespace internal \{(.*?)\}  // namespace internal", re.S)
DECLARED = re.compile(r"(?:struct|class|using|constexpr[\w\s:<>]*?|inline[\w\s:<>]*?|"
                      r"^[\w:<>,\s]*?)\s(\w+)\s*(?:[({=;]|final)", re.M)


def hion_area(path):
    """The library area an include of hion/... belongs to: runtime, model, train, ..."""
    parts = path.split("/")
    if len(parts) == 2 or (len(parts) == 3 and parts[1] == "systems"):
        return "runtime"
    return parts[1]


def sources(root, folder):
    for dirpath, _, files in os.walk(os.path.join(root, folder)):
        for name in files:
            if name.endswith((".h", ".hpp", ".cpp", ".c", ".inc")):
                yield os.path.join(dirpath, name)


def internal_names(root):
    """Names declared inside `namespace internal` blocks, per library folder."""
    names = {}
    for folder in LAYERS:
        found = set()
        for path in sources(root, folder):
            with open(path, encoding="utf-8") as f:
                text = f.read()
            for block in INTERNAL_BLOCK.findall(text):
                found.update(DECLARED.findall(block))
        names[folder] = found
    return names


def main():
    root = sys.argv[1]
    internals = internal_names(root)
    problems = []
    for folder, (hion_ok, third_ok) in LAYERS.items():
        own = internals[folder]
        others = set().union(*(n for f, n in internals.items() if f != folder)) - own
        for path in sources(root, folder):
            rel = os.path.relpath(path, root)
            with open(path, encoding="utf-8") as f:
                lines = f.read().split("\n")
            for number, line in enumerate(lines, 1):
                m = INCLUDE.match(line)
                if m:
                    inc = m.group(1)
                    if inc.startswith("hion/"):
                        area = hion_area(inc)
                        if area not in hion_ok:
                            problems.append(f"{rel}:{number}: {folder} may not include {inc} "
                                            f"(library '{area}' is not below it)")
                    elif inc.startswith(THIRD_PARTY) and not inc.startswith(tuple(third_ok)):
                        problems.append(f"{rel}:{number}: {folder} may not include {inc}")
                code = line.split("//", 1)[0]
                for qualifier, qualified, plain in INTERNAL_USE.findall(code):
                    name = qualified or plain
                    if qualifier and qualifier not in ("hion", SUBDIR.get(folder, folder)):
                        problems.append(f"{rel}:{number}: uses {qualifier}::internal::{name} "
                                        "of another library")
                    elif name in others and name not in own:
                        problems.append(f"{rel}:{number}: uses internal::{name} of another library")
    for p in problems:
        print(p)
    print(f"check_layers: {len(problems)} violation(s) in {len(LAYERS)} libraries")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
