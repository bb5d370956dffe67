"""Tangent (variational) dynamics of eq. (17) for Lyapunov exponents (``lyapunov_points``).

d(dX)' = dV, d(dV)' = -2 zeta D dV - K f'(X) dX, integrated with the trajectory by the same RK4 steps.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .steps import DIVERGENCE_LIMIT, _df, _may_cross, _rk4_stages, step_point


@njit(cache=True, inline="always")
def _rk4_tangent_plain(x, v, dx, dv, h, j, K, D, C, Sn, zz, fm, ac, as_, bb):
    """Whole-step RK4 of eq. (17) (``_rk4_stages``, the same arithmetic as the sweep kernel) and of its
    variational equation with the table coefficients."""
    hh = 0.5 * h
    K0 = K[j, 0]; Km = K[j, 1]; K1 = K[j, 2]
    xn, vn, a1, x2, x3, x4 = _rk4_stages(x, v, h, bb, zz, fm, ac, as_, K0, Km, K1, D[j, 0], D[j, 1], D[j, 2],
                                          C[j, 0], C[j, 1], C[j, 2], Sn[j, 0], Sn[j, 1], Sn[j, 2])
    c0 = zz * D[j, 0]; cm = zz * D[j, 1]; c1 = zz * D[j, 2]
    e1 = dv
    q1 = -c0 * dv - K0 * _df(x, bb) * dx
    y2 = dx + hh * e1
    e2 = dv + hh * q1
    q2 = -cm * e2 - Km * _df(x2, bb) * y2
    y3 = dx + hh * e2
    e3 = dv + hh * q2
    q3 = -cm * e3 - Km * _df(x3, bb) * y3
    y4 = dx + h * e3
    e4 = dv + h * q3
    q4 = -c1 * e4 - K1 * _df(x4, bb) * y4
    hs = h * (1.0 / 6.0)
    return (xn, vn, dx + hs * (e1 + 2.0 * (e2 + e3) + e4), dv + hs * (q1 + 2.0 * (q2 + q3) + q4))


# ----------------------------------------------------------------------------- Lyapunov exponent
@njit(cache=True, parallel=True)
def lyapunov_points(X0, V0, T, z2, Fm, Ac, As, b, grid, K, D, C, Sn, n_trans, n_rec, out_lle, out_status):
    """Largest Lyapunov exponent (per unit tau) of each point by Benettin's method: the tangent vector of
    the variational equation d(dX)' = dV, d(dV)' = -2 zeta D dV - K f'(X) dX (f' = 1 outside +-b, 0 inside;
    the coefficient jumps at fixed phases need no saltation matrix, f being continuous) is integrated with
    the trajectory and renormalised once per mesh period; lle = sum(log norms)/(n_rec T)."""
    P = X0.size
    S = grid.size - 1
    for p in prange(P):
        x = X0[p]
        v = V0[p]
        dx = 1.0
        dv = 0.0
        ext = np.empty(3)
        acc = 0.0
        status = 0
        for per in range(n_trans + n_rec):
            for j in range(S):
                du = grid[j + 1] - grid[j]
                h = du * T[p]
                xn, vn, dxn, dvn = _rk4_tangent_plain(x, v, dx, dv, h, j, K, D, C, Sn, z2[p], Fm[p], Ac[p],
                                                      As[p], b[p])
                if _may_cross(x, xn, v, vn, h, b[p]):  # rare: locate the crossing and split the step
                    xn, vn, dxn, dvn = step_point(x, v, dx, dv, h, j, grid[j], du, K, D, C, Sn, z2[p], Fm[p],
                                                  Ac[p], As[p], b[p], True, ext)
                x, v, dx, dv = xn, vn, dxn, dvn
            nrm = math.sqrt(dx * dx + dv * dv)
            if not (abs(x) < DIVERGENCE_LIMIT and abs(v) < DIVERGENCE_LIMIT) or not (nrm > 0.0 and nrm < 1e300):
                status = 1
                break
            if per >= n_trans:
                acc += math.log(nrm)
            dx /= nrm
            dv /= nrm
        out_status[p] = status
        out_lle[p] = acc / (n_rec * T[p]) if status == 0 else np.nan
