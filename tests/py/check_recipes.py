#!/usr/bin/env python3
"""Runs the recipes of docs/hdf5-schema.md on a result file, so that the documented code keeps working.

Usage: check_recipes.py docs/hdf5-schema.md FILE.h5

Every fenced block that opens with ```python under the "## Recipes" heading is run in its own namespace with
`path` set to FILE.h5 and matplotlib on the Agg backend; a block that raises fails the check. Each recipe ends with
assertions on what it computed, so a recipe that runs but computes nothing fails too.
"""
import re
import sys

import matplotlib

matplotlib.use("Agg")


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
        try:
            exec(compile(code, f"recipe {n}", "exec"), {"path": path, "__name__": "recipe"})
        except Exception as e:  # noqa: BLE001 - any failure of a documented recipe is a test failure
            raise SystemExit(f"FAIL: recipe {n} ({title}): {type(e).__name__}: {e}")
        print(f"recipe {n} ok: {title}")
    print("recipes: ok")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
