"""relmc.open: a result file (docs/hdf5-schema.md) as pandas DataFrames and an xarray Dataset.

The layout is read from the file itself, never from a list kept here: the rules and models from the root attributes,
the columns of every table from its compound type, the statistics of ``error_vs_time`` from the datasets present
(any ``p<digits>`` is a quantile: p50 = 0.5, p99 = 0.99, p999 = 0.999, p99_9 = 0.999; or a dataset's ``quantile``
attribute), and each dataset's axes from its attached dimension scales (``/time/t``: time), so that new
statistics, quantiles or per-sweep-point axes appear without a change here.
"""

from __future__ import annotations

import decimal
import re

import numpy as np

from . import _core

_QUANTILE = re.compile(r"^p(\d+)(?:[._](\d+))?$")


def _text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def _frame(ds):
    import pandas as pd

    df = pd.DataFrame(ds[()])
    for name in df.columns:
        if df[name].dtype == object and len(df) and isinstance(df[name].iloc[0], bytes):
            df[name] = df[name].str.decode("utf-8")
    return df


def _quantile_of(name, ds):
    if "quantile" in ds.attrs:
        return float(ds.attrs["quantile"])
    m = _QUANTILE.match(name)
    if not m:
        return None
    whole, frac = m.group(1), m.group(2)
    # p5 = 5 %, p50 = 50 %, p999 = 99.9 %, p9999 = 99.99 %, p99_9 = 99.9 %; the decimal percentage / 100, rounded once
    percent = f"{whole}.{frac}" if frac is not None else whole if len(whole) <= 2 else f"{whole[:2]}.{whole[2:]}"
    return float(decimal.Decimal(percent) / 100)


def _axes(ds, n_time, n_sweep):
    """Dimension names of a dataset: its attached scales' names, else by length (time, sweep_point)."""
    names = []
    for k, dim in enumerate(ds.dims):
        label = None
        if len(dim):
            label = dim[0].name.rsplit("/", 1)[-1]
            label = {"t": "time", "points": "sweep_point", "sample_index": "sample"}.get(label, label)
        if label is None and dim.label:
            label = dim.label
        if label is None:
            size = ds.shape[k]
            label = "time" if size == n_time and "time" not in names else (
                "sweep_point" if size == n_sweep and "sweep_point" not in names else f"dim_{k}")
        names.append(label)
    return names


class Results:
    """A relmc result file, read into memory.

    ``error_vs_time`` holds a variable a metric and statistic group as stored: ``position_error`` (rule, model,
    quantile, time), ``position_error_count`` / ``_mean`` / ... (rule, model, time), and with a sweep
    ``position_error_by_sweep_point`` (rule, model, quantile, sweep_point, time) with the swept values as coordinates.

    Attributes
    ----------
    attrs : dict
        The root attributes (study_name, status, samples_done, rules, models, engine_version, ...).
    rules, models : list of str
    study_toml : str
        The study text the file was made from.
    samples : pandas.DataFrame
        ``/samples``: each sample's drawn inputs (one row a sample, ``sample_index`` the key).
    truth : dict rule -> DataFrame
        ``/results/<rule>/truth/samples``: initialized state, truth status, drift.
    errors : dict (rule, model) -> DataFrame
        ``/results/<rule>/<model>/samples``: each sample's prediction error against truth.
    summaries : pandas.DataFrame
        Every ``summary`` table stacked, with ``rule`` and ``model`` (``truth`` for the truth's table) columns.
    error_vs_time : xarray.Dataset or pandas.DataFrame
        One variable a metric (``position_error``, ...), dimensions (rule, model, quantile or statistic axes as
        stored, time, ...), coordinates named; with xarray missing, one long DataFrame (rule, model, metric,
        statistic, quantile, the axes as stored, e.g. sweep_point with the swept values by name, time, value).
    time : numpy.ndarray
        ``/time/t`` (units in ``time_units``: ``s`` or ``orbit``).
    trajectory_samples : numpy.ndarray
        ``/trajectories/sample_index``: the samples whose trajectories the file stores, sorted (empty without
        trajectories); :meth:`trajectory` reads one of them.
    """

    def __init__(self, path):
        import h5py

        self.path = str(path)
        if h5py.is_hdf5(self.path):  # else h5py's own error below says what the file is not
            _core._finish_checkpoint(self.path)
        with h5py.File(self.path, "r") as f:
            self.attrs = {k: (_text(v) if isinstance(v, bytes) else
                              [_text(x) for x in v] if isinstance(v, np.ndarray) and v.dtype.kind in "OSU" else v)
                          for k, v in f.attrs.items()}
            self.rules = [_text(r) for r in f.attrs["rules"]]
            self.models = [_text(m) for m in f.attrs["models"]]
            self.study_toml = _text(f["/study/text"][()])
            self.time = f["/time/t"][()]
            self.time_units = _text(f["/time/t"].attrs.get("units", ""))
            self.samples = _frame(f["/samples"])
            self.sweep = {_text(k): f["/sweep"][_text(k)][()] for k in f["/sweep"].attrs.get("parameters", [])} \
                if "/sweep" in f else {}
            self.sweep_points = f["/sweep/points"][()] if "/sweep/points" in f else None
            self.trajectory_samples = (f["/trajectories/sample_index"][()] if "/trajectories/sample_index" in f
                                       else np.zeros(0, dtype=np.uint64))
            self.truth = {}
            self.errors = {}
            summaries = []
            for rule in self.rules:
                g = f["/results"][rule]
                self.truth[rule] = _frame(g["truth/samples"])
                for name in [*self.models, "truth"]:
                    if name in g and "summary" in g[name]:
                        s = _frame(g[name]["summary"])
                        s.insert(0, "model", name)
                        s.insert(0, "rule", rule)
                        summaries.append(s)
                for model in self.models:
                    self.errors[(rule, model)] = _frame(g[model]["samples"])
            import pandas as pd

            self.summaries = pd.concat(summaries, ignore_index=True) if summaries else pd.DataFrame()
            self.error_vs_time = self._read_error_vs_time(f)

    def _read_error_vs_time(self, f):
        import h5py

        n_time = len(self.time)
        n_sweep = 0 if self.sweep_points is None else len(self.sweep_points)
        # metric -> statistic -> (rule, model) -> (array, axis names, attrs)
        found = {}
        for rule in self.rules:
            for model in self.models:
                path = f"/results/{rule}/{model}/error_vs_time"
                if path not in f:
                    continue
                for metric, g in f[path].items():
                    # statistics of the metric, and of its subgroups (by_sweep_point: one row a sweep point) as the
                    # variable <metric>_<subgroup>
                    def visit(name, ds, metric=metric):
                        if not isinstance(ds, h5py.Dataset):
                            return
                        group, _, stat = name.rpartition("/")
                        var = metric if not group else f"{metric}_{group.replace('/', '_')}"
                        found.setdefault(var, {}).setdefault(stat, {})[(rule, model)] = (
                            ds[()], _axes(ds, n_time, n_sweep), dict(ds.attrs), _quantile_of(stat, ds))

                    g.visititems(visit)
        try:
            import xarray as xr
        except ImportError:
            return self._error_vs_time_frame(found)
        variables = {}
        for metric, stats in found.items():
            quantiles = sorted({v[3] for s in stats.values() for v in s.values() if v[3] is not None})
            names = {s for s, v in stats.items() if next(iter(v.values()))[3] is None}
            parts = {}
            if quantiles:
                parts[metric] = ("quantile", quantiles, [s for s in stats if next(iter(stats[s].values()))[3]
                                                         is not None])
            for s in sorted(names):
                parts[f"{metric}_{s}"] = (None, None, [s])
            for var, (qdim, qvals, members) in parts.items():
                if qdim:
                    members = sorted(members, key=lambda s: next(iter(stats[s].values()))[3])
                sample = next(iter(stats[members[0]].values()))
                dims = ["rule", "model"] + (["quantile"] if qdim else []) + sample[1]
                shape = [len(self.rules), len(self.models)] + ([len(members)] if qdim else []) + list(sample[0].shape)
                dtype = np.float64 if qdim or sample[0].dtype.kind == "f" else sample[0].dtype
                data = np.full(shape, np.nan if dtype == np.float64 else 0, dtype=dtype)
                for q, s in enumerate(members):
                    for (rule, model), (arr, _, _, _) in stats[s].items():
                        idx = (self.rules.index(rule), self.models.index(model)) + ((q,) if qdim else ())
                        data[idx] = arr
                coords = {"rule": self.rules, "model": self.models}
                if qdim:
                    coords["quantile"] = qvals if len(qvals) == len(members) else \
                        [next(iter(stats[s].values()))[3] for s in members]
                if "time" in dims:
                    coords["time"] = ("time", self.time, {"units": self.time_units})
                if "sweep_point" in dims:
                    coords["sweep_point"] = np.arange(shape[dims.index("sweep_point")])
                    for k, key in enumerate(self.sweep):
                        coords[key] = ("sweep_point", self.sweep[key][self.sweep_points[:, k]])
                units = sample[2].get("units")
                variables[var] = xr.DataArray(data, dims=dims, coords=coords,
                                              attrs={"units": _text(units)} if units is not None else {})
        return xr.Dataset(variables, attrs={"study_name": self.attrs.get("study_name", "")})

    def _error_vs_time_frame(self, found):
        import pandas as pd

        frames = []
        for metric, stats in found.items():
            for stat, by_pair in stats.items():
                for (rule, model), (arr, axes, _, q) in by_pair.items():
                    idx = pd.MultiIndex.from_product([range(n) for n in arr.shape], names=axes)
                    df = pd.DataFrame({"value": arr.reshape(-1)}, index=idx).reset_index()
                    if "time" in df:
                        df["time"] = self.time[df["time"].to_numpy()]
                    if "sweep_point" in df:  # the swept values by name, as the Dataset's coordinates on sweep_point
                        for k, key in enumerate(self.sweep):
                            df[key] = self.sweep[key][self.sweep_points[df["sweep_point"].to_numpy(), k]]
                    df.insert(0, "quantile", q)
                    df.insert(0, "statistic", stat)
                    df.insert(0, "metric", metric)
                    df.insert(0, "model", model)
                    df.insert(0, "rule", rule)
                    frames.append(df)
        out = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
        if "sweep_point" in out:  # missing (NaN) on the rows of the statistics over all sweep points
            out["sweep_point"] = out["sweep_point"].astype("Int64")
        return out

    def trajectory(self, rule, source, sample):
        """Sample ``sample``'s stored trajectory under ``rule`` from ``source`` (``"truth"`` or a model), read from
        the file: a DataFrame with ``t`` [s] and ``x y z`` [m], ``vx vy vz`` [m/s] (LVLH; the velocity convention is
        the group's ``velocity`` attribute, docs/hdf5-schema.md). KeyError when the file keeps no trajectory of
        that sample (``trajectory_samples`` lists those it keeps: row j of ``/trajectories`` is sample
        ``trajectory_samples[j]``)."""
        import h5py
        import pandas as pd

        kept = self.trajectory_samples
        j = int(np.searchsorted(kept, sample))
        if j >= len(kept) or int(kept[j]) != int(sample):
            raise KeyError(f"sample {sample} keeps no trajectory in {self.path} "
                           f"({len(kept)} do: Results.trajectory_samples)")
        with h5py.File(self.path, "r") as f:
            g = f["/trajectories"][rule][source]
            r, v = g["r_DC_H"][j], g["v_DC_H"][j]
            t = f["/trajectories"][rule]["t"][j]
        return pd.DataFrame({"t": t, "x": r[:, 0], "y": r[:, 1], "z": r[:, 2],
                             "vx": v[:, 0], "vy": v[:, 1], "vz": v[:, 2]})

    def __repr__(self):
        return (f"<relmc.Results {self.path}: study {self.attrs.get('study_name')!r}, "
                f"{self.attrs.get('samples_done')} of {self.attrs.get('samples_total')} samples, "
                f"rules {self.rules}, models {self.models}>")


def open(path):  # noqa: A001 (the documented name)
    """Read a relmc result file (``relmc run`` / :func:`relmc.run`) into a :class:`Results`: ``samples``,
    ``truth[rule]``, ``errors[(rule, model)]``, ``summaries`` as pandas DataFrames, ``error_vs_time`` as an xarray
    Dataset with coordinates rule, model, quantile, time (and sweep_point where stored) when xarray is installed,
    else as a long DataFrame. The layout is read from the file (docs/hdf5-schema.md). A commit that a killed run
    left written but not yet applied is finished first, as the relmc commands do, so that h5py reads a whole state."""
    return Results(path)
