"""The dynamic factor K_v of a response: the largest dynamic load over the recorded periods divided by the
static tooth force at the same torque (ISO 6336-1 / DIN 3990: the total tooth load, internal dynamic effects
included, over the tooth load at a speed approaching zero).

In gearlib's units both are in k_m b_n: the dynamic load is Fk = K(tau) f(X) (eq. 18, the elastic mesh force;
its extremes Fk_min, Fk_max over the integrator's steps, crossings and turning points), the static tooth force
is ``model.static_load(params)`` = J Fm, the largest Fk of the quasi-static limit Omega -> 0 (J = 1 for a smooth
mesh stiffness; the engagement jump K+/K- of the potential-energy stiffness otherwise). Why the elastic force
and not K f + 2 zeta D X', and why J Fm: docs/model.md, section 9.
"""
from __future__ import annotations

import numpy as np


def dynamic_factor(Fk_min, Fk_max, static_load):
    """The dynamic factor K_v: the largest dynamic load in the direction of the load over the static tooth force.

    Parameters
    ----------
    Fk_min, Fk_max : float or array_like
        The extremes of the dynamic load Fk = K f(X) over the recorded periods (a ``Response``'s, a sweep's or
        a map's), in units of k_m b_n.
    static_load : float or array_like
        The static tooth force F_0 at the same torque (``model.static_load``), same units; arrays broadcast.

    Returns
    -------
    float or ndarray
        Fk_max / F_0 for a positive F_0, Fk_min / F_0 for a negative one (the torque reversed, the back flanks
        loaded); NaN where F_0 = 0 (no load, no factor) or the extremes are not finite (a diverged point).
        K_v -> 1 as the speed goes to zero.

    References
    ----------
    ISO 6336-1:2006, clause 6 (internal dynamic factor K_v); DIN 3990-1; docs/model.md, section 9.2.
    """
    lo, hi, f0 = np.broadcast_arrays(np.asarray(Fk_min, float), np.asarray(Fk_max, float),
                                     np.asarray(static_load, float))
    with np.errstate(divide="ignore", invalid="ignore"):
        kv = np.where(f0 > 0, hi / np.where(f0 == 0, 1.0, f0), np.where(f0 < 0, lo / np.where(f0 == 0, 1.0, f0),
                                                                         np.nan))
    kv = np.where(np.isfinite(kv), kv, np.nan)
    return float(kv) if kv.ndim == 0 else kv


def peak_load(Fk_min, Fk_max, Fm):
    """The largest dynamic load in the direction of the load: Fk_max for Fm >= 0, Fk_min for a reversed load.

    Parameters
    ----------
    Fk_min, Fk_max : float
        The extremes of the dynamic load Fk over the recorded periods, in units of k_m b_n.
    Fm : float
        The mean load (its sign: which flanks carry it).

    Returns
    -------
    float
        The extreme of ``dynamic_factor``'s numerator, in the units of the extremes.

    References
    ----------
    docs/model.md, section 9.2.
    """
    return Fk_max if Fm >= 0 else Fk_min
