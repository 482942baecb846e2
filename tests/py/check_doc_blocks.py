#!/usr/bin/env python3
"""Runs the code blocks of README.md, docs/studies.md and docs/hdf5-schema.md as written.

Usage: check_doc_blocks.py RELMC SOURCE_DIR DEFAULT.h5 RESULT.h5

Each block runs in a scratch directory laid out as the README's commands expect, the source tree's: `build/relmc`
(RELMC), `studies/`, `scripts/`, `results/default.h5` (DEFAULT.h5, the default study's file) and `result.h5`
(RESULT.h5, the file the schema's examples name), with matplotlib on the Agg backend.
  - ```python blocks: run with /usr/bin/python3 (exit 0 required); a block that imports the relmc module runs with
    PYTHONPATH=<RELMC's directory>/python and is reported as skipped where the module was not built there.
    docs/hdf5-schema.md's "## Recipes" are tests/py/check_recipes.py's, not repeated here.
  - ```sh blocks whose every command is `build/relmc ...` or `python3 -c ...`: run with sh -e. The others
    (bootstrap, mpirun, job arrays, figures) install or need a cluster and are listed as not run.
  - ```toml blocks: a complete study ([study] in it) must pass `relmc validate`; a fragment is validated as the
    [truth] / [chief] / ... tables it shows placed into a minimal study. The README's default study must equal
    studies/default.toml byte for byte.
  - ```matlab blocks cannot run here (no MATLAB); the ```octave block is tests/octave/run_octave_readback.sh's.
A block that fails prints its stderr's tail; the script exits 1 after trying all of them.
"""
import os
import re
import subprocess
import sys
import tempfile

DOCS = ["README.md", "docs/studies.md", "docs/hdf5-schema.md"]
MINIMAL = """[study]
name = "doc_fragment"
seed = 1
[chief]
a_m = 7000000.0
[initializations]
rules = ["given"]
[models]
list = ["cw"]
[time]
orbits = 1
"""


def blocks(text):
    """(language, heading, code) of every fenced block, the heading being the last '## ' line above it."""
    out, heading, lang, code = [], "", None, []
    for line in text.splitlines(keepends=True):
        if lang is None:
            if line.startswith("## "):
                heading = line.strip()
            m = re.match(r"^```(\w*)\s*$", line)
            if m:
                lang, code = m.group(1), []
        elif line.startswith("```"):
            out.append((lang, heading, "".join(code)))
            lang = None
        else:
            code.append(line)
    return out


def runnable_sh(code):
    cmds = [l for l in code.replace("\\\n", " ").splitlines() if l.strip() and not l.lstrip().startswith("#")]
    return cmds and all(re.match(r"^\s*(build/relmc |python3 -c )", c) for c in cmds)


def fragment_study(code):
    """A minimal study with the fragment's tables in place of its own."""
    tables = set(re.findall(r"^\[([a-z_]+)[\].]", code, flags=re.M))
    kept, skip = [], False
    for line in MINIMAL.splitlines(keepends=True):
        m = re.match(r"^\[([a-z_]+)\]", line)
        if m:
            skip = m.group(1) in tables
        if not skip:
            kept.append(line)
    return "".join(kept) + code


def main(relmc, src, default_h5, result_h5):
    relmc, src = os.path.abspath(relmc), os.path.abspath(src)
    module_dir = os.path.join(os.path.dirname(relmc), "python")
    have_module = os.path.isdir(os.path.join(module_dir, "relmc"))
    failures, ran, skipped = [], 0, []
    readme_default = None
    for doc in DOCS:
        for n, (lang, heading, code) in enumerate(blocks(open(os.path.join(src, doc), encoding="utf-8").read()), 1):
            where = f"{doc} block {n} ({heading or 'top'}, {lang or 'text'})"
            with tempfile.TemporaryDirectory() as scratch:
                os.makedirs(os.path.join(scratch, "build"))
                os.symlink(relmc, os.path.join(scratch, "build", "relmc"))
                for d in ("studies", "scripts", "data"):
                    os.symlink(os.path.join(src, d), os.path.join(scratch, d))
                os.makedirs(os.path.join(scratch, "results"))
                os.symlink(os.path.abspath(default_h5), os.path.join(scratch, "results", "default.h5"))
                os.symlink(os.path.abspath(result_h5), os.path.join(scratch, "result.h5"))
                env = {**os.environ, "MPLBACKEND": "Agg"}
                if lang == "python":
                    if doc == "docs/hdf5-schema.md" and heading == "## Recipes":
                        continue
                    if re.search(r"^\s*import .*\brelmc\b", code, flags=re.M):
                        if not have_module:
                            skipped.append(f"{where}: the relmc module is not built beside {relmc}")
                            continue
                        env["PYTHONPATH"] = module_dir
                    cmd = ["/usr/bin/python3", "-"]
                elif lang == "sh":
                    if not runnable_sh(code):
                        skipped.append(f"{where}: installs, or needs a cluster or a long run")
                        continue
                    if "python3 -c" in code and "relmc" in code:
                        if not have_module:
                            skipped.append(f"{where}: the relmc module is not built beside {relmc}")
                            continue
                        env["PYTHONPATH"] = module_dir
                    env["PATH"] = "/usr/bin:" + env.get("PATH", "")
                    cmd = ["sh", "-e", "-"]
                elif lang == "toml":
                    if doc == "README.md" and 'name = "default"' in code:
                        readme_default = code
                    study = code if re.search(r"^\[study\]", code, flags=re.M) else fragment_study(code)
                    path = os.path.join(scratch, "block.toml")
                    open(path, "w", encoding="utf-8").write(study)
                    cmd, code = [relmc, "validate", path], ""
                else:
                    continue
                p = subprocess.run(cmd, input=code, text=True, capture_output=True, cwd=scratch, env=env)
            ran += 1
            if p.returncode != 0:
                failures.append(f"{where}: exit {p.returncode}: {(p.stderr or p.stdout).strip()[-1500:]}")
            else:
                print(f"ok: {where}")
    want = open(os.path.join(src, "studies", "default.toml"), encoding="utf-8").read()
    if readme_default != want:
        failures.append("README.md's default study block differs from studies/default.toml")
    for s in skipped:
        print(f"not run: {s}")
    for f in failures:
        print(f"FAIL: {f}")
    if ran < 8:
        failures.append(f"only {ran} blocks ran")
    if failures:
        raise SystemExit(1)
    print(f"doc blocks: {ran} ran, {len(skipped)} not run")


if __name__ == "__main__":
    main(*sys.argv[1:5])
