"""Independent reference models for the paper's Fig. 5 (Sec. 3.1, model validation).

``kahraman_singh(params, periods)`` integrates the Kahraman & Singh (1991) single-DOF gear pair, written
from their paper and not from ``gearlib.model``:

    X'' + 2 zeta X' + k(tau) f(X) = Fm + Fa Omega^2 cos(Omega tau + phi),

with k(tau) = sum_i k_i(tau)/k_m the mesh stiffness of the same stiffness model as ``params``
(``gearlib.stiffness.mesh_stiffness``), f the backlash function with half width b, no friction and a plain
viscous damping 2 zeta X'. The right-hand side is its own code here (it shares only the stiffness curve);
it is integrated with scipy's DOP853 mesh segment by mesh segment (the stiffness jumps at the mesh
breakpoints), with the stiffness of each segment represented by a Chebyshev fit.

``compare_ks(params, periods)`` runs gearlib's eq. (17) with mu = 0 (friction "none", the damping reading
of ``params``) through the fast kernel and the K&S model above from the same rest state, and returns the
largest difference of X over the run (paper: "X is equal to the displacement P in Ref. [5]").
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numpy.polynomial import chebyshev as _cheb
from scipy.integrate import solve_ivp

from . import stiffness as _stiffness
from .integrate import simulate

__all__ = ["kahraman_singh", "compare_ks", "KS_RTOL", "KS_ATOL", "KS_DEGREE"]

#: DOP853 tolerances of the independent K&S integration.
KS_RTOL = 1e-10
KS_ATOL = 1e-12
#: Degree of the per-segment Chebyshev fit of the mesh stiffness.
KS_DEGREE = 40


@lru_cache(maxsize=32)
def _segments(gear, model):
    edges = np.append(np.asarray(gear.mesh_breakpoints, dtype=float), 1.0)
    n = KS_DEGREE + 1
    xk = np.cos(np.pi * (np.arange(n) + 0.5) / n)          # nodes strictly inside the segment
    fits = []
    for ua, ub in zip(edges[:-1], edges[1:]):
        u = 0.5 * (ua + ub) + 0.5 * (ub - ua) * xk
        k = _stiffness.mesh_stiffness(gear, model, u)
        c = _cheb.chebfit(xk, k, KS_DEGREE)
        keep = np.flatnonzero(np.abs(c) > 1e-14 * max(1.0, np.abs(c).max()))
        c = c[: (keep[-1] + 1 if keep.size else 1)]       # drop the negligible tail (faster evaluation)
        fits.append((float(ua), float(ub), tuple(float(x) for x in c)))
    return tuple(fits)


def _clenshaw(x, c):
    """Chebyshev series sum c_j T_j(x) by Clenshaw's recurrence (plain floats: the RHS is called often)."""
    b1 = b2 = 0.0
    x2 = 2.0 * x
    for cj in c[:0:-1]:
        b1, b2 = cj + x2 * b1 - b2, b1
    return c[0] + x * b1 - b2


def kahraman_singh(params, periods=60, samples_per_period=64, x0=0.0, v0=0.0, rtol=KS_RTOL, atol=KS_ATOL):
    """kahraman_singh(params, periods=60, samples_per_period=64, x0=0.0, v0=0.0) -> (tau, X)

    The Kahraman & Singh (1991) model (module docstring) with Omega, zeta, b, Fm, Fa, phi, the gear and the
    stiffness model of ``params`` (its mu, friction and damping fields are ignored), from (x0, v0) at
    tau = 0, sampled at ``samples_per_period`` uniform points per mesh period over ``periods`` periods.
    """
    Om, z2, b = params.Omega, 2.0 * params.zeta, params.b
    Fm, A, ph = params.Fm, params.Fa * params.Omega**2, params.phi
    T = 2.0 * math.pi / Om
    fits = _segments(params.gear, params.stiffness)
    Q = int(samples_per_period)
    tq = np.arange(int(periods) * Q) / Q * T
    X = np.full(tq.size, np.nan)
    y = np.array([x0, v0], dtype=float)

    def f_backlash(x):
        if x > b:
            return x - b
        if x < -b:
            return x + b
        return 0.0

    for n in range(int(periods)):
        for ua, ub, c in fits:
            ta, tb = (n + ua) * T, (n + ub) * T
            scale = 2.0 / (tb - ta)

            def rhs(t, yy, ta=ta, scale=scale, c=c):
                k = _clenshaw(min(1.0, max(-1.0, (t - ta) * scale - 1.0)), c)
                return (yy[1], Fm + A * math.cos(Om * t + ph) - z2 * yy[1] - k * f_backlash(yy[0]))

            sol = solve_ivp(rhs, (ta, tb), y, method="DOP853", rtol=rtol, atol=atol, dense_output=True)
            m = (tq >= ta) & (tq < tb)
            if m.any():
                X[m] = sol.sol(tq[m])[0]
            y = sol.y[:, -1]
    return tq, X


@lru_cache(maxsize=64)
def _ks_cached(p, periods, samples_per_period):
    """kahraman_singh for a Params normalised to the fields it uses (damping/friction/mu ignored)."""
    tau, X = kahraman_singh(p, periods, samples_per_period)
    tau.setflags(write=False)
    X.setflags(write=False)
    return tau, X


def compare_ks(params, periods=60, samples_per_period=64, steps_per_period=256):
    """compare_ks(params, periods=60, samples_per_period=64, steps_per_period=256) -> dict

    gearlib's eq. (17) at mu = 0 (``params.replace(mu=0, friction="none")``, fast kernel, ``transient=0``)
    against ``kahraman_singh(params)`` over the first ``periods`` mesh periods from rest. Returns
    ``max_abs`` (largest |X_gearlib - X_KS|), ``rel`` (max_abs over the peak-to-peak of X_KS), ``ptp``,
    and the two series ``tau``, ``X``, ``X_ks``.
    """
    p0 = params.replace(mu=0.0, friction="none")
    r = simulate(p0, transient=0, periods=int(periods), method="fast", samples_per_period=samples_per_period,
                 steps_per_period=steps_per_period)
    tau, Xks = _ks_cached(p0.replace(damping="mean"), int(periods), int(samples_per_period))
    n = min(tau.size, r.X.size)
    d = np.abs(r.X[:n] - Xks[:n])
    ptp = float(np.ptp(Xks[:n]))
    max_abs = float(np.max(d)) if n else math.nan
    return {"max_abs": max_abs, "rel": max_abs / ptp if ptp > 0 else math.nan, "ptp": ptp,
            "tau": tau[:n], "X": r.X[:n], "X_ks": Xks[:n]}
