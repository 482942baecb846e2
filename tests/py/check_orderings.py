#!/usr/bin/env python3
"""Paper orderings on the drift columns of /results/<rule>/truth/samples (docs/targets.md section 1).

Usage: check_orderings.py zhang RESULT.h5      (tests/data/studies/e2e/zhang2002_fig3_short.toml)
       check_orderings.py hou STUDY.toml RESULT.h5   (tests/data/studies/e2e/hou2012_rules_short.toml)

zhang (Zhang et al. 2002, Example 1 / Fig. 3; R0 = 7500 km, track radius 10, 150, 1000 km, two-body truth):
  - the zhang_circle design is periodic: |along_track_rate| <= 1e-8 rho per revolution (its a_D = a_C exactly, so
    the drift is integrator noise: rtol 1e-12 over a few orbits gives ~1e-10 rho);
  - the hill_circle design drifts: |along_track_rate| >= 1e-3 rho per revolution, >= 1e4 times the Zhang design's;
  - the Hill drift grows with the radius, and as a second-order effect ~ rho^2: the 150 km / 10 km drift ratio is
    within [150, 300] of (150/10)^2 = 225 (Hill's linear design leaves a semi-major-axis error O(rho^2 / R0)).
hou (Hou et al. 2012 sec. 3, Figs 1-7; J2 truth; drift rates per revolution, Hou eqs 34-35):
  - the rules reproduce the printed velocities (eq. 28: 0.9664 / -0.4864 m/s, eq. 30: 0.9660 / -0.4864 m/s);
  - truth vs first-order theory: each rule's measured rates of Delta Omega, Delta(M + omega), Delta M agree with the
    first-order J2 mean rates (Hou eqs 14-16, mean a from the osculating one by Hou eq. 17) of its stored initial
    state, computed here independently (own element conversion), to 1e-9 rad/rev + 1 %: this ties the truth and the
    drift metric to the theory the rules are built on (the differences seen with a correct truth are <= 5e-10);
  - paper ordering (docs/targets.md section 1) for Delta(M + omega): |j2_rule2_nl| < |j2_rule1_nl| < |j2_rule1| < |lawden_periodic|;
  - Delta Omega: every J2 rule's |rate| <= 1e-2 of Lawden's (all four impose Delta Omega-dot = 0, eq. 28);
  - Delta M: |j2_rule2_nl| <= 1/30 of every other rule's (only rule 2 imposes Delta M-dot = 0, eqs 31-32; Hou
    Figs 5 and 7; the others are >= 7e-8 rad/rev, rule 2 + compensation at the theory's ~3e-10 floor).
Prints every number; exit 0 when every check passes.
"""
import sys
import tomllib

import h5py
import numpy as np
from orbit_elements import cartesian_from_elements

failures = []


def check(cond, msg):
    print(("ok   " if cond else "FAIL ") + msg)
    if not cond:
        failures.append(msg)


def truth_rows(path):
    with h5py.File(path, "r") as f:
        rules = list(f.attrs["rules"])  # variable-length UTF-8: str
        return {r: f[f"/results/{r}/truth/samples"][()] for r in rules}


def zhang(path):
    rows = truth_rows(path)
    z, h = rows["zhang_circle"], rows["hill_circle"]
    check(len(z) == 3 and (z["status"] == 0).all() and (h["status"] == 0).all(), "3 samples per design, status ok")
    rho = h["separation0"] / np.sqrt(1.25)  # hill_circle starts at (rho/2, 0, rho): |rho_0| = rho sqrt(5)/2
    check(np.allclose(rho, [10e3, 150e3, 1000e3], rtol=1e-12), f"track radii {rho}")
    for k in range(3):
        rz, rh = z["along_track_rate"][k], h["along_track_rate"][k]
        print(f"     rho = {rho[k] / 1e3:6.0f} km: along-track drift zhang_circle {rz:+.3e} m/rev, "
              f"hill_circle {rh:+.3e} m/rev ({abs(rh) / rho[k]:.2e} rho)")
        check(abs(rz) <= 1e-8 * rho[k], f"rho {rho[k] / 1e3:.0f} km: zhang_circle |drift| {abs(rz):.2e} <= 1e-8 rho")
        check(abs(rh) >= 1e-3 * rho[k], f"rho {rho[k] / 1e3:.0f} km: hill_circle |drift| {abs(rh):.2e} >= 1e-3 rho")
        check(abs(rh) >= 1e4 * abs(rz), f"rho {rho[k] / 1e3:.0f} km: Hill drift >= 1e4 x Zhang drift")
    a = np.abs(h["along_track_rate"])
    check(a[0] < a[1] < a[2], f"Hill drift grows with the radius: {a[0]:.3e} < {a[1]:.3e} < {a[2]:.3e} m/rev")
    ratio = a[1] / a[0]
    check(150 <= ratio <= 300, f"Hill drift ratio 150 km / 10 km = {ratio:.1f} (second order: 225)")


# ---- independent first-order J2 mean rates (Hou eqs 14-17), SI units ----------------------------------------

def mean_rates(r, v, mu, re, j2):
    """Omega-dot, omega-dot, M-dot [rad/s] to first order in J2 from the osculating state (Hou eqs 14-16, with
    a-bar = a - a_s, a_s of eq. 17 evaluated with osculating elements: O(J2^2) error)."""
    h = np.cross(r, v)
    rn, hn = np.linalg.norm(r), np.linalg.norm(h)
    a = 1.0 / (2.0 / rn - v @ v / mu)
    ev = np.cross(v, h) / mu - r / rn
    e = np.linalg.norm(ev)
    i = np.arccos(h[2] / hn)
    node = np.cross([0.0, 0.0, 1.0], h)
    u = np.arctan2((np.cross(node, r) @ h) / hn, node @ r)  # argument of latitude
    eta = np.sqrt(1 - e * e)
    s2 = np.sin(i) ** 2
    a_s = j2 * re ** 2 / a * ((1 - 1.5 * s2) * ((a / rn) ** 3 - eta ** -3) + 1.5 * s2 * (a / rn) ** 3 * np.cos(2 * u))
    ab = a - a_s
    n = np.sqrt(mu / ab ** 3)
    k = 1.5 * j2 * (re / (ab * (1 - e * e))) ** 2 * n
    return -k * np.cos(i), k * (2 - 2.5 * s2), n + k * eta * (1 - 1.5 * s2), n


def hou(study_path, path):
    st = tomllib.loads(open(study_path, encoding="utf-8").read())
    with h5py.File(path, "r") as f:
        mu, re, j2 = (float(f[f"/constants/{k}"][()]) for k in ("mu", "r_e", "j2"))
    ch = st["chief"]
    rc, vc = cartesian_from_elements(ch["a_m"], ch["e"], *(np.radians(ch[k]) for k in ("i_deg", "raan_deg", "argp_deg", "f_deg")),
                       mu)
    xh = rc / np.linalg.norm(rc)
    zh = np.cross(rc, vc) / np.linalg.norm(np.cross(rc, vc))
    C = np.array([xh, np.cross(zh, xh), zh])  # rows: LVLH axes on N
    Oc, wc, Mc, nc = mean_rates(rc, vc, mu, re, j2)
    T = 2 * np.pi / nc

    rows = truth_rows(path)
    order = ["lawden_periodic", "j2_rule1", "j2_rule1_nl", "j2_rule2", "j2_rule2_nl"]
    check(list(rows) == order, f"rules {list(rows)}")
    rate = {}
    print(f"     {'rule':16s} {'vx0_w':>9s} {'vy0_w':>9s} {'vz0_w':>9s} | measured [rad/rev]: "
          f"{'dOmega':>10s} {'d(M+w)':>10s} {'dM':>10s} | first-order theory: {'dOmega':>10s} {'d(M+w)':>10s} "
          f"{'dM':>10s} | along [m/rev]")
    for rule in order:
        t = rows[rule][0]
        check(t["status"] == 0, f"{rule}: truth status ok")
        rho = np.array([t["x0"], t["y0"], t["z0"]])
        dv = np.array([t["vx0_w"], t["vy0_w"], t["vz0_w"]])  # inertial difference on LVLH axes
        Od, wd, Md, _ = mean_rates(rc + C.T @ rho, vc + C.T @ dv, mu, re, j2)
        theory = np.array([Od - Oc, (Md + wd) - (Mc + wc), Md - Mc]) * T
        meas = np.array([t["d_raan_rate"], t["d_arglat_rate"], t["d_mean_anomaly_rate"]])
        rate[rule] = meas
        print(f"     {rule:16s} {dv[0]:9.6f} {dv[1]:9.6f} {dv[2]:9.6f} | {meas[0]:+10.3e} {meas[1]:+10.3e} "
              f"{meas[2]:+10.3e} | {theory[0]:+10.3e} {theory[1]:+10.3e} {theory[2]:+10.3e} | "
              f"{t['along_track_rate']:+.3f}")
        for name, m, th in zip(("dOmega", "d(M+w)", "dM"), meas, theory):
            check(abs(m - th) <= 1e-9 + 1e-2 * abs(th),
                  f"{rule}: measured {name} rate {m:+.3e} vs first-order theory {th:+.3e} rad/rev")
    # Hou's printed velocities (4 decimals).
    for rule, (vx, vy) in {"j2_rule1": (0.9664, -0.4864), "j2_rule1_nl": (0.9660, -0.4864)}.items():
        t = rows[rule][0]
        check(abs(t["vx0_w"] - vx) < 1e-4 and abs(t["vy0_w"] - vy) < 1e-4,
              f"{rule}: velocities {t['vx0_w']:.4f}, {t['vy0_w']:.4f} m/s = Hou's {vx}, {vy}")

    a = {r: np.abs(v) for r, v in rate.items()}
    c = [a[r][1] for r in ("j2_rule2_nl", "j2_rule1_nl", "j2_rule1", "lawden_periodic")]
    check(c[0] < c[1] < c[2] < c[3], "paper ordering (docs/targets.md section 1) |d(M+w) rate|: rule2_nl < rule1_nl < rule1 < Lawden: "
          + " < ".join(f"{x:.3e}" for x in c))
    for r in order[1:]:
        check(a[r][0] <= 1e-2 * a["lawden_periodic"][0],
              f"|dOmega rate| {r} {a[r][0]:.3e} <= 1e-2 x Lawden {a['lawden_periodic'][0]:.3e}")
    for r in order[:-1]:
        check(a["j2_rule2_nl"][2] <= a[r][2] / 30,
              f"|dM rate| rule2_nl {a['j2_rule2_nl'][2]:.3e} <= 1/30 x {r} {a[r][2]:.3e}")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "zhang":
        zhang(sys.argv[2])
    elif len(sys.argv) == 4 and sys.argv[1] == "hou":
        hou(sys.argv[2], sys.argv[3])
    else:
        sys.exit(__doc__)
    print(f"check_orderings {sys.argv[1]}: {'ok' if not failures else str(len(failures)) + ' failures'}")
    sys.exit(1 if failures else 0)
