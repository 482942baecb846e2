#!/usr/bin/env python3
"""Runs the recipes of docs/hdf5-schema.md on a result file, so that the documented code keeps working.

Usage: check_recipes.py docs/hdf5-schema.md FILE.h5

Every fenced block that opens with ```python under the "## Recipes" heading is run as written, as a script of its
own: `python3 - FILE.h5` with the block on stdin, in a scratch directory, matplotlib on the Agg backend (MPLBACKEND);
a block that exits non-zero fails the check. Each recipe ends with assertions on what it computed, so a recipe that
runs but computes nothing fails too.
"""
import os
import re
import subprocess
import sys
import tempfile


def recipes(markdown):
    section = markdown.split("\n## Recipes", 1)
    if len(section) != 2:
        raise SystemExit("FAIL: no '## Recipes' section")
    body = section[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", body, flags=re.S)


def main(doc, path):
    blocks = recipes(open(doc, encoding="utf-8").read())
    if len(blocks) < 3:
        raise SystemExit(f"FAIL: {len(blocks)} recipes, expected at least 3")
    for n, code in enumerate(blocks, 1):
        title = code.strip().splitlines()[0]
        with tempfile.TemporaryDirectory() as scratch:
            p = subprocess.run([sys.executable, "-", os.path.abspath(path)], input=code, text=True,
                               capture_output=True, cwd=scratch, env={**os.environ, "MPLBACKEND": "Agg"})
        if p.returncode != 0:
            raise SystemExit(f"FAIL: recipe {n} ({title}): exit {p.returncode}: {p.stderr.strip()[-2000:]}")
        print(f"recipe {n} ok: {title}")
    print("recipes: ok")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
