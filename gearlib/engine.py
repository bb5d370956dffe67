"""The engine: many parameter points turned into calls of the compiled kernels (``gearlib.kernels``).

Everything that integrates more than one point goes through here: ``run_batch`` (Poincare points, extremes,
status, final state and optional series of every point), ``lyapunov_many`` / ``largest_lyapunov`` (the
largest Lyapunov exponent) and ``run`` (a whole set of points with a start mode and an optional progress
bar). Points that share a gear, stiffness, friction and damping model and mu share one set of coefficient
tables (``step_tables``, cached) and run in one parallel kernel call; the other fields (``POINT_FIELDS``)
are per-point arrays (``point_arrays``).

Points are either ``Params`` objects (any sequence of them, or objects with the same fields), or a
``Points`` batch: one base ``Params`` and per-point arrays of some ``POINT_FIELDS``, validated at once
against ``model.FLOAT_FIELDS`` (a sweep of 10^7 values builds no Params per value).

Solver settings are the module constants below; every point is computed by the same arithmetic whatever
the batching, chunking or thread count, so results are bit-identical.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from . import kernels as _k
from .model import FLOAT_FIELDS, Params, coefficients
from .validate import choice, integer, number, numbers

__all__ = ["STEPS_PER_PERIOD", "TRANSIENT", "PERIODS", "LLE_TRANSIENT", "LLE_PERIODS", "START_MODES",
           "POINT_FIELDS", "TABLE_FIELDS", "Points", "step_tables", "point_arrays", "groups", "run_batch",
           "run", "lyapunov_many", "largest_lyapunov", "monodromy", "check_state"]

#: RK4 steps per mesh period (split among the smooth segments of the mesh cycle).
STEPS_PER_PERIOD = 256
#: Default mesh periods discarded (transient) and recorded.
TRANSIENT = 500
PERIODS = 200
#: Largest Lyapunov exponent: default transient and averaging periods.
LLE_TRANSIENT = 200
LLE_PERIODS = 600
#: How the initial state of each point is chosen (``run``).
START_MODES = ("zero", "continue-forward", "continue-backward")
#: Fields read per point by the kernels; the others (``TABLE_FIELDS``) select the coefficient tables.
POINT_FIELDS = ("Omega", "zeta", "b", "Fm", "Fa", "phi")
TABLE_FIELDS = ("gear", "stiffness", "friction", "damping", "mu")
#: Points per kernel call when a progress bar is shown.
PROGRESS_BATCH = 512
#: Show a progress bar when a run is estimated to take longer than this [s] ...
PROGRESS_AFTER_S = 3.0
#: ... from this rough cost of one RK4 point-step on one core [s] (for the estimate only).
STEP_COST_S = 6e-9


@dataclass(frozen=True)
class Points:
    """Points(base, values)  (build with ``Points.of(base, **arrays)``)

    P parameter points sharing the table fields of ``base`` (gear, models, mu); ``values`` maps some of
    ``POINT_FIELDS`` to float arrays of one length P, the other point fields are ``base``'s."""
    base: Params
    values: dict = field(default_factory=dict)

    @classmethod
    def of(cls, base: Params, **arrays) -> "Points":
        """Points.of(base, **arrays) -> Points, every array checked against ``model.FLOAT_FIELDS``."""
        if not isinstance(base, Params):
            raise ValueError(f"base={base!r} must be a gearlib.Params")
        vals, n = {}, None
        for name, a in arrays.items():
            choice("name", name, POINT_FIELDS, "per-point field")
            lo, hi, lo_open = FLOAT_FIELDS[name]
            a = np.ascontiguousarray(numbers(name, a, lo, hi, lo_open=lo_open).ravel())
            if n is not None and a.size != n:
                raise ValueError(f"{name} has {a.size} values, the other fields {n}")
            n = a.size
            vals[name] = a
        return cls(base, vals)

    def __len__(self):
        return next(iter(self.values.values())).size if self.values else 1

    def field(self, name) -> np.ndarray:
        """Per-point values of one of ``POINT_FIELDS`` (P,)."""
        if name in self.values:
            return self.values[name]
        return np.full(len(self), float(getattr(self.base, name)))

    def take(self, index) -> "Points":
        """The points at ``index`` (a slice or an integer array)."""
        return Points(self.base, {k: np.ascontiguousarray(v[index]) for k, v in self.values.items()}
                      if self.values else {})

    def params(self, i) -> Params:
        """The Params of point i (validated; built on demand)."""
        return self.base.replace(**{k: float(v[i]) for k, v in self.values.items()})


# ----------------------------------------------------------------------------- tables and arrays
@lru_cache(maxsize=64)
def _tables_cached(gear, stiffness, friction, damping, mu, steps_per_period):
    grid = _k.phase_grid(gear.mesh_breakpoints, steps_per_period)
    p = Params(gear=gear, stiffness=stiffness, friction=friction, damping=damping, mu=mu)
    K, D, C, Sn = _k.coefficient_tables(lambda u: coefficients(p, u), grid)
    for a in (grid, K, D, C, Sn):
        a.setflags(write=False)
    return grid, K, D, C, Sn


@lru_cache(maxsize=64)
def _step_lengths_cached(grid_bytes):
    grid = np.frombuffer(grid_bytes)
    du = grid[1:] - grid[:-1]
    vals, idx = np.unique(du, return_inverse=True)
    for a in (vals, idx):
        a.setflags(write=False)
    return np.ascontiguousarray(idx, dtype=np.int64), np.ascontiguousarray(vals)


def step_lengths(grid):
    """step_lengths(grid) -> (du_idx (S,), du_val (nd,)): the distinct step lengths grid[j+1] - grid[j] of a
    phase grid and the index of each step's length (the sweep kernel computes h = du T once per chunk for
    each distinct length)."""
    return _step_lengths_cached(np.ascontiguousarray(grid, dtype=float).tobytes())


def step_tables(params, steps_per_period: int = STEPS_PER_PERIOD):
    """step_tables(params, steps_per_period=256) -> (grid, K, D, C, Sn)

    The phase-aligned step grid and the coefficient tables on it (``kernels.coefficient_tables``), shared
    (cached) by every point with the same gear, models, mu and grid."""
    return _tables_cached(params.gear, params.stiffness, params.friction, params.damping, params.mu,
                          int(steps_per_period))


def point_arrays(points):
    """point_arrays(points) -> (T, 2 zeta, Fm, Fa Omega^2 cos phi, Fa Omega^2 sin phi, b), arrays (P,)

    The per-point kernel inputs of a ``Points`` batch or a sequence of Params-like objects."""
    if isinstance(points, Points):
        get = points.field
    else:
        def get(name):
            return np.array([getattr(p, name) for p in points], dtype=float)
    Om = get("Omega")
    A = get("Fa") * Om**2
    ph = get("phi")
    return (2 * np.pi / Om, 2 * get("zeta"), get("Fm"), A * np.cos(ph), A * np.sin(ph), get("b"))


def groups(points):
    """groups(points) -> list of (Points or list, index array): the points split by shared coefficient
    tables (``TABLE_FIELDS``), each with its positions in ``points``."""
    if isinstance(points, Points):
        return [(points, np.arange(len(points)))]
    by_key = {}
    for i, p in enumerate(points):
        by_key.setdefault(tuple(getattr(p, f) for f in TABLE_FIELDS), []).append(i)
    return [([points[i] for i in idx], np.asarray(idx)) for idx in by_key.values()]


def _template(points):
    return points.base if isinstance(points, Points) else points[0]


def check_state(x0, v0):
    """check_state(x0, v0) -> (x0, v0) as floats inside the divergence limit (ValueError otherwise)."""
    lim = _k.DIVERGENCE_LIMIT
    return (number("x0", x0, -lim, lim, lo_open=True, hi_open=True),
            number("v0", v0, -lim, lim, lo_open=True, hi_open=True))


# ----------------------------------------------------------------------------- the batch call
def run_batch(points, x0, v0, *, transient: int, periods: int, steps_per_period: int = STEPS_PER_PERIOD,
              samples_per_period: int = 4, series_periods: int = 0) -> dict:
    """run_batch(points, x0, v0, *, transient, periods, steps_per_period=256, samples_per_period=4,
    series_periods=0) -> dict of arrays

    Integrate every point from its (x0[i], v0[i]) (arrays (P,)) for ``transient`` mesh periods, then
    ``periods`` recorded ones, with the sweep kernel (``kernels.run_points``), one parallel call per group
    of shared coefficient tables. Returns ``poincare_X``, ``poincare_V`` (P, periods): X, X' at the start
    of every recorded period; ``extremes`` (P, 4): x_min, x_max, Fk_min, Fk_max over the recorded periods;
    ``status`` (P,) 0 ok, 1 diverged; ``final`` (P, 2); ``series_X``, ``series_V`` (P, series_periods *
    samples_per_period): uniform samples over the last ``series_periods`` recorded periods. A diverged
    point has NaN data."""
    P = len(points)
    x0 = np.broadcast_to(np.asarray(x0, dtype=float), (P,))
    v0 = np.broadcast_to(np.asarray(v0, dtype=float), (P,))
    Q = int(samples_per_period)
    nsq = int(series_periods) * Q
    out = {"poincare_X": np.full((P, periods), np.nan), "poincare_V": np.full((P, periods), np.nan),
           "extremes": np.full((P, 4), np.nan), "status": np.zeros(P, np.int64), "final": np.full((P, 2), np.nan),
           "series_X": np.full((P, nsq), np.nan), "series_V": np.full((P, nsq), np.nan)}
    for pts, idx in groups(points):
        n = idx.size
        grid, K, D, C, Sn = step_tables(_template(pts), steps_per_period)
        sj, sth = _k.sample_positions(grid, Q)
        T, z2, Fm, Ac, As, b = point_arrays(pts)
        pX = np.empty((n, periods))
        pV = np.empty((n, periods))
        ext = np.empty((n, 4))
        st = np.empty(n, np.int64)
        fin = np.empty((n, 2))
        sX = np.full((n, nsq), np.nan)
        sV = np.full((n, nsq), np.nan)
        du_idx, du_val = step_lengths(grid)
        none = np.empty((n, 0))
        redo = np.empty((n, 3), np.int64)
        _k.run_points(np.ascontiguousarray(x0[idx]), np.ascontiguousarray(v0[idx]), T, z2, Fm, Ac, As, b,
                      grid, K, D, C, Sn, du_idx, du_val, transient, periods, sj, sth, int(series_periods),
                      pX, pV, ext, st, fin, sX, sV, none, none, redo, _k.chunk_size(n, _k.numba_threads()))
        out.setdefault("redo", np.zeros((P, 3), np.int64))[idx] = redo
        for key, a in (("poincare_X", pX), ("poincare_V", pV), ("extremes", ext), ("status", st),
                       ("final", fin), ("series_X", sX), ("series_V", sV)):
            out[key][idx] = a
    return out


def _merge(parts, P, like):
    out = {k: np.empty((P,) + v.shape[1:], v.dtype) for k, v in like.items()}
    for sl, r in parts:
        for k in out:
            out[k][sl] = r[k]
    return out


def run(points, x0=0.0, v0=0.0, *, transient: int = TRANSIENT, periods: int = PERIODS,
        steps_per_period: int = STEPS_PER_PERIOD, start: str = "zero", samples_per_period: int = 4,
        series_periods: int = 0, progress=None) -> dict:
    """run(points, x0=0.0, v0=0.0, *, transient=500, periods=200, steps_per_period=256, start="zero",
    samples_per_period=4, series_periods=0, progress=None) -> dict

    ``run_batch`` over all points with a start mode: "zero" (every point from (x0, v0), in parallel),
    "continue-forward" / "continue-backward" (each point from the previous point's final state, in order or
    in reverse: path following through coexisting attractors; after a diverged point the path restarts
    from (x0, v0)). ``progress``: None (a tqdm bar when the run is estimated to take longer than
    PROGRESS_AFTER_S), True or False. Adds ``elapsed_s`` (the integration's wall time) to the result."""
    choice("start", start, START_MODES, "start mode")
    P = len(points)
    est = P * (transient + periods) * steps_per_period * STEP_COST_S / max(1, _k.numba_threads())
    bar = _progress_bar(P, progress if progress is not None else est > PROGRESS_AFTER_S)
    kw = dict(transient=transient, periods=periods, steps_per_period=steps_per_period,
              samples_per_period=samples_per_period, series_periods=series_periods)
    take = points.take if isinstance(points, Points) else (lambda sl: points[sl])
    t0 = time.perf_counter()
    parts = []
    if start == "zero":
        step = PROGRESS_BATCH if bar is not None else max(P, 1)
        for lo in range(0, P, step):
            sl = slice(lo, min(P, lo + step))
            n = sl.stop - sl.start
            parts.append((sl, run_batch(take(sl), np.full(n, x0), np.full(n, v0), **kw)))
            if bar is not None:
                bar.update(n)
    else:
        order = range(P) if start == "continue-forward" else range(P - 1, -1, -1)
        x, v = float(x0), float(v0)
        for i in order:
            r = run_batch(take(slice(i, i + 1)), np.array([x]), np.array([v]), **kw)
            parts.append((slice(i, i + 1), r))
            x, v = r["final"][0] if r["status"][0] == 0 else (float(x0), float(v0))
            if bar is not None:
                bar.update(1)
    if bar is not None:
        bar.close()
    res = _merge(parts, P, parts[0][1])
    res["elapsed_s"] = time.perf_counter() - t0
    return res


def _progress_bar(total, show):
    if not show:
        return None
    from tqdm.auto import tqdm
    return tqdm(total=total, unit="pt", desc="sweep")


# ----------------------------------------------------------------------------- Lyapunov exponent
def lyapunov_many(points, x0, v0, *, transient: int = LLE_TRANSIENT, periods: int = LLE_PERIODS,
                  steps_per_period: int = STEPS_PER_PERIOD) -> np.ndarray:
    """lyapunov_many(points, x0, v0, *, transient=200, periods=600, steps_per_period=256) -> ndarray (P,)

    Largest Lyapunov exponents (per unit tau) of many points from (x0[i], v0[i]) (grouped by shared
    coefficient tables, in parallel; ``kernels.lyapunov_points``). NaN where the trajectory diverges."""
    P = len(points)
    out = np.full(P, np.nan)
    x0 = np.broadcast_to(np.asarray(x0, dtype=float), (P,))
    v0 = np.broadcast_to(np.asarray(v0, dtype=float), (P,))
    for pts, idx in groups(points):
        grid, K, D, C, Sn = step_tables(_template(pts), steps_per_period)
        T, z2, Fm, Ac, As, b = point_arrays(pts)
        lle = np.empty(idx.size)
        st = np.empty(idx.size, np.int64)
        _k.lyapunov_points(np.ascontiguousarray(x0[idx]), np.ascontiguousarray(v0[idx]), T, z2, Fm, Ac, As, b,
                           grid, K, D, C, Sn, transient, periods, lle, st)
        out[idx] = lle
    return out


def largest_lyapunov(params: Params, x0: float = 0.0, v0: float = 0.0, transient: int = LLE_TRANSIENT,
                     periods: int = LLE_PERIODS, steps_per_period: int = STEPS_PER_PERIOD) -> float:
    """largest_lyapunov(params, x0=0.0, v0=0.0, transient=200, periods=600, steps_per_period=256) -> float

    Largest Lyapunov exponent per unit dimensionless time tau, from the variational equations of the
    piecewise-linear-in-X system integrated with the fast kernel (Benettin et al. 1980, "Lyapunov
    characteristic exponents for smooth dynamical systems", Meccanica 15; renormalised every mesh period;
    ``kernels.lyapunov_points``). NaN if the trajectory diverges."""
    if not isinstance(params, Params):
        raise ValueError(f"params={params!r} must be a gearlib.Params")
    transient = integer("transient", transient, 0, 10**7)
    periods = integer("periods", periods, 1, 10**7)
    S = integer("steps_per_period", steps_per_period, 8, 65536)
    x0, v0 = check_state(x0, v0)
    return float(lyapunov_many([params], [x0], [v0], transient=transient, periods=periods,
                               steps_per_period=S)[0])


# ----------------------------------------------------------------------------- monodromy matrix
def monodromy(points, x0, v0, *, periods: int, steps_per_period: int = STEPS_PER_PERIOD):
    """monodromy(points, x0, v0, *, periods, steps_per_period=256) -> (final (P, 2), M (P, 2, 2), status (P,))

    The stroboscopic map over ``periods`` mesh periods from (x0[i], v0[i]) and its Jacobian M (the
    monodromy matrix: the variational equation from the identity, integrated with the trajectory and split
    at the same backlash crossings; ``kernels.monodromy_points``). The Floquet multipliers of a period-n
    orbit through (x0, v0) are the eigenvalues of M for periods = n (Parker & Chua, "Practical Numerical
    Algorithms for Chaotic Systems", 1989, Ch. 5). Diverged points have status 1 and NaN data."""
    P = len(points)
    x0 = np.broadcast_to(np.asarray(x0, dtype=float), (P,))
    v0 = np.broadcast_to(np.asarray(v0, dtype=float), (P,))
    final = np.full((P, 2), np.nan)
    M = np.full((P, 2, 2), np.nan)
    status = np.zeros(P, np.int64)
    for pts, idx in groups(points):
        grid, K, D, C, Sn = step_tables(_template(pts), steps_per_period)
        T, z2, Fm, Ac, As, b = point_arrays(pts)
        fin = np.empty((idx.size, 2))
        mm = np.empty((idx.size, 2, 2))
        st = np.empty(idx.size, np.int64)
        _k.monodromy_points(np.ascontiguousarray(x0[idx]), np.ascontiguousarray(v0[idx]), T, z2, Fm, Ac, As, b,
                            grid, K, D, C, Sn, int(periods), fin, mm, st)
        final[idx], M[idx], status[idx] = fin, mm, st
    return final, M, status
