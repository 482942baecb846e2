"""The per-sample column tables of docs/hdf5-schema.md, read from the document itself.

The tests that check a result file's columns (check_readback.py; tests/cli/run_hou_control.sh for the control tables)
compare them with these tables, so that the document is what is checked and a column is declared by hand in one
place besides the engine's own declaration (engine/src/results/result_columns.cpp): its row in docs/hdf5-schema.md.

A table is the first Markdown table after a heading `### \\`<path>\\` columns` whose header is
`| column | type | units | meaning |`. A row's first cell lists its columns in backticks, separated by commas; a name
that starts with `_` replaces the last `_part` of the name before it (`pos_err_norm_max`, `_rms` is
pos_err_norm_max, pos_err_norm_rms). Every column of a row has the row's type and units.
"""
import os
import re

HEADING = re.compile(r"^###\s+`([^`]+)`\s+columns\b")
NAME = re.compile(r"`([^`]+)`")


def _names(cell):
    names = []
    for n in NAME.findall(cell):
        if n.startswith("_"):
            if not names or "_" not in names[-1]:
                raise ValueError(f"docs/hdf5-schema.md: '{n}' continues no name in '{cell}'")
            n = names[-1].rsplit("_", 1)[0] + n
        names.append(n)
    return names


def column_tables(path=None):
    """{table path, e.g. '/results/<rule>/truth/samples': [(column, type, units), ...] in table order}."""
    path = path or os.path.join(os.path.dirname(__file__), "..", "..", "docs", "hdf5-schema.md")
    tables, current, in_table = {}, None, False
    with open(path, encoding="utf-8") as f:
        for line in f:
            m = HEADING.match(line)
            if m:
                current, in_table = m.group(1), False
                continue
            if line.startswith("#"):
                current = None
                continue
            if current is None or not line.startswith("|"):
                if in_table:  # the table ended: only the first after its heading counts
                    current, in_table = None, False
                continue
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if not in_table:
                if [c.lower() for c in cells[:3]] == ["column", "type", "units"]:
                    in_table = True
                    tables[current] = []
                continue
            if set(cells[0]) <= set("-: "):
                continue  # the separator row
            if len(cells) < 3:
                raise ValueError(f"docs/hdf5-schema.md: a row of {current} has {len(cells)} cells: {line.strip()}")
            tables[current] += [(n, cells[1], cells[2]) for n in _names(cells[0])]
    return tables


if __name__ == "__main__":
    for table, cols in column_tables().items():
        print(table, len(cols), "columns:", ", ".join(f"{n} [{u}]" for n, _, u in cols))
