"""The uniform-grid RK4 baseline (``plain_rk4``): classical RK4 with ``steps_per_period`` equal steps per mesh
period, numba ``prange`` over points, one point at a time in scalar code; coefficients from tables at the
uniform half-step phases, no alignment of the steps to the jumps of K and D, no location of the backlash
crossings (steps straddle both)."""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ...kernels import DIVERGENCE_LIMIT
from ._common import _uniform_grid_run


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
    """Classical RK4 on a uniform grid of ``steps_per_period`` equal steps per mesh period, one point at a time.

    h = 2 pi/(Omega S) from (x0[i], v0[i]), in parallel over points: K and D at the 2S + 1 uniform half-step
    phases of a mesh period (``model.coefficients``; at a jump the value after it) and cos, sin of the forcing
    phase there. Steps straddle the jumps of K and D and the kinks of f (first-order error at the jumps).
    Extremes at the step nodes. A diverged point has status 1 and NaN data.

    Parameters
    ----------
    points : Points or sequence of Params
        The points.
    x0, v0 : float or array_like
        Their initial states (scalars broadcast).
    transient : int
        Mesh periods before the recording.
    periods : int
        Mesh periods recorded.
    steps_per_period : int, default 256
        S, the equal steps per mesh period.

    Returns
    -------
    dict
        The keys of ``engine.run_batch``: ``poincare_X``, ``poincare_V`` (P, periods), ``extremes`` (P, 4),
        ``status`` (P,), ``final`` (P, 2), ``transient`` (P,).
    """
    return _uniform_grid_run(points, x0, v0, transient, periods, steps_per_period,
                             lambda inputs, outputs, n: _plain_rk4_points(*inputs, *outputs))
