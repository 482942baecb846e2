#!/usr/bin/env python3
"""Independent check of relmc's spherical-harmonic gravity field (kernels/include/relmc/kernels/forces/gravity_field.hpp).

Usage: check_gravity_field.py GRAVITY_PROBE SOURCE_DIR

Reads data/gravity/GGM03S.txt itself (a plain whitespace parser, not relmc's), and evaluates the perturbing
acceleration of degrees 2..N in mpmath at 80 digits from the EXPLICIT (non-recursive) Legendre polynomials: by
Rodrigues' formula, d^m/dt^m P_n(t) = 1/(2^n n!) d^(n+m)/dt^(n+m) (t^2 - 1)^n, whose coefficients are exact integers
(alternating sums that cancel by up to ~1e40 at n = 70, hence the 80 digits). With t = sin(phi), u = cos(phi):
    Pbar_nm = N_nm u^m D^m P_n(t),                 N_nm = sqrt((2 - delta_m0) (2n+1) (n-m)! / (n+m)!),
    dPbar_nm/dphi = N_nm u^(m-1) (u^2 D^(m+1) P_n - m t D^m P_n),
    U = GM/r sum (R/r)^n Pbar_nm (C cos m lam + S sin m lam),  a = grad U in spherical components, then Cartesian.
Nothing of this is shared with relmc's kernel (normalized Cunningham recursion) or with the quad reference of
tests/kernels/forces/test_gravity_field.cpp (unnormalized three-term recursion).

Points: seeded random LEO positions (radii 6.5e6 .. 7.5e6 m, latitudes uniform in sin(phi)) plus the equator,
+-89.9 and +-89.999 degrees and r = R. Each is sent to gravity_probe (17 digits) with 20 x 20 and 70 x 70; a few also
with a separation of 1 m and 1 km for the differential (direct difference at 80 digits: exact for the purpose).

Tolerances, relative to the perturbation vector: 1e-13 for the acceleration (relmc rounds a partly cancelling sum of
up to 2600 terms: measured ~2e-15 here and in test_gravity_field's quad comparison; the margin covers the near-pole
points, where the sectoral terms underflow smoothly); 5e-14 for the differential, test_gravity_field's diff_tol.
"""

import math
import random
import subprocess
import sys

import mpmath as mp

mp.mp.dps = 80


def read_field(path):
    hdr, coef = {}, {}
    for line in open(path, encoding="ascii"):
        t = line.split()
        if not t or t[0].startswith("#"):
            continue
        if t[0] in ("name", "mu_m3ps2", "r_ref_m", "max_degree", "normalization", "tide_system"):
            hdr[t[0]] = t[1]
            continue
        coef[(int(t[0]), int(t[1]))] = (mp.mpf(t[2]), mp.mpf(t[3]))
    assert hdr["normalization"] == "fully_normalized"
    return mp.mpf(hdr["mu_m3ps2"]), mp.mpf(hdr["r_ref_m"]), coef


class Legendre:
    """Coefficients of D^m P_n (powers of t) for n <= N, m <= n + 1, from Rodrigues' formula, exact then rounded."""

    def __init__(self, N):
        self.c = {}
        for n in range(N + 1):
            den = 2**n * math.factorial(n)
            for m in range(n + 2):
                # (t^2 - 1)^n = sum_k C(n, k) (-1)^(n-k) t^(2k); its (n+m)-th derivative.
                terms = []
                for k in range(n + 1):
                    p = 2 * k - n - m
                    if p < 0:
                        continue
                    num = math.comb(n, k) * (-1) ** (n - k) * math.factorial(2 * k) // math.factorial(2 * k - n - m)
                    terms.append((p, mp.mpf(num) / den))
                self.c[(n, m)] = terms

    def d(self, n, m, tp):
        return mp.fsum(c * tp[p] for p, c in self.c[(n, m)])


def accel(mu, R, coef, leg, N, x, y, z):
    x, y, z = mp.mpf(x), mp.mpf(y), mp.mpf(z)
    rxy = mp.sqrt(x * x + y * y)
    r = mp.sqrt(x * x + y * y + z * z)
    t, u = z / r, rxy / r
    cl, sl = x / rxy, y / rxy
    lam = mp.atan2(y, x)
    tp = [t**k for k in range(N + 3)]
    gr = gphi = glam = mp.mpf(0)
    for n in range(2, N + 1):
        Rr = (R / r) ** n
        for m in range(n + 1):
            C, S = coef[(n, m)]
            Nnm = mp.sqrt((1 if m == 0 else 2) * (2 * n + 1) * mp.factorial(n - m) / mp.factorial(n + m))
            cm, sm = mp.cos(m * lam), mp.sin(m * lam)
            Dm, Dm1 = leg.d(n, m, tp), leg.d(n, m + 1, tp)
            um1 = u ** (m - 1) if m > 0 else None
            P = Nnm * u**m * Dm
            dP = Nnm * (u * Dm1 if m == 0 else um1 * (u * u * Dm1 - m * t * Dm))
            cs, sc = C * cm + S * sm, S * cm - C * sm
            gr += -(n + 1) * Rr * P * cs
            gphi += Rr * dP * cs
            if m > 0:
                glam += Rr * Nnm * um1 * Dm * m * sc
    k = mu / (r * r)
    gr, gphi, glam = gr * k, gphi * k, glam * k
    return [gr * u * cl - gphi * t * cl - glam * sl, gr * u * sl - gphi * t * sl + glam * cl, gr * t + gphi * u]


def rel(a, b):
    return float(mp.sqrt(sum((mp.mpf(p) - q) ** 2 for p, q in zip(a, b)) / sum(q * q for q in b)))


def points(R, count, rng):
    out = []
    fixed = [(7.0e6, 0.0, 0.3), (6.9e6, 89.9, 1.0), (6.9e6, -89.9, 4.0), (7.1e6, 89.999, 2.0), (7.1e6, -89.999, 5.5),
             (float(R), 23.0, -2.0)]
    for r, lat, lon in fixed:
        out.append((r, math.radians(lat), lon))
    while len(out) < count:
        out.append((rng.uniform(6.5e6, 7.5e6), math.asin(rng.uniform(-1.0, 1.0)), rng.uniform(-math.pi, math.pi)))
    return [(r * math.cos(la) * math.cos(lo), r * math.cos(la) * math.sin(lo), r * math.sin(la)) for r, la, lo in out]


def main():
    probe, src = sys.argv[1], sys.argv[2]
    path = src + "/data/gravity/GGM03S.txt"
    mu, R, coef = read_field(path)
    rng = random.Random(20261223)
    leg = Legendre(71)
    failures = 0
    for N, count in ((20, 24), (70, 10)):
        pts = points(R, count, rng)
        rhos = []
        for i in range(len(pts)):
            if i % 3 == 0:
                v = [rng.gauss(0, 1) for _ in range(3)]
                s = (1.0 if i % 2 == 0 else 1.0e3) / math.sqrt(sum(c * c for c in v))
                rhos.append([c * s for c in v])
            else:
                rhos.append(None)
        lines = []
        for p, rho in zip(pts, rhos):
            cols = list(p) + ([] if rho is None else list(rho))
            lines.append(" ".join(f"{c:.17g}" for c in cols))
        res = subprocess.run([probe, path, str(N), str(N)], input="\n".join(lines) + "\n", capture_output=True,
                             text=True, check=True)
        outs = [list(map(float, l.split())) for l in res.stdout.strip().splitlines()]
        assert len(outs) == len(pts), res.stderr
        worst_a = worst_d = 0.0
        for p, rho, o in zip(pts, rhos, outs):
            ref = accel(mu, R, coef, leg, N, *p)
            e = rel(o[:3], ref)
            worst_a = max(worst_a, e)
            if not e < 1e-13:
                failures += 1
                print(f"FAIL {N}x{N} acceleration at {p}: relative error {e:.3g}")
            if rho is not None:
                pd = [mp.mpf(a) + mp.mpf(b) for a, b in zip(p, rho)]
                refd = [a - b for a, b in zip(accel(mu, R, coef, leg, N, *pd), ref)]
                ed = rel(o[3:], refd)
                worst_d = max(worst_d, ed)
                if not ed < 5e-14:
                    failures += 1
                    print(f"FAIL {N}x{N} differential at {p} rho {rho}: relative error {ed:.3g}")
        print(f"{N} x {N}: {len(pts)} points, worst relative error acceleration {worst_a:.3g}, "
              f"differential {worst_d:.3g}")
    if failures:
        sys.exit(f"{failures} comparisons outside tolerance")
    print("gravity field: relmc agrees with the explicit-Legendre mpmath reference")


if __name__ == "__main__":
    main()
