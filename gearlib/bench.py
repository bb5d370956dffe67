"""Benchmark of the integration engines (``make bench``, ``python -m gearlib bench --json [--quick]``).

Measured in one run, on the same machine state, so the ratios are meaningful:

(a) scipy ``solve_ivp`` RK45 at rtol 1e-6 over whole trajectories of the paper's light-load Omega sweep (the
    straightforward approach: one call over the run, a lean Python right-hand side with table look-up of the
    coefficients, ``_baseline_rhs``), its time per
    trajectory-period and the error of its Poincare points against a tight reference (``simulate`` with the
    reference method: DOP853, rtol 1e-10, segmented at every jump and kink);
(b) the wall time of a 1000-point Omega sweep (light load, 0.05 <= Omega <= 2.2, 500 transient + 200
    recorded mesh periods, 256 steps per period; the whole ``sweep()`` call, median of several runs,
    compilation excluded; ``sweep_1000_integration_s`` is the integration alone) and the fast engine's error
    on the trajectories of (a);
(c) the ratio of (a)'s time per trajectory-period to (b)'s;
(d) RK4 steps per second per core in (b).
Errors are the largest Poincare-point difference divided by the orbit size (x_max - x_min).
"""
from __future__ import annotations

import statistics
import time

import numpy as np
from scipy.integrate import solve_ivp

from . import kernels as _k
from .integrate import simulate
from .model import coefficients, paper_params
from .sweeps import sweep

#: Trajectories of (a): periodic orbits of the light-load Omega sweep (no impact, single-sided P2, P5).
BENCH_OMEGAS = (0.3, 0.83, 1.2)
BENCH_TRANSIENT = 100
BENCH_PERIODS = 40
SWEEP_POINTS = 1000
SWEEP_RANGE = (0.05, 2.2)


#: Coefficient table points per mesh period for the solve_ivp baseline's right-hand side.
BASELINE_TABLE = 4096


def _baseline_rhs(params):
    """A lean Python right-hand side of eq. (17) for the solve_ivp baseline: K(u) and D(u) by np.interp
    from a table of ``model.coefficients`` on BASELINE_TABLE points per mesh period (no quadrature, no
    per-call model evaluation), forcing and backlash with ``math``: what a careful user would write."""
    import math

    ug = np.arange(BASELINE_TABLE + 1) / BASELINE_TABLE
    Kt, Dt = coefficients(params, np.minimum(ug, 1.0 - 1e-12))
    Om, b, z2, Fm, A, ph = params.Omega, params.b, 2 * params.zeta, params.Fm, params.Fa * params.Omega**2, params.phi
    c = Om / (2 * math.pi)

    def f(t, y):
        x, v = y
        u = (t * c) % 1.0
        fx = x - b if x > b else (x + b if x < -b else 0.0)
        return (v, Fm + A * math.cos(Om * t + ph) - z2 * np.interp(u, ug, Dt) * v - np.interp(u, ug, Kt) * fx)
    return f


def _rk45(params, transient, periods):
    """solve_ivp RK45, rtol 1e-6 (atol 1e-9), one call over the whole run with ``_baseline_rhs``; Poincare
    points from the dense output at the strobe times."""
    T = 2 * np.pi / params.Omega
    t_end = (transient + periods) * T
    tp = (transient + np.arange(periods)) * T
    f = _baseline_rhs(params)
    t0 = time.perf_counter()
    sol = solve_ivp(f, (0.0, t_end), [0.0, 0.0], method="RK45", rtol=1e-6, atol=1e-9, t_eval=tp)
    dt = time.perf_counter() - t0
    return sol.y.T, dt


def _err(points, ref):
    scale = max(ref.x_max - ref.x_min, 1e-12)
    return float(np.max(np.abs(points - ref.poincare)) / scale)


def run(quick: bool = False, explore: bool = True) -> dict:
    """run(quick=False, explore=True) -> dict of measurements (see the module docstring)."""
    reps = 3 if quick else 7
    omegas = BENCH_OMEGAS[:2] if quick else BENCH_OMEGAS
    base = paper_params("light")
    out = {"threads": _k.numba_threads(), "quick": bool(quick)}
    # warm-up: load / compile the kernels before any timing
    simulate(base, 1, 1, method="fast")
    sweep(base, "Omega", np.linspace(*SWEEP_RANGE, 16), transient=2, periods=2, progress=False)
    # (a) + fast error on the same trajectories
    t_ivp, e_ivp, e_fast, per_traj = [], [], [], []
    for Om in omegas:
        p = base.replace(Omega=Om)
        ref = simulate(p, BENCH_TRANSIENT, BENCH_PERIODS, method="reference")
        pts, dt = _rk45(p, BENCH_TRANSIENT, BENCH_PERIODS)
        t_ivp.append(dt / (BENCH_TRANSIENT + BENCH_PERIODS))
        e_ivp.append(_err(pts, ref))
        fast = simulate(p, BENCH_TRANSIENT, BENCH_PERIODS, method="fast")
        e_fast.append(_err(fast.poincare, ref))
        per_traj.append({"Omega": Om, "solve_ivp_s_per_period": t_ivp[-1], "solve_ivp_error": e_ivp[-1],
                         "fast_error": e_fast[-1]})
    out["trajectories"] = per_traj
    out["solve_ivp_s_per_traj_period"] = statistics.median(t_ivp)
    out["solve_ivp_error"] = max(e_ivp)
    out["fast_error"] = max(e_fast)
    # (b) the 1000-point sweep
    values = np.linspace(*SWEEP_RANGE, SWEEP_POINTS)
    times, integ = [], []
    for _ in range(reps):
        t0 = time.perf_counter()
        ds = sweep(base, "Omega", values, transient=500, periods=200, steps_per_period=256, progress=False)
        times.append(time.perf_counter() - t0)  # the whole call: Params per point, kernel, Dataset
        integ.append(ds.attrs["elapsed_s"])     # the integration alone
    out["sweep_times_s"] = times
    out["sweep_1000_s"] = statistics.median(times)
    out["sweep_1000_integration_s"] = statistics.median(integ)
    per_tp = out["sweep_1000_s"] / (SWEEP_POINTS * 700)
    out["fast_s_per_traj_period"] = per_tp
    # (c), (d)
    out["ratio_vs_solve_ivp"] = out["solve_ivp_s_per_traj_period"] / per_tp
    out["steps_per_s_per_core"] = SWEEP_POINTS * 700 * 256 / out["sweep_1000_s"] / out["threads"]
    if explore:
        try:
            from .explore import measure_update_ms
            out["explore_update_ms"] = float(measure_update_ms(n=3 if quick else 7))
        except ImportError:  # pragma: no cover - explorer not installed
            out["explore_update_ms"] = None
    return out


def format_report(r: dict) -> str:
    """Human-readable summary of ``run()``."""
    lines = [
        f"threads: {r['threads']}{'  (quick)' if r['quick'] else ''}",
        f"(a) solve_ivp RK45 rtol 1e-6: {r['solve_ivp_s_per_traj_period'] * 1e3:.3f} ms per trajectory-period, "
        f"Poincare error {r['solve_ivp_error']:.2e} (relative to orbit size)",
        f"(b) 1000-point Omega sweep, 700 periods x 256 steps: median {r['sweep_1000_s']:.3f} s "
        f"(runs: {', '.join(f'{t:.3f}' for t in r['sweep_times_s'])}; integration alone "
        f"{r['sweep_1000_integration_s']:.3f} s); fast error {r['fast_error']:.2e}",
        f"(c) ratio vs solve_ivp (time per trajectory-period): {r['ratio_vs_solve_ivp']:.0f}",
        f"(d) RK4 steps per second per core: {r['steps_per_s_per_core']:.3e}",
    ]
    for t in r["trajectories"]:
        lines.append(f"    Omega={t['Omega']}: solve_ivp {t['solve_ivp_s_per_period'] * 1e3:.3f} ms/period, "
                     f"error {t['solve_ivp_error']:.2e}; fast error {t['fast_error']:.2e}")
    if r.get("explore_update_ms") is not None:
        lines.append(f"explorer update (compute): median {r['explore_update_ms']:.1f} ms")
    return "\n".join(lines)
