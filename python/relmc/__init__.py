"""relmc: Monte Carlo assessment of spacecraft relative-motion models, from Python.

The same engine as the ``relmc`` command (no second implementation): NumPy arrays in, NumPy arrays out.

Conventions (README "Using it", docs/studies.md "Velocity conventions"): SI units (m, m/s, s), degrees only in keys
ending in ``_deg``; relative states ``[x, y, z, vx, vy, vz]`` in the chief's LVLH frame (x radial, y along-track,
z orbit normal). Velocities come in two conventions and every function says which:

* ``"rotating"``: d/dt of the LVLH coordinates (the frame's true rate under the chosen forces; a model predicts the
  rate of the frame it declares, :func:`models` ``velocity``: its osculating two-body frame, or the J2 frame with its
  roll for koenig_j2 / gim_alfriend);
* ``"inertial"``: the inertial difference v_D - v_C on LVLH axes (Hou's J2 rules use it).

Functions: :func:`propagate`, :func:`init`, :func:`run`, :func:`open`, :func:`models`, :func:`rules`,
:func:`forces`. Bad input raises :class:`InputError` (a ValueError) with the command line's one-line message, e.g.
``--chief: e = 1.2: eccentricity must be in [0, 1)``; wrong array types and shapes raise TypeError / ValueError
naming the argument. docs/python.md is the guide.
"""

from __future__ import annotations

import os as _os
import numbers as _numbers
from collections.abc import Mapping as _Mapping

import numpy as _np

from . import _core
from ._core import InputError, PredictionError
from ._results import Results, open  # noqa: A001 (relmc.open is the documented name)
from ._study import study_toml

__version__: str = _core.__version__
__commit__: str = _core.__commit__

__all__ = ["propagate", "init", "run", "open", "models", "rules", "forces", "study_toml", "Results", "InputError",
           "PredictionError", "STATUS", "__version__"]

#: Codes of the status array :func:`propagate` returns: those of the result file's status column (docs/hdf5-schema.md
#: "Sample status"), but 4 (unbound), a study rule's verdict on a deputy rather than an outcome of a propagation.
STATUS = {code: name for code, name in enumerate(_core._status_names) if code != 4}

_CHIEF_KEYS = ("a_m", "e", "i_deg", "raan_deg", "argp_deg", "f_deg")


def _values(flag, key, v):
    """v as a flat float64 array, or InputError with the command line's message for a value that is not a number
    ("--chief: a_m = 'abc' is not a number"), not NumPy's, which names neither argument nor key."""
    try:
        return _np.asarray(v, dtype=_np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise InputError(f"{flag}: {key} = {v!r} is not a number") from None


def _real(flag, v):
    """One number, or InputError as the command line words it ("--accuracy: 'abc' is not a number")."""
    try:
        return float(v)
    except (TypeError, ValueError):
        raise InputError(f"{flag}: {v!r} is not a number") from None


def _chief_table(chief):
    """(keys, (C, K) float64) of a dict of numbers or arrays, or of a structured array with fields by key."""
    if isinstance(chief, _np.ndarray) and chief.dtype.names:
        keys = list(chief.dtype.names)
        values = _np.stack([_values("--chief", k, chief[k]) for k in keys], axis=1)
        return keys, _np.ascontiguousarray(values)
    # a dict, any other mapping, or a pandas DataFrame (its columns, e.g. relmc.open(...).samples[[...]]) or Series
    if isinstance(chief, _Mapping) or (hasattr(chief, "keys") and hasattr(chief, "__getitem__")
                                       and type(chief).__module__.startswith("pandas")):
        keys = [str(k) for k in chief.keys()]
        cols = [_values("--chief", str(k), chief[k]) for k in chief.keys()]
        rows = max((c.size for c in cols), default=1)
        for k, c in zip(keys, cols):
            if c.size not in (1, rows):
                raise ValueError(f"chief: {k} has {c.size} values, others {rows}")
        values = _np.stack([_np.broadcast_to(c, (rows,)) for c in cols], axis=1) if keys else _np.zeros((1, 0))
        return keys, _np.ascontiguousarray(values, dtype=_np.float64)
    raise TypeError("chief: expected a dict {'a_m': .., 'e': .., 'i_deg': .., 'raan_deg': .., 'argp_deg': .., "
                    "'f_deg': ..} (numbers, or arrays of one value a deputy), a pandas DataFrame or a structured array "
                    f"with those fields, got {type(chief).__name__}")


def _case(chief, constants, forces, force_options, epoch, moon_inclination_deg, moon_phase_deg, spacecraft):
    a = _core._CaseArgs()
    a.chief_keys, a.chief_values = _chief_table(chief)
    if constants is None:
        constants = "egm2008"
    if isinstance(constants, str):
        a.preset = constants
    elif isinstance(constants, dict):
        unknown = set(constants) - {"preset", "mu", "re", "j2"}
        if unknown:
            raise InputError(f"constants: unknown key(s) {sorted(unknown)} (expected preset, mu, re, j2)")
        a.preset = constants.get("preset", "egm2008")
        a.mu, a.re, a.j2 = (None if constants.get(k) is None else _real(f"--{k}", constants[k])
                             for k in ("mu", "re", "j2"))
    else:
        raise TypeError("constants: expected a preset name (egm2008, hou2012, zhang2002) or a dict "
                        "{'preset': .., 'mu': .., 're': .., 'j2': ..}")
    if isinstance(forces, str):
        a.forces = [f.strip() for f in forces.split(",")]
    elif forces is not None:  # None: the engine's default (force_registry.hpp default_force_names), as the command's
        a.forces = list(forces)
    a.force_options = [f"{k}={v}" for k, v in (force_options or {}).items()]
    a.epoch = epoch or ""
    a.moon_inclination_deg = _real("--moon_inclination_deg", moon_inclination_deg)
    a.moon_phase_deg = _real("--moon_phase_deg", moon_phase_deg)
    if spacecraft is not None:
        if isinstance(spacecraft, dict):
            unknown = set(spacecraft) - {"cd_area_over_mass", "cr_area_over_mass"}
            if unknown:
                raise InputError(f"spacecraft: unknown key(s) {sorted(unknown)} "
                                 "(expected cd_area_over_mass, cr_area_over_mass)")
            pairs = []
            for key in ("cd_area_over_mass", "cr_area_over_mass"):
                v = spacecraft.get(key, (0.0, 0.0))
                if _np.ndim(v) != 1 or len(v) != 2:
                    raise InputError(f"spacecraft: {key} = {v!r}: expected (chief, deputy) [m^2/kg]")
                pairs += [float(v[0]), float(v[1])]
            spacecraft = _np.array([pairs], dtype=_np.float64)
        a.spacecraft = spacecraft
    return a


def _threads(threads):
    """The engine's thread count as ``relmc run --threads`` takes it: a whole number in [0, 1024] (0: all cores),
    checked by the command's own rule (its text: an integer's digits; anything else by its repr, which the rule
    refuses), so that both accept and refuse the same values with the same message."""
    integral = isinstance(threads, _numbers.Integral) and not isinstance(threads, bool)
    return _core._threads(str(int(threads)) if integral else repr(threads))


def _options(options):
    """(name, text) pairs as ``relmc propagate --option NAME=VALUE`` takes them: a choice option's value by name
    (e.g. ``"gauss"``), a switch's bool, any other value a real number (written so that it reads back exactly)."""
    if options is not None and not isinstance(options, _Mapping):
        raise TypeError(f"options: expected a dict {{name: value}}, got {type(options).__name__}")
    out = []
    for k, v in (options or {}).items():
        if isinstance(v, (bool, _np.bool_)):
            v = "true" if v else "false"
        elif isinstance(v, _numbers.Real):
            v = repr(float(v))
        elif not isinstance(v, str):
            raise InputError(f"--option: {k} = {v!r} is not a number or a choice's name")
        out.append((str(k), v))
    return out


def propagate(model, chief, deputies, times, *, velocity="rotating", output_velocity=None, forces=None,
              force_options=None,
              epoch=None, moon_inclination_deg=0.0, moon_phase_deg=0.0, spacecraft=None, constants="egm2008",
              options=None, accuracy=1e-9, integrator=None, rtol=0.0, threads=0, out=None):
    """Predict N deputies' relative states at given times with one model, or with the numerical truth.

    The batch form of ``relmc propagate`` (same engine, same bits): every lane goes through the models' vector
    kernels, or the truth's Runge-Kutta-Nystrom batch, on the engine's threads, with the GIL released.

    Parameters
    ----------
    model : str
        A model of :func:`models` (e.g. ``"yamanaka_ankersen"``), or ``"truth"`` (numerical integration under
        ``forces``).
    chief : dict or structured array
        Osculating chief elements at epoch: ``{"a_m": .., "e": .., "i_deg": .., "raan_deg": .., "argp_deg": ..,
        "f_deg": ..}`` (a_m and e required, angles default to 0). Values may be numbers (one chief for every
        deputy) or arrays of N (one chief a deputy); a pandas DataFrame or a structured array with these fields
        (columns) works the same.
        0 <= e < 1, perigee above the surface.
    deputies : numpy.ndarray, (N, 6) float64, C-contiguous
        Initial relative states ``[x_m, y_m, z_m, vx_mps, vy_mps, vz_mps]`` in the chief's LVLH frame at epoch,
        velocities in the convention ``velocity``. Other dtypes, shapes or non-contiguous views are refused.
    times : numpy.ndarray, (T,) or (N, T) float64
        Output times after epoch [s], non-decreasing, >= 0: one grid for all, or one a deputy.
    velocity : {"rotating", "inertial"}
        Convention of the given deputy velocities (see help(relmc)).
    output_velocity : {"rotating", "inertial"}, optional
        Convention of the returned velocities; default: ``velocity``.
    forces : sequence of str or str, optional
        The truth's forces (:func:`forces`; ``two_body`` required), which also set the LVLH frame's true rate that
        rotating velocities are read with; default: the engine's default, two-body alone, as ``relmc propagate``
        without ``--forces`` and a study without ``[truth] forces``. ``force_options`` maps ``"FORCE.NAME"`` to a value (``relmc propagate
        --force-option``); ``epoch`` is a UTC ISO 8601 time (gravity_field, drag, srp, sun, moon);
        ``moon_inclination_deg`` / ``moon_phase_deg`` place the circular Moon (``moon_circular``).
    spacecraft : dict, optional
        ``{"cd_area_over_mass": (chief, deputy), "cr_area_over_mass": (chief, deputy)}`` [m^2/kg] for drag and srp.
    constants : str or dict
        A preset (``egm2008``, ``hou2012``, ``zhang2002``) or ``{"preset": .., "mu": .., "re": .., "j2": ..}``.
    options : dict, optional
        The model's options by name, as ``relmc propagate --option`` takes them (:func:`models` lists each
        model's, with default and range): numbers; a switch a bool; a choice option its value's name, e.g.
        ``{"derivatives": "gauss"}`` for koenig_j2_drag. Options not given take their defaults.
    accuracy, integrator, rtol
        Truth only: target relative position error (relative to the separation, 1e-12 .. 1e-3); the integrator
        (``rkn86`` default, ``dop853`` under drag, ``cvode``); an expert override of the relative tolerance.
    threads : int
        Engine threads, 0 to 1024 (as ``relmc run --threads``); 0: all cores. Results do not depend on it.
    out : numpy.ndarray, (N, T, 6) float64, C-contiguous, optional
        Where to write the states (NumPy's ``out=``): a loop over batches can reuse one array instead of a new
        one a call (for 1e5 x 100 states, 480 MB whose fresh pages the kernel zeroes: about 0.04 s of 0.25 s CPU for
        yamanaka_ankersen, docs/python.md "Speed").

    Returns
    -------
    states : numpy.ndarray, (N, T, 6) float64
        Relative states at each time, positions [m] and velocities [m/s] in the convention ``output_velocity``.
        ``out`` when given; otherwise a new array, which from 4 MB on holds memory of the module's own (2 MB
        aligned, freed with the array; docs/python.md "Speed"): an ordinary writable array, but one that
        ``ndarray.resize`` refuses in place (``np.resize`` or a copy works).
    status : numpy.ndarray, (N,) uint8
        Per deputy: 0 ok; truth 1 impact, 2 solver_failure, 3 invalid_input (states NaN from the stop on);
        a model's 5 outside_domain (the chief is outside the model's declared domain, :func:`models` ``validity``:
        e.g. koenig_j2 within 1 deg of the critical or an equatorial inclination; the states are the model's, not
        reliable, NaN where it has none: ``relmc propagate`` warns or refuses) or 6 not_finite (a state that is not
        finite elsewhere). :data:`STATUS` names them, as the result file's status column does.

    Raises
    ------
    InputError
        Bad values, with the command line's message (e.g. unknown model, e out of range, NaN).
    TypeError, ValueError
        ``deputies`` / ``times`` not float64, wrong shape or not C-contiguous.

    Example
    -------
    >>> import numpy as np, relmc
    >>> s, st = relmc.propagate("yamanaka_ankersen", {"a_m": 7.5e6, "e": 0.1},
    ...                         np.array([[100.0, 0, 50, 0, -0.2, 0.1]]), np.array([0.0, 3000, 6000]))
    """
    case = _case(chief, constants, forces, force_options, epoch, moon_inclination_deg, moon_phase_deg, spacecraft)
    return _core.propagate(str(model), case, deputies, times, str(velocity),
                           str(velocity if output_velocity is None else output_velocity), _options(options), _threads(threads),
                           _real("--accuracy", accuracy), integrator, _real("--rtol", rtol), out)


def init(rule, chief, deputies, *, params=None, velocity="rotating", forces=None, force_options=None,
         epoch=None, moon_inclination_deg=0.0, moon_phase_deg=0.0, spacecraft=None, constants="egm2008", threads=0):
    """Initialize N deputies by a rule; the batch form of ``relmc init``.

    Parameters
    ----------
    rule : str
        A rule of :func:`rules` (``given``, ``cw_no_drift``, ``j2_rule1``, ...).
    chief : dict or structured array
        As in :func:`propagate`.
    deputies : numpy.ndarray, (N, 6) float64, C-contiguous
        ``[x_m, y_m, z_m, vx_mps, vy_mps, vz_mps]``, velocities in the convention ``velocity``; the components the
        rule solves for (:func:`rules` ``solves``) are not read (NaN is fine there).
    params : dict, optional
        The rule's per-deputy inputs (``{"rho_m": ..}`` for the circle designs): numbers or arrays of N.
    velocity, forces, force_options, epoch, moon_inclination_deg, moon_phase_deg, spacecraft, constants, threads
        As in :func:`propagate` (the forces set the frame's true rate of the rotating convention).

    Returns
    -------
    dict
        ``"rotating"`` and ``"inertial"``: (N, 6) float64, the initialized states in both velocity conventions;
        ``"valid"``: (N,) bool, False where the rule has no solution (those rows are NaN).
    """
    case = _case(chief, constants, forces, force_options, epoch, moon_inclination_deg, moon_phase_deg, spacecraft)
    params = params or {}
    keys = list(params)
    cols = [_values("--param", k, params[k]) for k in keys]
    rows = max((c.size for c in cols), default=1)
    values = (_np.stack([_np.broadcast_to(c, (rows,)) for c in cols], axis=1) if keys
              else _np.zeros((1, 0), dtype=_np.float64))
    return _core.init(str(rule), case, deputies, str(velocity), keys, _np.ascontiguousarray(values),
                      _threads(threads))


def _tqdm_progress():
    try:
        from tqdm import tqdm  # optional: a bar when installed
    except ImportError:
        return None, None
    bar = {}

    def callback(done, total):
        if "bar" not in bar:
            bar["bar"] = tqdm(total=total, initial=done, unit="sample", desc="relmc")
        b = bar["bar"]
        b.update(done - b.n)

    def close():
        if "bar" in bar:
            bar["bar"].close()

    return callback, close


def run(study, *, output=None, threads=0, progress=None, force=False, resume=False):
    """Run a study into its HDF5 result file, as ``relmc run`` does.

    Parameters
    ----------
    study : str, os.PathLike or dict
        A study file's path, a TOML text (any string holding a newline or starting with ``[``), or a dict of
        tables as the TOML would hold them (docs/studies.md documents every key; :func:`study_toml` shows the
        text a dict becomes).
    output : str, optional
        The result file (default: the study's ``[output] path``, relative to the working directory).
    threads : int
        Worker threads, 0 to 1024 (``relmc run --threads``); 0: all cores. Results do not depend on it.
    progress : None, bool or callable
        ``callable(samples_done, samples_total)`` after each chunk; None: a tqdm bar when tqdm is installed, else
        nothing; True: tqdm, else the command line's meter on stderr; False: nothing. An exception from the
        callable stops the run cleanly and is raised.
    force, resume : bool
        Overwrite an existing file; finish an interrupted run of the same study (its completed chunks kept).

    Returns
    -------
    dict
        ``path``, ``samples_done``, ``samples_total``, ``samples_this_run``, ``seconds``, ``threads``,
        ``summary`` (the command line's summary table), ``already_complete``, ``interrupted``.

    Raises
    ------
    KeyboardInterrupt
        After Ctrl-C (SIGINT) or SIGTERM: the chunks in progress finish and the file holds every completed chunk;
        ``relmc.run(study, resume=True)`` (or ``relmc run STUDY --resume``) completes it. A second Ctrl-C ends the
        process at once, as on the command line.
    InputError
        A study or output problem, with the command line's message.
    """
    if isinstance(study, dict):
        text, label, from_file = study_toml(study), "<dict>", False
    elif isinstance(study, _os.PathLike) or (isinstance(study, str) and "\n" not in study
                                            and not study.lstrip().startswith("[")):
        text, label, from_file = "", _os.fspath(study), True
    elif isinstance(study, str):
        text, label, from_file = study, "<string>", False
    else:
        raise TypeError("study: expected a path, a TOML string or a dict")
    if not (progress is None or isinstance(progress, bool) or callable(progress)):
        raise TypeError(f"progress: expected None, True, False or a callable(samples_done, samples_total), got "
                        f"{type(progress).__name__}")
    close = None
    meter = False
    callback = None
    if callable(progress):
        callback = progress
    elif progress is None or progress is True:
        callback, close = _tqdm_progress()
        meter = progress is True and callback is None
    try:
        out = _core.run(text, label, from_file, None if output is None else _os.fspath(output), _threads(threads),
                        bool(force), bool(resume), callback, meter)
    finally:
        if close is not None:
            close()
    if out["interrupted"]:
        raise KeyboardInterrupt(f"relmc: interrupted: {out['samples_done']} of {out['samples_total']} samples are in "
                                f"{out['path']}; finish with relmc.run(..., resume=True)")
    return out


def models():
    """The prediction models of the registry: list of dicts with ``name``, ``source`` (paper and equations),
    ``validity``, ``chief_inputs``, ``options`` (name, unit, meaning, default, min, max, whole, domain) and
    ``velocity`` (the convention the model predicts in). ``relmc models --json`` prints the same registry."""
    return _core.models()


def rules():
    """The initialization rules of the registry: list of dicts with ``name``, ``source``, ``validity``, ``solves``
    (the components the rule sets), ``needs`` (its per-deputy parameters, e.g. rho_m) and ``velocity``."""
    return _core.rules()


def forces():
    """The truth's forces of the registry: list of dicts with ``name``, ``source``, ``validity``, ``required`` and
    ``options`` (name, unit, default, domain, meaning; set them with ``force_options={"FORCE.NAME": value}``)."""
    return _core.forces()
