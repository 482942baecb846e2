#!/usr/bin/python3
"""Check scripts/plot_study.py on a small result file made by relmc.

Usage: test_plot_study.py RELMC SOURCE_DIR   (exit status 0 when every check passes)

Runs a tiny study in a temporary directory (2 x 2 swept values, 2 draws each, 2 rules, 2 models, stored
trajectories; about a second), then checks:
  - plot_study.py exits 0, prints one path per PNG, and every path is a non-empty PNG file; the expected figures
    (error_vs_time, one sweep figure per swept parameter, drift, tracks) are all there;
  - the swept value it assigns to each sample (recovered from /study/text by the layout of docs/studies.md) agrees
    with what the engine did, seen through two stored values that depend on one swept parameter each: the
    sample's last grid time (/trajectories/<rule>/t) = orbits x 2 pi sqrt(a^3 / mu) with a = (R_E + hp) / (1 - e)
    depends on e only, and the hill_circle design's initial separation |rho_0| = rho sqrt(5) / 2 (x0 = rho / 2,
    z0 = rho) on rho_m only;
  - a file that is not HDF5, and an HDF5 file that is not a relmc result, give exit status 2 and one message.
"""
import math
import os
import subprocess
import sys
import tempfile

STUDY = """
[study]
name = "plot_check"
seed = 5
samples = 2

[chief]
hp_m = 600.0e3
e = [0.0, 0.05]
i_deg = 50.0
f_deg = {dist = "uniform", min = 0.0, max = 360.0}

[deputy]
rho_m = [100.0, 1000.0]

[initializations]
rules = ["zhang_circle", "hill_circle"]

[models]
list = ["cw", "yamanaka_ankersen"]

[truth]
forces = ["two_body"]

[time]
orbits = 2
points_per_orbit = 16

[output]
trajectories = 2          # every draw of each of the 4 sweep points: /trajectories/<rule>/t holds each sample's
trajectories_of = "all"   # own time grid
"""


def main(relmc, source):
    failures = []

    def check(cond, msg):
        if not cond:
            failures.append(msg)
            print("FAIL:", msg)

    script = os.path.join(source, "scripts", "plot_study.py")
    sys.path.insert(0, os.path.join(source, "scripts"))
    import h5py
    import numpy as np
    import plot_study

    with tempfile.TemporaryDirectory(prefix="relmc_plot_") as tmp:
        study = os.path.join(tmp, "plot_check.toml")
        result = os.path.join(tmp, "plot_check.h5")
        with open(study, "w") as f:
            f.write(STUDY)
        run = subprocess.run([relmc, "run", study, "--output", result, "--quiet", "--threads", "1"],
                             capture_output=True, text=True)
        check(run.returncode == 0, f"relmc run failed ({run.returncode}): {run.stderr.strip()}")
        if run.returncode != 0:
            return 1

        out = os.path.join(tmp, "png")
        p = subprocess.run([sys.executable, script, result, "--out", out, "--prefix", "pc"], capture_output=True,
                           text=True)
        check(p.returncode == 0, f"plot_study.py exit {p.returncode}: {p.stderr.strip()}")
        paths = p.stdout.split()
        expected = {f"pc_{k}.png" for k in ("error_vs_time", "sweep_e", "sweep_rho_m", "drift", "tracks")}
        check({os.path.basename(x) for x in paths} == expected, f"figures {sorted(paths)}, expected {expected}")
        for path in paths:
            ok = os.path.isfile(path) and os.path.getsize(path) > 1000
            if ok:
                with open(path, "rb") as f:
                    ok = f.read(8) == b"\x89PNG\r\n\x1a\n"
            check(ok, f"{path} is not a PNG file")

        # The sweep mapping against the engine's own columns.
        res = plot_study.Result(result)
        e, rho = res.sweep_value["e"], res.sweep_value["rho_m"]
        check(sorted(set(e)) == [0.0, 0.05] and sorted(set(rho)) == [100.0, 1000.0], "recovered sweep values")
        with h5py.File(result, "r") as f:
            mu = float(f["/constants/mu"][()])
            r_e = float(f["/constants/r_e"][()])
            truth = f["/results/hill_circle/truth/samples"][()]
            t_last = f["/trajectories/hill_circle/t"][:, -1]
        check(np.all(truth["status"] == 0), "hill_circle truth rows not all ok")
        idx = truth["sample_index"].astype(int)
        check(list(idx) == list(range(len(t_last))), "trajectories are not samples 0..N-1")
        a = (r_e + 600.0e3) / (1.0 - e[: len(t_last)])
        t_expect = 2 * 2 * math.pi * np.sqrt(a ** 3 / mu)
        # The grid ends at 2 two-body periods of the sample's chief: e = 0.05 gives a 5 % larger a, a 8 % longer
        # span, so a wrong mapping fails by 8 %; 1e-12 relative allows the engine's own rounding.
        err_t = np.max(np.abs(t_last / t_expect - 1))
        check(err_t < 1e-12, f"grid end does not follow the recovered e (max rel. error {err_t:.3g})")
        ratio = truth["separation0"] / rho[idx]
        # Hill circle: |rho_0| / rho = sqrt(1/4 + 1) exactly in exact arithmetic; 1e-12 covers rounding.
        err_r = np.max(np.abs(ratio / (math.sqrt(5) / 2) - 1))
        check(err_r < 1e-12, f"separation0 does not follow the recovered rho_m (max rel. error {err_r:.3g})")

        # Files that are not relmc results.
        text_file = os.path.join(tmp, "not.h5")
        with open(text_file, "w") as f:
            f.write("not an HDF5 file\n")
        other = os.path.join(tmp, "other.h5")
        with h5py.File(other, "w") as f:
            f["x"] = np.arange(3)
        for bad in (text_file, other, os.path.join(tmp, "missing.h5")):
            q = subprocess.run([sys.executable, script, bad, "--out", out], capture_output=True, text=True)
            msg = q.stderr.strip()
            check(q.returncode == 2 and msg.startswith("plot_study.py: ") and "\n" not in msg and q.stdout == "",
                  f"{os.path.basename(bad)}: exit {q.returncode}, stderr {msg!r}")

        print(f"test_plot_study: {len(paths)} figures; grid end rel. error {err_t:.2g}, "
              f"separation0 rel. error {err_r:.2g}")

    print(f"test_plot_study: {'ok' if not failures else str(len(failures)) + ' failures'}")
    return 0 if not failures else 1


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: test_plot_study.py RELMC SOURCE_DIR")
    sys.exit(main(sys.argv[1], sys.argv[2]))
