"""A study given as a dict, written as the TOML text relmc reads (docs/studies.md): top-level keys are tables, and
anything below them is written inline ({dist = "uniform", min = 0.0, max = 360.0}, or a sub-table such as
[models.koenig_j2] as koenig_j2 = {mean_map = false}: the same table to a TOML reader)."""

from __future__ import annotations

import math
import numbers


def _value(v, where):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        x = float(v)
        if math.isnan(x):
            return "nan"
        if math.isinf(x):
            return "inf" if x > 0 else "-inf"
        return repr(x)  # the shortest text that reads back to the same double
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_key(k)} = {_value(x, f'{where}.{k}')}" for k, x in v.items()) + "}"
    if hasattr(v, "tolist"):
        return _value(v.tolist(), where)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x, where) for x in v) + "]"
    raise TypeError(f"study: {where}: cannot write a {type(v).__name__} in TOML")


def _key(k):
    k = str(k)
    return k if k and all(c.isalnum() or c in "_-" for c in k) else _value(k, k)


def study_toml(study: dict) -> str:
    """The TOML text of a study dict ({"study": {...}, "chief": {...}, ...}), as :func:`relmc.run` writes it."""
    if not isinstance(study, dict):
        raise TypeError("study: expected a dict of tables")
    lines = []
    for table, body in study.items():
        if not isinstance(body, dict):
            raise TypeError(f"study: [{table}] must be a dict of keys")
        lines.append(f"[{_key(table)}]")
        lines.extend(f"{_key(k)} = {_value(v, f'{table}.{k}')}" for k, v in body.items())
        lines.append("")
    return "\n".join(lines)
