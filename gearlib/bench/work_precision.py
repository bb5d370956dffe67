"""The work-precision frontier of ``make bench`` (``work_precision``): the time of the 1000-point light-load
Omega diagram against the error at periodic points, for gearlib and every peer, measured in one run.

Time (``time_s``): the 1000-point diagram of ``bench.settings`` (Omega 0.05 .. 2.2, 500 + 200 mesh periods),
the median of ``repetitions`` interleaved repetitions of every setting; gearlib through ``engine.run_batch``
(at ``steps_per_period`` or ``tol``: the probe of the error estimate included), the uniform RK4 baselines
``simd_rk4`` (points in vector lanes) and ``plain_rk4`` (scalar), and LSODA (``baselines.lsoda``: scipy
``odeint`` with a compiled right-hand side). The scalar peers run on an evenly spaced subset of the diagram
(``PLAIN_SUBSET`` points for ``plain_rk4``, ``LSODA_SUBSET`` for LSODA), their time scaled to 1000 points
(``scaled_from`` says from how many): their cost per point does not depend on the point's motion.

Error (``median_error``, ``max_error``): over the five periodic points ``WP_OMEGAS`` of the same diagram, the
largest difference of the Poincare points (X and X', 100 + 40 periods) from the reference integrator's
(``simulate(method="reference")``, DOP853 rtol 1e-10, segmented at every jump and kink), relative to the
orbit's size.

Derived keys: ``speedup_at_equal_error`` {"simd_rk4", "lsoda"}: the peer's time at gearlib-256's median
error over gearlib-256's time, interpolated in log-log between the peer's two settings that bracket that
error, or extrapolated from its two most accurate settings with their measured slope where it needs more
accuracy than any setting run (then ``extrapolated[peer]`` is True); ``per_step_vs_simd_rk4``: gearlib's
time over simd_rk4's at the same 256 steps per period; and the ``tol=1e-6`` diagram against 256 steps
(``tol_1e-6_speedup``, ``tol_1e-6_labels_equal``: points with the same ``analysis.sweep_labels`` label and
impact state; ``tol_1e-6_median_error``: its median error at the five points).
"""
from __future__ import annotations

import math
import statistics
import time
import warnings

import numpy as np

from . import settings as _s
from ..engine.baselines import lsoda, plain_rk4, simd_rk4
from ..engine.batch import run_batch
from ..engine.points import Points
from ..engine.simulation import simulate
from ..model.params import paper_params
from .suite import _err, _labels_equal

#: The periodic points of the light-load diagram the errors are measured at (no impact P1, P1 just above the
#: jump, single-sided P2, P5, P1 at the high end).
WP_OMEGAS = (0.3, 0.6, 0.83, 1.2, 2.0)
WP_TRANSIENT = 100
WP_PERIODS = 40
GEARLIB_STEPS = (64, 128, 256, 512)
GEARLIB_TOLS = (1e-4, 1e-6, 1e-8)
RK4_STEPS = (256, 1024, 4096)
LSODA_RTOLS = (1e-6, 1e-9, 1e-11)
#: LSODA's absolute tolerance over its rtol (X and X' are of order 1; a thousandth of rtol made the long mesh periods
#: of Omega < 0.1 cost 5 times more for the same error at the five points).
LSODA_ATOL_FACTOR = 1.0
#: Points of the evenly spaced subsets the scalar peers are timed on (then scaled to the diagram).
PLAIN_SUBSET = 100
LSODA_SUBSET = 10


def _settings():
    """The (method, setting) pairs of the frontier, in the order they are run."""
    out = [("gearlib", f"steps={S}") for S in GEARLIB_STEPS] + [("gearlib", f"tol={t:g}") for t in GEARLIB_TOLS]
    out += [("simd_rk4", f"steps={S}") for S in RK4_STEPS] + [("plain_rk4", f"steps={S}") for S in RK4_STEPS]
    return out + [("lsoda", f"rtol={r:g}") for r in LSODA_RTOLS]


def _runner(method, setting, transient, periods):
    """fn(points) -> run_batch-like dict for one (method, setting)."""
    key, val = setting.split("=")
    if method == "gearlib":
        kw = {"tol": float(val)} if key == "tol" else {"steps_per_period": int(val)}
        return lambda pts: run_batch(pts, 0.0, 0.0, transient=transient, periods=periods, warn=False, **kw)
    if method in ("simd_rk4", "plain_rk4"):
        fn = simd_rk4 if method == "simd_rk4" else plain_rk4
        return lambda pts: fn(pts, 0.0, 0.0, transient=transient, periods=periods, steps_per_period=int(val))
    rtol = float(val)
    return lambda pts: lsoda(pts, 0.0, 0.0, transient=transient, periods=periods, rtol=rtol,
                             atol=LSODA_ATOL_FACTOR * rtol)


def _errors(method, setting, refs, light):
    pts = Points.of(light, Omega=np.asarray(WP_OMEGAS))
    r = _runner(method, setting, WP_TRANSIENT, WP_PERIODS)(pts)
    return [_err(np.column_stack([r["poincare_X"][i], r["poincare_V"][i]]), ref) for i, ref in enumerate(refs)]


def _subset(method, n, lsoda_points=LSODA_SUBSET):
    if method == "plain_rk4":
        return min(n, PLAIN_SUBSET)
    if method == "lsoda":
        return min(n, lsoda_points)
    return n


def time_at_error(points, target):
    """The time of a method at a given error, from its measured (time, error) points.

    Log-log interpolated between the two settings bracketing the target, else extrapolated from the two most
    accurate settings (or the two least accurate) with their measured slope d log t / d log e.

    Parameters
    ----------
    points : list of tuple
        (time, error) of each setting.
    target : float
        The error.

    Returns
    -------
    time : float
        The time (NaN if fewer than two finite points).
    extrapolated : bool
        Whether the time is extrapolated.
    """
    pts = sorted((e, t) for t, e in points if np.isfinite(e) and np.isfinite(t) and e > 0 and t > 0)
    if len(pts) < 2:
        return math.nan, True
    le, lt = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
    x = math.log(target)
    for k in range(len(pts) - 1):
        if le[k] <= x <= le[k + 1] and le[k + 1] > le[k]:
            w = (x - le[k]) / (le[k + 1] - le[k])
            return float(math.exp(lt[k] + w * (lt[k + 1] - lt[k]))), False
    k = 0 if x < le[0] else len(pts) - 2
    if le[k + 1] == le[k]:
        return math.nan, True
    slope = (lt[k + 1] - lt[k]) / (le[k + 1] - le[k])
    return float(math.exp(lt[k] + slope * (x - le[k]))), True


def run(quick: bool = False, points: int | None = None, lsoda_points: int = LSODA_SUBSET) -> dict:
    """The work-precision frontier (module docstring): time against error of every method and setting.

    Parameters
    ----------
    quick : bool, default False
        One repetition instead of three.
    points : int, optional
        A diagram of that many points instead of SWEEP_POINTS, every time scaled to SWEEP_POINTS (a
        reduced-resolution frontier, notebook 02's quick mode).
    lsoda_points : int, default 10
        LSODA's subset (``LSODA_SUBSET``).

    Returns
    -------
    dict
        {"work_precision": [...], "speedup_at_equal_error": {...}, "extrapolated": {...},
        "per_step_vs_simd_rk4", "tol_1e-6_speedup", "tol_1e-6_labels_equal", "tol_1e-6_median_error", ...}.
    """
    from ..runs.sweeps import sweep

    reps = 1 if quick else 3
    light = paper_params("light")
    n_full = _s.SWEEP_POINTS
    values = np.linspace(*_s.SWEEP_RANGE, n_full if points is None else int(points))
    n = values.size
    pts = Points.of(light, Omega=values)
    settings = _settings()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        refs = [simulate(light.replace(Omega=Om), WP_TRANSIENT, WP_PERIODS, method="reference") for Om in WP_OMEGAS]
        errors = {ms: _errors(*ms, refs, light) for ms in settings}   # also compiles / loads every kernel
        times = {ms: [] for ms in settings}
        for rep in range(reps):
            for ms in settings:
                m = _subset(ms[0], n, lsoda_points)
                if ms[0] == "lsoda" and rep > 0:
                    continue                                  # seconds per run: once
                sub = pts if m == n else pts.take(np.linspace(0, n - 1, m).round().astype(int))
                fn = _runner(*ms, _s.SWEEP_TRANSIENT, _s.SWEEP_PERIODS)
                t0 = time.perf_counter()
                fn(sub)
                times[ms].append((time.perf_counter() - t0) * n_full / m)
        kw = dict(transient=_s.SWEEP_TRANSIENT, periods=_s.SWEEP_PERIODS, progress=False)
        labels_equal = _labels_equal(sweep(light, "Omega", values, steps_per_period=256, **kw),
                                     sweep(light, "Omega", values, tol=1e-6, **kw))
    frontier = []
    for (method, setting), ts in times.items():
        e = errors[(method, setting)]
        frontier.append({"method": method, "setting": setting, "time_s": statistics.median(ts),
                         "median_error": float(np.median(e)), "max_error": float(np.max(e)),
                         "errors": e, "times_s": ts, "scaled_from": _subset(method, n, lsoda_points)})
    row = {(r["method"], r["setting"]): r for r in frontier}
    g256 = row[("gearlib", "steps=256")]
    target = g256["median_error"]
    speed, extra = {}, {}
    for peer in ("simd_rk4", "lsoda"):
        t, ex = time_at_error([(r["time_s"], r["median_error"]) for r in frontier if r["method"] == peer], target)
        speed[peer] = t / g256["time_s"]
        extra[peer] = bool(ex)
    tol6 = row[("gearlib", "tol=1e-06")]
    return {"work_precision": frontier, "speedup_at_equal_error": speed, "extrapolated": extra,
            "equal_error_target": target, "per_step_vs_simd_rk4": g256["time_s"] / row[("simd_rk4", "steps=256")]["time_s"],
            "tol_1e-6_speedup": g256["time_s"] / tol6["time_s"], "tol_1e-6_labels_equal": labels_equal,
            "tol_1e-6_labels_of": n,
            "tol_1e-6_median_error": tol6["median_error"], "work_precision_repetitions": reps,
            "work_precision_omegas": list(WP_OMEGAS)}


def format_report(r: dict) -> str:
    """Human-readable summary of ``run()``.

    Parameters
    ----------
    r : dict
        A result of ``run``.

    Returns
    -------
    str
        The lines of (h).
    """
    lines = [f"(h) work-precision frontier, 1000-point Omega diagram (time) against the error at Omega = "
             f"{', '.join(f'{o:g}' for o in r['work_precision_omegas'])} (median / max, relative to the orbit):"]
    for w in r["work_precision"]:
        sc = f" (scaled from {w['scaled_from']} points)" if w["scaled_from"] != _s.SWEEP_POINTS else ""
        lines.append(f"    {w['method']:>9s} {w['setting']:<11s} {w['time_s']:9.3f} s  {w['median_error']:.2e} / "
                     f"{w['max_error']:.2e}{sc}")
    s, ex = r["speedup_at_equal_error"], r["extrapolated"]
    lines.append(f"    at gearlib-256's median error {r['equal_error_target']:.2e}: simd_rk4 {s['simd_rk4']:.3g}x"
                 f"{' (extrapolated)' if ex['simd_rk4'] else ''}, lsoda {s['lsoda']:.3g}x"
                 f"{' (extrapolated)' if ex['lsoda'] else ''} gearlib's time")
    lines.append(f"    per step vs simd_rk4 at 256 steps: {r['per_step_vs_simd_rk4']:.2f} (target <= 1.2); tol=1e-6: "
                 f"{r['tol_1e-6_speedup']:.2f}x faster than 256 steps (target >= 2.5), labels equal "
                 f"{r['tol_1e-6_labels_equal']}/{r['tol_1e-6_labels_of']}, median error "
                 f"{r['tol_1e-6_median_error']:.2e}")
    return "\n".join(lines)
