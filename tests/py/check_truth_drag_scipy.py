"""relmc's truth under two-body + J2 + exponential drag against SciPy, from nothing relmc computed.

Usage: check_truth_drag_scipy.py RELMC

Both spacecraft are integrated here in inertial coordinates with scipy's DOP853 (rtol 1e-13) under the textbook
forces written out independently of relmc: -mu r / r^3, the J2 gradient, and drag -1/2 B rho |w| w with the
co-rotating atmosphere w = v - omega_E x r, rho = rho0 exp(-(h - h0) / H), h = |r| - R (1 - f (z / |r|)^2)
(atmosphere.hpp's altitude). The chief is at 400 km (drag ~1e-6 m/s^2), the deputy 1 km along-track with a
ballistic coefficient 10 % larger, so differential drag drives the relative motion: over one day it moves the deputy
by ~2.5 km. Every integrator of relmc propagate --model truth must give the same LVLH positions within 1e-8 of the
initial separation (SciPy's solution moves by 1e-6 m when its rtol goes from 1e-13 to 3e-14, 1e-9 of the 1 km;
relmc's own target is 1e-9 of the separation, and its DOP853 and CVODE agree with SciPy to 4e-11 of it here). A sign or factor error in drag moves the result by metres; a wrong relative wind (no co-rotation) by
~6 % of the drag drift (omega_E r / v): both far outside the tolerance. The same check without drag shows the drag
is really on (the positions must differ by > 100 m).
"""

import json
import pathlib
import subprocess
import sys

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from orbit_elements import cartesian_from_elements  # noqa: E402

relmc = sys.argv[1]
MU, RE, J2 = 3.986004415e14, 6378136.3, 1.08262668e-3  # egm2008 preset (constants.hpp)
OMEGA_E = 2.0 * np.pi * 1.00273781191135448 / 86400.0  # IERS 2010 eq. 5.15 rate (epoch.hpp)
R_REF, FLAT = 6378137.0, 1.0 / 298.257223563  # WGS-84 (atmosphere.hpp defaults)
RHO0, H0, SCALE = 3.725e-12, 400.0e3, 58.515e3  # exponential defaults (atmosphere.hpp, Vallado Table 8-4)
B_C, B_D = 0.022, 0.0242  # C_D A / m of chief and deputy [m^2/kg]
A_M, E, I_DEG = RE + 400.0e3, 0.001, 51.6
T = [0.0, 3000.0, 20000.0, 86400.0]


def lvlh(r, v):
    x = r / np.linalg.norm(r)
    h = np.cross(r, v)
    z = h / np.linalg.norm(h)
    return np.array([x, np.cross(z, x), z])


def accel(r, v, b, drag):
    rn = np.linalg.norm(r)
    a = -MU * r / rn**3
    w = r[2] ** 2 / rn**2
    k = -1.5 * J2 * MU * RE**2 / rn**5
    a = a + k * np.array([r[0] * (1 - 5 * w), r[1] * (1 - 5 * w), r[2] * (3 - 5 * w)])
    if drag:
        h = rn - R_REF * (1 - FLAT * (r[2] / rn) ** 2)
        rho = RHO0 * np.exp(-(h - H0) / SCALE)
        wind = v - np.cross([0.0, 0.0, OMEGA_E], r)
        a = a - 0.5 * b * rho * np.linalg.norm(wind) * wind
    return a


def reference(drag):
    rc, vc = cartesian_from_elements(A_M, E, np.radians(I_DEG), 0.0, 0.0, 0.0, MU)
    C = lvlh(rc, vc)
    rd, vd = rc + C.T @ np.array([0.0, 1000.0, 0.0]), vc.copy()  # inertial velocity difference 0 (--velocity inertial)

    def rhs(_, y):
        return np.concatenate([y[3:6], accel(y[0:3], y[3:6], B_C, drag), y[9:12], accel(y[6:9], y[9:12], B_D, drag)])

    sol = solve_ivp(rhs, (0, T[-1]), np.concatenate([rc, vc, rd, vd]), method="DOP853", rtol=1e-13, atol=1e-9,
                    t_eval=T)
    assert sol.success, sol.message
    out = []
    for k in range(len(T)):
        y = sol.y[:, k]
        out.append(lvlh(y[0:3], y[3:6]) @ (y[6:9] - y[0:3]))
    return np.array(out)


def relmc_truth(drag, integrator="rkn86"):
    forces = "two_body,j2,drag" if drag else "two_body,j2"
    cmd = [relmc, "propagate", "--model", "truth", "--integrator", integrator, "--forces", forces,
           "--force-option", "drag.density=exponential",
           "--chief", f"a_m={A_M!r},e={E},i_deg={I_DEG}", "--velocity", "inertial",
           "--deputy", "x_m=0,y_m=1000,z_m=0,vx_mps=0,vy_mps=0,vz_mps=0",
           "--cd_area_over_mass", f"{B_C},{B_D}", "--t_s", ",".join(f"{t:g}" for t in T), "--json"]
    if not drag:
        cmd = [c for c in cmd if c not in ("--force-option", "drag.density=exponential")]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return np.array([s["position_m"] for s in json.loads(out)["states"]])


ref = reference(True)
sep0 = np.linalg.norm(ref[0])
worst = {}
for integrator in ("rkn86", "dop853", "cvode"):
    got = relmc_truth(True, integrator)
    err = np.linalg.norm(got - ref, axis=1) / sep0
    print(f"{integrator}: t [s]   relmc y [m]        scipy y [m]        |diff| / initial separation")
    for k, t in enumerate(T):
        print(f"  {t:8.0f} {got[k, 1]:18.9f} {ref[k, 1]:18.9f} {err[k]:12.3e}")
    worst[integrator] = err.max()
bad = {k: v for k, v in worst.items() if not v < 1e-8}
assert not bad, f"relmc's drag truth differs from SciPy's by more than 1e-8 of the separation: {bad}"
no_drag = relmc_truth(False)
shift = np.linalg.norm(no_drag[-1] - got[-1])
print(f"drag moves the deputy by {shift:.1f} m over the day")
assert shift > 100.0, f"drag seems off: it moves the deputy by only {shift} m"
print("truth drag vs scipy: ok")
