"""Parameter sweeps as labelled data: ``sweep`` (one parameter) and ``sweep_grid`` (two parameters).

A sweep runs eq. (17) at every parameter value through the engine (``gearlib.engine.run``: the fast
phase-aligned RK4 kernel, all points together, in parallel) and returns an ``xarray.Dataset`` with dims
(name, sample): Poincare X and X' once per mesh period (the sampling period follows the swept Omega), the
extremes of X and of the dynamic load Fk over the integrator's steps, the impact state
(``analysis.impact_codes``) and a status per point; every parameter is an attribute and
``ds.to_netcdf(path)`` round-trips. A diverging point is marked (status 1, NaN data) and the sweep goes on.
Results are bit-identical whatever the chunking, batching or thread count.

``start="continue-forward"`` / ``"continue-backward"`` seed each value from the previous value's final state
(path following through coexisting attractors, as in a slow experiment); those runs are sequential.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from . import engine as _engine
from .analysis import IMPACT_STATES, impact_codes
from .engine import LLE_PERIODS, PERIODS, START_MODES, STEPS_PER_PERIOD, TRANSIENT, Points
from .model import Params
from .validate import choice, integer, renamed

__all__ = ["sweep", "sweep_grid", "SWEEPABLE", "START_MODES", "KEEP_MODES", "RENAMED"]

SWEEPABLE = ("Omega", "zeta", "b", "mu", "Fm", "Fa", "phi")
KEEP_MODES = ("poincare", "series")
#: Keyword arguments of earlier versions, refused with the new name.
RENAMED = {"record": "periods=", "lle_periods": "lle=N (N averaging periods; lle=True takes 300)"}
#: Averaging periods of the Lyapunov exponent for ``lle=True``.
SWEEP_LLE_PERIODS = 300


def _values(name, values):
    choice("name", name, SWEEPABLE, "sweepable parameter")
    values = np.asarray(values, dtype=float).ravel()
    if values.size == 0:
        raise ValueError("values=[] is empty, allowed: at least one value")
    return values


def _points(params, name, values):
    """The points of a one-parameter sweep: a ``Points`` batch when ``name`` is a per-point field (no Params
    per value), else one validated Params per value (mu enters the coefficient tables)."""
    if not isinstance(params, Params):
        raise ValueError(f"params={params!r} must be a gearlib.Params")
    if name in _engine.POINT_FIELDS:
        return Points.of(params, **{name: values})
    return [params.replace(**{name: float(v)}) for v in values]


def _lle_periods(lle):
    if lle is True:
        return SWEEP_LLE_PERIODS
    if lle is False or lle is None or lle == 0:
        return 0
    return integer("lle", lle, 1, 10**7)


def _dataset(res, dims, coords, shape, b, params, settings, Q, keep):
    periods = res["poincare_X"].shape[1]
    rs = lambda a, *tail: a.reshape(*shape, *tail)  # noqa: E731
    ext = res["extremes"]
    codes = impact_codes(ext[:, 0], ext[:, 1], b)
    impact = np.array(["diverged" if c < 0 else IMPACT_STATES[c] for c in codes], dtype=object)
    data = {
        "poincare_X": (dims + ("sample",), rs(res["poincare_X"], periods)),
        "poincare_V": (dims + ("sample",), rs(res["poincare_V"], periods)),
        "x_min": (dims, rs(ext[:, 0])), "x_max": (dims, rs(ext[:, 1])),
        "Fk_min": (dims, rs(ext[:, 2])), "Fk_max": (dims, rs(ext[:, 3])),
        "status": (dims, rs(res["status"])), "impact": (dims, rs(impact).astype(str)),
        "final_X": (dims, rs(res["final"][:, 0])), "final_V": (dims, rs(res["final"][:, 1])),
    }
    if keep == "series":
        nsq = res["series_X"].shape[1]
        data["X_series"] = (dims + ("t",), rs(res["series_X"], nsq))
        data["V_series"] = (dims + ("t",), rs(res["series_V"], nsq))
        coords = dict(coords, u=("t", np.arange(nsq) / Q))
    if settings.get("transient") == _engine.AUTO:  # the transient periods each point ran
        data["transient_periods"] = (dims, rs(res["transient"]))
    ds = xr.Dataset(data, coords=dict(coords, sample=np.arange(periods)))
    attrs = {k: (v if isinstance(v, (int, float, str)) else str(v)) for k, v in params.as_dict().items()}
    attrs.update(settings)
    attrs["swept"] = ",".join(dims)
    attrs["status_meaning"] = "0 ok, 1 diverged"
    attrs["elapsed_s"] = float(res["elapsed_s"])
    ds.attrs = attrs
    ds["poincare_X"].attrs["long_name"] = "X at integer mesh phase (Poincare section)"
    if "u" in ds.coords:
        ds["u"].attrs["long_name"] = "mesh phase since the start of the series"
    return ds


def _b_of(points):
    return points.field("b") if isinstance(points, Points) else np.array([p.b for p in points])


def sweep(params: Params, name: str, values, transient: int = TRANSIENT, periods: int = PERIODS,
          steps_per_period: int = STEPS_PER_PERIOD, start: str = "zero", keep: str = "poincare", *,
          x0: float = 0.0, v0: float = 0.0, series_periods: int = 64, samples_per_period: int = 32,
          lle=False, progress=None, client=None, **old) -> xr.Dataset:
    """sweep(params, name, values, transient=500, periods=200, steps_per_period=256, start="zero",
    keep="poincare", *, x0=0.0, v0=0.0, series_periods=64, samples_per_period=32, lle=False,
    progress=None, client=None) -> xarray.Dataset

    Integrate eq. (17) at every value of parameter ``name`` (one of ``SWEEPABLE``) with the other fields of
    ``params``: ``transient`` mesh periods discarded, ``periods`` recorded (one Poincare point each);
    ``transient="auto"``: each point's transient ends once its Poincare sequence has converged to a
    periodic orbit, at most 500 periods (``engine.run_batch``; variable ``transient_periods``).
    ``start``: "zero" (every point from (x0, v0), parallel), "continue-forward" / "continue-backward"
    (each value from the previous value's final state). ``keep="series"`` also stores X, X' over the last
    ``series_periods`` periods at ``samples_per_period`` uniform samples per period (for spectra).
    ``lle``: False, True (the largest Lyapunov exponent of every point over 300 periods from its final
    state, variable ``lle``, per unit tau) or the number of averaging periods.
    ``progress``: None (a tqdm bar for sweeps estimated longer than a few seconds), True or False.
    ``client``: a ``dask.distributed.Client`` to spread a "zero"-start sweep over its workers in chunks
    (results are identical to a local run).
    Returns a Dataset with dims (name, sample): poincare_X, poincare_V, x_min, x_max, Fk_min, Fk_max,
    status, impact, final_X, final_V (+ X_series, V_series over (name, t), lle).
    """
    renamed(old, RENAMED, "sweep")
    values = _values(name, values)
    choice("start", start, START_MODES, "start mode")
    choice("keep", keep, KEEP_MODES, "keep mode")
    transient = _engine.transient_arg(transient)
    periods = integer("periods", periods, 1, 10**6)
    S = integer("steps_per_period", steps_per_period, 8, 65536)
    Q = integer("samples_per_period", samples_per_period, 4, 4096)
    series_periods = integer("series_periods", series_periods, 1, 10**6)
    n_lle = _lle_periods(lle)
    x0, v0 = _engine.check_state(x0, v0)
    points = _points(params, name, values)
    if client is not None:
        if start != "zero":
            raise ValueError(f"start={start!r} cannot run on a dask client, allowed there: 'zero'")
        return _sweep_dask(client, params, name, values, dict(
            transient=transient, periods=periods, steps_per_period=S, keep=keep, x0=x0, v0=v0,
            series_periods=series_periods, samples_per_period=Q, lle=n_lle))
    n_series = min(series_periods, periods) if keep == "series" else 0
    res = _engine.run(points, x0, v0, transient=transient, periods=periods, steps_per_period=S, start=start,
                      samples_per_period=Q, series_periods=n_series, progress=progress)
    settings = {"name": name, "transient": transient, "periods": periods, "steps_per_period": S, "start": start,
                "keep": keep, "x0": x0, "v0": v0, "samples_per_period": Q}
    ds = _dataset(res, (name,), {name: values}, (values.size,), _b_of(points), params, settings, Q, keep)
    if n_lle:
        ds["lle"] = ((name,), _engine.lyapunov_many(points, res["final"][:, 0], res["final"][:, 1], transient=0,
                                                    periods=n_lle, steps_per_period=S))
        ds.attrs["lle_periods"] = n_lle
    return ds


def sweep_grid(params: Params, name1: str, values1, name2: str, values2, transient: int = TRANSIENT,
               periods: int = 100, steps_per_period: int = STEPS_PER_PERIOD, *, x0: float = 0.0,
               v0: float = 0.0, progress=None, **old) -> xr.Dataset:
    """sweep_grid(params, name1, values1, name2, values2, transient=500, periods=100,
    steps_per_period=256, *, x0=0.0, v0=0.0, progress=None) -> xarray.Dataset

    A 2-D parameter map: every (value1, value2) pair from (x0, v0); dims (name1, name2, sample), the same
    variables as ``sweep``."""
    renamed(old, RENAMED, "sweep_grid")
    v1 = _values(name1, values1)
    v2 = _values(name2, values2)
    if name1 == name2:
        raise ValueError(f"name2={name2!r} must differ from name1")
    transient = _engine.transient_arg(transient)
    periods = integer("periods", periods, 1, 10**6)
    S = integer("steps_per_period", steps_per_period, 8, 65536)
    x0, v0 = _engine.check_state(x0, v0)
    if name1 in _engine.POINT_FIELDS and name2 in _engine.POINT_FIELDS:
        a, c = np.meshgrid(v1, v2, indexing="ij")
        points = Points.of(params, **{name1: a.ravel(), name2: c.ravel()})
    else:
        points = [params.replace(**{name1: float(a), name2: float(c)}) for a in v1 for c in v2]
    res = _engine.run(points, x0, v0, transient=transient, periods=periods, steps_per_period=S, progress=progress)
    settings = {"name": f"{name1},{name2}", "transient": transient, "periods": periods, "steps_per_period": S,
                "start": "zero", "keep": "poincare", "x0": x0, "v0": v0}
    return _dataset(res, (name1, name2), {name1: v1, name2: v2}, (v1.size, v2.size), _b_of(points), params,
                    settings, 4, "poincare")


def _sweep_chunk(params, name, values, kw):
    kw = dict(kw)
    return sweep(params, name, values, kw.pop("transient"), kw.pop("periods"), kw.pop("steps_per_period"), "zero",
                 kw.pop("keep"), progress=False, **kw)


def _sweep_dask(client, params, name, values, kw):
    n_workers = max(1, len(client.scheduler_info().get("workers", {})))
    nchunks = max(1, min(values.size, 4 * n_workers))
    chunks = [c for c in np.array_split(values, nchunks) if c.size]
    futures = [client.submit(_sweep_chunk, params, name, c, kw, pure=False) for c in chunks]
    parts = client.gather(futures)
    ds = xr.concat(parts, dim=name)
    ds.attrs = dict(parts[0].attrs)
    ds.attrs["elapsed_s"] = float(sum(p.attrs["elapsed_s"] for p in parts))
    ds.attrs["dask_chunks"] = len(parts)
    return ds
