#!/usr/bin/env python3
"""Check an interrupted relmc result file against the complete result of the same study (docs/hdf5-schema.md,
"Interruption and --resume").

Usage: check_partial.py PARTIAL.h5 COMPLETE.h5

PARTIAL must open with h5py, say status = running, have some but not all chunks marked in
/progress/chunk_written, and samples_done / chunks_done attributes that agree with those marks. Every row of a
marked chunk, in every per-sample table, must hold the same bytes as the complete file's row (the rows of a chunk
are final once marked); every row of an unmarked chunk inside the dataset extent must be a fill row
(sample_index 2^64 - 1, status -1) or equal the final row (a chunk whose rows reached the disk before its mark).
Trajectory rows of marked chunks must equal the complete file's too. Prints a one-line verdict; exit 0 / 1.
"""
import sys

import h5py
import numpy as np


def main(partial, complete):
    fails = []
    with h5py.File(partial, "r") as p, h5py.File(complete, "r") as c:
        status = p.attrs["status"]
        status = status.decode() if isinstance(status, bytes) else str(status)
        if status != "running":
            fails.append(f"status attribute is {status!r}, expected 'running'")
        written = p["/progress/chunk_written"][()].astype(bool)
        n_chunks = int(c.attrs["chunks_total"])
        C = int(c.attrs["chunk_size"])
        N = int(c.attrs["samples_total"])
        if written.size != n_chunks:
            fails.append(f"chunk_written has {written.size} entries, expected {n_chunks}")
        k = int(written.sum())
        if not 0 < k < n_chunks:
            fails.append(f"{k} of {n_chunks} chunks written: expected some but not all")
        if int(p.attrs["chunks_done"]) != k:
            fails.append(f"chunks_done = {int(p.attrs['chunks_done'])} but {k} chunks are marked")
        rows_marked = sum(min(C, N - j * C) for j in np.nonzero(written)[0])
        if int(p.attrs["samples_done"]) != rows_marked:
            fails.append(f"samples_done = {int(p.attrs['samples_done'])} but marked chunks hold {rows_marked}")

        tables = []
        p["/results"].visititems(lambda n, o: tables.append("/results/" + n)
                                 if isinstance(o, h5py.Dataset) and n.endswith("/samples") else None)
        if not tables:
            fails.append("no /results/*/samples tables")
        for name in tables:
            a, b = p[name][()], c[name][()]
            for j in range(n_chunks):
                lo, hi = j * C, min((j + 1) * C, N)
                if lo >= len(a):
                    if written[j]:
                        fails.append(f"{name}: chunk {j} marked written but beyond the extent {len(a)}")
                    continue
                got, want = a[lo:min(hi, len(a))], b[lo:min(hi, len(a))]
                same = got.tobytes() == want.tobytes()
                if written[j] and not same:
                    fails.append(f"{name}: rows of written chunk {j} differ from the complete run")
                elif not written[j] and not same:
                    fill = (got["sample_index"] == np.iinfo(np.uint64).max) & (got["status"] == -1)
                    if not fill.all():
                        fails.append(f"{name}: unwritten chunk {j} holds rows that are neither fill nor final")
        if "trajectories" in c:
            kept = c["/trajectories/sample_index"][()]  # row j holds sample kept[j]: chunk j's are a range
            if p["/trajectories/sample_index"][()].tobytes() != kept.tobytes():
                fails.append("/trajectories/sample_index differs from the complete run's")
            trajs = []
            c["/trajectories"].visititems(lambda n, o: trajs.append("/trajectories/" + n)
                                          if isinstance(o, h5py.Dataset) and o.ndim >= 2 else None)
            for name in trajs:
                a, b = p[name], c[name][()]
                for j in range(n_chunks):
                    lo, hi = (int(x) for x in np.searchsorted(kept, [j * C, (j + 1) * C]))
                    if lo == hi or not written[j]:
                        continue
                    if a.shape[0] < hi or a[lo:hi].tobytes() != b[lo:hi].tobytes():
                        fails.append(f"{name}: trajectories of written chunk {j} differ from the complete run")
    for m in fails:
        print("FAIL:", m)
    print(f"check_partial: {partial}: {k}/{n_chunks} chunks written: {'ok' if not fails else 'FAILED'}")
    return 1 if fails else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
