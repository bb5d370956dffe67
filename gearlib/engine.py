"""The engine: many parameter points turned into calls of the compiled kernels (``gearlib.kernels``).

Everything that integrates a batch of points goes through here: ``run_batch`` (Poincare points, extremes,
status, final state and optional series of every point; ``transient="auto"``), ``lyapunov_many`` /
``largest_lyapunov`` (the largest Lyapunov exponent) and ``monodromy`` (the stroboscopic map's Jacobian).
Long runs split their points into chunks of such batches (``gearlib.executor``). Points that share a gear,
stiffness, friction and damping model and mu share one set of coefficient tables (``step_tables``,
cached) and, grouped further by their steps per period (``step_groups``: the step bound in tau), run in
parallel kernel calls (one per group; ``transient="auto"``: one every ``AUTO_LAUNCH`` periods); the other
fields (``POINT_FIELDS``) are per-point arrays (``point_arrays``).

Points are either ``Params`` objects (any sequence of them, or objects with the same fields), or a
``Points`` batch: one base ``Params`` and per-point arrays of some ``POINT_FIELDS``, validated at once
against ``model.FLOAT_FIELDS`` (a sweep of 10^7 values builds no Params per value).

Solver settings are the module constants below; every point is computed by the same arithmetic whatever
the batching, chunking or thread count, so results are bit-identical.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from functools import lru_cache

import numba
import numpy as np

from . import kernels as _k
from .model import FLOAT_FIELDS, Params, coefficients
from .validate import choice, integer, number, numbers

__all__ = ["STEPS_PER_PERIOD", "TRANSIENT", "PERIODS", "LLE_TRANSIENT", "LLE_PERIODS", "START_MODES",
           "POINT_FIELDS", "TABLE_FIELDS", "H_MAX", "AUTO", "AUTO_BLOCK", "TRANSIENT_DAMPING_TIMES",
           "ShortTransientWarning", "Points",
           "step_tables", "steps_for", "point_arrays", "groups", "step_groups", "run_batch",
           "auto_transient", "check_transient", "transient_arg", "lyapunov_many", "largest_lyapunov", "monodromy",
           "check_state"]

#: RK4 steps per mesh period (split among the smooth segments of the mesh cycle): the minimum; a point whose
#: steps would be longer than H_MAX in tau gets twice, four times, ... as many (``steps_for``).
STEPS_PER_PERIOD = 256
#: Largest RK4 step in tau. A mesh period is 2 pi/Omega in tau, so a fixed number of steps per period gives
#: steps growing like 1/Omega (RK4 on eq. 17 is unstable beyond h ~ 2.4 and diverges at Omega = 0.005 with
#: 256 steps). 0.5 is just above the step at the paper's smallest Omega (0.05: 0.491), so the paper's
#: diagrams keep 256 steps per period and their bits (docs/engine.md, "Step bound").
H_MAX = 0.5
#: Most steps per mesh period ``steps_for`` gives (Omega above ~1.2e-5 at H_MAX = 0.5).
MAX_STEPS_PER_PERIOD = 2**20
#: Default mesh periods discarded (transient) and recorded.
TRANSIENT = 500
PERIODS = 200
#: ``transient=AUTO``: each point stops its transient once its Poincare sequence has converged to a periodic
#: orbit (``analysis.converged_period``), checked every AUTO_BLOCK mesh periods, at most TRANSIENT periods.
AUTO = "auto"
AUTO_BLOCK = 8
#: Periods per kernel call of the adaptive transient (a multiple of AUTO_BLOCK; fewer calls, some periods
#: past a point's stop computed and discarded; the results do not depend on it).
AUTO_LAUNCH = 32
#: A transient covering fewer than this many damping time constants 1/zeta (in tau) is warned about.
TRANSIENT_DAMPING_TIMES = 5.0
#: Largest Lyapunov exponent: default transient and averaging periods.
LLE_TRANSIENT = 200
LLE_PERIODS = 600
#: How the initial state of each point of a sweep is chosen (``sweeps.sweep``, ``executor.run`` orders).
START_MODES = ("zero", "continue-forward", "continue-backward")
#: Fields read per point by the kernels; the others (``TABLE_FIELDS``) select the coefficient tables.
POINT_FIELDS = ("Omega", "zeta", "b", "Fm", "Fa", "phi")
TABLE_FIELDS = ("gear", "stiffness", "friction", "damping", "mu")
#: Rough cost of one RK4 point-step on one core [s], for run-time estimates (chunk sizes, progress):
#: 2.8e-9 measured in a quiet ``make bench`` (steps_per_s_per_core 3.6e8). It was 6e-9, which split the
#: 1000-point diagram into two chunks and cost ~9 % of ``sweep_1000_s`` (0.237 -> 0.216 s, same run).
STEP_COST_S = 3e-9


class ShortTransientWarning(UserWarning):
    """The transient covers fewer than TRANSIENT_DAMPING_TIMES damping time constants 1/zeta
    (``check_transient``)."""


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


def _take(points, index):
    return points.take(index) if isinstance(points, Points) else [points[i] for i in index]


@lru_cache(maxsize=256)
def _max_step(breakpoints, steps_per_period):
    return float(np.max(np.diff(_k.phase_grid(np.asarray(breakpoints), steps_per_period))))


def steps_for(breakpoints, T, steps_per_period: int = STEPS_PER_PERIOD):
    """steps_for(breakpoints, T, steps_per_period=256) -> int array: the steps per mesh period of each
    mesh period T (tau): steps_per_period times the smallest power of two 2^k for which the longest step of
    the phase grid is at most H_MAX in tau (k = 0 at the paper's Omega >= 0.05). A period that would need
    more than MAX_STEPS_PER_PERIOD (Omega below ~1.2e-5) keeps steps_per_period, with a UserWarning: its
    run diverges or is inaccurate as before the bound."""
    T = np.atleast_1d(np.asarray(T, dtype=float))
    bp = tuple(float(u) for u in breakpoints)
    S0 = int(steps_per_period)
    out = np.full(T.size, S0, dtype=np.int64)
    too_long = []
    for i, t in enumerate(T):
        S = S0
        while _max_step(bp, S) * t > H_MAX and 2 * S <= MAX_STEPS_PER_PERIOD:
            S *= 2
        if _max_step(bp, S) * t > H_MAX:
            too_long.append(t)
        else:
            out[i] = S
    if too_long:
        warnings.warn(f"Omega={2 * np.pi / max(too_long):.3g}{' and others' if len(too_long) > 1 else ''} needs more "
                      f"than {MAX_STEPS_PER_PERIOD} steps per mesh period to keep the step below H_MAX={H_MAX} "
                      f"(Omega > {2 * np.pi / (MAX_STEPS_PER_PERIOD * H_MAX):.2g}): it runs with {S0} steps per period "
                      f"and may diverge", UserWarning, stacklevel=3)
    return out


def step_groups(points, steps_per_period: int = STEPS_PER_PERIOD):
    """step_groups(points, steps_per_period=256) -> list of (points, index array, S): ``groups`` split
    further by the steps per period S each point needs (``steps_for``); every group runs on one table."""
    out = []
    for pts, idx in groups(points):
        T = point_arrays(pts)[0]
        S = steps_for(_template(pts).gear.mesh_breakpoints, T, steps_per_period)
        for s_ in np.unique(S):
            sel = np.flatnonzero(S == s_)
            out.append((pts if sel.size == idx.size else _take(pts, sel), idx[sel], int(s_)))
    return out


def transient_arg(transient, name="transient"):
    """transient_arg(transient) -> "auto" or an int in [0, 1e7] (ValueError otherwise)."""
    if isinstance(transient, str):
        if transient == AUTO:
            return AUTO
        raise ValueError(f"{name}={transient!r} is not allowed, allowed: an integer >= 0 or {AUTO!r}")
    return integer(name, transient, 0, 10**7)


def check_transient(points, transient, stacklevel=3):
    """check_transient(points, transient) -> None: a ShortTransientWarning (a UserWarning) when the
    transient (mesh periods; for "auto" its maximum TRANSIENT) covers fewer than TRANSIENT_DAMPING_TIMES
    damping time constants 1/zeta
    of some point (in tau: transient 2 pi/Omega): at large Omega the default 500 periods are a few tau
    units only (Omega = 999: 3.1 tau, against 1/zeta = 14.3 at zeta = 0.07), and the result may still be
    transient. No warning for transient = 0 (a continued run) or zeta = 0."""
    n = TRANSIENT if transient == AUTO else int(transient)
    if n <= 0 or len(points) == 0:
        return
    if hasattr(points, "field"):  # a Points batch (or sweeps.Varied)
        Om, zeta = points.field("Omega"), points.field("zeta")
    else:
        Om = np.array([p.Omega for p in points], dtype=float)
        zeta = np.array([p.zeta for p in points], dtype=float)
    tau = n * 2 * np.pi / Om
    need = np.where(zeta > 0, TRANSIENT_DAMPING_TIMES / np.where(zeta > 0, zeta, 1.0), 0.0)
    short = tau < need
    if short.any():
        i = int(np.argmax(np.where(short, need / tau, 0.0)))
        warnings.warn(f"the transient of {n} mesh periods covers only {tau[i]:.3g} tau units at Omega="
                      f"{Om[i]:.4g} (zeta={zeta[i]:.4g}: {TRANSIENT_DAMPING_TIMES:g} damping time constants 1/zeta "
                      f"are {need[i]:.3g} tau)"
                      f"{'' if short.sum() == 1 else f'; {int(short.sum())} points are affected'}: "
                      f"the result may still be transient, use a transient of at least "
                      f"{int(np.ceil(np.max(need[short] / (2 * np.pi / Om[short]))))} periods",
                      ShortTransientWarning, stacklevel=stacklevel)


def check_state(x0, v0):
    """check_state(x0, v0) -> (x0, v0) as floats inside the divergence limit (ValueError otherwise)."""
    lim = _k.DIVERGENCE_LIMIT
    return (number("x0", x0, -lim, lim, lo_open=True, hi_open=True),
            number("v0", v0, -lim, lim, lo_open=True, hi_open=True))


# ----------------------------------------------------------------------------- the batch call
def _kernel(pts, x0, v0, S, n_trans, n_rec, Q=4, n_series=0, strobe=False):
    """One ``kernels.run_points`` call for a group sharing its table of S steps per period."""
    n = len(x0)
    grid, K, D, C, Sn = step_tables(_template(pts), S)
    sj, sth = _k.sample_positions(grid, Q)
    T, z2, Fm, Ac, As, b = point_arrays(pts)
    nsq = int(n_series) * Q
    r = {"poincare_X": np.empty((n, n_rec)), "poincare_V": np.empty((n, n_rec)), "extremes": np.empty((n, 4)),
         "status": np.empty(n, np.int64), "final": np.empty((n, 2)), "series_X": np.full((n, nsq), np.nan),
         "series_V": np.full((n, nsq), np.nan), "strobe_X": np.empty((n, n_trans if strobe else 0)),
         "strobe_V": np.empty((n, n_trans if strobe else 0)), "redo": np.empty((n, 2), np.int64)}
    with numba.parallel_chunksize(1):  # chunks handed out one at a time: their costs differ (crossings)
        _k.run_points(np.ascontiguousarray(x0, dtype=float), np.ascontiguousarray(v0, dtype=float), T, z2, Fm, Ac, As,
                      b, grid, K, D, C, Sn, int(n_trans), int(n_rec), sj, sth, int(n_series),
                      r["poincare_X"], r["poincare_V"], r["extremes"], r["status"], r["final"], r["series_X"],
                      r["series_V"], r["strobe_X"], r["strobe_V"], r["redo"], _k.chunk_size(n, _k.numba_threads()))
    return r


def initial_states(x0, v0, P: int):
    """initial_states(x0, v0, P) -> (x0, v0) as float arrays (P,): scalars or (P,) arrays broadcast (read-only
    views, no copies), the initial states of a batch of P points."""
    return (np.broadcast_to(np.asarray(x0, dtype=float), (P,)), np.broadcast_to(np.asarray(v0, dtype=float), (P,)))


def _auto(pts, x0, v0, S, max_transient):
    """The adaptive transient of one table group. The points still in their transient run together for
    AUTO_LAUNCH periods per kernel call (its Poincare points recorded); after every AUTO_BLOCK periods
    the rule of ``analysis.converged_period`` looks at each point's Poincare points so far
    (``kernels.convergence.first_converged``: all checks of a call at once, compiled), and a point stops at the
    first such check it passes, with its state there (the Poincare point, bit for bit the state a run
    stopped there would have). Returns the states at the end of each point's transient, the periods it
    ran and the redo counts (of the periods run, including those past the stop within a call)."""
    from .analysis import CONVERGED_RTOL, CONVERGED_WINDOW, MAX_PERIOD
    from .kernels.convergence import first_converged

    n = len(x0)
    x = np.array(x0, dtype=float)
    v = np.array(v0, dtype=float)
    used = np.full(n, int(max_transient), np.int64)
    redo = np.zeros((n, 2), np.int64)
    H = MAX_PERIOD + max(2 * MAX_PERIOD, CONVERGED_WINDOW)  # the points the rule needs for n = MAX_PERIOD
    hX = np.empty((n, 0))  # the last (up to H) Poincare points of the active points, in their order
    hV = np.empty((n, 0))
    active = np.arange(n)
    t = 0
    while active.size and t < max_transient:
        L = min(AUTO_LAUNCH, max_transient - t)
        r = _kernel(pts if active.size == n else _take(pts, active), x[active], v[active], S, L, 0, strobe=True)
        redo[active] += r["redo"]
        h0 = hX.shape[1]
        seqX = np.concatenate([hX, r["strobe_X"]], axis=1)  # Poincare points of periods t - h0 .. t + L - 1
        seqV = np.concatenate([hV, r["strobe_V"]], axis=1)
        stop = first_converged(seqX, seqV, r["status"], h0, t, L, AUTO_BLOCK, max_transient, H,  # the check
                               MAX_PERIOD, CONVERGED_RTOL, CONVERGED_WINDOW)  # (periods since t) it stops at
        go_on = stop < 0
        stopped = ~go_on & (stop < L)
        i_stop = active[stopped]
        c_stop = stop[stopped]
        x[i_stop] = seqX[stopped, h0 + c_stop]  # the state at the start of period t + c: its Poincare point
        v[i_stop] = seqV[stopped, h0 + c_stop]
        used[i_stop] = t + c_stop
        ran = ~stopped  # ran the whole call: still in its transient, diverged, or stopped at its end
        x[active[ran]] = r["final"][ran, 0]
        v[active[ran]] = r["final"][ran, 1]
        used[active[ran & ~go_on]] = t + L
        hX = seqX[go_on, -H:]
        hV = seqV[go_on, -H:]
        t += L
        active = active[go_on]
    return x, v, used, redo


def run_batch(points, x0, v0, *, transient, periods: int, steps_per_period: int = STEPS_PER_PERIOD,
              samples_per_period: int = 4, series_periods: int = 0, warn: bool = True) -> dict:
    """run_batch(points, x0, v0, *, transient, periods, steps_per_period=256, samples_per_period=4,
    series_periods=0, warn=True) -> dict of arrays

    Integrate every point from its (x0[i], v0[i]) (arrays (P,)) for ``transient`` mesh periods, then
    ``periods`` recorded ones, with the sweep kernel (``kernels.run_points``), one parallel call per group
    of shared coefficient tables and steps per period (``step_groups``: at least ``steps_per_period``,
    more where the step would exceed H_MAX in tau). ``transient="auto"``: each point's transient stops
    once its Poincare sequence has converged to a periodic orbit (``analysis.converged_period``, checked
    every AUTO_BLOCK periods), at most TRANSIENT periods; a chaotic point runs them all.
    Returns ``poincare_X``, ``poincare_V`` (P, periods): X, X' at the start of every recorded period;
    ``extremes`` (P, 4): x_min, x_max, Fk_min, Fk_max over the recorded periods; ``status`` (P,) 0 ok,
    1 diverged; ``final`` (P, 2); ``series_X``, ``series_V`` (P, series_periods * samples_per_period):
    uniform samples over the last ``series_periods`` recorded periods; ``transient`` (P,) the transient
    periods each point ran; ``steps_per_period`` (P,) the steps per period it used; ``redo`` (P, 2) steps
    redone by the scalar path, of them steps with a located crossing. A diverged
    point has NaN data. ``warn``: ``check_transient`` (a UserWarning for a transient shorter than a few
    damping time constants)."""
    transient = transient_arg(transient)
    periods = int(periods)
    if warn:
        check_transient(points, transient)
    P = len(points)
    x0, v0 = initial_states(x0, v0, P)
    Q = int(samples_per_period)
    nsq = int(series_periods) * Q
    out = {"poincare_X": np.full((P, periods), np.nan), "poincare_V": np.full((P, periods), np.nan),
           "extremes": np.full((P, 4), np.nan), "status": np.zeros(P, np.int64), "final": np.full((P, 2), np.nan),
           "series_X": np.full((P, nsq), np.nan), "series_V": np.full((P, nsq), np.nan),
           "transient": np.zeros(P, np.int64), "steps_per_period": np.zeros(P, np.int64),
           "redo": np.zeros((P, 2), np.int64)}
    for pts, idx, S in step_groups(points, steps_per_period):
        xs, vs = x0[idx], v0[idx]
        if transient == AUTO:
            xs, vs, used, redo = _auto(pts, xs, vs, S, TRANSIENT)
            r = _kernel(pts, xs, vs, S, 0, periods, Q, series_periods)
            r["redo"] = r["redo"] + redo
        else:
            used = transient
            r = _kernel(pts, xs, vs, S, transient, periods, Q, series_periods)
        out["transient"][idx] = used
        out["steps_per_period"][idx] = S
        for key in ("poincare_X", "poincare_V", "extremes", "status", "final", "series_X", "series_V", "redo"):
            out[key][idx] = r[key]
    return out


def auto_transient(points, x0, v0, *, max_transient: int = TRANSIENT,
                   steps_per_period: int = STEPS_PER_PERIOD) -> np.ndarray:
    """auto_transient(points, x0, v0, *, max_transient=500, steps_per_period=256) -> int array (P,)

    The transient (mesh periods) ``transient="auto"`` gives each point from (x0[i], v0[i]): the first
    multiple of AUTO_BLOCK at which its Poincare sequence has converged (``analysis.converged_period``),
    at most ``max_transient``. A fixed-transient run with these periods reproduces the auto run bit for bit
    (``cli.state`` uses it for ``--transient auto``)."""
    P = len(points)
    x0, v0 = initial_states(x0, v0, P)
    out = np.zeros(P, np.int64)
    for pts, idx, S in step_groups(points, steps_per_period):
        out[idx] = _auto(pts, x0[idx], v0[idx], S, int(max_transient))[2]
    return out


# ----------------------------------------------------------------------------- Lyapunov exponent
def lyapunov_many(points, x0, v0, *, transient: int = LLE_TRANSIENT, periods: int = LLE_PERIODS,
                  steps_per_period: int = STEPS_PER_PERIOD, final: bool = False):
    """lyapunov_many(points, x0, v0, *, transient=200, periods=600, steps_per_period=256, final=False)
    -> ndarray (P,), or (exponents (P,), final states (P, 2)) with ``final``

    Largest Lyapunov exponents (per unit tau) of many points from (x0[i], v0[i]) (grouped by shared
    coefficient tables and steps per period, ``step_groups``, in parallel; ``kernels.lyapunov_points``).
    NaN where the trajectory diverges. ``final``: also the states after the transient + periods, the bits
    ``run_batch`` gives (the tangent kernel steps the sweep kernel's trajectory), so a caller that goes on
    from there need not integrate the trajectory again."""
    P = len(points)
    out = np.full(P, np.nan)
    fin = np.full((P, 2), np.nan)
    x0, v0 = initial_states(x0, v0, P)
    for pts, idx, S in step_groups(points, steps_per_period):
        grid, K, D, C, Sn = step_tables(_template(pts), S)
        T, z2, Fm, Ac, As, b = point_arrays(pts)
        lle = np.empty(idx.size)
        st = np.empty(idx.size, np.int64)
        f = np.empty((idx.size, 2))
        _k.lyapunov_points(np.ascontiguousarray(x0[idx]), np.ascontiguousarray(v0[idx]), T, z2, Fm, Ac, As, b,
                           grid, K, D, C, Sn, transient, periods, lle, st, f)
        out[idx] = lle
        fin[idx] = f
    return (out, fin) if final else out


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
    x0, v0 = initial_states(x0, v0, P)
    final = np.full((P, 2), np.nan)
    M = np.full((P, 2, 2), np.nan)
    status = np.zeros(P, np.int64)
    for pts, idx, S in step_groups(points, steps_per_period):
        grid, K, D, C, Sn = step_tables(_template(pts), S)
        T, z2, Fm, Ac, As, b = point_arrays(pts)
        fin = np.empty((idx.size, 2))
        mm = np.empty((idx.size, 2, 2))
        st = np.empty(idx.size, np.int64)
        _k.monodromy_points(np.ascontiguousarray(x0[idx]), np.ascontiguousarray(v0[idx]), T, z2, Fm, Ac, As, b,
                            grid, K, D, C, Sn, int(periods), fin, mm, st)
        final[idx], M[idx], status[idx] = fin, mm, st
    return final, M, status
