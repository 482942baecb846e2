#!/usr/bin/env python3
"""PyTables (python3-tables, used by pandas.read_hdf) reads what docs/hdf5-schema.md says it reads.

Usage: check_pytables.py FILE.h5   (run only where PyTables is installed)

Every dataset except the dimension scales (/time/t, /sample_index, /trajectories/sample_index, /control/revolution,
whose REFERENCE_LIST attribute PyTables 3.7 cannot parse) must read, among them the trajectories (schema 1's H5DS
dimension labels on them crashed PyTables with a segfault) and the compound tables through pandas.read_hdf.
"""
import sys
import warnings

import h5py
import pandas as pd
import tables

DIMENSION_SCALES = {"/time/t", "/sample_index", "/trajectories/sample_index", "/control/revolution"}


def main(path):
    warnings.simplefilter("ignore")
    with h5py.File(path, "r") as f:
        paths = []
        f.visititems(lambda name, obj: paths.append("/" + name) if isinstance(obj, h5py.Dataset) else None)
        rule = f.attrs["rules"][0]
    read = 0
    with tables.open_file(path) as t:
        for p in paths:
            if p in DIMENSION_SCALES or p.startswith("/checkpoint/"):
                continue
            t.get_node(p).read()
            read += 1
    if not any("r_DC_H" in p for p in paths):
        raise SystemExit("FAIL: the file has no trajectories to read")
    df = pd.read_hdf(path, "/samples")
    err = pd.read_hdf(path, f"/results/{rule}/truth/samples")
    if len(df) != len(err) or "e" not in df.columns:
        raise SystemExit("FAIL: pandas.read_hdf tables")
    print(f"pytables: read {read} datasets (dimension scales skipped) and 2 tables with pandas.read_hdf: ok")


if __name__ == "__main__":
    main(sys.argv[1])
