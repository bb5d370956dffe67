"""What the baselines share: the initial states of a batch, the output arrays with ``run_batch``'s keys, the
per-point fields and the driver of the uniform-grid RK4 kernels."""
from __future__ import annotations

import numpy as np

from ...model.equation import coefficients
from ..points import Points, _template, groups, initial_states


def _prepare(points, x0, v0):
    P = len(points)
    x0, v0 = (np.ascontiguousarray(a) for a in initial_states(x0, v0, P))
    return P, x0, v0


def _empty(P, periods):
    return {"poincare_X": np.full((P, periods), np.nan), "poincare_V": np.full((P, periods), np.nan),
            "extremes": np.full((P, 4), np.nan), "status": np.zeros(P, np.int64), "final": np.full((P, 2), np.nan)}


def _point_fields(pts):
    if isinstance(pts, Points):
        return {k: pts.field(k) for k in ("Omega", "zeta", "Fm", "Fa", "phi", "b")}
    return {k: np.array([getattr(p, k) for p in pts], dtype=float) for k in ("Omega", "zeta", "Fm", "Fa", "phi", "b")}


def _uniform_grid_run(points, x0, v0, transient, periods, steps_per_period, launch):
    """The driver of ``plain_rk4`` and ``simd_rk4``: per group of shared tables, K and D at the 2S + 1 uniform
    half-step phases of a mesh period and cos, sin of the forcing phase there, then
    ``launch(inputs, outputs, n)`` with the kernel's inputs (X0, V0, Omega, 2 zeta, Fm, Fa Omega^2 cos phi,
    Fa Omega^2 sin phi, b, Kt, Dt, Ct, St, S, transient, periods) and outputs (poincare_X, poincare_V,
    extremes, status, final) of the group's n points."""
    P, x0, v0 = _prepare(points, x0, v0)
    transient = int(transient)
    periods = int(periods)
    S = int(steps_per_period)
    out = _empty(P, periods)
    out["transient"] = np.full(P, transient, np.int64)
    u = np.arange(2 * S + 1) / (2 * S)
    for pts, idx in groups(points):
        f = _point_fields(pts)
        Kt, Dt = coefficients(_template(pts), u % 1.0)  # u = 1 is u = 0 of the next period
        n = idx.size
        r = {"poincare_X": np.empty((n, periods)), "poincare_V": np.empty((n, periods)),
             "extremes": np.empty((n, 4)), "status": np.empty(n, np.int64), "final": np.empty((n, 2))}
        A = f["Fa"] * f["Omega"] ** 2
        launch((np.ascontiguousarray(x0[idx]), np.ascontiguousarray(v0[idx]), f["Omega"], 2.0 * f["zeta"], f["Fm"],
                A * np.cos(f["phi"]), A * np.sin(f["phi"]), f["b"], np.ascontiguousarray(Kt),
                np.ascontiguousarray(Dt), np.cos(2 * np.pi * u), np.sin(2 * np.pi * u), S, transient, periods),
               (r["poincare_X"], r["poincare_V"], r["extremes"], r["status"], r["final"]), n)
        for k, a in r.items():
            out[k][idx] = a
    return out
