#!/usr/bin/env python3
"""The include direction of docs/architecture.md, checked over every #include "..." line of the C++ tree.

Usage: check_include_direction.py SOURCE_DIR     the self-test, then the tree; exit 1 and list each include that
                                                 runs the wrong way
       check_include_direction.py --self-test    only show that the check catches a wrong include (exit 1 if not)

The rules are read from docs/architecture.md itself, so the document and the check cannot drift apart: every table
row whose first cell is a backticked unit (`kernels`, `engine/truth`, ...) and whose last cell lists backticked
units is "this unit may include those". A file's unit is its layer (kernels, engine, mpi, cli, python, bench, fuzz,
tests) and, in kernels/ and engine/, its folder: kernels/include/relmc/kernels/AREA/x.hpp and kernels/src/AREA/x.cpp
are in kernels/AREA. An include from unit U of a file in unit V (V != U) is allowed when the layer rows allow V's
layer from U's layer and, for two folders of one layer, when U's folder row lists V.

On a flat library (kernels/src/x.cpp, no folders) only the layer rules apply; in a library of folders every folder
must have a row, every row's folder must exist, and every file must be in a folder (a new file left directly in
kernels/src or engine/include/relmc/engine belongs to no row). Includes that resolve to no file of the tree (the generated
relmc_commit.hpp, third-party headers in quotes) are not checked.
"""
import os
import re
import sys
import tempfile

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
ROW = re.compile(r"^\|\s*`([a-z_/]+)`\s*\|.*\|([^|]*)\|\s*$")
UNIT = re.compile(r"`([a-z_/]+)`")
LAYERS = ("kernels", "engine", "mpi", "cli", "python", "bench", "fuzz", "tests")
CXX = (".cpp", ".hpp", ".h", ".cc")


def read_rules(doc):
    """{unit: set of units it may include} from the tables of docs/architecture.md."""
    rules = {}
    with open(doc, encoding="utf-8") as f:
        for line in f:
            m = ROW.match(line.rstrip("\n"))
            if m and (m.group(1) in LAYERS or m.group(1).startswith(("kernels/", "engine/"))):
                rules[m.group(1)] = set(UNIT.findall(m.group(2)))
    return rules


def unit_of(rel):
    """(layer, folder or None) of a path relative to the source directory, None outside the C++ tree."""
    parts = rel.split("/")
    if parts[0] in ("kernels", "engine") and len(parts) > 2:
        lib = parts[0]
        if lib == "engine" and parts[1] == "mpi":
            return ("mpi", None)
        if lib == "engine" and parts[1] == "cli":
            return ("cli", None)
        if parts[1] == "src":
            return (lib, parts[2] if len(parts) > 3 else None)
        if parts[1] == "include" and parts[2:4] == ["relmc", lib]:
            return (lib, parts[4] if len(parts) > 5 else None)
        return None
    if parts[0] == "python":
        return ("python", None)
    if parts[0] in ("bench", "fuzz", "tests"):
        return (parts[0], None)
    return None


def resolve(src, rel, name):
    """The included file's path relative to src, searched as the build does: beside the including file, then the
    public include directories and the libraries' private ones (CMakeLists.txt)."""
    here = os.path.dirname(rel)
    for base in (here, "kernels/include", "engine/include", "engine/mpi/include", "kernels/src", "engine/src",
                 "engine/cli", "tests"):
        cand = os.path.normpath(os.path.join(base, name))
        if os.path.isfile(os.path.join(src, cand)):
            return cand
    return None


def folders_present(src):
    """The folders kernels/src/AREA and engine/src/AREA holding sources, as units."""
    out = set()
    for lib in ("kernels", "engine"):
        d = os.path.join(src, lib, "src")
        if os.path.isdir(d):
            for e in os.listdir(d):
                if os.path.isdir(os.path.join(d, e)):
                    out.add(f"{lib}/{e}")
    return out


def check(src, doc=None):
    rules = read_rules(doc or os.path.join(src, "docs", "architecture.md"))
    problems = []
    present = folders_present(src)
    moved = bool(present)
    if moved:
        for u in sorted(present - set(rules)):
            problems.append(f"{u}/: a folder docs/architecture.md does not describe (add its row)")
        for u in sorted(u for u in rules if "/" in u and u not in present):
            problems.append(f"{u}: a row of docs/architecture.md for a folder that does not exist")
    for layer in LAYERS:
        if layer not in rules:
            problems.append(f"{layer}: no row in docs/architecture.md")
    n_includes = 0
    for root, dirs, files in os.walk(src):
        dirs[:] = [d for d in dirs if not d.startswith(".") and not d.startswith("build")]
        for fn in files:
            if not fn.endswith(CXX):
                continue
            rel = os.path.relpath(os.path.join(root, fn), src)
            u = unit_of(rel)
            if u is None:
                continue
            if u[0] in ("kernels", "engine") and u[1] is None and any(f.startswith(u[0] + "/") for f in present):
                problems.append(f"{rel}: not in a folder of docs/architecture.md (move it into the one that owns it)")
            with open(os.path.join(src, rel), encoding="utf-8", errors="replace") as f:
                for lineno, line in enumerate(f, 1):
                    m = INCLUDE.match(line)
                    if not m:
                        continue
                    target = resolve(src, rel, m.group(1))
                    v = unit_of(target) if target else None
                    if v is None or v == u:
                        continue
                    n_includes += 1
                    if u[0] != v[0]:
                        if v[0] not in rules.get(u[0], set()):
                            problems.append(f"{rel}:{lineno}: {u[0]} may not include {v[0]} ({m.group(1)})")
                    elif u[1] and v[1]:
                        a, b = f"{u[0]}/{u[1]}", f"{v[0]}/{v[1]}"
                        if b not in rules.get(a, set()):
                            problems.append(f"{rel}:{lineno}: {a} may not include {b} ({m.group(1)})")
    for p in problems:
        print("check_include_direction:", p)
    kind = f"{len(present)} folders" if moved else "flat tree: layer rules only"
    print(f"check_include_direction: {n_includes} includes across units checked ({kind}): "
          f"{'all in the direction of docs/architecture.md' if not problems else str(len(problems)) + ' problems'}")
    return 0 if not problems else 1


def self_test():
    """A tiny tree with one include against each kind of rule: the check must report each, and pass without them."""
    doc = ("| unit | may include |\n|---|---|\n" + "".join(f"| `{l}` | x | `kernels` |\n" for l in LAYERS) +
           "| `kernels/core` | owns | |\n| `kernels/models` | owns | `kernels/core` |\n")
    good = {"kernels/src/core/a.cpp": '#include "relmc/kernels/core/a.hpp"\n',
            "kernels/include/relmc/kernels/core/a.hpp": "",
            "kernels/src/models/m.cpp": '#include "relmc/kernels/core/a.hpp"\n#include "core/p.hpp"\n',
            "kernels/src/core/p.hpp": "",
            "engine/src/e.cpp": '#include "relmc/kernels/core/a.hpp"\n'}
    bad = {"kernels/src/core/b.cpp": '#include "models/q.hpp"\n',  # folder against its row
           "kernels/src/models/q.hpp": "",
           "kernels/src/models/n.cpp": '#include "relmc/engine/x.hpp"\n',  # layer against its row
           "engine/include/relmc/engine/x.hpp": "",
           "kernels/src/loose.cpp": ""}  # a file outside the folders of a library that has them
    ok = True
    with tempfile.TemporaryDirectory() as d:
        def write(files):
            for p, text in files.items():
                os.makedirs(os.path.dirname(os.path.join(d, p)), exist_ok=True)
                with open(os.path.join(d, p), "w") as f:
                    f.write(text)
        os.makedirs(os.path.join(d, "docs"))
        with open(os.path.join(d, "docs", "architecture.md"), "w") as f:
            f.write(doc)
        write(good)
        ok &= check(d) == 0
        write(bad)
        ok &= check(d) == 1
    print(f"check_include_direction --self-test: {'the check tells a wrong include from a right one' if ok else 'FAILED'}")
    return 0 if ok else 1


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sys.exit(self_test() if sys.argv[1] == "--self-test" else self_test() or check(sys.argv[1]))
