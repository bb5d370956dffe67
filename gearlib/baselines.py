"""Peer baselines: eq. (17) integrated the way a careful user (or the paper) would, for comparisons.

``plain_rk4``  classical RK4 on a uniform grid of ``steps_per_period`` steps per mesh period, numba
               ``prange`` over points, one point at a time in scalar code: coefficients from tables at the
               uniform half-step phases, no alignment of the steps to the jumps of K and D, no location of
               the backlash crossings (steps straddle both). This is what ``make bench`` times against the
               engine (``plain_rk4_1000_s``), and a "likely numerics of the paper" (uniform RK4 at 64-200
               steps per period).
``rk45``       scipy ``solve_ivp`` RK45 over each whole trajectory (one call per point, no segmenting at the
               jumps or kinks, as MATLAB ode45 would be used), Poincare points from its dense output.

Both take the engine's points (``engine.Points`` or a sequence of Params) and states, and return the keys of
``engine.run_batch``: ``poincare_X``, ``poincare_V`` (P, periods), ``extremes`` (P, 4) x_min, x_max, Fk_min,
Fk_max over the recorded periods (at the method's own steps), ``status`` (P,) 0 ok / 1 diverged or failed,
``final`` (P, 2), ``transient`` (P,). They are correct implementations of eq. (17) with their own right-hand sides of the same equation
(Fm + Fa Omega^2 cos(Omega tau + phi) - 2 zeta D X' - K f(X), K and D from the engine's coefficient tables
or interpolated from ``model.coefficients``); only the numerics differ from the engine's.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from . import engine as _engine
from .kernels import DIVERGENCE_LIMIT
from .model import coefficients

__all__ = ["plain_rk4", "rk45", "RK45_TABLE"]

#: Coefficient table points per mesh period of ``rk45``'s right-hand side (linear interpolation inside each
#: smooth segment between the mesh breakpoints, so the jumps of K and D sit exactly at the breakpoints;
#: interpolation error ~ (1/RK45_TABLE)^2 |K''| / 8, ~1e-7 relative, below the solver's tolerances).
RK45_TABLE = 4096


def _prepare(points, x0, v0):
    P = len(points)
    x0, v0 = (np.ascontiguousarray(a) for a in _engine.initial_states(x0, v0, P))
    return P, x0, v0


def _empty(P, periods):
    return {"poincare_X": np.full((P, periods), np.nan), "poincare_V": np.full((P, periods), np.nan),
            "extremes": np.full((P, 4), np.nan), "status": np.zeros(P, np.int64), "final": np.full((P, 2), np.nan)}


def _point_fields(pts):
    if isinstance(pts, _engine.Points):
        return {k: pts.field(k) for k in ("Omega", "zeta", "Fm", "Fa", "phi", "b")}
    return {k: np.array([getattr(p, k) for p in pts], dtype=float) for k in ("Omega", "zeta", "Fm", "Fa", "phi", "b")}


# ----------------------------------------------------------------------------- uniform RK4
@njit(cache=True, parallel=True)
def _plain_rk4_points(X0, V0, Om, z2, Fm, Ac, As, b, Kt, Dt, Ct, St, S, n_trans, n_rec,
                      out_pX, out_pV, out_ext, out_status, out_final):
    """RK4 with h = T/S; the stage at tau = k h/2 (k = 0 .. 2S within a period) reads Kt[k], Dt[k] and
    the forcing Fm + Fa Omega^2 cos(Omega tau + phi) = Fm + Ac Ct[k] - As St[k] (Ct, St = cos, sin of
    2 pi k/(2S): the grid is the same in every period)."""
    P = X0.size
    for p in prange(P):
        x = X0[p]
        v = V0[p]
        bb = b[p]
        h = 2.0 * math.pi / Om[p] / S
        xmin = np.inf
        xmax = -np.inf
        fmin = np.inf
        fmax = -np.inf
        status = 0
        for per in range(n_trans + n_rec):
            if per >= n_trans:
                out_pX[p, per - n_trans] = x
                out_pV[p, per - n_trans] = v
            for j in range(S):
                k = 2 * j
                # the forcing at the three stage times of the step (start, midpoint, end)
                g0 = Fm[p] + Ac[p] * Ct[k] - As[p] * St[k]
                gm = Fm[p] + Ac[p] * Ct[k + 1] - As[p] * St[k + 1]
                g1 = Fm[p] + Ac[p] * Ct[k + 2] - As[p] * St[k + 2]
                f = x - bb if x > bb else (x + bb if x < -bb else 0.0)
                a0 = g0 - z2[p] * Dt[k] * v - Kt[k] * f
                x2 = x + 0.5 * h * v
                v2 = v + 0.5 * h * a0
                f = x2 - bb if x2 > bb else (x2 + bb if x2 < -bb else 0.0)
                a2 = gm - z2[p] * Dt[k + 1] * v2 - Kt[k + 1] * f
                x3 = x + 0.5 * h * v2
                v3 = v + 0.5 * h * a2
                f = x3 - bb if x3 > bb else (x3 + bb if x3 < -bb else 0.0)
                a3 = gm - z2[p] * Dt[k + 1] * v3 - Kt[k + 1] * f
                x4 = x + h * v3
                v4 = v + h * a3
                f = x4 - bb if x4 > bb else (x4 + bb if x4 < -bb else 0.0)
                a4 = g1 - z2[p] * Dt[k + 2] * v4 - Kt[k + 2] * f
                x = x + h / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4)
                v = v + h / 6.0 * (a0 + 2.0 * a2 + 2.0 * a3 + a4)
                if per >= n_trans:
                    f = x - bb if x > bb else (x + bb if x < -bb else 0.0)
                    fk = Kt[k + 2] * f
                    xmin = min(xmin, x)
                    xmax = max(xmax, x)
                    fmin = min(fmin, fk)
                    fmax = max(fmax, fk)
            if not (abs(x) < DIVERGENCE_LIMIT and abs(v) < DIVERGENCE_LIMIT):
                status = 1
                break
        out_status[p] = status
        if status:
            for k in range(n_rec):
                out_pX[p, k] = np.nan
                out_pV[p, k] = np.nan
        out_final[p, 0] = x if status == 0 else np.nan
        out_final[p, 1] = v if status == 0 else np.nan
        out_ext[p, 0] = xmin if status == 0 else np.nan
        out_ext[p, 1] = xmax if status == 0 else np.nan
        out_ext[p, 2] = fmin if status == 0 else np.nan
        out_ext[p, 3] = fmax if status == 0 else np.nan


def plain_rk4(points, x0, v0, *, transient: int, periods: int, steps_per_period: int = 256) -> dict:
    """plain_rk4(points, x0, v0, *, transient, periods, steps_per_period=256) -> dict (``engine.run_batch``'s
    keys)

    Classical RK4 with ``steps_per_period`` equal steps per mesh period (h = 2 pi/(Omega S)) from
    (x0[i], v0[i]), in parallel over points: K and D at the 2S + 1 uniform half-step phases of a mesh period
    (``model.coefficients``; at a jump the value after it) and cos, sin of the forcing phase there.
    Steps straddle the jumps of K and D and the kinks of f (first-order error at the jumps). Extremes at
    the step nodes. A diverged point has status 1 and NaN data."""
    P, x0, v0 = _prepare(points, x0, v0)
    transient = int(transient)
    periods = int(periods)
    S = int(steps_per_period)
    out = _empty(P, periods)
    out["transient"] = np.full(P, transient, np.int64)
    u = np.arange(2 * S + 1) / (2 * S)
    for pts, idx in _engine.groups(points):
        f = _point_fields(pts)
        Kt, Dt = coefficients(_engine._template(pts), u % 1.0)  # u = 1 is u = 0 of the next period
        n = idx.size
        r = {"poincare_X": np.empty((n, periods)), "poincare_V": np.empty((n, periods)),
             "extremes": np.empty((n, 4)), "status": np.empty(n, np.int64), "final": np.empty((n, 2))}
        A = f["Fa"] * f["Omega"] ** 2
        _plain_rk4_points(x0[idx], v0[idx], f["Omega"], 2.0 * f["zeta"], f["Fm"], A * np.cos(f["phi"]),
                          A * np.sin(f["phi"]), f["b"], np.ascontiguousarray(Kt), np.ascontiguousarray(Dt),
                          np.cos(2 * np.pi * u), np.sin(2 * np.pi * u), S, transient, periods,
                          r["poincare_X"], r["poincare_V"], r["extremes"], r["status"], r["final"])
        for k, a in r.items():
            out[k][idx] = a
    return out


# ----------------------------------------------------------------------------- solve_ivp RK45
def _segment_tables(params, m=RK45_TABLE):
    """Per smooth segment between the mesh breakpoints: (start, 1/width, K nodes, D nodes) with
    ~m nodes per mesh period (at least 16 per segment), values taken inside the segment at its ends."""
    edges = np.append(np.asarray(params.gear.mesh_breakpoints, dtype=float), 1.0)
    segs = []
    for ua, ub in zip(edges[:-1], edges[1:]):
        k = max(16, int(math.ceil((ub - ua) * m)))
        uu = ua + (ub - ua) * np.arange(k + 1) / k
        uu[0] += 1e-12
        uu[-1] -= 1e-12
        K, D = coefficients(params, uu)
        segs.append((float(ua), float(k / (ub - ua)), K.tolist(), D.tolist(), k))
    return edges[:-1].tolist(), segs


def _rhs_of(params):
    """A Python right-hand side of eq. (17) for solve_ivp: the phase u = Omega tau/(2 pi) mod 1, K and D
    interpolated linearly inside u's smooth segment (``_segment_tables``), forcing and f with ``math``."""
    import bisect

    starts, segs = _segment_tables(params)
    Om, b, z2, Fm, A, ph = params.Omega, params.b, 2 * params.zeta, params.Fm, params.Fa * params.Omega**2, params.phi
    c = Om / (2 * math.pi)

    def f(t, y):
        x, v = y
        u = (t * c) % 1.0
        ua, inv, Kn, Dn, k = segs[max(0, bisect.bisect_right(starts, u) - 1)]
        pos = min(max((u - ua) * inv, 0.0), float(k))
        i = min(int(pos), k - 1)
        w = pos - i
        K = Kn[i] + w * (Kn[i + 1] - Kn[i])
        D = Dn[i] + w * (Dn[i + 1] - Dn[i])
        fx = x - b if x > b else (x + b if x < -b else 0.0)
        return (v, Fm + A * math.cos(Om * t + ph) - z2 * D * v - K * fx)
    return f, segs, starts


def rk45(points, x0, v0, *, transient: int, periods: int, rtol: float = 1e-6, atol: float = 1e-9) -> dict:
    """rk45(points, x0, v0, *, transient, periods, rtol=1e-6, atol=1e-9) -> dict (``engine.run_batch``'s
    keys, plus ``nfev`` (P,))

    scipy ``solve_ivp(method="RK45")`` over each point's whole run (transient + periods mesh periods) from
    (x0[i], v0[i]), one call per point, points one after another: no segmenting at the jumps of K, D or the
    backlash kinks (the solver's error control meets them as it can, like MATLAB ode45 with default
    options). Poincare points from the dense output at the strobe times tau = 2 pi n/Omega; extremes over
    the solver's own steps in the recorded periods (and the strobes). A failed or diverged run has status 1
    and NaN data."""
    from scipy.integrate import solve_ivp

    P, x0, v0 = _prepare(points, x0, v0)
    transient = int(transient)
    periods = int(periods)
    out = _empty(P, periods)
    out["transient"] = np.full(P, transient, np.int64)
    out["nfev"] = np.zeros(P, np.int64)
    for i in range(P):
        p = points.params(i) if isinstance(points, _engine.Points) else points[i]
        T = 2 * np.pi / p.Omega
        f, segs, starts = _rhs_of(p)
        sol = solve_ivp(f, (0.0, (transient + periods) * T), [x0[i], v0[i]], method="RK45", rtol=rtol, atol=atol,
                        dense_output=True)
        out["nfev"][i] = sol.nfev
        if sol.status != 0 or not np.all(np.isfinite(sol.y[:, -1])) or np.any(np.abs(sol.y[:, -1]) >= DIVERGENCE_LIMIT):
            out["status"][i] = 1
            continue
        tp = (transient + np.arange(periods)) * T
        pts = sol.sol(tp)
        out["poincare_X"][i], out["poincare_V"][i] = pts[0], pts[1]
        rec = sol.t >= transient * T
        xs = np.concatenate([sol.y[0][rec], pts[0]])
        ts = np.concatenate([sol.t[rec], tp])
        u = (ts * p.Omega / (2 * np.pi)) % 1.0
        K, _ = coefficients(p, u)
        fk = K * np.where(xs > p.b, xs - p.b, np.where(xs < -p.b, xs + p.b, 0.0))
        out["extremes"][i] = (xs.min(), xs.max(), fk.min(), fk.max())
        out["final"][i] = sol.y[:, -1]
    return out
