"""The stopping rules of the attractor mapper (``beyond.attractors``), compiled: when may a Poincare sequence
stop, and which attractor has it reached?

At every check (every ``engine.AUTO_BLOCK`` periods, the checks of the adaptive transient) a sequence stops
at the first rule it passes, in this order:

1. **proximity** to a known attractor k (Attractors.jl's ``AttractorsViaProximity``, Datseris, Rossi &
   Wagemakers 2023, with the distance of a Poincare point to the attractor's Poincare set): for a periodic k
   (``Kper[k] > 0``), each of its last ``Khits[k]`` points lies within ``Keps[k]`` of k's orbit points and
   the last is no farther than the first (the sequence approaches the orbit); for a non-periodic k (a cloud
   of points: chaos, a torus) the mean over its last ``Khits[k]`` points of the distance to the nearest
   point of the cloud is within ``Keps[k]``. The nearest attractor (in units of its Keps) wins a tie.
2. **convergence** to a period-n orbit: ``convergence.converged_row``, the rule of the adaptive transient
   (``analysis.converged_period``) with its constants;
3. **recurrence** (after at least ``rec_min`` periods): the last 2 r points (r = ``rec_half``) are not even
   loosely periodic (``converged_row`` at ``loose_rtol``), and their two halves A, B are one cloud: the
   mutual mean nearest-neighbour distance max(d(A->B), d(B->A)) is within ``nn_factor`` of their own mean
   spacings (the cloud rule of ``beyond.attractors.group``), each half's extent (max - min of X and of V)
   is at least ``extent_ratio`` of the other's (a sequence still contracting onto an orbit, or expanding,
   shrinks or grows between the halves) and, for no lag q <= min(max_period, r / 2), the mean distance of
   the points q apart in B is below ``lag_ratio`` of that in A (a sequence contracting onto a period-q
   orbit whose extent is the orbit's own: light load, Omega = 2.08, a state approaching the P6 at a
   multiplier 0.69 per 6 periods passed the other tests; the logistic map's chaos at r = 4 has ratios down
   to 0.73 over the 48 lags of 2 x 96 points).

Each rule looks only at the sequence's own points and at the known attractors, so a decision does not depend
on the batch. Serial, as ``convergence.first_converged``.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .convergence import _spread, converged_row

#: The reasons a sequence stops (``first_stop`` info column 0).
NONE, NEAR, CONVERGED, RECURRENT, DIVERGED = 0, 1, 2, 3, 4


@njit(cache=True)
def _nearest(x, v, KX, KV, lo, hi):
    """Distance from (x, v) to the nearest of the points KX[lo:hi], KV[lo:hi]."""
    best = math.inf
    for j in range(lo, hi):
        dx = x - KX[j]
        dv = v - KV[j]
        d = dx * dx + dv * dv
        if d < best:
            best = d
    return math.sqrt(best)


@njit(cache=True)
def near_attractor(X, V, e, m, KX, KV, Kstart, Kper, Keps, Khits):
    """The known attractor the last m points of a sequence are near (rule 1 of the module docstring), or -1.

    For a periodic attractor k (``Kper[k] > 0``) each of its last ``Khits[k]`` points lies within ``Keps[k]``
    of k's orbit points and the last is no farther than the first (the sequence approaches the orbit); for a
    cloud (``Kper[k] == 0``) the mean over its last ``Khits[k]`` points of the distance to the nearest point of
    the cloud is within ``Keps[k]``. The nearest attractor in units of its Keps wins a tie (Attractors.jl's
    ``AttractorsViaProximity`` [1]_).

    Parameters
    ----------
    X, V : ndarray of float64
        The Poincare sequence of one state.
    e : int
        The end of the points looked at (X[e-m:e]).
    m : int
        The points available before ``e``.
    KX, KV : ndarray of float64
        The points of the known attractors, one after the other.
    Kstart : ndarray of int
        Attractor k's points are KX[Kstart[k]:Kstart[k + 1]] (K + 1 entries).
    Kper : ndarray of int
        The period of each attractor, 0 for a cloud.
    Keps : ndarray of float64
        The radius of each attractor.
    Khits : ndarray of int
        The points within the radius each attractor needs.

    Returns
    -------
    int
        k, or -1 when the points are near none.

    References
    ----------
    .. [1] G. Datseris, K. L. Rossi and A. Wagemakers, "Framework for global stability analysis of dynamical
           systems", Chaos 33, 073151 (2023).
    """
    best = -1
    best_r = math.inf
    for k in range(Kper.size):
        h = Khits[k]
        if h > m or h <= 0:
            continue
        lo, hi = Kstart[k], Kstart[k + 1]
        eps = Keps[k]
        if Kper[k] > 0:
            ok = True
            worst = 0.0
            first = 0.0
            last = 0.0
            for i in range(e - h, e):
                d = _nearest(X[i], V[i], KX, KV, lo, hi)
                if not d <= eps:
                    ok = False
                    break
                if i == e - h:
                    first = d
                last = d
                if d > worst:
                    worst = d
            if not ok or last > first:
                continue
            r = worst / eps if eps > 0 else math.inf
        else:
            s = 0.0
            for i in range(e - h, e):
                s += _nearest(X[i], V[i], KX, KV, lo, hi)
            s /= h
            if not s <= eps:
                continue
            r = s / eps if eps > 0 else math.inf
        if r < best_r:
            best_r = r
            best = k
    return best


@njit(cache=True)
def _spacing(X, V, lo, hi):
    """Mean distance of each point of X[lo:hi] to its nearest other point there."""
    s = 0.0
    for i in range(lo, hi):
        best = math.inf
        for j in range(lo, hi):
            if j != i:
                dx = X[i] - X[j]
                dv = V[i] - V[j]
                d = dx * dx + dv * dv
                if d < best:
                    best = d
        s += math.sqrt(best)
    return s / (hi - lo)


@njit(cache=True)
def _directed(X, V, alo, ahi, blo, bhi):
    """Mean over the points of A = [alo, ahi) of the distance to the nearest point of B = [blo, bhi)."""
    s = 0.0
    for i in range(alo, ahi):
        s += _nearest(X[i], V[i], X, V, blo, bhi)
    return s / (ahi - alo)


@njit(cache=True)
def _lag_mean(X, V, lo, hi, q):
    """Mean distance between the points q apart within X[lo:hi], V[lo:hi]."""
    s = 0.0
    for i in range(lo, hi - q):
        dx = X[i + q] - X[i]
        dv = V[i + q] - V[i]
        s += math.sqrt(dx * dx + dv * dv)
    return s / (hi - q - lo)


@njit(cache=True)
def recurrent(X, V, e, r, max_period, loose_rtol, window, nn_factor, extent_ratio, lag_ratio):
    """Rule 3 of the module docstring (recurrence) on the last 2 r points X[e-2r:e], V[e-2r:e].

    The points are not even loosely periodic (``converged_row`` at ``loose_rtol``), each half's extent (max - min
    of X and of V) is at least ``extent_ratio`` of the other's, for no lag q <= min(max_period, r / 2) the mean
    distance of the points q apart in the second half is below ``lag_ratio`` of that in the first, and the two
    halves are one cloud: max(d(A->B), d(B->A)) of the mean nearest-neighbour distances is within
    ``nn_factor`` of their own mean spacings.

    Parameters
    ----------
    X, V : ndarray of float64
        The Poincare sequence of one state.
    e : int
        The end of the points looked at.
    r : int
        Points per half.
    max_period : int
        Largest period (of the loose periodicity test and of the lags).
    loose_rtol : float
        The loose tolerance of the periodicity test.
    window : int
        ``converged_row``'s window.
    nn_factor : float
        Largest mutual distance of the halves, in units of their own spacing.
    extent_ratio : float
        Least ratio of the halves' extents.
    lag_ratio : float
        Least ratio of the lagged distances of the second half to the first.

    Returns
    -------
    bool
        Whether the points are recurrent (False when one is not finite).
    """
    a, b = e - 2 * r, e - r
    for k in range(a, e):
        if not (np.isfinite(X[k]) and np.isfinite(V[k])):
            return False
    if converged_row(X, V, a, e, max_period, loose_rtol, window) > 0:
        return False
    for C in (X, V):
        pa, pb = _spread(C, a, b), _spread(C, b, e)   # finite points (checked above)
        if pa < extent_ratio * pb or pb < extent_ratio * pa:
            return False
    for q in range(1, min(max_period, r // 2) + 1):   # contracting onto a period-q orbit
        if _lag_mean(X, V, b, e, q) < lag_ratio * _lag_mean(X, V, a, b, q):
            return False
    gap = max(_directed(X, V, a, b, b, e), _directed(X, V, b, e, a, b))
    own = max(_spacing(X, V, a, b), _spacing(X, V, b, e))
    return gap <= nn_factor * own


@njit(cache=True)
def first_stop(seqX, seqV, status, h0, t, L, block, max_transient, history, max_period, rtol, window, loose_rtol,
               KX, KV, Kstart, Kper, Keps, Khits, rec_min, rec_half, nn_factor, extent_ratio, lag_ratio):
    """One kernel call of the mapper: the first check at which each sequence passes a stopping rule, and why.

    As ``convergence.first_converged`` (``engine.adaptive.run_until``): row i of seqX, seqV holds the Poincare
    points of periods t - h0 .. t + L - 1; the checks fall at the periods t + c that are multiples of ``block``
    (c <= L, t + c < max_transient) and look at the last min(t + c, history) points before period t + c; at each
    the rules of the module docstring are tried in order (proximity ``near_attractor``, convergence
    ``convergence.converged_row``, recurrence ``recurrent`` after ``rec_min`` periods).

    Parameters
    ----------
    seqX, seqV : ndarray of float64, shape (P, h0 + L)
        The Poincare points of the call and the history before it.
    status : ndarray of int, shape (P,)
        0 for a point that ran the call without diverging.
    h0 : int
        Points of history before period t in each row.
    t : int
        The periods done before the call.
    L : int
        Periods of the call.
    block : int
        The checks fall on multiples of this many periods.
    max_transient : int
        The checks stop here.
    history : int
        Most points a check looks at.
    max_period, rtol, window
        The convergence rule's arguments (``convergence.converged_row``).
    loose_rtol : float
        The loose tolerance of the recurrence rule.
    KX, KV, Kstart, Kper, Keps, Khits
        The known attractors, as ``near_attractor`` takes them.
    rec_min : int
        Least periods before the recurrence rule applies.
    rec_half : int
        Points per half of the recurrence rule.
    nn_factor, extent_ratio, lag_ratio : float
        The recurrence rule's constants (``recurrent``).

    Returns
    -------
    stop : ndarray of int64, shape (P,)
        The first c at which a rule passes; L for a point that diverged in the call; -1 where none passes.
    info : ndarray of int64, shape (P, 3)
        Per point: the reason (NEAR, CONVERGED, RECURRENT, DIVERGED), the attractor (NEAR) and the period
        (CONVERGED).
    """
    P = seqX.shape[0]
    stop = np.full(P, -1, np.int64)
    info = np.zeros((P, 3), np.int64)
    for i in range(P):
        if status[i] != 0:
            stop[i] = L
            info[i, 0] = DIVERGED
            continue
        c = block - t % block
        while c <= L and t + c < max_transient:
            m = min(t + c, history)
            e = h0 + c
            k = near_attractor(seqX[i], seqV[i], e, m, KX, KV, Kstart, Kper, Keps, Khits)
            if k >= 0:
                stop[i] = c
                info[i, 0] = NEAR
                info[i, 1] = k
                break
            n = converged_row(seqX[i], seqV[i], e - m, e, max_period, rtol, window)
            if n > 0:
                stop[i] = c
                info[i, 0] = CONVERGED
                info[i, 2] = n
                break
            if t + c >= rec_min and m >= 2 * rec_half and recurrent(seqX[i], seqV[i], e, rec_half, max_period,
                                                                    loose_rtol, window, nn_factor, extent_ratio,
                                                                    lag_ratio):
                stop[i] = c
                info[i, 0] = RECURRENT
                break
            c += block
    return stop, info
