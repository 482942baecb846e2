#!/usr/bin/python3
"""Plain Python / SciPy baseline of relmc's numerical truth benchmark (bench/bench_truth.cpp).

Problem (the same as bench_truth.cpp): LEO two-body + J2 with the egm2008 constants of
kernels/include/relmc/kernels/core/constants.hpp, the Monte Carlo cloud of make_cloud() (chief elements and LVLH relative
states, rotating-frame rate), 2 orbits of the nominal chief with an output every 1/8 orbit.

Formulation (the same 12 variables per sample as relmc/engine/truth/truth.hpp): chief inertial state [r_C, v_C] and deputy
relative state [rho, rho_dot] = [r_D - r_C, v_D - v_C] on N axes, SI units. The deputy's two-body differential
acceleration uses Encke's form -mu / r_D^3 (rho - F(q) r_C) (forces.hpp), so it keeps its digits at 100 m next to
7000 km; its J2 differential is the plain difference a_J2(r_C + rho) - a_J2(r_C) (J2 is 1e-3 of the central term,
so the cancellation costs about eps x r / rho x 1e-3, ~2e-14 of the differential at 100 m). Each sample is one
scipy.integrate.solve_ivp(method="DOP853") call, outputs from DOP853's dense output (t_eval).

Error control. solve_ivp's test is |err_k| <= atol_k + rtol |y_k| per component. The scale of each component is set
like relmc's per-lane weights: rtol on the chief (|r_C|, |v_C| as atol scale), and for the relative state
atol = rtol x |rho_0| on positions and rtol x (|rho_dot_0| + n |rho_0|) on velocities, so the relative state is
controlled relative to the separation, not to the orbit radius (one scalar atol for a cloud of 100 m .. 10 km
separations would be too loose for the first or needlessly tight for the last).

Accuracy. Every benchmarked sample is integrated again at rtol = 1e-13 (the reference); the report gives the largest
relative separation error |rho - rho_ref| / |rho_ref| over samples at the final time and over all output times.

With --relmc PATH, the first few samples are also propagated by `relmc propagate --model truth` (its defaults, the
DOP853 at accuracy 1e-9, as in bench_truth) and compared with the same reference: both integrators are then measured
against one yardstick.

Usage:  truth_scipy.py OUTPUT.json [--samples N] [--rtol R] [--relmc build/relmc]
Writes a JSON with sample_orbits/s (wall clock of the timed integrations only; sample_orbits/s_cpu on process CPU
time, the robust figure on a shared machine), samples, orbits, tolerances, the measured accuracy, machine and versions.
"""

import argparse
import datetime
import json
import math
import os
import platform
import subprocess
import sys
import time

import numpy as np
import scipy
from scipy.integrate import solve_ivp

# egm2008 (constants.hpp)
MU = 3.986004415e14  # [m^3/s^2]
R_E = 6378136.3  # [m]
J2 = 1.08262668e-3  # [-]
K_J2 = -1.5 * J2 * MU * R_E * R_E  # [m^5/s^2]
DEG = math.pi / 180.0
TWO_PI = 2.0 * math.pi
ORBITS = 2.0
A0 = 6.978e6  # [m] nominal chief semi-major axis of make_cloud


def cartesian_from_elements(a, e, i, raan, argp, f):
    """Inertial position and velocity of a two-body orbit (elements.cpp cartesian_from_elements)."""
    p = a * (1.0 - e * e)
    r = p / (1.0 + e * math.cos(f))
    vk = math.sqrt(MU / p)
    u = argp + f
    cu, su = math.cos(u), math.sin(u)
    cO, sO = math.cos(raan), math.sin(raan)
    ci, si = math.cos(i), math.sin(i)
    ir = np.array([cO * cu - sO * su * ci, sO * cu + cO * su * ci, su * si])
    it = np.array([-cO * su - sO * cu * ci, -sO * su + cO * cu * ci, cu * si])
    vr = vk * e * math.sin(f)
    vt = vk * (1.0 + e * math.cos(f))
    return r * ir, vr * ir + vt * it


def lvlh_dcm(r, v):
    """dcm_HN (rows: radial, along-track, normal) and the two-body frame rate |h| / r^2 (lvlh.hpp)."""
    h = np.cross(r, v)
    x = r / np.linalg.norm(r)
    z = h / np.linalg.norm(h)
    y = np.cross(z, x)
    return np.array([x, y, z]), np.linalg.norm(h) / np.dot(r, r)


def make_cloud(n):
    """Initial 12-variable states of bench_truth.cpp's make_cloud(n) and its output times."""
    y0, inputs = [], []
    for k in range(n):
        u = k / n
        s1, s2 = math.sin(12.9898 * k), math.cos(78.233 * k)
        a, e, inc = A0 + 1.0e4 * s1, 0.001 * (1.0 + s2), (51.6 + 0.5 * s2) * DEG
        raan, argp, f = 0.3 * u, 1.0 + s1, TWO_PI * u
        sep = 100.0 * 100.0**u  # 100 m .. 10 km
        nn = math.sqrt(MU / a**3)
        rel_H = np.array([0.5 * sep * s1, sep, 0.5 * sep * s2])
        vrel_H = np.array([0.5 * nn * sep * s2, -nn * sep * s1, nn * sep * s1])
        r_C, v_C = cartesian_from_elements(a, e, inc, raan, argp, f)
        dcm_HN, w = lvlh_dcm(r_C, v_C)
        # rotating-frame rate -> inertial difference on H axes: w_H = v_H + omega x r_H, omega = (0, 0, w)
        winert_H = vrel_H + np.cross([0.0, 0.0, w], rel_H)
        y0.append(np.concatenate([r_C, v_C, dcm_HN.T @ rel_H, dcm_HN.T @ winert_H]))
        inputs.append(((a, e, inc, raan, argp, f), np.concatenate([rel_H, vrel_H])))
    period = TWO_PI / math.sqrt(MU / A0**3)
    outputs = int(8 * ORBITS)
    t = np.array([ORBITS * period * k / outputs for k in range(outputs + 1)])
    return y0, t, inputs


def rhs(_t, y):
    """Chief acceleration (two-body + J2) and Encke differential acceleration of the deputy."""
    x, yy, z, vx, vy, vz, px, py, pz, qx, qy, qz = y
    rc2 = x * x + yy * yy + z * z
    rc = math.sqrt(rc2)
    rc3 = rc2 * rc
    # chief: two-body + J2
    wc = z * z / rc2
    pc = K_J2 / (rc3 * rc2)
    f1c = 1.0 - 5.0 * wc
    acx = -MU * x / rc3 + pc * x * f1c
    acy = -MU * yy / rc3 + pc * yy * f1c
    acz = -MU * z / rc3 + pc * z * (3.0 - 5.0 * wc)
    # deputy minus chief: two-body in Encke's form
    q = (px * (2.0 * x + px) + py * (2.0 * yy + py) + pz * (2.0 * z + pz)) / rc2
    s = (1.0 + q) ** 1.5
    fq = q * (3.0 + 3.0 * q + q * q) / (1.0 + s)
    rd3 = rc3 * s
    k = -MU / rd3
    dax = k * (px - fq * x)
    day = k * (py - fq * yy)
    daz = k * (pz - fq * z)
    # J2: plain difference
    dx, dy, dz = x + px, yy + py, z + pz
    rd2 = dx * dx + dy * dy + dz * dz
    wd = dz * dz / rd2
    pd = K_J2 / (rd3 * rd2)
    f1d = 1.0 - 5.0 * wd
    dax += pd * dx * f1d - pc * x * f1c
    day += pd * dy * f1d - pc * yy * f1c
    daz += pd * dz * (3.0 - 5.0 * wd) - pc * z * (3.0 - 5.0 * wc)
    return [vx, vy, vz, acx, acy, acz, qx, qy, qz, dax, day, daz]


def scales(y0):
    """Per-component magnitudes (relmc's per-lane weights, truth.hpp): |r_C|, |v_C|, |rho|, |rho_dot| + n |rho|."""
    rc, vc = np.linalg.norm(y0[0:3]), np.linalg.norm(y0[3:6])
    rho, rhod = np.linalg.norm(y0[6:9]), np.linalg.norm(y0[9:12])
    n = vc / rc
    return np.repeat([rc, vc, rho, rhod + n * rho], 3)


def integrate(y0, t, rtol, full=False):
    """One sample: relative positions rho(t) on N axes at the output times (3 x m), and the solver's rhs count
    (with full: the whole 12 x m state instead of rho)."""
    atol = rtol * scales(y0)
    sol = solve_ivp(rhs, (t[0], t[-1]), y0, method="DOP853", t_eval=t, rtol=rtol, atol=atol)
    if not sol.success:
        raise RuntimeError(f"solve_ivp failed: {sol.message}")
    return (sol.y if full else sol.y[6:9]), sol.nfev


def relmc_check(relmc, inputs, t, ref_rtol, y0s):
    """relmc's own truth (`relmc propagate --model truth`, its defaults: RKN 8(6) at accuracy 1e-9, as in bench_truth)
    for the given samples against this script's reference: max relative separation error at the final time."""
    worst = 0.0
    for (el, rel), y0 in zip(inputs, y0s):
        a, e, inc, raan, argp, f = el
        chief = (f"a_m={a!r},e={e!r},i_deg={inc / DEG!r},raan_deg={raan / DEG!r},argp_deg={argp / DEG!r},"
                 f"f_deg={f / DEG!r}")
        # The deputy's velocity as the inertial difference on LVLH axes, exactly this script's initial state: a
        # rotating-frame rate would be read by relmc with the frame's true rate (its roll under J2, lvlh.hpp),
        # not the two-body rate make_cloud converts with, and start relmc from another state.
        dcm_HN, _ = lvlh_dcm(y0[0:3], y0[3:6])
        v_w_H = dcm_HN @ y0[9:12]
        deputy = ",".join(f"{k}={v!r}" for k, v in zip(["x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps"],
                                                       [*rel[:3], *v_w_H]))
        cmd = [relmc, "propagate", "--model", "truth", "--forces", "two_body,j2", "--chief", chief,
               "--deputy", deputy, "--velocity", "inertial", "--t_s", f"0,{t[-1]!r}", "--json"]
        out = json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)
        rho_H = np.array(out["states"][-1]["position_m"])
        ref = integrate(y0, t, ref_rtol, full=True)[0][:, -1]
        dcm_HN, _ = lvlh_dcm(ref[0:3], ref[3:6])
        ref_H = dcm_HN @ ref[6:9]
        worst = max(worst, float(np.linalg.norm(rho_H - ref_H) / np.linalg.norm(ref_H)))
    return worst


def machine():
    model, cores = "unknown", os.cpu_count()
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"cpu_model": model, "cores": cores, "affinity_cores": len(os.sched_getaffinity(0))}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("output", help="JSON result file")
    ap.add_argument("--samples", type=int, default=128, help="Monte Carlo samples (make_cloud(n))")
    ap.add_argument("--rtol", type=float, default=3e-12, help="DOP853 relative tolerance (atol scaled, see doc)")
    ap.add_argument("--ref-rtol", type=float, default=1e-13, help="tolerance of the accuracy reference")
    ap.add_argument("--relmc", help="relmc executable: also measure relmc's truth against the reference")
    ap.add_argument("--relmc-samples", type=int, default=8, help="samples of the relmc check (the first ones)")
    args = ap.parse_args()

    y0s, t, inputs = make_cloud(args.samples)
    start, start_cpu = time.perf_counter(), time.process_time()
    runs = [integrate(y0, t, args.rtol) for y0 in y0s]
    seconds, cpu_seconds = time.perf_counter() - start, time.process_time() - start_cpu
    ref_runs = [integrate(y0, t, args.ref_rtol) for y0 in y0s]
    refs = [r[0] for r in ref_runs]

    err_final, err_all = 0.0, 0.0
    for (rho, _), ref in zip(runs, refs):
        e = np.linalg.norm(rho - ref, axis=0) / np.linalg.norm(ref, axis=0)
        err_final = max(err_final, float(e[-1]))
        err_all = max(err_all, float(e.max()))
    nfev = sum(r[1] for r in runs)
    k = min(args.relmc_samples, args.samples)
    relmc_err = relmc_check(args.relmc, inputs[:k], t, args.ref_rtol, y0s[:k]) if args.relmc else None
    result = {
        "name": "truth_scipy_dop853",
        "problem": "bench_truth.cpp make_cloud: LEO two-body + J2 (egm2008), Encke 12-variable state, "
        "2 orbits, output every 1/8 orbit",
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "samples": args.samples,
        "orbits": ORBITS,
        "seconds": seconds,
        "sample_orbits/s": args.samples * ORBITS / seconds,
        "cpu_seconds": cpu_seconds,
        "sample_orbits/s_cpu": args.samples * ORBITS / cpu_seconds,
        "rhs_evals_per_orbit": nfev / args.samples / ORBITS,
        "method": "DOP853",
        "rtol": args.rtol,
        "atol": "rtol x per-sample scale: |r_C|, |v_C|, |rho_0|, |rho_dot_0| + n |rho_0|",
        "reference_rtol": args.ref_rtol,
        "reference_rhs_evals_per_orbit": sum(r[1] for r in ref_runs) / args.samples / ORBITS,
        "max_rel_sep_error_final": err_final,
        "max_rel_sep_error_all_outputs": err_all,
        "relmc_truth_max_rel_sep_error_final": relmc_err,
        "relmc_truth_check_samples": k if args.relmc else 0,
        "threads": 1,
        "machine": machine(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
    }
    with open(args.output, "w") as fh:
        json.dump(result, fh, indent=2)
        fh.write("\n")
    print(
        f"truth_scipy: {args.samples} samples x {ORBITS:g} orbits in {seconds:.2f} s = "
        f"{result['sample_orbits/s']:.3g} sample-orbits/s ({result['sample_orbits/s_cpu']:.3g} on CPU time); "
        f"rtol {args.rtol:g}; max rel. separation error "
        f"{err_final:.2e} (final), {err_all:.2e} (all outputs) vs rtol {args.ref_rtol:g}"
    )
    if relmc_err is not None:
        print(f"truth_scipy: relmc truth (rtol 1e-13) vs the same reference, {k} samples: {relmc_err:.2e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
