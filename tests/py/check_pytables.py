#!/usr/bin/env python3
"""PyTables (python3-tables, used by pandas.read_hdf) reads what docs/hdf5-schema.md says it reads.

Usage: check_pytables.py FILE.h5   (run only where PyTables is installed)

Browsing the whole file must not fail: print(file) (every node's repr) and walk_nodes(), which load every node's
attributes; PyTables 3.7 failed on both (KeyError 'Reference') while the dimension scales /time/t, /sample_index,
/trajectories/sample_index and /control/revolution kept H5DS's REFERENCE_LIST, a compound of object references
(engine/include/relmc/engine/results/hdf5_file.hpp attach_dimension_scale). Every dataset must read, the dimension scales
and the trajectories among them (schema 1's H5DS dimension labels on those crashed PyTables with a segfault), and
none may be an UnImplemented node; h5py must still find each error-vs-time dataset's time scale through .dims. The
compound tables read through pandas.read_hdf; the plain arrays do not (pandas.read_hdf reads only what PyTables
stores as a Table or pandas wrote itself, as documented): the check insists that read_hdf refuses /time/t, so the
documentation is corrected if that ever changes.
"""
import sys
import warnings

import h5py
import pandas as pd
import tables

SCALES = {"/time/t", "/sample_index", "/trajectories/sample_index", "/control/revolution"}


def main(path):
    warnings.simplefilter("ignore")
    with h5py.File(path, "r") as f:
        paths = []
        f.visititems(lambda name, obj: paths.append("/" + name) if isinstance(obj, h5py.Dataset) else None)
        rule, model = f.attrs["rules"][0], f.attrs["models"][0]
        p90 = f[f"/results/{rule}/{model}/error_vs_time/position_error/p90"]
        if p90.dims[0][0].name != "/time/t":
            raise SystemExit(f"FAIL: h5py finds {p90.dims[0][0].name} as p90's time scale")
    read = scales = 0
    with tables.open_file(path) as t:
        listing = str(t)
        nodes = sum(1 for _ in t.walk_nodes())
        for p in paths:
            node = t.get_node(p)
            if isinstance(node, tables.UnImplemented):
                raise SystemExit(f"FAIL: PyTables cannot read {p} (UnImplemented)")
            node.read()
            read += 1
            scales += p in SCALES
    if not any("r_DC_H" in p for p in paths) or scales < 3:
        raise SystemExit(f"FAIL: the file has no trajectories or too few dimension scales ({scales}) to read")
    df = pd.read_hdf(path, "/samples")
    err = pd.read_hdf(path, f"/results/{rule}/truth/samples")
    if len(df) != len(err) or "e" not in df.columns:
        raise SystemExit("FAIL: pandas.read_hdf tables")
    try:
        pd.read_hdf(path, "/time/t")
        raise SystemExit("FAIL: pandas.read_hdf now reads a plain array: update docs/hdf5-schema.md 'Other tools'")
    except (TypeError, ValueError, KeyError):
        pass
    print(f"pytables: print(file) ({listing.count(chr(10))} lines) and walk_nodes() ({nodes} nodes), read {read} "
          f"datasets ({scales} dimension scales) and 2 tables with pandas.read_hdf: ok")


if __name__ == "__main__":
    main(sys.argv[1])
