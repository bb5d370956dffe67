"""The sweep kernel: many points integrated together on the phase grid (``run_points``).

All points advance together, the inner loop over points (vectorised by LLVM), in parallel over chunks of
points. A point whose step may cross a kink (ends in different regions, or X' changes sign near +-b) is
redone by the scalar path (``steps.step_point``, inlined). Every point is computed by the same arithmetic
whatever the chunking, vector width or thread count, so results are bit-identical.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from .steps import DIVERGENCE_LIMIT, _f, _herm, _may_cross, _rk4_plain, step_point


@njit(cache=True, parallel=True)
def run_points(X0, V0, T, z2, Fm, Ac, As, b, grid, K, D, C, Sn, n_trans, n_rec,
               sj, sth, n_series, out_pX, out_pV, out_ext, out_status, out_final, out_sX, out_sV, chunk):
    """Integrate P points for n_trans + n_rec mesh periods on the phase grid.

    Per point p: T = 2 pi/Omega (mesh period in tau), z2 = 2 zeta, Fm, Ac = Fa Omega^2 cos(phi),
    As = Fa Omega^2 sin(phi), b. Tables K, D, C, Sn (S, 3) as from ``coefficient_tables``.
    Outputs: Poincare X, V at the start of each recorded period (P, n_rec); out_ext (P, 4) = x_min, x_max,
    Fk_min, Fk_max over the recorded periods (nodes, located crossings and interpolated turning points);
    out_status (P,) 0 ok / 1 diverged; out_final (P, 2); series X, V (P, n_series*Q) at the sample
    positions (sj, sth) over the last n_series periods.
    """
    P = X0.size
    S = grid.size - 1
    Q = sj.size
    nchunks = (P + chunk - 1) // chunk
    for c in prange(nchunks):
        lo = c * chunk
        hi = min(P, lo + chunk)
        n = hi - lo
        x = X0[lo:hi].copy()
        v = V0[lo:hi].copy()
        Tl = T[lo:hi].copy()
        zl = z2[lo:hi].copy()
        fl = Fm[lo:hi].copy()
        acl = Ac[lo:hi].copy()
        asl = As[lo:hi].copy()
        bl = b[lo:hi].copy()
        xs = np.empty(n)
        vs = np.empty(n)
        a0 = np.empty(n)
        nw = (n + 7) // 8
        cand = np.zeros(8 * nw, np.uint8)  # candidate flags, scanned 8 at a time through cw
        cw = cand.view(np.uint64)
        dead = np.zeros(n, np.bool_)
        xmin = np.empty(n)
        xmax = np.empty(n)
        fmin = np.empty(n)
        fmax = np.empty(n)
        ext = np.empty(3)
        for per in range(n_trans + n_rec):
            rec = per >= n_trans
            k_rec = per - n_trans
            if per == n_trans or per == 0:  # extremes count from the start of the recording
                for p in range(n):
                    xmin[p] = np.inf
                    xmax[p] = -np.inf
                    fmin[p] = np.inf
                    fmax[p] = -np.inf
            if rec:
                for p in range(n):
                    out_pX[lo + p, k_rec] = x[p] if not dead[p] else np.nan
                    out_pV[lo + p, k_rec] = v[p] if not dead[p] else np.nan
            s_on = rec and (per >= n_trans + n_rec - n_series)
            s_base = (per - (n_trans + n_rec - n_series)) * Q
            q = 0
            for j in range(S):
                du = grid[j + 1] - grid[j]
                u0 = grid[j]
                K0 = K[j, 0]; Km = K[j, 1]; K1 = K[j, 2]
                D0 = D[j, 0]; Dm = D[j, 1]; D1 = D[j, 2]
                C0 = C[j, 0]; Cm = C[j, 1]; C1 = C[j, 2]
                S0 = Sn[j, 0]; Sm = Sn[j, 1]; S1 = Sn[j, 2]
                anyc = False
                if rec:
                    for p in range(n):  # vectorised pass: plain RK4 for every point, node extremes
                        xx = x[p]
                        vv = v[p]
                        h = du * Tl[p]
                        bb = bl[p]
                        xn, vn, k1 = _rk4_plain(xx, vv, h, bb, zl[p], fl[p], acl[p], asl[p],
                                                K0, Km, K1, D0, Dm, D1, C0, Cm, C1, S0, Sm, S1)
                        x[p] = xn
                        v[p] = vn
                        fk = K1 * _f(xn, bb)    # load just before the end of the step
                        fk0 = K0 * _f(xx, bb)   # and just after its start (after a stiffness jump)
                        xmin[p] = min(xmin[p], xn)
                        xmax[p] = max(xmax[p], xn)
                        fmin[p] = min(fmin[p], min(fk, fk0))
                        fmax[p] = max(fmax[p], max(fk, fk0))
                        cc = _may_cross(xx, xn, vv, vn, h, bb)
                        if s_on or cc:  # the step start: for the samples (all) or the redo (candidates)
                            xs[p] = xx
                            vs[p] = vv
                        if s_on:
                            a0[p] = k1
                        cand[p] = cc
                        anyc |= cc  # an OR reduction: cheaper than counting in the vector loop
                else:
                    for p in range(n):  # vectorised pass: plain RK4 for every point (no samples: no a0)
                        xx = x[p]
                        vv = v[p]
                        h = du * Tl[p]
                        bb = bl[p]
                        xn, vn, k1 = _rk4_plain(xx, vv, h, bb, zl[p], fl[p], acl[p], asl[p],
                                                K0, Km, K1, D0, Dm, D1, C0, Cm, C1, S0, Sm, S1)
                        x[p] = xn
                        v[p] = vn
                        cc = _may_cross(xx, xn, vv, vn, h, bb)
                        if cc:  # only a candidate's step is redone from its start (a masked store)
                            xs[p] = xx
                            vs[p] = vv
                        cand[p] = cc
                        anyc |= cc  # an OR reduction: cheaper than counting in the vector loop
                if anyc:  # scalar path: locate crossings and split those steps
                    for w in range(nw):
                        if cw[w] == 0:
                            continue
                        for p in range(8 * w, min(8 * w + 8, n)):
                            if cand[p] == 0 or dead[p]:
                                continue
                            ext[0] = np.inf
                            ext[1] = -np.inf
                            xn, vn, _d1, _d2 = step_point(xs[p], vs[p], 0.0, 0.0, du * Tl[p], j, u0, du,
                                                          K, D, C, Sn, zl[p], fl[p], acl[p], asl[p], bl[p], False, ext,
                                                          x[p], v[p], True)
                            x[p] = xn
                            v[p] = vn
                            fk = K1 * _f(xn, bl[p])
                            xmin[p] = min(min(xmin[p], ext[0]), xn)
                            xmax[p] = max(max(xmax[p], ext[1]), xn)
                            fmin[p] = min(fmin[p], fk)
                            fmax[p] = max(fmax[p], fk)
                            if ext[2] > 0.0:  # a located crossing |X| = b: f and Fk vanish there
                                fmin[p] = min(fmin[p], 0.0)
                                fmax[p] = max(fmax[p], 0.0)
                if s_on:
                    while q < Q and sj[q] == j:
                        th = sth[q]
                        for p in range(n):
                            P_ = lo + p
                            h = du * Tl[p]
                            a1 = fl[p] + acl[p] * C1 - asl[p] * S1 - zl[p] * D1 * v[p] - K1 * _f(x[p], bl[p])
                            out_sX[P_, s_base + q] = _herm(xs[p], x[p], h * vs[p], h * v[p], th) if not dead[p] else np.nan
                            out_sV[P_, s_base + q] = _herm(vs[p], v[p], h * a0[p], h * a1, th) if not dead[p] else np.nan
                        q += 1
            for p in range(n):  # divergence check once per mesh period
                xx = x[p]
                vv = v[p]
                if not dead[p] and not (abs(xx) < DIVERGENCE_LIMIT and abs(vv) < DIVERGENCE_LIMIT):
                    dead[p] = True
                if dead[p]:
                    x[p] = 0.0
                    v[p] = 0.0
        for p in range(n):
            out_status[lo + p] = 1 if dead[p] else 0
            out_final[lo + p, 0] = x[p] if not dead[p] else np.nan
            out_final[lo + p, 1] = v[p] if not dead[p] else np.nan
            out_ext[lo + p, 0] = xmin[p] if not dead[p] else np.nan
            out_ext[lo + p, 1] = xmax[p] if not dead[p] else np.nan
            out_ext[lo + p, 2] = fmin[p] if not dead[p] else np.nan
            out_ext[lo + p, 3] = fmax[p] if not dead[p] else np.nan
