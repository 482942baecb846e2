#!/usr/bin/env python3
"""Compare two relmc result files dataset by dataset, byte for byte (docs/hdf5-schema.md).

Usage: compare_results.py [--ignore-attribute NAME]... A.h5 B.h5

Every dataset outside /checkpoint must exist in both files with the same shape, dtype and bytes (so NaNs compare
equal, and -0.0 differs from +0.0). /checkpoint holds the writer's resume state in two slots written alternately:
which slot holds the newest state depends on how many checkpoints the run wrote (wall-clock timing), so the slots
are not compared by name; instead the state of each file's best slot (the one holding the most chunks, as the
writer's resume takes it) must be the same words: chunk list and merged error-vs-time accumulators, whose
serialization is canonical (statistics.hpp). Attributes of every group and dataset are compared too, except the
wall-clock stamps creation_time and completion_time, and any attribute named by --ignore-attribute (files of two
builds of one source change, scripts/compare_builds.sh: engine_commit).
Also requires that both files hold /results and, if either holds /trajectories, both do. Exit 0 when identical;
otherwise prints every difference (first differing element of each dataset) and exits 1.
"""
import sys

import h5py
import numpy as np

SKIP_PREFIXES = ("checkpoint",)
SKIP_ATTRS = {"creation_time", "completion_time"}


def collect(f):
    datasets, groups = {}, {}

    def visit(name, obj):
        if name.split("/")[0] in SKIP_PREFIXES:
            return
        (datasets if isinstance(obj, h5py.Dataset) else groups)[name] = obj

    f.visititems(visit)
    groups["/"] = f
    return datasets, groups


def attr_key(v, f):
    """A comparable form of an attribute value: bytes for plain arrays; object references (dimension scales)
    by the path of the object they point to; variable-length strings by value."""
    if isinstance(v, h5py.Reference):
        return ("ref", f[v].name if v else None)
    if isinstance(v, (bytes, str)):
        return ("str", v)
    a = np.asarray(v)
    if a.dtype.names is not None and any(a.dtype[c].kind == "O" for c in a.dtype.names):
        return ("compound", tuple(tuple(attr_key(row[c], f) for c in a.dtype.names) for row in a.reshape(-1)))
    if a.dtype.kind == "O":
        return ("object", a.shape, tuple(attr_key(x, f) for x in a.reshape(-1)))
    return (a.dtype.str, a.shape, a.tobytes())


def compare_attrs(name, a, b, out):
    ka = set(a.attrs) - SKIP_ATTRS
    kb = set(b.attrs) - SKIP_ATTRS
    if ka != kb:
        out.append(f"{name}: attribute sets differ: only in A {sorted(ka - kb)}, only in B {sorted(kb - ka)}")
    for k in sorted(ka & kb):
        if attr_key(a.attrs[k], a.file) != attr_key(b.attrs[k], b.file):
            out.append(f"{name}: attribute {k} differs: {str(a.attrs[k])[:200]} vs {str(b.attrs[k])[:200]}")


def first_difference(x, y):
    """Index and values of the first element whose bytes differ (x, y same shape and dtype)."""
    fx, fy = x.reshape(-1), y.reshape(-1)
    if fx.dtype.names is None:
        raw = lambda v: v.view(np.uint8).reshape(len(v), -1) if v.dtype.itemsize else v
        bx, by = raw(np.ascontiguousarray(fx)), raw(np.ascontiguousarray(fy))
        bad = np.nonzero((bx != by).any(axis=1))[0]
        i = int(bad[0])
        return f"{bad.size} elements differ; first at flat index {i}: {fx[i]!r} vs {fy[i]!r}"
    for c in fx.dtype.names:
        cx, cy = np.ascontiguousarray(fx[c]), np.ascontiguousarray(fy[c])
        if cx.tobytes() != cy.tobytes():
            bad = [i for i in range(len(cx)) if cx[i:i + 1].tobytes() != cy[i:i + 1].tobytes()]
            return f"column {c}: {len(bad)} rows differ; first row {bad[0]}: {cx[bad[0]]!r} vs {cy[bad[0]]!r}"
    return "bytes differ (padding?)"


STATE_MAGIC_WORDS = 4  # magic, format, layout fingerprint, chunk count; then the chunk bit words


def best_checkpoint(f):
    """The words of the checkpoint slot holding the most chunks (None if no slot holds a state)."""
    best, best_count = None, -1
    for name in ("state_0", "state_1"):
        w = f["checkpoint"][name][()] if "checkpoint" in f and name in f["checkpoint"] else np.zeros(0, np.uint64)
        if w.size < 7:
            continue
        nwords = int(w[STATE_MAGIC_WORDS])
        bits = w[STATE_MAGIC_WORDS + 1:STATE_MAGIC_WORDS + 1 + nwords]
        count = sum(bin(int(x)).count("1") for x in bits)
        if count > best_count:
            best, best_count = w, count
    return best


def compare_checkpoints(fa, fb, out):
    a, b = best_checkpoint(fa), best_checkpoint(fb)
    if (a is None) != (b is None):
        out.append(f"/checkpoint: a state in only one file ({'A' if a is not None else 'B'})")
    elif a is not None and a.tobytes() != b.tobytes():
        n = min(a.size, b.size)
        bad = np.nonzero(a[:n] != b[:n])[0]
        where = f"first differing word {int(bad[0])}" if bad.size else "one is a prefix of the other"
        out.append(f"/checkpoint: best slots differ ({a.size} vs {b.size} words, {where})")
    return 0 if a is None else a.nbytes


def compare(path_a, path_b):
    out = []
    with h5py.File(path_a, "r") as fa, h5py.File(path_b, "r") as fb:
        da, ga = collect(fa)
        db, gb = collect(fb)
        for need in ("results",):
            if need not in ga or need not in gb:
                out.append(f"/{need} missing in {'A' if need not in ga else 'B'}")
        if ("trajectories" in ga) != ("trajectories" in gb):
            out.append("/trajectories present in only one file")
        if set(da) != set(db):
            out.append(f"dataset sets differ: only in A {sorted(set(da) - set(db))[:10]}, "
                       f"only in B {sorted(set(db) - set(da))[:10]}")
        if set(ga) != set(gb):
            out.append(f"group sets differ: only in A {sorted(set(ga) - set(gb))}, only in B {sorted(set(gb) - set(ga))}")
        n_bytes = 0
        for name in sorted(set(da) & set(db)):
            a, b = da[name], db[name]
            if a.shape != b.shape or a.dtype != b.dtype:
                out.append(f"/{name}: shape/dtype {a.shape} {a.dtype} vs {b.shape} {b.dtype}")
                continue
            x, y = a[()], b[()]
            if isinstance(x, bytes) or np.isscalar(x) or np.ndim(x) == 0:
                x, y = np.asarray(x), np.asarray(y)
            if x.tobytes() != y.tobytes():
                out.append(f"/{name}: {first_difference(x, y)}")
            n_bytes += x.nbytes
            compare_attrs("/" + name, a, b, out)
        for name in sorted(set(ga) & set(gb)):
            compare_attrs(name if name == "/" else "/" + name, ga[name], gb[name], out)
        n_bytes += compare_checkpoints(fa, fb, out)
        n_sets = len(set(da) & set(db))
    for msg in out:
        print("DIFF:", msg)
    print(f"compare_results: {path_a} vs {path_b}: {n_sets} datasets, {n_bytes} bytes: "
          f"{'identical' if not out else str(len(out)) + ' differences'}")
    return 0 if not out else 1


if __name__ == "__main__":
    args = sys.argv[1:]
    while len(args) > 2 and args[0] == "--ignore-attribute":
        SKIP_ATTRS.add(args[1])
        args = args[2:]
    if len(args) != 2 or args[0].startswith("--"):
        sys.exit(__doc__)
    sys.exit(compare(args[0], args[1]))
