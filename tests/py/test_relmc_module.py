"""The relmc Python module (python/, docs/python.md) against the relmc command on the same inputs.

Run by ctest (py_module) as `python3 -m pytest tests/py/test_relmc_module.py` with PYTHONPATH holding the built
package and RELMC the command. Reference values: the command's own output (`relmc propagate --json`, `relmc init
--json` print each number in its shortest round-trip form, so float() gives back the exact double; `relmc run` writes
a file compared dataset by dataset with tests/py/compare_results.py). The command computes a single case through its
scalar path (predict() one time at a time, truth_propagate() one lane alone), the module through the batch path
(case_batch.hpp: blocks of lanes, multi-time kernels, truth batches of 16 lanes on several threads), so equality is
the claim that a lane's bits do not depend on its batch, its position or the entry point (models.hpp, truth.hpp).
Tolerance: none (bit equality), except where stated.
"""

import json
import os
import signal
import subprocess
import sys
import threading
import time
import types

import numpy as np
import pytest

import relmc

RELMC = os.environ.get("RELMC", "relmc")
SOURCE = os.environ.get("RELMC_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "tests", "py"))

CHIEF = {"a_m": 7.5e6, "e": 0.1, "i_deg": 51.6, "raan_deg": 20.0, "argp_deg": 30.0, "f_deg": 40.0}
KEYS = ("x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps")


def cli(*args):
    r = subprocess.run([RELMC, *args], capture_output=True, text=True)
    return r


def cli_json(*args):
    r = cli(*args, "--json")
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def chief_text(c):
    return ",".join(f"{k}={v!r}" for k, v in c.items())


def deputy_text(d):
    return ",".join(f"{k}={float(v)!r}" for k, v in zip(KEYS, d))


def deputies(n, seed=1):
    rng = np.random.default_rng(seed)
    d = np.empty((n, 6))
    d[:, :3] = rng.uniform(-1000, 1000, (n, 3))
    d[:, 3:] = rng.normal(0, 0.1, (n, 3))
    return d


def cli_states(model, chief, dep, times, extra=(), velocity="rotating"):
    j = cli_json("propagate", "--model", model, "--chief", chief_text(chief), "--deputy", deputy_text(dep),
                 "--t_s", ",".join(repr(float(t)) for t in times), "--velocity", velocity, *extra)
    pos = np.array([s["position_m"] for s in j["states"]])
    return (np.hstack([pos, np.array([s["velocity_rotating_mps"] for s in j["states"]])]),
            np.hstack([pos, np.array([s["velocity_inertial_mps"] for s in j["states"]])]))


def test_version():
    assert relmc.__version__ and isinstance(relmc.__version__, str)
    assert cli("--version").stdout.startswith(relmc.__version__)


@pytest.mark.parametrize("model,options,extra", [
    ("yamanaka_ankersen", None, ()),
    ("zhang_exact", None, ()),
    ("koenig_j2", {"mean_map": False}, ("--option", "mean_map=false")),
])
def test_propagate_equals_cli(model, options, extra):
    # 37 deputies: two blocks of the batch path and a partial one, lanes at every position of a 16-lane vector.
    d = deputies(37)
    t = np.array([0.0, 600.0, 3000.0, 6000.0, 86400.0])
    rot, st = relmc.propagate(model, CHIEF, d, t, options=options, threads=2)
    ine, _ = relmc.propagate(model, CHIEF, d, t, options=options, velocity="inertial", threads=2)
    mixed, _ = relmc.propagate(model, CHIEF, d, t, options=options, output_velocity="inertial", threads=1)
    assert rot.shape == (37, 5, 6) and st.shape == (37,) and st.dtype == np.uint8 and (st == 0).all()
    buf = np.full((37, 5, 6), np.nan)
    again, _ = relmc.propagate(model, CHIEF, d, t, options=options, threads=2, out=buf)
    assert np.shares_memory(again, buf)
    np.testing.assert_array_equal(buf, rot)
    for i in (0, 1, 15, 16, 17, 31, 36):
        r_cli, w_cli = cli_states(model, CHIEF, d[i], t, extra)
        np.testing.assert_array_equal(rot[i], r_cli)
        np.testing.assert_array_equal(mixed[i], w_cli)
        np.testing.assert_array_equal(ine[i], cli_states(model, CHIEF, d[i], t, extra, velocity="inertial")[1])


def test_drag_model_equals_cli():
    # koenig_j2_drag reads per-lane inputs (its drag derivatives, from the forces and coefficients) besides the state
    chief = dict(CHIEF, a_m=6.9e6, e=0.01)
    d = deputies(18, seed=6)
    t = np.array([0.0, 3000.0, 6000.0])
    kw = {"forces": "two_body,j2,drag", "force_options": {"drag.density": "exponential"},
          "spacecraft": {"cd_area_over_mass": (0.01, 0.02)}}
    extra = ("--forces", "two_body,j2,drag", "--force-option", "drag.density=exponential", "--cd_area_over_mass",
             "0.01,0.02")
    rot, st = relmc.propagate("koenig_j2_drag", chief, d, t, threads=2, **kw)
    ine, _ = relmc.propagate("koenig_j2_drag", chief, d, t, output_velocity="inertial", threads=2, **kw)
    assert (st == 0).all()
    for i in (0, 16, 17):
        r_cli, w_cli = cli_states("koenig_j2_drag", chief, d[i], t, extra)
        np.testing.assert_array_equal(rot[i], r_cli)
        np.testing.assert_array_equal(ine[i], w_cli)


@pytest.mark.parametrize("options,extra", [
    ({"derivatives": "given", "da_dot": -2e-8, "dey_dot": 1e-9},
     ("--option", "derivatives=given,da_dot=-2e-08,dey_dot=1e-09")),
    ({"derivatives": "zero", "mean_map": False}, ("--option", "derivatives=zero,mean_map=false")),
])
def test_choice_options_by_name_equal_cli(options, extra):
    # A choice option by its value's name, as --option takes it (model_option::choices); under derivatives = given or
    # zero the model reads no per-lane inputs (the case of an empty lane-input array, which once read past its end).
    chief = dict(CHIEF, a_m=6.9e6, e=0.01)
    d = deputies(17, seed=7)
    t = np.array([0.0, 3000.0, 6000.0])
    rot, st = relmc.propagate("koenig_j2_drag", chief, d, t, options=options, forces="two_body,j2", threads=2)
    assert (st == 0).all()
    for i in (0, 16):
        r_cli, _ = cli_states("koenig_j2_drag", chief, d[i], t, ("--forces", "two_body,j2", *extra))
        np.testing.assert_array_equal(rot[i], r_cli)
    # the name is the value: derivatives = zero is koenig_j2 bit for bit (the drag model's own test says so)
    if options["derivatives"] == "zero":
        k, _ = relmc.propagate("koenig_j2", chief, d, t, options={"mean_map": False}, forces="two_body,j2")
        np.testing.assert_array_equal(rot, k)


def test_domains_as_the_cli():
    # Every model at chiefs probing each declared limit (models.hpp outside_domain), one chief a lane: a lane's status
    # is 5 (outside_domain) exactly where relmc propagate prints the domain line (warning or error, the rule of
    # tests/cli/model_domains.sh), else 0; the codes are the result file's (sample_status.hpp).
    assert relmc.STATUS[5] == "outside_domain" and relmc.STATUS[6] == "not_finite" and 4 not in relmc.STATUS
    chiefs = [{"a_m": 7.0e6, "e": e, "i_deg": i} for e, i in
              ((0.05, 63.4), (0.05, 0.0), (0.05, 0.5), (0.0, 40.0), (0.01, 40.0), (0.06, 51.6))]
    table = {k: np.array([c[k] for c in chiefs]) for k in chiefs[0]}
    d = np.tile([100.0, 200.0, 50.0, 0.0, -0.2, 0.0], (len(chiefs), 1))
    t = np.array([0.0, 1000.0])
    flagged = 0
    for m in relmc.models():
        s, st = relmc.propagate(m["name"], table, d, t, forces="two_body,j2")
        for c, code, lane in zip(chiefs, st, s):
            r = cli("propagate", "--model", m["name"], "--chief", chief_text(c), "--deputy", deputy_text(d[0]),
                    "--t_s", "0,1000", "--forces", "two_body,j2", "--json")
            outside = "is outside its domain" in r.stderr
            assert code == (5 if outside else 0), (m["name"], c, code, r.stderr)
            assert r.returncode == (0 if np.isfinite(lane).all() else 2), (m["name"], c, r.returncode)
            flagged += outside
    assert flagged >= 10  # koenig_j2, its drag forms and gim_alfriend at 63.4, 0 and 0.5 deg at least


def test_defaults_are_the_commands():
    # No forces: the engine's default (force_registry.hpp default_force_names), as relmc propagate without --forces;
    # a NumPy bool is a switch's value like a Python bool.
    d = deputies(3, seed=8)
    t = np.array([0.0, 3000.0])
    s, st = relmc.propagate("truth", CHIEF, d, t)
    np.testing.assert_array_equal(s[1], cli_states("truth", CHIEF, d[1], t)[0])
    a, _ = relmc.propagate("koenig_j2", CHIEF, d, t, options={"mean_map": np.bool_(False)})
    b, _ = relmc.propagate("koenig_j2", CHIEF, d, t, options={"mean_map": False})
    np.testing.assert_array_equal(a, b)


def test_propagate_chief_per_deputy_and_times_per_deputy():
    d = deputies(20, seed=2)
    chiefs = np.zeros(20, dtype=[(k, "f8") for k in ("a_m", "e", "i_deg", "f_deg")])
    chiefs["a_m"] = np.linspace(6.9e6, 4.2e7, 20)
    chiefs["e"] = np.linspace(0.0, 0.6, 20)
    chiefs["i_deg"] = 28.5
    chiefs["f_deg"] = np.linspace(0, 350, 20)
    times = np.sort(np.random.default_rng(3).uniform(0, 20000, (20, 4)), axis=1)
    s, st = relmc.propagate("yamanaka_ankersen", chiefs, d, times)
    for i in (0, 7, 19):
        c = {k: float(chiefs[k][i]) for k in chiefs.dtype.names}
        np.testing.assert_array_equal(s[i], cli_states("yamanaka_ankersen", c, d[i], times[i])[0])


@pytest.mark.parametrize("model", [m["name"] for m in relmc.models()] + ["truth"])
def test_every_model_both_conventions_per_deputy_chiefs_and_times(model):
    # Every model (and the truth) with a chief and a time grid a deputy, deputies given in either velocity convention
    # and returned in either: lanes 0 and 3 equal the command's single case (its rotating and inertial output for the
    # same --velocity), bit for bit. The chiefs stay inside every model's declared domain (e >= 0.06, i away from 0 and
    # the critical 63.4 deg).
    n = 5
    chiefs = {"a_m": np.linspace(6.9e6, 8e6, n), "e": np.linspace(0.06, 0.2, n), "i_deg": np.linspace(20, 98, n),
              "raan_deg": 10.0, "argp_deg": np.linspace(0, 300, n), "f_deg": np.linspace(5, 355, n)}
    d = deputies(n, seed=11)
    times = np.sort(np.random.default_rng(12).uniform(0, 9000, (n, 3)), axis=1)
    for given in ("rotating", "inertial"):
        out = {v: relmc.propagate(model, chiefs, d, times, velocity=given, output_velocity=v, forces="two_body,j2",
                                  threads=2) for v in ("rotating", "inertial")}
        assert all((st == 0).all() for _, st in out.values()), (model, given)
        for i in (0, 3):
            c = {k: float(np.broadcast_to(v, (n,))[i]) for k, v in chiefs.items()}
            r_cli, w_cli = cli_states(model, c, d[i], times[i], ("--forces", "two_body,j2"), velocity=given)
            np.testing.assert_array_equal(out["rotating"][0][i], r_cli)
            np.testing.assert_array_equal(out["inertial"][0][i], w_cli)


def test_chief_as_dataframe_or_series():
    # A pandas DataFrame of chiefs (one a deputy) and a Series (one for all) are read by column name as a dict is:
    # the same bits; an unknown column is the command's --chief message.
    pd = pytest.importorskip("pandas")
    d = deputies(4, seed=13)
    t = np.array([0.0, 2000.0])
    table = {"a_m": np.linspace(8e6, 9e6, 4), "e": [0.01, 0.05, 0.1, 0.2], "i_deg": 45.0, "f_deg": [0, 90, 180, 270]}
    ref, _ = relmc.propagate("yamanaka_ankersen", table, d, t)
    got, _ = relmc.propagate("yamanaka_ankersen", pd.DataFrame(table), d, t)
    np.testing.assert_array_equal(got, ref)
    one, _ = relmc.propagate("yamanaka_ankersen", CHIEF, d, t)
    np.testing.assert_array_equal(relmc.propagate("yamanaka_ankersen", pd.Series(CHIEF), d, t)[0], one)
    with pytest.raises(relmc.InputError) as e:
        relmc.propagate("cw", pd.DataFrame(dict(table, sample_index=np.arange(4))), d, t)
    assert "--chief: unknown element 'sample_index'" in str(e.value)


@pytest.mark.parametrize("forces,integrator", [("two_body,j2", None), ("two_body,j2", "cvode"),
                                                ("two_body,j2,drag", None)])
def test_truth_equals_cli(forces, integrator):
    d = deputies(18, seed=4)
    t = np.linspace(0.0, 6000.0, 7)
    extra = ["--forces", forces] + (["--integrator", integrator] if integrator else [])
    kw = {"integrator": integrator} if integrator else {}
    if "drag" in forces:  # exponential density (no epoch), a ballistic coefficient each
        kw.update(spacecraft={"cd_area_over_mass": (0.01, 0.02)}, force_options={"drag.density": "exponential"})
        extra += ["--cd_area_over_mass", "0.01,0.02", "--force-option", "drag.density=exponential"]
    rot, st = relmc.propagate("truth", CHIEF, d, t, forces=forces, threads=2, **kw)
    ine, _ = relmc.propagate("truth", CHIEF, d, t, forces=forces, velocity="inertial", threads=2, **kw)
    assert (st == 0).all()
    for i in (0, 15, 16, 17):
        r_cli, w_cli = cli_states("truth", CHIEF, d[i], t, extra)
        np.testing.assert_array_equal(rot[i], r_cli)
        w_cli_w = cli_states("truth", CHIEF, d[i], t, extra, velocity="inertial")[1]
        np.testing.assert_array_equal(ine[i], w_cli_w)


def test_init_equals_cli():
    # Hou 2012 eq. (28), the README's example
    chief = {"a_m": 1.3156e7, "e": 0.5, "i_deg": 45.0, "raan_deg": 0.0, "argp_deg": 30.0, "f_deg": 30.0}
    d = np.array([[344.2817, 0.0, 68.8564, np.nan, np.nan, 0.1070], [100.0, 20.0, -30.0, np.nan, np.nan, -0.05]])
    out = relmc.init("j2_rule1", chief, d, velocity="inertial", constants="hou2012")
    assert out["valid"].all()
    for i in range(2):
        j = cli_json("init", "--rule", "j2_rule1", "--constants", "hou2012", "--chief", chief_text(chief),
                     "--deputy", f"x_m={d[i,0]!r},y_m={d[i,1]!r},z_m={d[i,2]!r},vz_mps={d[i,5]!r}",
                     "--velocity", "inertial")
        np.testing.assert_array_equal(out["rotating"][i], j["position_m"] + j["velocity_rotating_mps"])
        np.testing.assert_array_equal(out["inertial"][i], j["position_m"] + j["velocity_inertial_mps"])
    # the paper's printed velocity (Hou 2012 eq. 28: 0.9664, -0.4864), to its four digits
    np.testing.assert_allclose(out["inertial"][0, 3:5], [0.9664, -0.4864], atol=6e-5)


def test_init_params_per_deputy_and_no_solution():
    rho = np.array([1000.0, 2500.0, 4000.0])
    d = np.zeros((3, 6))
    out = relmc.init("zhang_circle", CHIEF, d, params={"rho_m": rho}, forces="two_body,j2")
    for i in range(3):
        j = cli_json("init", "--rule", "zhang_circle", "--chief", chief_text(CHIEF), "--param",
                     f"rho_m={rho[i]!r}", "--forces", "two_body,j2")
        np.testing.assert_array_equal(out["rotating"][i], j["position_m"] + j["velocity_rotating_mps"])
    # J2 rules divide by e: a circular chief has no solution -> NaN and valid False (the command refuses it)
    circ = dict(CHIEF, e=0.0)
    out = relmc.init("j2_rule1", circ, np.array([[100.0, 0, 50, 0, 0, 0.1]]))
    assert not out["valid"][0] and np.isnan(out["rotating"][0]).all()
    r = cli("init", "--rule", "j2_rule1", "--chief", chief_text(circ), "--deputy", "x_m=100,y_m=0,z_m=50,vz_mps=0.1")
    assert r.returncode == 2 and "no solution" in r.stderr


@pytest.mark.parametrize("call,kind,text", [
    (lambda: relmc.propagate("nope", CHIEF, deputies(2), np.array([0.0])), relmc.InputError, "unknown model 'nope'"),
    (lambda: relmc.propagate("cw", CHIEF, deputies(2).astype(np.float32), np.array([0.0])), TypeError, "float64"),
    (lambda: relmc.propagate("cw", CHIEF, np.asfortranarray(deputies(3)), np.array([0.0])), ValueError,
     "C-contiguous"),
    (lambda: relmc.propagate("cw", CHIEF, deputies(4)[::2], np.array([0.0])), ValueError, "C-contiguous"),
    (lambda: relmc.propagate("cw", CHIEF, deputies(2)[:, :5].copy(), np.array([0.0])), ValueError, "(N, 6)"),
    (lambda: relmc.propagate("cw", CHIEF, deputies(2), np.zeros((3, 2))), ValueError, "3 rows for 2"),
    (lambda: relmc.propagate("cw", CHIEF, np.array([[1.0, np.nan, 0, 0, 0, 0]]), np.array([0.0])), relmc.InputError,
     "--deputy: y_m = nan is not a finite number"),
    (lambda: relmc.propagate("cw", CHIEF, deputies(1), np.array([0.0, np.nan])), relmc.InputError, "time #2"),
    (lambda: relmc.propagate("cw", CHIEF, deputies(1), np.array([5.0, 1.0])), relmc.InputError, "non-decreasing"),
    (lambda: relmc.propagate("truth", CHIEF, deputies(1), np.zeros(0)), relmc.InputError, "--t_s: the list is empty"),
    (lambda: relmc.propagate("cw", dict(CHIEF, e=1.2), deputies(1), np.array([0.0])), relmc.InputError,
     "--chief: e = 1.2"),
    (lambda: relmc.propagate("cw", {"e": 0.1}, deputies(1), np.array([0.0])), relmc.InputError, "a_m"),
    (lambda: relmc.propagate("cw", CHIEF, deputies(1), np.array([0.0]), forces="two_body,nope"), relmc.InputError,
     "--forces: unknown force 'nope'"),
    (lambda: relmc.propagate("truth", CHIEF, deputies(1), np.array([0.0]), forces="two_body,moon"), relmc.InputError,
     "--forces: moon needs --epoch (UTC"),  # the command line's flag, not the study file's [truth] epoch
    (lambda: relmc.propagate("koenig_j2", CHIEF, deputies(1), np.array([0.0]), options={"mean_mapp": 1}),
     relmc.InputError, "mean_mapp"),
    (lambda: relmc.propagate("koenig_j2_drag", CHIEF, deputies(1), np.array([0.0]), options={"derivatives": "nope"}),
     relmc.InputError, 'derivatives = nope: derivatives takes one of "zero", "gauss", "fit", "given"'),
    (lambda: relmc.propagate("koenig_j2_drag", CHIEF, deputies(1), np.array([0.0]), options={"derivatives": None}),
     relmc.InputError, "derivatives = None is not a number or a choice's name"),
    (lambda: relmc.propagate("koenig_j2", CHIEF, deputies(1), np.array([0.0]), options={"mean_map": 2}),
     relmc.InputError, "mean_map = 2.0: mean_map takes a switch"),
    (lambda: relmc.propagate("cw", CHIEF, deputies(1), np.array([0.0]), threads=-1), relmc.InputError,
     "--threads: -1: expected a whole number in [0, 1024] (0: all cores)"),
    (lambda: relmc.propagate("cw", CHIEF, deputies(1), np.array([0.0]), threads=2.5), relmc.InputError,
     "--threads: 2.5"),
    (lambda: relmc.propagate("koenig_j2", CHIEF, deputies(1), np.array([0.0]), options=[("mean_map", 0)]),
     TypeError, "options: expected a dict"),
    (lambda: relmc.propagate("truth", CHIEF, deputies(1), np.array([0.0]), spacecraft={"cd_area_over_mass": 0.01}),
     relmc.InputError, "spacecraft: cd_area_over_mass = 0.01: expected (chief, deputy)"),
    (lambda: relmc.propagate("cw", CHIEF, deputies(1), np.array([0.0]), velocity="sideways"), relmc.InputError,
     "--velocity"),
    (lambda: relmc.propagate("cw", CHIEF, [[0.0] * 6], np.array([0.0])), TypeError, "NumPy float64 array"),
    (lambda: relmc.propagate("cw", CHIEF, deputies(2), np.array([0.0, 1.0]), out=np.zeros((2, 3, 6))), ValueError,
     "out: expected shape (2, 2, 6)"),
    (lambda: relmc.propagate("cw", [CHIEF], deputies(1), np.array([0.0])), TypeError, "chief: expected a dict"),
    (lambda: relmc.propagate("truth", CHIEF, deputies(1), np.array([0.0]), accuracy="abc"), relmc.InputError,
     "--accuracy: 'abc' is not a number"),
    (lambda: relmc.propagate("cw", CHIEF, deputies(1), np.array([0.0]), constants={"mu": "x"}), relmc.InputError,
     "--mu: 'x' is not a number"),
    (lambda: relmc.run(STUDY, progress=1), TypeError, "progress: expected None, True, False or a callable"),
    (lambda: relmc.run(STUDY, progress="yes"), TypeError, "got str"),
    (lambda: relmc.init("zhang_circle", CHIEF, deputies(1)), relmc.InputError, "rho_m"),
    (lambda: relmc.init("nope", CHIEF, deputies(1)), relmc.InputError, "unknown rule 'nope'"),
])
def test_bad_input(call, kind, text):
    with pytest.raises(kind) as e:
        call()
    assert text in str(e.value)
    assert "\n" not in str(e.value)


def test_bad_input_messages_are_the_cli_ones():
    d = "x_m=1,y_m=0,z_m=0,vx_mps=0,vy_mps=0,vz_mps=0"
    for py_call, args in [
        (lambda: relmc.propagate("nope", CHIEF, deputies(1), np.array([1.0])),
         ["propagate", "--model", "nope", "--chief", chief_text(CHIEF), "--deputy", d, "--t_s", "1"]),
        (lambda: relmc.init("given", {"a_m": 7e6, "e": -0.1}, deputies(1)),
         ["init", "--rule", "given", "--chief", "a_m=7e6,e=-0.1", "--deputy", d]),
        (lambda: relmc.init("given", {"a_m": 7e6, "e": 0.5}, deputies(1)),
         ["init", "--rule", "given", "--chief", "a_m=7e6,e=0.5", "--deputy", d]),
        (lambda: relmc.init("given", CHIEF, deputies(1), constants="mars"),
         ["init", "--rule", "given", "--chief", chief_text(CHIEF), "--deputy", d, "--constants", "mars"]),
        # a value that is not a number, by key (NumPy's "could not convert string to float" named neither)
        (lambda: relmc.init("given", {"a_m": "abc", "e": 0.05}, deputies(1)),
         ["init", "--rule", "given", "--chief", "a_m=abc,e=0.05", "--deputy", d]),
        (lambda: relmc.init("zhang_circle", CHIEF, deputies(1), params={"rho_m": "abc"}),
         ["init", "--rule", "zhang_circle", "--chief", chief_text(CHIEF), "--deputy", d, "--param", "rho_m=abc"]),
    ]:
        with pytest.raises(relmc.InputError) as e:
            py_call()
        r = cli(*args)
        assert r.returncode == 2
        assert r.stderr.strip() == f"relmc: {e.value}"


def test_threads_rule_is_the_commands(tmp_path):
    # relmc run --threads and threads= share one rule (case_values.hpp threads_violation): a whole number in [0, 1024];
    # above it libgomp can end the process when it cannot create the threads (a Python session with it), so both
    # refuse, with the same message. 2**40 once reached pybind11 as an int it could not convert (TypeError listing
    # the signature). Each value is refused by the command at parsing, before the study is read.
    path = tmp_path / "s.toml"
    path.write_text(STUDY)
    for value in (-1, 1025, 2**40, 2.5):
        with pytest.raises(relmc.InputError) as e:
            relmc.run(str(path), output=str(tmp_path / "x.h5"), threads=value, progress=False)
        assert str(e.value) == f"--threads: {value}: expected a whole number in [0, 1024] (0: all cores)"
        r = cli("run", str(path), "--output", str(tmp_path / "x.h5"), "--threads", str(value))
        assert r.returncode == 2 and r.stderr.startswith(f"relmc: {e.value} "), r.stderr
        assert not (tmp_path / "x.h5").exists()
    for value in (True, None, "2"):  # not a whole number as Python types go, shown by repr
        with pytest.raises(relmc.InputError) as e:
            relmc.propagate("cw", CHIEF, deputies(1), np.array([0.0]), threads=value)
        assert str(e.value).startswith(f"--threads: {value!r}: expected")
    # the bound itself and 1000 are accepted, and do not change a bit (n = 3: most threads get no block)
    d, t = deputies(3), np.array([0.0, 3000.0])
    ref, _ = relmc.propagate("yamanaka_ankersen", CHIEF, d, t, threads=1)
    for value in (1000, 1024, np.int64(2)):
        s, st = relmc.propagate("yamanaka_ankersen", CHIEF, d, t, threads=value)
        np.testing.assert_array_equal(s, ref)


def test_large_result_owns_its_memory():
    # A result of 4 MB or more is memory of the module's own (2 MB aligned, module.cpp new_states_array), kept alive by
    # the array: its lanes equal the command's and a small call's bit for bit, it is a writable C-contiguous float64
    # array, and a view of it outlives the array it came from (the memory is freed with the last reference, not
    # before: a use after free would show as changed values here or crash under ASan).
    d = deputies(9000, seed=21)
    t = np.linspace(0.0, 6000.0, 10)  # 9000 x 10 x 6 doubles: 4.3 MB
    big, st = relmc.propagate("yamanaka_ankersen", CHIEF, d, t)
    assert big.nbytes >= 4 << 20 and (st == 0).all()
    assert big.flags.c_contiguous and big.flags.writeable and big.dtype == np.float64
    small, _ = relmc.propagate("yamanaka_ankersen", CHIEF, d[8990:], t)
    assert small.nbytes < 4 << 20
    np.testing.assert_array_equal(big[8990:], small)
    np.testing.assert_array_equal(big[8995], cli_states("yamanaka_ankersen", CHIEF, d[8995], t)[0])
    tail = big[8990:]
    del big
    relmc.propagate("yamanaka_ankersen", CHIEF, deputies(9000, seed=22), t)  # new allocations after the del
    np.testing.assert_array_equal(tail, small)
    tail[0, 0, 0] = 1.0  # still writable memory


def test_gil_released_during_propagate():
    # A second thread counts while a long truth propagation runs: with the GIL held it could not run at all.
    d = deputies(4096, seed=5)
    t = np.linspace(0.0, 200000.0, 50)  # 31 orbits each: about 1.3e5 sample-orbits, 0.3 s or more on one thread
    ticks = []
    running = threading.Event()
    done = threading.Event()

    def count():
        running.set()
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    th = threading.Thread(target=count)
    th.start()
    running.wait()
    t0 = time.perf_counter()
    relmc.propagate("truth", CHIEF, d, t, forces="two_body,j2", threads=1)
    t1 = time.perf_counter()
    done.set()
    th.join()
    during = [x for x in ticks if t0 < x < t1]
    assert t1 - t0 > 0.2, "the propagation was too short to test the GIL"
    # one tick a ms while free; the sleep's latency on a loaded machine leaves far fewer, but never ~0
    assert len(during) > 0.1 * (t1 - t0) * 1000, (len(during), t1 - t0)


STUDY = """
[study]
name = "module_check"
seed = 7
samples = 40
[constants]
preset = "egm2008"
[chief]
hp_m = 500.0e3
e = [0.0, 0.05]
i_deg = 51.6
raan_deg = {dist = "uniform", min = 0.0, max = 360.0}
f_deg = {dist = "uniform", min = 0.0, max = 360.0}
[deputy]
x_m = {dist = "uniform", min = -500.0, max = 500.0}
y_m = {dist = "uniform", min = -500.0, max = 500.0}
z_m = {dist = "uniform", min = -500.0, max = 500.0}
vx_mps = {dist = "normal", mean = 0.0, sd = 0.05}
vy_mps = {dist = "normal", mean = 0.0, sd = 0.05}
vz_mps = {dist = "normal", mean = 0.0, sd = 0.05}
[initializations]
rules = ["given", "cw_no_drift"]
[models]
list = ["cw", "yamanaka_ankersen"]
[truth]
forces = ["two_body", "j2"]
[time]
orbits = 2
points_per_orbit = 16
[output]
path = "module_check.h5"
trajectories = 4
"""


def compare_files(a, b):
    r = subprocess.run([sys.executable, os.path.join(SOURCE, "tests", "py", "compare_results.py"), a, b],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def test_run_equals_cli(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(STUDY)
    ref = tmp_path / "cli.h5"
    r = cli("run", str(path), "--output", str(ref), "--quiet")
    assert r.returncode == 0, r.stderr
    calls = []
    out = relmc.run(str(path), output=str(tmp_path / "a.h5"), threads=2, progress=lambda d, n: calls.append((d, n)))
    assert out["samples_done"] == out["samples_total"] == 80 and not out["interrupted"]
    assert calls and calls[-1] == (80, 80) and all(a <= b for (a, _), (b, _) in zip(calls, calls[1:]))
    compare_files(str(ref), str(tmp_path / "a.h5"))
    # the same study as a TOML string and as a dict
    relmc.run(STUDY, output=str(tmp_path / "b.h5"), progress=False)
    compare_files(str(ref), str(tmp_path / "b.h5"))
    # a dict: the file records the TOML text it became (relmc.study_toml), which the command then runs to the same bits
    import tomllib
    as_dict = tomllib.loads(STUDY)
    relmc.run(as_dict, output=str(tmp_path / "c.h5"), progress=False)
    (tmp_path / "d.toml").write_text(relmc.study_toml(as_dict))
    assert cli("run", str(tmp_path / "d.toml"), "--output", str(tmp_path / "d.h5"), "--quiet").returncode == 0
    compare_files(str(tmp_path / "d.h5"), str(tmp_path / "c.h5"))
    # and the dict's text is the same study: the results match the TOML file's outside /study/text
    import h5py
    with h5py.File(ref, "r") as a, h5py.File(tmp_path / "c.h5", "r") as b:
        for name in ("/results/given/cw/samples", "/results/cw_no_drift/yamanaka_ankersen/samples", "/samples"):
            assert a[name][()].tobytes() == b[name][()].tobytes()
    with pytest.raises(relmc.InputError) as e:
        relmc.run(STUDY, output=str(tmp_path / "c.h5"), progress=False)
    assert "exists; use --force" in str(e.value)


def test_run_interrupt_leaves_resumable_file(tmp_path):
    # Ctrl-C as the command gets it: SIGINT to the process during the run (here from the progress callback, at the
    # first chunk, so that the test does not depend on timing); the file then holds the completed chunks and a
    # resume completes it to the bits of an uninterrupted run.
    study = STUDY.replace("samples = 40", "samples = 800")
    ref = tmp_path / "ref.h5"
    relmc.run(study, output=str(ref), progress=False)
    out = tmp_path / "int.h5"
    sent = []

    def interrupt(done, total):
        if not sent and done > 0:
            sent.append(done)
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(KeyboardInterrupt) as e:
        relmc.run(study, output=str(out), threads=1, progress=interrupt)
    assert "resume=True" in str(e.value)
    import h5py
    with h5py.File(out, "r") as f:
        assert f.attrs["status"] == "running" and 0 < f.attrs["samples_done"] < f.attrs["samples_total"]
    # Python's own SIGINT handling is back: the next Ctrl-C is a KeyboardInterrupt of the interpreter
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    done = relmc.run(study, output=str(out), resume=True, progress=False)
    assert done["samples_this_run"] < done["samples_total"] == done["samples_done"]
    compare_files(str(ref), str(out))


def test_tqdm_bar_when_installed(tmp_path, monkeypatch):
    bars = []

    class FakeBar:
        def __init__(self, total, initial, **kw):
            self.total, self.n, self.closed = total, initial, False
            bars.append(self)

        def update(self, k):
            self.n += k

        def close(self):
            self.closed = True

    monkeypatch.setitem(sys.modules, "tqdm", types.SimpleNamespace(tqdm=FakeBar))
    relmc.run(STUDY, output=str(tmp_path / "t.h5"))
    assert len(bars) == 1 and bars[0].n == bars[0].total == 80 and bars[0].closed


def test_open(tmp_path):
    import h5py
    out = tmp_path / "o.h5"
    relmc.run(STUDY, output=str(out), progress=False)
    res = relmc.open(str(out))
    assert res.rules == ["given", "cw_no_drift"] and res.models == ["cw", "yamanaka_ankersen"]
    assert len(res.samples) == 80 and set(res.errors) == {(r, m) for r in res.rules for m in res.models}
    with h5py.File(out, "r") as f:
        for (rule, model), df in res.errors.items():
            raw = f[f"/results/{rule}/{model}/samples"][()]
            assert list(df.columns) == list(raw.dtype.names)
            np.testing.assert_array_equal(df["pos_err_max"].to_numpy(), raw["pos_err_max"])
        ds = res.error_vs_time
        # every statistic dataset of the file is in the Dataset, at its rule, model (and quantile)
        n_checked = 0
        for rule in res.rules:
            for model in res.models:
                g = f[f"/results/{rule}/{model}/error_vs_time"]
                stored = []
                g.visititems(lambda name, d: stored.append((name, d)) if isinstance(d, h5py.Dataset) else None)
                for name, d in stored:
                    group, _, stat = name.rpartition("/")
                    var = group.replace("/", "_")
                    q = relmc._results._quantile_of(stat, d)
                    if q is not None:
                        got = ds[var].sel(rule=rule, model=model, quantile=q).to_numpy()
                    else:
                        got = ds[f"{var}_{stat}"].sel(rule=rule, model=model).to_numpy()
                    np.testing.assert_array_equal(got, d[()])
                    n_checked += 1
        assert n_checked >= 4 * 8
        assert "time" in ds.dims and "quantile" in ds.coords and ds["quantile"].min() > 0
        if "position_error_by_sweep_point" in ds:  # the study sweeps e over two values: a row each
            assert ds["position_error_by_sweep_point"].sizes["sweep_point"] == 2
            np.testing.assert_array_equal(ds["e"].to_numpy(), [0.0, 0.05])
        np.testing.assert_array_equal(ds["time"].to_numpy(), f["/time/t"][()])
        # trajectories = 4 a sweep point, the first valid ones (given and cw_no_drift: every draw): samples 0..3 of
        # e = 0 and 40..43 of e = 0.05; row j of /trajectories is trajectory_samples[j]
        np.testing.assert_array_equal(res.trajectory_samples, [0, 1, 2, 3, 40, 41, 42, 43])
        tr = res.trajectory("cw_no_drift", "yamanaka_ankersen", 41)
        np.testing.assert_array_equal(tr[["x", "y", "z"]].to_numpy(),
                                      f["/trajectories/cw_no_drift/yamanaka_ankersen/r_DC_H"][5])
        np.testing.assert_array_equal(tr["t"].to_numpy(), f["/trajectories/cw_no_drift/t"][5])
        with pytest.raises(KeyError):
            res.trajectory("given", "truth", 4)
    s = res.summaries
    assert {"rule", "model", "column", "count"} <= set(s.columns) and set(s["model"]) == {"cw", "yamanaka_ankersen",
                                                                                           "truth"}


@pytest.mark.skipif("RELMC_JOURNAL_STOP" not in os.environ, reason="needs tests/tools/journal_stop (ctest sets it)")
def test_open_finishes_an_unapplied_commit(tmp_path):
    # A writer killed inside a commit, once its journal is complete and before any of it is applied, leaves the
    # previous checkpoint for h5py and the new state for the engine's driver (hdf5_journal.hpp). relmc.open reads
    # the new one, and after it so does h5py (the commit is finished, the journal spent).
    import h5py
    out = tmp_path / "o.h5"
    relmc.run(STUDY, output=str(out), progress=False)
    stop = subprocess.run([os.environ["RELMC_JOURNAL_STOP"], str(out), "journal_case", "applied"],
                          capture_output=True, text=True)
    assert stop.returncode == 86, stop.stderr
    with h5py.File(out, "r") as f:
        assert "journal_case" not in f.attrs, "the stop came after the commit was applied: nothing left to finish"
    res = relmc.open(str(out))
    assert res.attrs["journal_case"] == "applied" and len(res.samples) == 80
    with h5py.File(out, "r") as f:
        assert f.attrs["journal_case"] == "applied"


def test_open_without_xarray(tmp_path, monkeypatch):
    # Without xarray, error_vs_time is one long DataFrame holding the Dataset's values: each (rule, model, metric,
    # statistic) row set equals the Dataset's array, the per-sweep-point rows carry the swept values by name (e) as
    # the Dataset's coordinate does, and sweep_point stays an integer (missing on the rows over all sweep points).
    out = tmp_path / "o.h5"
    relmc.run(STUDY, output=str(out), progress=False)
    ds = relmc.open(str(out)).error_vs_time
    monkeypatch.setitem(sys.modules, "xarray", None)  # import xarray raises ImportError
    df = relmc.open(str(out)).error_vs_time
    assert not hasattr(df, "data_vars") and str(df["sweep_point"].dtype) == "Int64"
    rows = df[(df.rule == "cw_no_drift") & (df.model == "yamanaka_ankersen")]
    p50 = rows[(rows.metric == "position_error") & (rows.statistic == "p50")]
    np.testing.assert_array_equal(p50["value"].to_numpy(),
                                  ds["position_error"].sel(rule="cw_no_drift", model="yamanaka_ankersen",
                                                           quantile=0.5).to_numpy())
    np.testing.assert_array_equal(p50["time"].to_numpy(), ds["time"].to_numpy())
    by = rows[(rows.metric == "position_error_by_sweep_point") & (rows.statistic == "p90")]
    want = ds["position_error_by_sweep_point"].sel(rule="cw_no_drift", model="yamanaka_ankersen", quantile=0.9)
    np.testing.assert_array_equal(by["value"].to_numpy(), want.to_numpy().reshape(-1))
    np.testing.assert_array_equal(by["e"].to_numpy(), np.repeat(ds["e"].to_numpy(), ds.sizes["time"]))
    assert p50["sweep_point"].isna().all() and (by["sweep_point"].to_numpy() == np.repeat([0, 1], ds.sizes["time"])).all()


def test_quantile_names():
    q = relmc._results._quantile_of
    assert [q(n, types.SimpleNamespace(attrs={})) for n in ("p5", "p50", "p90", "p99", "p999", "p99_9", "mean")] == \
        [0.05, 0.5, 0.9, 0.99, 0.999, 0.999, None]


def test_force_parameters_are_keywords():
    # Every force parameter the engine declares (truth_forces.hpp force_parameters) is a keyword of propagate and init,
    # in relmc/__init__.py and its .pyi stub, and set through to the engine: a parameter added to the engine without
    # its Python keyword fails here.
    import ast
    import inspect
    keys = list(relmc._core._force_parameter_keys)
    assert keys, "no force parameters declared"
    stub = ast.parse(open(os.path.join(os.path.dirname(relmc.__file__), "__init__.pyi")).read())
    stub_args = {f.name: {a.arg for a in f.args.kwonlyargs + f.args.args} for f in stub.body
                 if isinstance(f, ast.FunctionDef)}
    for fn in (relmc.propagate, relmc.init):
        assert set(keys) <= set(inspect.signature(fn).parameters), (fn.__name__, keys)
        assert set(keys) <= stub_args[fn.__name__], (fn.__name__, keys)
    a = relmc._core._CaseArgs()
    for k in keys:
        setattr(a, k, 12.5)
        assert getattr(a, k) == 12.5, k


def test_registries_equal_cli():
    j = cli_json("models")
    assert [m["name"] for m in relmc.models()] == [m["name"] for m in j["models"]]
    assert [r["name"] for r in relmc.rules()] == [r["name"] for r in j["rules"]]
    assert [f["name"] for f in relmc.forces()] == [f["name"] for f in j["forces"]]
    for m, mj in zip(relmc.models(), j["models"]):
        assert m["source"] == mj["source"] and [o["name"] for o in m["options"]] == [o["name"] for o in mj["options"]]
