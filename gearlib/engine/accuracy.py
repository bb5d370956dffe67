"""Accuracy as the input (``tol=``): the steps per mesh period each point needs so that its final-state error
stays below a tolerance, from an error estimate the engine computes on the point's own trajectory.

The estimate (``error_estimates``) is step doubling over the first ``TOL_PROBE_PERIODS`` mesh periods of the
point's run, from its own initial state: the same periods at S1, 2 S1 and 4 S1 steps per period (S1 =
``TOL_BASE_STEPS`` raised by the step bound in tau, ``tables.steps_for``). With d1 = |y(S1) - y(2 S1)| and
d2 = |y(2 S1) - y(4 S1)| (y = (X, X') at the end of the probe; |.| = max(|dX|, |dX'|) over the orbit's size,
the range of X over the probe's second half at 4 S1) the measured order is p = log2(d1 / d2) and the error
at S1 is Richardson's d1 2^p / (2^p - 1) (Hairer, Norsett & Wanner, "Solving ODEs I", Sec. II.4, step
doubling); at S1 2^k it is that times 2^(-p k). ``steps_for_tol`` takes the smallest k whose estimate is at
most ``tol`` (p clamped to [ORDER_MIN, ORDER_MAX] for the extrapolation), at most ``TOL_MAX_STEPS``.

Every number here is a function of the point's own parameters and initial state (its own probe, its own
arithmetic): the choice, and so the result, is the same whatever the batching, chunking, threads or
machines. A point run with ``tol`` has the bits of the same point run with ``steps_per_period`` = its
chosen steps.

Measured on the 1000-point light-load Omega diagram (docs/engine.md, "Accuracy as the input"): at the
periodic points the final-state error after 500 + 200 periods over the estimate at 64 steps has median
1.00 and 90th percentile 1.37 (the error of a contracting periodic orbit is set within a few periods).
At chaotic points no step count makes the final state accurate (sensitive dependence); their estimate
is that of the probe, and their labels do not depend on it.
"""
from __future__ import annotations

import numpy as np

from .._validate import integer, number
from .points import initial_states
from .settings import STEPS_PER_PERIOD, TOL_BASE_STEPS, TOL_MAX_STEPS, TOL_PROBE_PERIODS, TOL_RANGE

#: The measured order is clamped to this range before it extrapolates the estimate (RK4: 4; below 1 the
#: doubling does not converge, above 5 the differences are rounding).
ORDER_MIN = 1.0
ORDER_MAX = 5.0
#: Smallest orbit size [b_n] the relative error is taken against (a point at rest has none).
SCALE_FLOOR = 1e-9


def solver_steps(steps_per_period=None, tol=None):
    """The steps per period or the tolerance of a run, validated: one of them, not both.

    Parameters
    ----------
    steps_per_period : int, optional
        RK4 steps per mesh period, in [8, 65536] (default 256, ``STEPS_PER_PERIOD``, when ``tol`` is not given).
    tol : float, optional
        The tolerance of ``tol=``, in TOL_RANGE.

    Returns
    -------
    steps_per_period : int or None
        The steps per period (None with ``tol``).
    tol : float or None
        The tolerance (None without it).

    Raises
    ------
    ValueError
        For a value out of range, or both given (naming both).
    """
    if tol is None:
        S = STEPS_PER_PERIOD if steps_per_period is None else steps_per_period
        return integer("steps_per_period", S, 8, 65536), None
    if steps_per_period is not None:
        raise ValueError(f"steps_per_period={steps_per_period!r} and tol={tol!r} were both given, allowed: one of "
                         f"them (tol picks the steps per period of every point)")
    return None, number("tol", tol, *TOL_RANGE)


def _base_steps(points, base):
    from .tables import step_groups

    out = np.empty(len(points), np.int64)
    for _, idx, S in step_groups(points, base):
        out[idx] = S
    return out


def _clamped(order):
    """The measured order as the extrapolation uses it: in [ORDER_MIN, ORDER_MAX], ORDER_MAX where undefined."""
    return np.clip(np.where(np.isnan(order), ORDER_MAX, order), ORDER_MIN, ORDER_MAX)


def error_estimates(points, x0, v0, *, base_steps: int = TOL_BASE_STEPS,
                    probe_periods: int = TOL_PROBE_PERIODS) -> dict:
    """Step doubling over the first ``probe_periods`` mesh periods of every point from its own initial state.

    The same periods at S1, 2 S1 and 4 S1 steps per period (module docstring). With d1 = |y(S1) - y(2 S1)| and
    d2 = |y(2 S1) - y(4 S1)| (y = (X, X') at the end of the probe; |.| = max(|dX|, |dX'|) over the orbit's size,
    the range of X over the probe's second half at 4 S1) the measured order is p = log2(d1 / d2) and the error
    at S1 is Richardson's d1 2^p / (2^p - 1) [1]_, p clamped to [ORDER_MIN, ORDER_MAX].

    Parameters
    ----------
    points : Points or sequence of Params
        The points.
    x0, v0 : float or array_like
        Their initial states (scalars broadcast).
    base_steps : int, default TOL_BASE_STEPS
        S1 before the step bound in tau (64).
    probe_periods : int, default TOL_PROBE_PERIODS
        Mesh periods of the probe (16).

    Returns
    -------
    dict
        Arrays (P,): ``steps`` S1 (``base_steps`` after the step bound in tau), ``d1``, ``d2`` (the final-state
        differences S1 / 2 S1 and 2 S1 / 4 S1, relative to the orbit's size ``scale``), ``scale``, ``order``
        (log2(d1 / d2), NaN where undefined) and ``estimate`` (the error at S1; inf where a probe diverged).

    Raises
    ------
    ValueError
        For ``base_steps`` or ``probe_periods`` out of range.

    References
    ----------
    .. [1] E. Hairer, S. P. Norsett and G. Wanner, "Solving Ordinary Differential Equations I", 2nd ed.,
           Springer 1993, Sec. II.4 (error estimation by step doubling, Richardson extrapolation).
    """
    from .batch import run_batch

    base_steps = integer("base_steps", base_steps, 8, 65536)
    probe_periods = integer("probe_periods", probe_periods, 2, 10**4)
    P = len(points)
    x0, v0 = initial_states(x0, v0, P)
    S1 = _base_steps(points, base_steps)
    half = probe_periods // 2
    runs = [run_batch(points, x0, v0, transient=probe_periods - half, periods=half, steps_per_period=S1 * m,
                      warn=False) for m in (1, 2, 4)]
    ext = runs[2]["extremes"]
    scale = np.maximum(ext[:, 1] - ext[:, 0], SCALE_FLOOR)

    def diff(a, b):
        return np.max(np.abs(a["final"] - b["final"]), axis=1) / scale

    d1, d2 = diff(runs[0], runs[1]), diff(runs[1], runs[2])
    with np.errstate(divide="ignore", invalid="ignore"):
        order = np.log2(d1 / d2)
    order = np.where(np.isfinite(order), order, np.nan)
    p = _clamped(order)
    est = d1 * 2.0**p / (2.0**p - 1.0)
    bad = np.zeros(P, bool)
    for r in runs:
        bad |= r["status"] != 0
    est = np.where(bad | ~np.isfinite(est), np.inf, est)
    return {"steps": S1, "d1": d1, "d2": d2, "order": order, "scale": scale, "estimate": est}


def steps_for_tol(points, x0, v0, tol, **kw) -> dict:
    """The steps per mesh period of every point for a final-state error of at most ``tol`` relative to its orbit.

    S1 2^k with the smallest k >= 0 whose estimate est(S1) 2^(-p k) (``error_estimates``) is at most ``tol``, at
    most TOL_MAX_STEPS (or S1 where the step bound raised it beyond). A point whose probe diverged runs at
    4 S1 and reports its divergence.

    Parameters
    ----------
    points : Points or sequence of Params
        The points.
    x0, v0 : float or array_like
        Their initial states.
    tol : float
        The tolerance, in TOL_RANGE.
    **kw
        Passed to ``error_estimates`` (``base_steps``, ``probe_periods``).

    Returns
    -------
    dict
        Arrays (P,): ``steps_per_period``, ``error_estimate`` (the estimate at the chosen steps; above ``tol``
        where the cap was reached, inf where a probe diverged) and ``order`` (the measured order).

    Raises
    ------
    ValueError
        For ``tol`` out of range.
    """
    _, tol = solver_steps(None, tol)
    e = error_estimates(points, x0, v0, **kw)
    S1, est, order = e["steps"], e["estimate"], e["order"]
    p = _clamped(order)
    kmax = np.floor(np.log2(np.maximum(TOL_MAX_STEPS, S1) / S1)).astype(np.int64)
    with np.errstate(divide="ignore", invalid="ignore"):
        need = np.log2(est / tol) / p
    k = np.where(est <= tol, 0, np.ceil(np.nan_to_num(need, nan=0.0, posinf=1e9)))
    k = np.minimum(k.astype(np.int64), kmax)
    diverged = ~np.isfinite(est)
    k = np.where(diverged, np.minimum(2, kmax), k)
    S = S1 * 2**k
    out_est = np.where(diverged, np.inf, est * 2.0 ** (-p * k))
    return {"steps_per_period": S.astype(np.int64), "error_estimate": out_est, "order": order}
