"""Coexisting attractors and their basins of attraction over a grid of initial states.

Every initial state (X0, X0') of an n x n grid is integrated with the same parameters, and the cells are
grouped into attractors by their Poincare sets, not by their labels (two different period-1 orbits are two
attractors; the rule of ``beyond.attractors``: ``group_attractors``). By default each cell stops early
(``early=True``, the mapper of ``beyond.attractors``): first a 4 x 4 sub-grid of probe cells runs with the
convergence and recurrence rules alone and gives the attractors known at this parameter value; then every
cell runs until its Poincare sequence is near one of them, has converged or recurred, or has run the
``transient`` budget (and then records ``periods`` points, as a fixed run). ``early=False`` runs every cell
for the fixed ``transient`` + ``periods`` and groups the records afterwards (the method before issue 23; the
two give the same grid on the light load at Omega = 2.1, 16 x 16 cells, with 8 times fewer periods:
``tests/beyond/test_basins.py``).

Cells are assigned greedily in grid order (deterministic), and attractors are numbered by their first member
in grid order. Each attractor is named by motion with the labelling rule ``analysis.decide`` applied to
``periods`` Poincare points of its first member and its largest Lyapunov exponent (``engine.lyapunov_many``
from that member's final state, as ``state`` computes it). Diverged cells form the attractor "diverged".
Basins of a periodically forced oscillator with backlash: Kahraman & Singh, J. Sound Vib. 146 (1991) 135;
Nusse & Yorke (1998).
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from .. import engine as _engine
from ..runs import executor as _executor
from ..analysis import decide, motion_label
from ..kernels import DIVERGENCE_LIMIT
from ..engine.points import Points
from ..engine.settings import LLE_PERIODS, LLE_TRANSIENT
from ..model.params import Params
from ..runs.sweeps import accuracy_attrs, cost_per_point, params_attrs
from .._validate import integer, number
from .attractors import (NN_FACTOR, REASONS, REC_HALF, REC_MIN, SET_RTOL, _orbit_set, _state_sets, _unsettled,
                         describe, group, group_attractors, _merge_same, probe, recheck, same_orbits, settle)
from .fractions import fractions  # noqa: F401  (``basins.fractions``: the fractions along a parameter)
from .settings import BASIN_PERIODS, BASIN_TRANSIENT

#: Probe cells per side of the grid (``early=True``): their attractors are the known ones of the proximity rule.
PROBES_PER_SIDE = 4


def _basin_chunk(points, state, *, x0, v0, transient, periods, steps_per_period):
    """One chunk of a basin grid at fixed run lengths (``executor.run``, locally or on a Dask worker): the
    engine's batch from the chunk's initial states."""
    r = _engine.run_batch(points, x0, v0, transient=transient, periods=periods, steps_per_period=steps_per_period)
    return {k: r[k] for k in ("poincare_X", "poincare_V", "final", "status")}


def _settle_chunk(points, state, *, x0, v0, known, transient, periods, steps_per_period):
    """One chunk of a basin grid with early stopping (``attractors.settle`` against the ``known`` attractors of
    the probes)."""
    r = settle(points, x0, v0, known, budget=transient, periods=periods, steps_per_period=steps_per_period)
    return {k: r[k] for k in ("reason", "near", "period", "stopped", "integrated", "final", "set_X", "set_V",
                              "status")}


def _probe_cells(n: int, per_side: int = PROBES_PER_SIDE) -> np.ndarray:
    """The flat indices of the probe cells of an n x n grid: a per_side x per_side sub-grid spread over it.

    Corners included.
    """
    ij = np.unique(np.round(np.linspace(0, n - 1, min(per_side, n))).astype(int))
    return (ij[:, None] * n + ij[None, :]).ravel()


def basins(params: Params, X_range, V_range, n: int, *, transient: int = BASIN_TRANSIENT, periods: int = BASIN_PERIODS,
           steps_per_period: int | None = None, early: bool = True, store=None, scheduler=None, chunk=None,
           progress=None, tol=None) -> xr.Dataset:
    """The attractor reached from each initial state of an n x n grid, and the basins of the attractors.

    The grid is X0 in ``X_range`` = (lo, hi), X0' in ``V_range``. ``early=True``: each cell runs until its
    Poincare sequence is near an attractor of the probe cells (a 4 x 4 sub-grid run first), has converged or
    recurred (``attractors.settle``), at most ``transient`` mesh periods, and then records ``periods`` Poincare
    points; ``early=False``: every cell runs ``transient`` periods and records ``periods``. The cells are
    grouped into attractors by their Poincare sets (``attractors.group``) and named by motion (``decide`` on
    ``periods`` points of the first member, with its exponent). The cells run in chunks through
    ``executor.run`` (docs/runs.md). The grouping needs every cell, so an interrupted run raises
    ``executor.Interrupted`` without a dataset (with a store the finished chunks are kept).

    Parameters
    ----------
    params : Params
        The parameters.
    X_range, V_range : tuple of float
        (lo, hi) of X0 and of X0', lo < hi.
    n : int
        Cells per side, in [2, 4096].
    transient : int, default 1000
        Mesh periods before the record (``beyond.settings.BASIN_TRANSIENT``; the budget with ``early``).
    periods : int, default 200
        Poincare points recorded (``beyond.settings.BASIN_PERIODS``).
    steps_per_period : int, optional
        RK4 steps per mesh period (default 256).
    early : bool, default True
        Whether each cell stops early (the mapper of ``beyond.attractors``).
    store : path, optional
        A checkpoint store: the same call again resumes.
    scheduler : dask.distributed.Client or str, optional
        Dask workers, as in ``sweeps.sweep``.
    chunk : int, optional
        Cells per chunk.
    progress : bool, optional
        As in ``sweeps.sweep``.
    tol : float, optional
        Instead of ``steps_per_period`` (not both): the grid runs at one step count, the largest that
        ``engine.accuracy.steps_for_tol`` picks for the probe cells (a final-state error of at most ``tol``
        relative to the orbit's size), so that every cell is compared on one map; the attributes ``tol``,
        ``tol_steps`` (the probes' choices), ``error_estimate_max`` and ``steps_per_period`` (the step count
        run) say so, as in ``sweeps.sweep``.

    Returns
    -------
    xarray.Dataset
        ``attractor`` (X0, V0) index into the attractor dimension (-1: diverged); ``stopped`` (X0, V0) the
        periods each cell ran before it stopped (``transient`` for a fixed run) and ``reason`` (one of
        ``attractors.REASONS``, "budget" for a fixed run); per attractor ``motion`` ("P1", "chaos", "diverged",
        ...; a repeated label gets " #2" etc.), ``label`` (the plain motion label), ``period``, ``lle``,
        ``fraction`` of the cells, ``cell`` (its first member, flat index) and its Poincare points
        ``points_X``, ``points_V`` (attractor, sample) (the orbit's points for a periodic attractor,
        NaN-padded); attribute ``integrated_periods``: the mesh periods integrated in all (probes, cells,
        records and exponents).

    Raises
    ------
    ValueError
        For a bad argument (naming it, its value and what is allowed).
    executor.Interrupted
        On Ctrl-C (no dataset).
    """
    if not isinstance(params, Params):
        raise ValueError(f"params={params!r} must be a gearlib.Params")
    n = integer("n", n, 2, 4096)
    rng = []
    for nm, r in (("X_range", X_range), ("V_range", V_range)):
        try:
            lo, hi = (float(v) for v in r)
        except (TypeError, ValueError):
            raise ValueError(f"{nm}={r!r} must be a pair (lo, hi) of numbers") from None
        lo = number(f"{nm}[0]", lo, -DIVERGENCE_LIMIT, DIVERGENCE_LIMIT, lo_open=True, hi_open=True)
        hi = number(f"{nm}[1]", hi, -DIVERGENCE_LIMIT, DIVERGENCE_LIMIT, lo_open=True, hi_open=True)
        if not hi > lo:
            raise ValueError(f"{nm}=({lo}, {hi}) is empty, allowed: lo < hi")
        rng.append(np.linspace(lo, hi, n))
    X0, V0 = rng
    transient = integer("transient", transient, 0, 10**7)
    periods = integer("periods", periods, 8, 10**6)
    steps_per_period, tol = _engine.solver_steps(steps_per_period, tol)
    if not isinstance(early, (bool, np.bool_)):
        raise ValueError(f"early={early!r} must be True or False")
    gx, gv = np.meshgrid(X0, V0, indexing="ij")
    pts = Points.of(params, Omega=np.full(n * n, params.Omega))
    choice = None
    probes = _probe_cells(n)
    if tol is not None:  # one step count for the grid: the largest the probe cells need for ``tol``
        choice = _engine.accuracy.steps_for_tol(pts.take(probes), gx.ravel()[probes], gv.ravel()[probes], tol)
        steps_per_period = int(choice["steps_per_period"].max())
    settings = dict(transient=transient, periods=periods, steps_per_period=steps_per_period)
    arguments = dict(params=params.as_dict(), X_range=[float(X0[0]), float(X0[-1])],
                     V_range=[float(V0[0]), float(V0[-1])], n=n, early=bool(early), **settings,
                     **({"tol": tol} if tol is not None else {}))
    common = dict(per_point={"x0": gx.ravel(), "v0": gv.ravel()}, chunk=chunk, store=store, kind="basins",
                  inputs={"X0": gx.ravel(), "V0": gv.ravel()}, arguments=arguments, scheduler=scheduler,
                  progress=progress, desc="basins", lazy=False)
    integrated = 0
    if early:
        known, integrated = probe(pts.take(probes), gx.ravel()[probes], gv.ravel()[probes], budget=transient,
                                  periods=periods, steps_per_period=steps_per_period)
        R = max(2 * REC_HALF, periods)
        run = _executor.run(
            pts, _settle_chunk, kwargs=dict(settings, known=known),
            outputs={"reason": ((), np.int64, -2), "near": ((), np.int64, -1), "period": ((), np.int64, 0),
                     "stopped": ((), np.int64, 0), "integrated": ((), np.int64, 0),
                     "final": ((2,), np.float64, np.nan), "set_X": ((R,), np.float64, np.nan),
                     "set_V": ((R,), np.float64, np.nan), "status": ((), np.int64, -2)},
            cost_s=cost_per_point(min(transient, 4 * REC_MIN), periods // 4, steps_per_period),
            **common)
        r = {k: np.asarray(v) for k, v in run.data.items()}
        sets, pers, near = _state_sets(r)
        index, g = group(sets, pers, near, known)
        index, g, extra = recheck(pts, index, g, r["final"], _unsettled(r), steps_per_period=steps_per_period)
        integrated += extra
        stopped, reason = r["stopped"], np.asarray(REASONS, dtype=object)[r["reason"]]
        integrated += int(r["integrated"].sum())
    else:
        run = _executor.run(
            pts, _basin_chunk, kwargs=settings,
            outputs={"poincare_X": ((periods,), np.float64, np.nan), "poincare_V": ((periods,), np.float64, np.nan),
                     "final": ((2,), np.float64, np.nan), "status": ((), np.int64, -2)},
            cost_s=cost_per_point(transient, periods, steps_per_period), **common)
        r = {k: np.asarray(v) for k, v in run.data.items()}
        poincare = np.stack([r["poincare_X"], r["poincare_V"]], axis=-1)
        index, first, pers_k = group_attractors(poincare, r["status"])
        stopped = np.full(n * n, transient)
        reason = np.where(r["status"] == 0, "budget", "diverged").astype(object)
        integrated += n * n * (transient + periods)
    # attractors in the order of their first member in the grid; known ones no cell reached are dropped
    if early:
        order = sorted((f, k) for k, f in enumerate(g.first) if f >= 0)
        renum = np.full(len(g), -1)
        for new, (_, k) in enumerate(order):
            renum[k] = new
        index = np.where(index >= 0, renum[np.maximum(index, 0)], -1)
        reps = [f for f, _ in order]
        pers = [g.periods[k] for _, k in order]
    else:
        reps, pers = list(first), list(pers_k)
    k = len(reps)
    if early:   # the record and exponent of each attractor from its first member's stop
        d = describe(pts.take(np.asarray(reps, int)), r["final"][reps, 0], r["final"][reps, 1], periods=periods,
                     steps_per_period=steps_per_period)
        integrated += int(d["integrated"])
        # one orbit found twice: into the first (in grid order)
        index, keep = _merge_same(same_orbits(d, g.scale), index)
        reps, pers, k = [reps[j] for j in keep], [pers[j] for j in keep], keep.size
        records = np.stack([d["record_X"][keep], d["record_V"][keep]], axis=-1)
        lle = d["lle"][keep]
    else:
        records = poincare[reps] if k else np.empty((0, periods, 2))
        lle = _engine.lyapunov_many(pts.take(np.asarray(reps, int)), r["final"][reps, 0], r["final"][reps, 1],
                                    transient=LLE_TRANSIENT, periods=LLE_PERIODS,
                                    steps_per_period=steps_per_period) if k else np.empty(0)
        integrated += k * (LLE_TRANSIENT + LLE_PERIODS)
    labels, names, counts = [], [], {}
    width = max([p for p in pers if p] + [periods])
    PX = np.full((k + 1, width), np.nan)
    PV = np.full((k + 1, width), np.nan)
    for j, p in enumerate(pers):
        kind, per, _ = decide(records[j], lle[j], k01=False)
        lab = motion_label(kind, per)
        counts[lab] = counts.get(lab, 0) + 1
        labels.append(lab)
        names.append(lab if counts[lab] == 1 else f"{lab} #{counts[lab]}")
        s = _orbit_set(records[j], p) if p else records[j]
        PX[j, :len(s)], PV[j, :len(s)] = s[:, 0], s[:, 1]
    index = index.copy()
    n_div = int(np.sum(index < 0))
    lle = np.asarray(lle, float)
    if n_div:
        index[index < 0] = k
        labels.append("diverged")
        names.append("diverged")
        pers = list(pers) + [0]
        lle = np.append(lle, np.nan)
        reps = list(reps) + [int(np.flatnonzero(index == k)[0])]
    else:
        PX, PV = PX[:k], PV[:k]
    m = len(names)
    frac = np.bincount(index, minlength=m) / index.size
    ds = xr.Dataset(
        {"attractor": (("X0", "V0"), index.reshape(n, n)),
         "stopped": (("X0", "V0"), np.asarray(stopped, np.int64).reshape(n, n)),
         "reason": (("X0", "V0"), np.asarray(reason, dtype=str).reshape(n, n)),
         "motion": ("k", np.array(names, dtype=str)), "label": ("k", np.array(labels, dtype=str)),
         "period": ("k", np.asarray(pers, int)), "lle": ("k", lle),
         "fraction": ("k", frac), "cell": ("k", np.asarray(reps, int)),
         "points_X": (("k", "sample"), PX), "points_V": (("k", "sample"), PV)},
        coords={"X0": X0, "V0": V0, "k": np.arange(m)})
    ds.attrs = params_attrs(params)
    ds.attrs.update(accuracy_attrs(pts, params, steps_per_period, tol,
                                   *((choice["steps_per_period"], choice["error_estimate"]) if tol is not None
                                     else ())))
    ds.attrs.update(transient=transient, periods=periods, steps_per_period=steps_per_period,
                    early=int(bool(early)), integrated_periods=int(integrated),
                    rule="Poincare sets: periodic sets within SET_RTOL of the spread, clouds within NN_FACTOR "
                         "nearest-neighbour spacings", SET_RTOL=SET_RTOL, NN_FACTOR=NN_FACTOR)
    return ds
