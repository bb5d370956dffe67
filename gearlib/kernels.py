"""Numba kernels: phase-aligned fixed-step RK4 for eq. (17), with located backlash crossings, and its
variational (tangent) form for Lyapunov exponents.

The step grid (``phase_grid``) splits each mesh period into the smooth segments between the mesh
breakpoints (engagement, disengagement, pitch point of every pair) and gives each segment a whole number of
equal steps, so no step straddles a jump of the coefficients: RK4 keeps its fourth order (Hairer, Norsett &
Wanner, "Solving ODEs I", Sec. II.6 on discontinuities). The phase of a step is its integer index ``j`` in
the grid, never ``tau % period``. Coefficients come from tables on the grid: per step the value just after
its start, at its midpoint and just before its end (``coefficient_tables``).

Backlash crossings |X| = b (f has a kink there) are located inside a step from the cubic Hermite
interpolant of the RK4 step (X and X' at both ends), and the step is split at the crossing; coefficients at
fractional positions inside the step come from the quadratic through the three table values (exact to
O(h^3), used only on the few split steps), forcing is evaluated exactly.

The sweep kernel ``run_points`` advances many points at once with the inner loop over points (vectorised by
LLVM; no fast-math, the multiply-adds are explicit IEEE fused multiply-adds (``_fma``), so every operation is
correctly rounded and results are independent of chunking, vector width and thread count); a point whose
step may cross a kink (ends in different regions, or X' changes sign) is redone by the scalar path
(``step_point``, inlined into the sweep kernel).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from numba.core import types as _nbtypes
from numba.extending import intrinsic

#: A trajectory with |X| or |X'| above this (or not finite) is reported as diverged.
DIVERGENCE_LIMIT = 1e6
#: Largest number of points per chunk in the parallel sweep kernel (the vectorised inner loop runs over a
#: chunk; chunks are spread over the threads). Results do not depend on the chunking.
CHUNK = 128


def chunk_size(P, threads):
    """Points per chunk: enough chunks for every thread, at most CHUNK, a multiple of 8."""
    c = -(-P // max(1, 2 * threads))
    c = -(-c // 8) * 8
    return int(min(CHUNK, max(8, c)))
#: Largest number of located backlash crossings inside one step before the rest of the step is accepted.
MAX_CROSSINGS_PER_STEP = 8
#: After a located crossing, a further crossing closer than this fraction of the remaining step is not split
#: off: the sub-step ends on the kink only to the accuracy of RK4 (about h^5), so the cubic through the rest
#: of the step may touch |X| = b again within ~1e-6 of its start without a physical re-crossing; a real
#: bounce that short changes the step by O((1e-4 h)^2 |X'|) at most.
RECROSSING_GAP = 1e-4
#: Offset [mesh periods] used to take a coefficient just after / before a breakpoint.
EDGE_OFFSET = 1e-12


def phase_grid(breakpoints, steps_per_period):
    """phase_grid(breakpoints, steps_per_period) -> grid (S+1,) of mesh phases in [0, 1]

    Each smooth segment between consecutive breakpoints gets a whole number (>= 1) of equal steps; the
    numbers follow the segment lengths (largest-remainder rounding) and sum to ``steps_per_period``.
    """
    S = int(steps_per_period)
    edges = np.append(np.asarray(breakpoints, dtype=float), 1.0)
    lengths = np.diff(edges)
    if S < lengths.size:
        raise ValueError(f"steps_per_period={steps_per_period!r} is out of range, allowed range "
                         f"[{lengths.size}, 65536] (at least one step per smooth segment)")
    ideal = lengths * S
    n = np.maximum(1, np.floor(ideal).astype(int))
    while n.sum() < S:
        n[np.argmax(ideal - n)] += 1
    while n.sum() > S:
        k = np.argmax(np.where(n > 1, n - ideal, -np.inf))
        n[k] -= 1
    pieces = [edges[k] + (edges[k + 1] - edges[k]) * np.arange(n[k]) / n[k] for k in range(lengths.size)]
    return np.append(np.concatenate(pieces), 1.0)


def coefficient_tables(coeff_fn, grid, offset=EDGE_OFFSET):
    """coefficient_tables(coeff_fn, grid) -> (K (S,3), D (S,3), C (S,3), Sn (S,3))

    For every step j: the stiffness term K and damping multiplier D just after the step start, at its
    midpoint and just before its end (``coeff_fn(u) -> (K, D)``, from ``model.coefficients``), and
    cos / sin(2 pi u) at the exact start, midpoint and end (forcing, eq. 17).
    """
    g0, g1 = grid[:-1], grid[1:]
    gm = 0.5 * (g0 + g1)
    us = np.stack([g0 + offset, gm, g1 - offset], axis=1)
    ue = np.stack([g0, gm, g1], axis=1)
    K, D = coeff_fn(us.ravel())
    S = g0.size
    return (np.ascontiguousarray(K.reshape(S, 3)), np.ascontiguousarray(D.reshape(S, 3)),
            np.cos(2 * np.pi * ue), np.sin(2 * np.pi * ue))


def sample_positions(grid, samples_per_period):
    """For Q uniform samples u = q/Q per mesh period: the step index j_q containing it and theta in [0,1)."""
    Q = int(samples_per_period)
    uq = np.arange(Q) / Q
    j = np.searchsorted(grid, uq, side="right") - 1
    j = np.clip(j, 0, grid.size - 2)
    theta = (uq - grid[j]) / (grid[j + 1] - grid[j])
    return j.astype(np.int64), theta


# ----------------------------------------------------------------------------- scalar building blocks
@intrinsic
def _fma(typingctx, a, b, c):
    """_fma(a, b, c) -> a * b + c with one rounding (IEEE 754 fusedMultiplyAdd, LLVM ``llvm.fma.f64``).

    Explicit, so the result is the same in the vectorised loop body, its scalar remainder and every other
    caller (fast-math contraction would leave that choice to the compiler); one instruction on x86-64 with
    FMA3, a correctly rounded libm call elsewhere."""
    sig = _nbtypes.float64(_nbtypes.float64, _nbtypes.float64, _nbtypes.float64)

    def codegen(context, builder, signature, args):
        return builder.fma(*args)
    return sig, codegen


@njit(cache=True, inline="always")
def _f(x, b):
    """Backlash function f(X) (paper eq. 16), branch-free: X - clip(X, -b, b), which is X - b above b,
    X + b below -b and exactly 0 inside (the same IEEE results as the three-branch form)."""
    return x - max(-b, min(x, b))


@njit(cache=True, inline="always")
def _df(x, b):
    """f'(X): 1 outside the dead zone, 0 inside."""
    return 1.0 if (x > b or x < -b) else 0.0


@njit(cache=True, inline="always")
def _herm_power(x0, x1, d0, d1):
    """(c2, c3) of the cubic Hermite in power form, x0 + s (d0 + s (c2 + s c3))."""
    return 3.0 * (x1 - x0) - 2.0 * d0 - d1, 2.0 * (x0 - x1) + d0 + d1


@njit(cache=True, inline="always")
def _herm(x0, x1, d0, d1, s):
    """Cubic Hermite on s in [0,1] with values x0, x1 and (scaled) slopes d0, d1."""
    c2, c3 = _herm_power(x0, x1, d0, d1)
    return _fma(s, _fma(s, _fma(s, c3, c2), d0), x0)


@njit(cache=True, inline="always")
def _rot(c0, s0, d):
    """(cos(a + d), sin(a + d)) from (cos a, sin a) = (c0, s0): Taylor series of cos d, sin d for |d| < 0.05
    (truncation below d^10/10! < 3e-20; d <= 2 pi / 200 at 256 steps per period), math.cos / math.sin
    otherwise."""
    if d == 0.0:
        return c0, s0
    if abs(d) < 0.05:
        d2 = d * d
        cd = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0)))
        sd = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0 * (1.0 - d2 / 72.0))))
    else:
        cd = math.cos(d)
        sd = math.sin(d)
    return c0 * cd - s0 * sd, s0 * cd + c0 * sd


@njit(cache=True)
def _sub_rk4(x, v, dx, dv, ta, tb, h, j, u0, du, K, D, C, Sn, z2, Fm, Ac, As, b, tangent):
    """One RK4 step from fraction ta to tb of step j (length (tb-ta) h); optionally the tangent (dx, dv).
    Coefficients inside the step: quadratic through the table values; forcing: exact (rotation of the
    step-start phase)."""
    hs = (tb - ta) * h
    tm = 0.5 * (ta + tb)
    # the quadratic through the three table values in power form: c0 + t (c1 + t c2)
    k0 = K[j, 0]
    k1 = -3.0 * K[j, 0] + 4.0 * K[j, 1] - K[j, 2]
    k2 = 2.0 * K[j, 0] - 4.0 * K[j, 1] + 2.0 * K[j, 2]
    q0 = D[j, 0]
    q1 = -3.0 * D[j, 0] + 4.0 * D[j, 1] - D[j, 2]
    q2 = 2.0 * D[j, 0] - 4.0 * D[j, 1] + 2.0 * D[j, 2]
    Km = _fma(tm, _fma(tm, k2, k1), k0)
    Dm = _fma(tm, _fma(tm, q2, q1), q0)
    Ka = _fma(ta, _fma(ta, k2, k1), k0)
    Da = _fma(ta, _fma(ta, q2, q1), q0)
    Kb = _fma(tb, _fma(tb, k2, k1), k0)
    Db = _fma(tb, _fma(tb, q2, q1), q0)
    w = 2.0 * math.pi * du
    ca, sa = _rot(C[j, 0], Sn[j, 0], w * ta)
    cm, sm = _rot(C[j, 0], Sn[j, 0], w * tm)
    if tb == 1.0:  # the step end: exact table values
        cb, sb = C[j, 2], Sn[j, 2]
    else:
        cb, sb = _rot(C[j, 0], Sn[j, 0], w * tb)
    xn, vn, a1, x2, x3, x4 = _rk4_stages(x, v, hs, b, z2, Fm, Ac, As, Ka, Km, Kb, Da, Dm, Db,
                                          ca, cm, cb, sa, sm, sb)
    if tangent:
        e1 = dv
        g1 = -z2 * Da * dv - Ka * _df(x, b) * dx
        e2 = dv + 0.5 * hs * g1
        g2 = -z2 * Dm * (dv + 0.5 * hs * g1) - Km * _df(x2, b) * (dx + 0.5 * hs * e1)
        e3 = dv + 0.5 * hs * g2
        g3 = -z2 * Dm * (dv + 0.5 * hs * g2) - Km * _df(x3, b) * (dx + 0.5 * hs * e2)
        e4 = dv + hs * g3
        g4 = -z2 * Db * (dv + hs * g3) - Kb * _df(x4, b) * (dx + hs * e3)
        dxn = dx + hs / 6.0 * (e1 + 2.0 * e2 + 2.0 * e3 + e4)
        dvn = dv + hs / 6.0 * (g1 + 2.0 * g2 + 2.0 * g3 + g4)
        return xn, vn, dxn, dvn
    return xn, vn, dx, dv


@njit(cache=True, inline="always")
def _dherm(x0, x1, d0, d1, s):
    """d/ds of ``_herm``."""
    c2, c3 = _herm_power(x0, x1, d0, d1)
    return _fma(s, _fma(s, 3.0 * c3, 2.0 * c2), d0)


@njit(cache=True)
def _bisect(x0, x1, d0, d1, lo, hi, target):
    """Root of H(s) = target on [lo, hi] where H is monotone and brackets it: Newton steps safeguarded by
    bisection (converges in a few iterations to ~1e-15 in s)."""
    flo = _herm(x0, x1, d0, d1, lo) - target
    s = lo + (hi - lo) * flo / (flo - (_herm(x0, x1, d0, d1, hi) - target))
    for _ in range(50):
        fs = _herm(x0, x1, d0, d1, s) - target
        if fs == 0.0:
            return s
        if (fs < 0.0) == (flo < 0.0):
            lo = s
            flo = fs
        else:
            hi = s
        d = _dherm(x0, x1, d0, d1, s)
        sn = s - fs / d if d != 0.0 else 0.5 * (lo + hi)
        if not (lo < sn < hi):
            sn = 0.5 * (lo + hi)
        if abs(sn - s) < 1e-15 or hi - lo < 1e-15:
            return sn
        s = sn
    return s


@njit(cache=True, inline="always")
def _piece_root(x0, x1, d0, d1, lo, hi, b, smin):
    """Smallest crossing of +-b on a monotone piece [lo, hi] of the Hermite cubic beyond smin; -1 if none."""
    if hi <= smin:
        return -1.0
    lo = max(lo, smin)
    ylo = _herm(x0, x1, d0, d1, lo)
    yhi = _herm(x0, x1, d0, d1, hi)
    best = -1.0
    if (ylo - b) * (yhi - b) < 0.0:
        best = _bisect(x0, x1, d0, d1, lo, hi, b)
    if (ylo + b) * (yhi + b) < 0.0:
        s = _bisect(x0, x1, d0, d1, lo, hi, -b)
        if best < 0.0 or s < best:
            best = s
    return best if best > smin else -1.0


@njit(cache=True)
def _first_crossing(x0, x1, d0, d1, b, smin):
    """(s, e1, e2): the smallest s in (smin, 1] where the Hermite cubic crosses +b or -b (-1 if none), and
    the cubic's critical points inside (0, 1) in increasing order (-1 where absent)."""
    # critical points of the cubic: H'(s) = A s^2 + B s + C
    A = 6.0 * x0 + 3.0 * d0 - 6.0 * x1 + 3.0 * d1
    B = -6.0 * x0 - 4.0 * d0 + 6.0 * x1 - 2.0 * d1
    C = d0
    e1 = -1.0
    e2 = -1.0
    if abs(A) > 1e-300:
        disc = B * B - 4.0 * A * C
        if disc >= 0.0:
            r = math.sqrt(disc)
            s1 = (-B - r) / (2.0 * A)
            s2 = (-B + r) / (2.0 * A)
            if s1 > s2:
                s1, s2 = s2, s1
            if 0.0 < s1 < 1.0:
                e1 = s1
            if 0.0 < s2 < 1.0:
                if e1 < 0.0:
                    e1 = s2
                else:
                    e2 = s2
    elif abs(B) > 1e-300:
        s1 = -C / B
        if 0.0 < s1 < 1.0:
            e1 = s1
    lo = 0.0
    if e1 >= 0.0:
        s = _piece_root(x0, x1, d0, d1, lo, e1, b, smin)
        if s >= 0.0:
            return s, e1, e2
        lo = e1
    if e2 >= 0.0:
        s = _piece_root(x0, x1, d0, d1, lo, e2, b, smin)
        if s >= 0.0:
            return s, e1, e2
        lo = e2
    return _piece_root(x0, x1, d0, d1, lo, 1.0, b, smin), e1, e2


@njit(cache=True, inline="always")
def _turns_near_kink(xn, vv, vn, h, bb):
    """X' changes sign within the step and the step ends within 2 h (|v0| + |v1|) of +-b: the cubic
    Hermite interpolant cannot move further than that from its end, so it may touch |X| = b."""
    return vv * vn <= 0.0 and abs(abs(xn) - bb) <= 2.0 * h * (abs(vv) + abs(vn))


@njit(cache=True, inline="always")
def _may_cross(xx, xn, vv, vn, h, bb):
    """True if the step may cross |X| = b: the ends lie in different regions of f, or X' changes sign
    (a turning point) within a conservative distance 2 h (|v0| + |v1|) of +-b (the cubic Hermite
    interpolant cannot move further than that from its end)."""
    return ((xx > bb) != (xn > bb)) or ((xx < -bb) != (xn < -bb)) or _turns_near_kink(xn, vv, vn, h, bb)


@njit(cache=True, inline="always")
def _may_recross(x, xn, v, vn, h, b):
    """After a located crossing (x on the kink, to RK4 accuracy): True if the rest of the step may cross
    again. The region entered follows from the direction of motion (not from the side of b on which the
    rounded x lies): above +b if moving up through +b, below -b if moving down through -b, the dead zone
    otherwise; then as ``_may_cross`` (different end region, or a turning point near +-b)."""
    if x > 0.0:
        new = 1 if v > 0.0 else 0
    else:
        new = -1 if v < 0.0 else 0
    end = 1 if xn > b else (-1 if xn < -b else 0)
    return end != new or _turns_near_kink(xn, v, vn, h, b)


@njit(cache=True, inline="always")
def step_point(x, v, dx, dv, h, j, u0, du, K, D, C, Sn, z2, Fm, Ac, As, b, tangent, ext, xpre=0.0, vpre=0.0,
               have_pre=False):
    """One full step j of one point with located backlash crossings; ext = [xmin, xmax] updated in place
    with the interpolated extremes and crossing points inside the step; ext[2] = number of crossings.
    ``xpre, vpre`` (with have_pre) is the plain RK4 result of the whole step, already computed by the
    vectorised pass (not used with the tangent)."""
    ta = 0.0
    ext[2] = 0.0
    for it in range(MAX_CROSSINGS_PER_STEP):
        if it == 0 and have_pre and not tangent:
            xn, vn, dxn, dvn = xpre, vpre, dx, dv
        else:
            xn, vn, dxn, dvn = _sub_rk4(x, v, dx, dv, ta, 1.0, h, j, u0, du, K, D, C, Sn, z2, Fm, Ac, As, b, tangent)
        span = (1.0 - ta) * h
        if it > 0 and not _may_recross(x, xn, v, vn, span, b):
            return xn, vn, dxn, dvn  # the rest of the step stays in one region: nothing more to locate
        d0 = span * v
        d1 = span * vn
        s, e1, e2 = _first_crossing(x, xn, d0, d1, b, 1e-9 if it == 0 else RECROSSING_GAP)
        if s < 0.0 or s >= 1.0 - 1e-12:
            if e1 >= 0.0:
                y = _herm(x, xn, d0, d1, e1)
                ext[0] = min(ext[0], y)
                ext[1] = max(ext[1], y)
            if e2 >= 0.0:
                y = _herm(x, xn, d0, d1, e2)
                ext[0] = min(ext[0], y)
                ext[1] = max(ext[1], y)
            return xn, vn, dxn, dvn
        tc = ta + s * (1.0 - ta)
        x, v, dx, dv = _sub_rk4(x, v, dx, dv, ta, tc, h, j, u0, du, K, D, C, Sn, z2, Fm, Ac, As, b, tangent)
        ext[0] = min(ext[0], x)
        ext[1] = max(ext[1], x)
        ext[2] += 1.0
        ta = tc
    xn, vn, dxn, dvn = _sub_rk4(x, v, dx, dv, ta, 1.0, h, j, u0, du, K, D, C, Sn, z2, Fm, Ac, As, b, tangent)
    return xn, vn, dxn, dvn


@njit(cache=True, inline="always")
def _rk4_stages(xx, vv, h, bb, zz, fm, ac, as_, K0, Km, K1, D0, Dm, D1, C0, Cm, C1, S0, Sm, S1):
    """Classical RK4 step of eq. (17), X'' = Fm + Fa Omega^2 cos(Omega tau + phi) - 2 zeta D X' - K f(X),
    with the coefficients K, D and cos, sin of the forcing phase at the step's start (0), midpoint (m) and
    end (1); ac = Fa Omega^2 cos(phi), as_ = Fa Omega^2 sin(phi), zz = 2 zeta. Returns (X, X') at the end,
    the first stage's acceleration k1 and the stage positions x2, x3, x4 (for the variational equation).
    Written with explicit fused multiply-adds (``_fma``): fewer roundings and about 1.6x the throughput of
    separate multiplies and adds."""
    hh = 0.5 * h
    g0 = _fma(ac, C0, _fma(-as_, S0, fm))
    gm = _fma(ac, Cm, _fma(-as_, Sm, fm))
    g1 = _fma(ac, C1, _fma(-as_, S1, fm))
    c0 = zz * D0
    cm = zz * Dm
    c1 = zz * D1
    k1 = _fma(-K0, _f(xx, bb), _fma(-c0, vv, g0))
    x2 = _fma(hh, vv, xx)
    v2 = _fma(hh, k1, vv)
    k2 = _fma(-Km, _f(x2, bb), _fma(-cm, v2, gm))
    x3 = _fma(hh, v2, xx)
    v3 = _fma(hh, k2, vv)
    k3 = _fma(-Km, _f(x3, bb), _fma(-cm, v3, gm))
    x4 = _fma(h, v3, xx)
    v4 = _fma(h, k3, vv)
    k4 = _fma(-K1, _f(x4, bb), _fma(-c1, v4, g1))
    hs = h * (1.0 / 6.0)
    return (_fma(hs, _fma(2.0, v2 + v3, vv + v4), xx), _fma(hs, _fma(2.0, k2 + k3, k1 + k4), vv), k1,
            x2, x3, x4)


@njit(cache=True, inline="always")
def _rk4_plain(xx, vv, h, bb, zz, fm, ac, as_, K0, Km, K1, D0, Dm, D1, C0, Cm, C1, S0, Sm, S1):
    """Classical RK4 step of eq. (17) with table coefficients (start, midpoint, end of the step):
    (X, X', k1), see ``_rk4_stages``."""
    xn, vn, k1, _x2, _x3, _x4 = _rk4_stages(xx, vv, h, bb, zz, fm, ac, as_, K0, Km, K1, D0, Dm, D1,
                                            C0, Cm, C1, S0, Sm, S1)
    return xn, vn, k1


# ----------------------------------------------------------------------------- the sweep kernel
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


def numba_threads() -> int:
    """Number of threads the parallel kernels use."""
    import numba
    return int(numba.get_num_threads())
