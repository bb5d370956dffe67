"""The vectorised uniform-grid RK4 baseline (``simd_rk4``): what a performance-minded numba user writes for
many points at once. Classical RK4 with ``steps_per_period`` equal steps per mesh period, the points of a
chunk in the vector lanes (the loop over points innermost, one contiguous array per state variable and
per-point parameter, the step's coefficients hoisted out of it as scalars), chunks in parallel (numba
``prange``), ``fastmath`` on (LLVM may contract multiply-adds and vectorise freely). The same tables as
``plain_rk4`` (K, D, cos, sin at the 2S + 1 uniform half-step phases of a mesh period), no alignment of the
steps to the jumps of K and D, no location of the backlash crossings (f(X) = X - clip(X, -b, b) at every
stage, branch-free): first order across the kinks and jumps, like ``plain_rk4``, whose arithmetic it
follows (its numbers differ from ``plain_rk4``'s by rounding only: fastmath contracts and reorders).

The per-step cost of a bare vector RK4 on this machine: ``make bench`` reports gearlib's time over this
one's at the same 256 steps (``per_step_vs_simd_rk4``); the generated assembly of the inner loop is read
by ``bench.assembly.simd_rk4_loops``.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ...kernels import DIVERGENCE_LIMIT
from ._common import _uniform_grid_run

#: Largest number of points per chunk (a chunk's ~12 lane arrays stay in the L1 cache).
SIMD_CHUNK = 128


@njit(cache=True, fastmath=True, inline="always")
def _rk4_lanes(n, x, v, h, hh, h6, nb, bb, z2, fm, ac, as_, K0, Km, K1, D0, Dm, D1, C0, Cm, C1, S0, Sm, S1):
    """One RK4 step of eq. (17) for the n lanes of a chunk (the inner, vectorised loop)."""
    for p in range(n):
        xx = x[p]
        vv = v[p]
        g0 = fm[p] + ac[p] * C0 - as_[p] * S0
        gm = fm[p] + ac[p] * Cm - as_[p] * Sm
        g1 = fm[p] + ac[p] * C1 - as_[p] * S1
        c0 = z2[p] * D0
        cm = z2[p] * Dm
        c1 = z2[p] * D1
        a1 = g0 - c0 * vv - K0 * (xx - min(max(xx, nb[p]), bb[p]))
        x2 = xx + hh[p] * vv
        v2 = vv + hh[p] * a1
        a2 = gm - cm * v2 - Km * (x2 - min(max(x2, nb[p]), bb[p]))
        x3 = xx + hh[p] * v2
        v3 = vv + hh[p] * a2
        a3 = gm - cm * v3 - Km * (x3 - min(max(x3, nb[p]), bb[p]))
        x4 = xx + h[p] * v3
        v4 = vv + h[p] * a3
        a4 = g1 - c1 * v4 - K1 * (x4 - min(max(x4, nb[p]), bb[p]))
        x[p] = xx + h6[p] * (vv + 2.0 * (v2 + v3) + v4)
        v[p] = vv + h6[p] * (a1 + 2.0 * (a2 + a3) + a4)


@njit(cache=True, parallel=True, fastmath=True)
def _simd_rk4_points(X0, V0, Om, z2, Fm, Ac, As, b, Kt, Dt, Ct, St, S, n_trans, n_rec, chunk,
                     out_pX, out_pV, out_ext, out_status, out_final):
    """RK4 with h = T/S for every point; per chunk of points the lanes advance together, one step of the
    uniform grid at a time (the stage at tau = k h/2 reads Kt[k], Dt[k], Ct[k], St[k], k = 0 .. 2S)."""
    P = X0.size
    nch = (P + chunk - 1) // chunk
    for c in prange(nch):
        lo = c * chunk
        n = min(P, lo + chunk) - lo
        x = X0[lo:lo + n].copy()
        v = V0[lo:lo + n].copy()
        h = 2.0 * math.pi / Om[lo:lo + n] / S
        hh = 0.5 * h
        h6 = h / 6.0
        bb = b[lo:lo + n].copy()
        nb = -bb
        zz = z2[lo:lo + n].copy()
        fm = Fm[lo:lo + n].copy()
        ac = Ac[lo:lo + n].copy()
        as_ = As[lo:lo + n].copy()
        xmin = np.full(n, np.inf)
        xmax = np.full(n, -np.inf)
        fmin = np.full(n, np.inf)
        fmax = np.full(n, -np.inf)
        dead = np.zeros(n, np.bool_)
        for per in range(n_trans + n_rec):
            rec = per >= n_trans
            if rec:
                for p in range(n):
                    out_pX[lo + p, per - n_trans] = x[p]
                    out_pV[lo + p, per - n_trans] = v[p]
            for j in range(S):
                k = 2 * j
                _rk4_lanes(n, x, v, h, hh, h6, nb, bb, zz, fm, ac, as_, Kt[k], Kt[k + 1], Kt[k + 2],
                           Dt[k], Dt[k + 1], Dt[k + 2], Ct[k], Ct[k + 1], Ct[k + 2], St[k], St[k + 1], St[k + 2])
                if rec:  # extremes at the step nodes
                    K1 = Kt[k + 2]
                    for p in range(n):
                        xx = x[p]
                        fk = K1 * (xx - min(max(xx, nb[p]), bb[p]))
                        xmin[p] = min(xmin[p], xx)
                        xmax[p] = max(xmax[p], xx)
                        fmin[p] = min(fmin[p], fk)
                        fmax[p] = max(fmax[p], fk)
            for p in range(n):  # divergence check once per mesh period: a diverged lane is frozen at 0
                if dead[p] or not (abs(x[p]) < DIVERGENCE_LIMIT and abs(v[p]) < DIVERGENCE_LIMIT):
                    dead[p] = True
                    x[p] = 0.0
                    v[p] = 0.0
        for p in range(n):
            i = lo + p
            out_status[i] = 1 if dead[p] else 0
            if dead[p]:
                for k in range(n_rec):
                    out_pX[i, k] = np.nan
                    out_pV[i, k] = np.nan
            out_final[i, 0] = np.nan if dead[p] else x[p]
            out_final[i, 1] = np.nan if dead[p] else v[p]
            out_ext[i, 0] = np.nan if dead[p] else xmin[p]
            out_ext[i, 1] = np.nan if dead[p] else xmax[p]
            out_ext[i, 2] = np.nan if dead[p] else fmin[p]
            out_ext[i, 3] = np.nan if dead[p] else fmax[p]


def simd_rk4(points, x0, v0, *, transient: int, periods: int, steps_per_period: int = 256) -> dict:
    """Classical RK4 on a uniform grid, the points of a chunk in the vector lanes: the peer of the per-step cost.

    ``steps_per_period`` equal steps per mesh period (h = 2 pi/(Omega S)) from (x0[i], v0[i]), the points of each
    chunk (at most SIMD_CHUNK) in the vector lanes and the chunks in parallel (module docstring). Tables as
    ``plain_rk4``'s: K and D at the 2S + 1 uniform half-step phases of a mesh period (``model.coefficients``; at
    a jump the value after it), cos and sin of the forcing phase there. Steps straddle the jumps of K and D and
    the kinks of f (first-order error there). Extremes at the step nodes. A diverged point has status 1 and NaN
    data.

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
        The keys of ``engine.run_batch``, as ``plain_rk4``.
    """
    from ...kernels import numba_threads

    def launch(inputs, outputs, n):
        chunk = int(min(SIMD_CHUNK, max(8, -(-n // (2 * numba_threads())) // 8 * 8 + 8)))
        _simd_rk4_points(*inputs, chunk, *outputs)

    return _uniform_grid_run(points, x0, v0, transient, periods, steps_per_period, launch)
