#!/usr/bin/env python3
"""Convert a Basilisk / PDS-SHADR-style spherical-harmonic coefficient table into relmc's gravity-field text format
(docs/gravity-fields.md, kernels/include/relmc/kernels/forces/gravity_field.hpp).

Input (e.g. AVSLab/basilisk supportData/LocalGravData/GGM03S.txt): a first line
    r_ref [m], GM [m^3/s^2], third value (Basilisk: Earth rotation rate [rad/s]), degree, order,
    normalization flag (1 = fully normalized), reference longitude, reference latitude
then comma-separated lines `n, m, C, S, sigma_C, sigma_S`.

The conversion is mechanical: the header values become relmc header lines with their tokens unchanged, every
coefficient line keeps its tokens unchanged (only the commas go), lines with n > --max-degree are dropped. Nothing
is rounded or recomputed. Usage:

    python3 scripts/convert_gravity_field.py GGM03S.txt data/gravity/GGM03S.gfr --name GGM03S --max-degree 180 \
        --origin "AVSLab/basilisk supportData/LocalGravData/GGM03S.txt (commit babdff7a60ae)"
"""

import argparse
import hashlib
import sys


def split(line):
    return [t for t in line.replace(",", " ").split() if t]


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("source")
    ap.add_argument("output")
    ap.add_argument("--name", required=True)
    ap.add_argument("--max-degree", type=int, required=True)
    ap.add_argument("--tide-system", default="unknown", help="as the source states it; 'unknown' when it does not")
    ap.add_argument("--origin", default="", help="where the source file came from (a provenance comment)")
    ap.add_argument("--comment", action="append", default=[], help="further provenance comment lines")
    a = ap.parse_args(argv)

    raw = open(a.source, "rb").read()
    lines = raw.decode("ascii").splitlines()
    head = split(lines[0])
    if len(head) < 6:
        sys.exit(f"{a.source}:1: expected r_ref, GM, ..., degree, order, normalization flag")
    r_ref, gm, third, degree, order, norm = head[:6]
    if norm != "1":
        sys.exit(f"{a.source}:1: normalization flag {norm!r}: only 1 (fully normalized) is converted")
    if a.max_degree > int(degree):
        sys.exit(f"--max-degree {a.max_degree} above the source's degree {degree}")

    out = [
        "# relmc gravity-field file; format: docs/gravity-fields.md",
        f"# model {a.name}, converted by scripts/convert_gravity_field.py (tokens copied unchanged, commas removed,"
        f" degrees > {a.max_degree} dropped)",
    ]
    if a.origin:
        out.append(f"# source file: {a.origin}")
    out.append(f"# source sha256: {hashlib.sha256(raw).hexdigest()}")
    out.append(f"# source header: {lines[0].strip()}")
    out.append(f"#   (r_ref, GM, {third} = third value (Basilisk: rotation rate [rad/s]), degree {degree}, "
               f"order {order}, normalization flag {norm} = fully normalized, reference lon / lat)")
    out += [f"# {c}" for c in a.comment]
    out.append("# columns: n m Cbar_nm Sbar_nm sigma_Cbar sigma_Sbar")
    out += [
        f"name {a.name}",
        f"mu_m3ps2 {gm}",
        f"r_ref_m {r_ref}",
        f"max_degree {a.max_degree}",
        "normalization fully_normalized",
        f"tide_system {a.tide_system}",
    ]
    for k, line in enumerate(lines[1:], start=2):
        t = split(line)
        if not t:
            continue
        if len(t) < 4:
            sys.exit(f"{a.source}:{k}: short line")
        if int(t[0]) <= a.max_degree:
            out.append(" ".join(t))
    with open(a.output, "w", encoding="ascii", newline="\n") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main(sys.argv[1:])
