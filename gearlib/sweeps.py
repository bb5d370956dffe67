"""Parameter sweeps as labelled data: ``sweep`` (one parameter) and ``sweep_grid`` (two parameters).

A sweep integrates eq. (17) at every parameter value with the fast phase-aligned RK4 kernel
(``gearlib.kernels.run_points``: all points advance together, the inner loop over points, in parallel over
chunks of points) and returns an ``xarray.Dataset`` with dims (name, sample): Poincare X and X' once per mesh
period (the sampling period follows the swept Omega), the extremes of X and of the dynamic load Fk over the
integrator's steps, the impact state and a status per point; every parameter is an attribute and
``ds.to_netcdf(path)`` round-trips. A diverging point is marked (status 1, NaN data) and the sweep goes on.
Every point is computed by the same arithmetic whatever the chunking, batching or thread count, so results
are bit-identical.

``start="continue-forward"`` / ``"continue-backward"`` seed each value from the previous value's final state
(path following through coexisting attractors, as in a slow experiment); those runs are sequential.
"""
from __future__ import annotations

import math
import time

import numpy as np
import xarray as xr

from . import kernels as _k
from .integrate import STEPS_PER_PERIOD, lyapunov_many, point_arrays, step_tables, _int_arg, _float_arg
from .analysis import IMPACT_STATES as IMPACT_NAMES, _impact_codes
from .model import Params

__all__ = ["sweep", "sweep_grid", "SWEEPABLE", "START_MODES", "KEEP_MODES", "impact_codes"]

SWEEPABLE = ("Omega", "zeta", "b", "mu", "Fm", "Fa", "phi")
START_MODES = ("zero", "continue-forward", "continue-backward")
KEEP_MODES = ("poincare", "series")
#: Show a progress bar when a sweep is estimated to take longer than this [s].
PROGRESS_AFTER_S = 3.0
#: Rough cost of one RK4 point-step on one core, for the progress estimate only [s].
STEP_COST_S = 6e-9
#: Points per batch when a progress bar is shown.
BATCH = 512


def impact_codes(x_min, x_max, b):
    """Impact state code per point by the paper's definitions (``analysis.impact_state``): 0 none,
    1 single-sided, 2 double-sided; -1 where the extremes are not finite (a diverged point)."""
    lo, hi, bb = np.broadcast_arrays(np.asarray(x_min, float), np.asarray(x_max, float), np.asarray(b, float))
    ok = np.isfinite(lo) & np.isfinite(hi)
    return np.where(ok, _impact_codes(np.where(ok, lo, 0.0), np.where(ok, hi, 0.0), bb), -1)


def _check(name, values, start, keep):
    if name not in SWEEPABLE:
        raise ValueError(f"name={name!r} is not a sweepable parameter, allowed: {', '.join(SWEEPABLE)}")
    values = np.asarray(values, dtype=float).ravel()
    if values.size == 0:
        raise ValueError("values=[] is empty, allowed: at least one value")
    if start not in START_MODES:
        raise ValueError(f"start={start!r} is not a start mode, allowed: {', '.join(START_MODES)}")
    if keep not in KEEP_MODES:
        raise ValueError(f"keep={keep!r} is not a keep mode, allowed: {', '.join(KEEP_MODES)}")
    return values


def run_batch(plist, x0, v0, transient, record, S, Q, n_series):
    """run_batch(plist, x0, v0, transient, record, S, Q, n_series) -> dict of arrays

    Run the sweep kernel on any list of points (Params, or objects with the same per-point fields and
    table fields): grouped by shared coefficient tables, one parallel kernel call per group. Returns
    pX, pV (P, record), ext (P, 4), status (P,), final (P, 2), sX, sV (P, n_series*Q)."""
    P = len(plist)
    out = {
        "pX": np.full((P, record), np.nan), "pV": np.full((P, record), np.nan),
        "ext": np.full((P, 4), np.nan), "status": np.zeros(P, np.int64), "final": np.full((P, 2), np.nan),
        "sX": np.full((P, n_series * Q), np.nan), "sV": np.full((P, n_series * Q), np.nan),
    }
    groups = {}
    for i, p in enumerate(plist):
        groups.setdefault((p.gear, p.stiffness, p.friction, p.damping, p.mu), []).append(i)
    for idx in groups.values():
        idx = np.asarray(idx)
        chunk = _k.chunk_size(idx.size, _k.numba_threads())
        grid, K, D, C, Sn = step_tables(plist[idx[0]], S)
        sj, sth = _k.sample_positions(grid, Q)
        T, z2, Fm, Ac, As, b = point_arrays([plist[i] for i in idx])
        n = idx.size
        pX = np.empty((n, record)); pV = np.empty((n, record)); ext = np.empty((n, 4))
        st = np.empty(n, np.int64); fin = np.empty((n, 2))
        sX = np.full((n, n_series * Q), np.nan); sV = np.full((n, n_series * Q), np.nan)
        _k.run_points(np.ascontiguousarray(x0[idx]), np.ascontiguousarray(v0[idx]), T, z2, Fm, Ac, As, b,
                      grid, K, D, C, Sn, transient, record, sj, sth, n_series, pX, pV, ext, st, fin, sX, sV,
                      chunk)
        out["pX"][idx], out["pV"][idx], out["ext"][idx] = pX, pV, ext
        out["status"][idx], out["final"][idx], out["sX"][idx], out["sV"][idx] = st, fin, sX, sV
    return out


def _merge(parts, P, record, nsq):
    out = {"pX": np.empty((P, record)), "pV": np.empty((P, record)), "ext": np.empty((P, 4)),
           "status": np.empty(P, np.int64), "final": np.empty((P, 2)), "sX": np.empty((P, nsq)),
           "sV": np.empty((P, nsq))}
    for sl, r in parts:
        for k in out:
            out[k][sl] = r[k]
    return out


def _progress(total, show):
    if not show:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:  # pragma: no cover
        return None
    return tqdm(total=total, unit="pt", desc="sweep")


def _points(params, assignments):
    """Params for each point; ValueError names the field and the value that is out of range."""
    return [params.replace(**a) for a in assignments]


def _execute(plist, transient, record, S, start, keep, x0, v0, series_periods, Q, progress):
    P = len(plist)
    n_series = min(series_periods, record) if keep == "series" else 0
    est = P * (transient + record) * S * STEP_COST_S / max(1, _k.numba_threads())
    show = progress if progress is not None else est > PROGRESS_AFTER_S
    bar = _progress(P, show)
    t0 = time.perf_counter()
    if start == "zero":
        X0 = np.full(P, x0, dtype=float)
        V0 = np.full(P, v0, dtype=float)
        parts = []
        step = BATCH if bar is not None else P
        for lo in range(0, P, step):
            sl = slice(lo, min(P, lo + step))
            parts.append((sl, run_batch(plist[sl], X0[sl], V0[sl], transient, record, S, Q, n_series)))
            if bar is not None:
                bar.update(sl.stop - sl.start)
        res = _merge(parts, P, record, n_series * Q)
    else:
        order = range(P) if start == "continue-forward" else range(P - 1, -1, -1)
        parts = []
        x, v = float(x0), float(v0)
        for i in order:
            r = run_batch([plist[i]], np.array([x]), np.array([v]), transient, record, S, Q, n_series)
            parts.append((slice(i, i + 1), r))
            if r["status"][0] == 0:
                x, v = r["final"][0]
            else:  # after a divergence, restart the path from the initial state
                x, v = float(x0), float(v0)
            if bar is not None:
                bar.update(1)
        res = _merge(parts, P, record, n_series * Q)
    if bar is not None:
        bar.close()
    res["elapsed"] = time.perf_counter() - t0
    return res


def _dataset(res, dims, coords, shape, plist, params, settings, Q, keep):
    record = res["pX"].shape[1]
    rs = lambda a, *tail: a.reshape(*shape, *tail)  # noqa: E731
    b = np.array([p.b for p in plist])
    codes = impact_codes(res["ext"][:, 0], res["ext"][:, 1], b)
    impact = np.array(["diverged" if c < 0 else IMPACT_NAMES[c] for c in codes], dtype=object)
    data = {
        "poincare_X": (dims + ("sample",), rs(res["pX"], record)),
        "poincare_V": (dims + ("sample",), rs(res["pV"], record)),
        "x_min": (dims, rs(res["ext"][:, 0])), "x_max": (dims, rs(res["ext"][:, 1])),
        "Fk_min": (dims, rs(res["ext"][:, 2])), "Fk_max": (dims, rs(res["ext"][:, 3])),
        "status": (dims, rs(res["status"])), "impact": (dims, rs(impact).astype(str)),
        "final_X": (dims, rs(res["final"][:, 0])), "final_V": (dims, rs(res["final"][:, 1])),
    }
    if keep == "series":
        nsq = res["sX"].shape[1]
        data["X_series"] = (dims + ("t",), rs(res["sX"], nsq))
        data["V_series"] = (dims + ("t",), rs(res["sV"], nsq))
        coords = dict(coords, u=("t", np.arange(nsq) / Q))
    ds = xr.Dataset(data, coords=dict(coords, sample=np.arange(record)))
    attrs = {}
    for k, v in params.as_dict().items():
        attrs[k] = v if isinstance(v, (int, float, str)) else str(v)
    attrs.update(settings)
    attrs["swept"] = ",".join(dims)
    attrs["status_meaning"] = "0 ok, 1 diverged"
    attrs["elapsed_s"] = float(res["elapsed"])
    ds.attrs = attrs
    ds["poincare_X"].attrs["long_name"] = "X at integer mesh phase (Poincare section)"
    if "u" in ds.coords:
        ds["u"].attrs["long_name"] = "mesh phase since the start of the series"
    return ds


def sweep(params: Params, name: str, values, transient: int = 500, record: int = 200,
          steps_per_period: int = STEPS_PER_PERIOD, start: str = "zero", keep: str = "poincare", *,
          x0: float = 0.0, v0: float = 0.0, series_periods: int = 64, samples_per_period: int = 32,
          lle: bool = False, lle_periods: int = 300, progress=None, client=None) -> xr.Dataset:
    """sweep(params, name, values, transient=500, record=200, steps_per_period=256, start="zero",
    keep="poincare", *, x0=0.0, v0=0.0, series_periods=64, samples_per_period=32, lle=False,
    lle_periods=300, progress=None, client=None) -> xarray.Dataset

    Integrate eq. (17) at every value of parameter ``name`` (one of ``SWEEPABLE``) with the other fields of
    ``params``: ``transient`` mesh periods discarded, ``record`` recorded (one Poincare point each).
    ``start``: "zero" (every point from (x0, v0), parallel), "continue-forward" / "continue-backward"
    (each value from the previous value's final state). ``keep="series"`` also stores X, X' over the last
    ``series_periods`` periods at ``samples_per_period`` uniform samples per period (for spectra).
    ``lle=True`` adds the largest Lyapunov exponent per point (``lle`` variable, per unit tau).
    ``progress``: None (a tqdm bar for sweeps estimated longer than a few seconds), True or False.
    ``client``: a ``dask.distributed.Client`` to spread a "zero"-start sweep over its workers in chunks
    (results are identical to a local run).
    Returns a Dataset with dims (name, sample): poincare_X, poincare_V, x_min, x_max, Fk_min, Fk_max,
    status, impact, final_X, final_V (+ X_series, V_series over (name, t), lle).
    """
    values = _check(name, values, start, keep)
    transient = _int_arg("transient", transient, 0, 10**7)
    record = _int_arg("record", record, 1, 10**6)
    S = _int_arg("steps_per_period", steps_per_period, 8, 65536)
    Q = _int_arg("samples_per_period", samples_per_period, 4, 4096)
    series_periods = _int_arg("series_periods", series_periods, 1, 10**6)
    x0 = _float_arg("x0", x0)
    v0 = _float_arg("v0", v0)
    plist = _points(params, [{name: float(v)} for v in values])
    if client is not None:
        if start != "zero":
            raise ValueError(f"start={start!r} cannot run on a dask client, allowed there: 'zero'")
        return _sweep_dask(client, params, name, values, transient, record, S, keep, x0, v0,
                           series_periods, Q, lle, lle_periods)
    res = _execute(plist, transient, record, S, start, keep, x0, v0, series_periods, Q, progress)
    settings = {"name": name, "transient": transient, "record": record, "steps_per_period": S, "start": start,
                "keep": keep, "x0": x0, "v0": v0, "samples_per_period": Q}
    ds = _dataset(res, (name,), {name: values}, (values.size,), plist, params, settings, Q, keep)
    if lle:
        ds["lle"] = ((name,), lyapunov_many(plist, res["final"][:, 0], res["final"][:, 1], 0, lle_periods, S))
        ds.attrs["lle_periods"] = lle_periods
    return ds


def sweep_grid(params: Params, name1: str, values1, name2: str, values2, transient: int = 500,
               record: int = 100, steps_per_period: int = STEPS_PER_PERIOD, *, x0: float = 0.0,
               v0: float = 0.0, progress=None) -> xr.Dataset:
    """sweep_grid(params, name1, values1, name2, values2, transient=500, record=100,
    steps_per_period=256, *, x0=0.0, v0=0.0, progress=None) -> xarray.Dataset

    A 2-D parameter map: every (value1, value2) pair from (x0, v0); dims (name1, name2, sample), the same
    variables as ``sweep``."""
    v1 = _check(name1, values1, "zero", "poincare")
    v2 = _check(name2, values2, "zero", "poincare")
    if name1 == name2:
        raise ValueError(f"name2={name2!r} must differ from name1")
    transient = _int_arg("transient", transient, 0, 10**7)
    record = _int_arg("record", record, 1, 10**6)
    S = _int_arg("steps_per_period", steps_per_period, 8, 65536)
    plist = _points(params, [{name1: float(a), name2: float(c)} for a in v1 for c in v2])
    res = _execute(plist, transient, record, S, "zero", "poincare", x0, v0, 1, 4, progress)
    settings = {"name": f"{name1},{name2}", "transient": transient, "record": record, "steps_per_period": S,
                "start": "zero", "keep": "poincare", "x0": x0, "v0": v0}
    return _dataset(res, (name1, name2), {name1: v1, name2: v2}, (v1.size, v2.size), plist, params,
                    settings, 4, "poincare")


def _sweep_chunk(params, name, values, transient, record, S, keep, x0, v0, series_periods, Q, lle, lle_periods):
    return sweep(params, name, values, transient, record, S, "zero", keep, x0=x0, v0=v0,
                 series_periods=series_periods, samples_per_period=Q, lle=lle, lle_periods=lle_periods,
                 progress=False)


def _sweep_dask(client, params, name, values, transient, record, S, keep, x0, v0, series_periods, Q, lle,
                lle_periods):
    n_workers = max(1, len(client.scheduler_info().get("workers", {})))
    nchunks = max(1, min(values.size, 4 * n_workers))
    chunks = np.array_split(values, nchunks)
    futures = [client.submit(_sweep_chunk, params, name, c, transient, record, S, keep, x0, v0,
                             series_periods, Q, lle, lle_periods, pure=False) for c in chunks if c.size]
    parts = client.gather(futures)
    ds = xr.concat(parts, dim=name)
    ds.attrs = dict(parts[0].attrs)
    ds.attrs["elapsed_s"] = float(sum(p.attrs["elapsed_s"] for p in parts))
    ds.attrs["dask_chunks"] = len(parts)
    return ds
