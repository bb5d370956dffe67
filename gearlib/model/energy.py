"""Energy balance of a response: the power of tooth friction in the mesh and the work of every term of
eq. (17) over the recorded periods. Functions of results only (a ``Response``); nothing is integrated here.

Pair forces. Eq. (14) multiplies each pair's elastic force k_i f(x) and its share of the damping force by
eta_i, so the meshing force of pair i that friction acts on is, in units of k_m b_n,

    F_i = (k_i / k_m) f(X) + 2 zeta d_i X',      d_i = 1/N ("mean"), 1 ("paper"), 0 ("constant")

with d_i the damping weight of the reading (``model.DAMPING_MODELS``: D = sum_i eta_i d_i, plus 1 - sum_i d_i
for "constant"). The friction force is F_fi = lambda_i mu F_i (eq. 7).

Friction power. The flanks slide at omega_1 l_1i - omega_2 l_2i (``friction.sliding_velocity``) at the
nominal speeds (omega_1 = Omega omega_n / z_1, paper Sec. 2.1), so the power of friction on the two gears
together is (eqs. 9, 10, 12)

    P_f = sum_i lambda_i mu F_i (omega_2 l_2i - omega_1 l_1i)           [W, with F_i in N]

which is <= 0 for the "dissipative" model and >= 0 for the printed "paper" sign (docs/model.md).

Work balance of the relative motion. Multiplying eq. (17) by X' and integrating over the recorded periods
gives  Delta(X'^2/2) = W_forcing + W_damping + W_stiffness + W_friction + residual, where
W_friction = -int sum_i (eta_i - 1) F_i X' dtau is the part of the stiffness and damping terms due to
friction; the residual measures the quadrature and integration error.

Quadrature over the integrator's own steps (a Response of the fast method carries them,
``Response.steps``): each piece between two nodes (step nodes and located crossings |X| = b) lies in one
smooth segment of the mesh cycle and one region of f(X), so the trajectory is smooth there. On each piece X
is the cubic Hermite interpolant of (X, X') at its ends and X' that of (X', X'') (X'' from eq. 17 with the
coefficients on the piece's side of a breakpoint), and the works are 3-point Gauss-Legendre sums on the
piece (exact for degree 5). The interpolation error is O(h^4) in X and X' and enters the works at
O(h^4), the RK4 error of the nodes at O(h^4): the residual falls at the scheme's order. Measured
(light load, dissipative friction, 100 + 10 periods; tests/model/test_energy.py, docs/model.md §3),
|residual| / largest term at 64 / 128 / 256 / 512 steps per period: Omega = 0.5 (single-sided impact):
2.2e-6, 4.6e-7, 3.9e-8, 2.8e-9; 1.2: 1.5e-7, 1.3e-8, 9.6e-10, 6.2e-11; 2.1: 1.2e-7, 1.1e-8, 7.1e-10,
4.2e-11.

A response without steps (the reference method) is integrated by the trapezoid rule on its uniform samples
with every breakpoint added as two nodes (the values just before and just after the jump; X and X' there by
cubic Hermite interpolation with the model's own X''): second order where the motion is smooth, first order
across the backlash crossings (the kink of f(X) falls between samples): with 1024 samples per period of
the reference method 1.3e-5 (Omega = 0.5), 1.8e-5 (1.2), 5.5e-7 (2.1) of the largest term.

References: Hairer, Norsett & Wanner, "Solving ODEs I", Sec. II.6 (dense output by Hermite interpolation);
Abramowitz & Stegun 25.4.29 (Gauss-Legendre nodes and weights).
"""
from __future__ import annotations

import numpy as np

from . import friction as _friction
from . import stiffness as _stiffness
from .equation import coefficients, phase_of, rhs


def _damping_weights(params) -> float:
    """d: the weight of each pair's eta_i in the damping multiplier D."""
    return {"mean": 1.0 / params.gear.n_pairs, "paper": 1.0, "constant": 0.0}[params.damping]


def _pair_stiffness(params, u):
    return _stiffness.pair_stiffness(params.gear, params.stiffness, u)


def _backlash(params, X):
    """f(X) of eq. (16) (``model.backlash``) as X - clip(X, -b, b), which keeps a NaN a NaN."""
    return np.asarray(X, dtype=float) - np.clip(X, -params.b, params.b)


def _forces(params, k, fX, V):
    """F_i = (k_i / k_m) f(X) + 2 zeta d_i X' (module docstring) from the pair stiffnesses ``k`` (N, n), f(X)
    and X' at the same samples."""
    return k * fX + 2.0 * params.zeta * _damping_weights(params) * (k > 0) * np.asarray(V, dtype=float)


def pair_forces(params, tau, X, V):
    """The meshing force F_i of every pair at samples of a motion, in units of k_m b_n.

    F_i = (k_i / k_m) f(X) + 2 zeta d_i X' (module docstring): the elastic force of pair i and its share of
    the damping force, which eq. (14) multiplies by eta_i [1]_, with d_i the damping weight of the reading
    ``params.damping`` (1/N "mean", 1 "paper", 0 "constant").

    Parameters
    ----------
    params : Params
        The parameters (``gear``, ``stiffness``, ``b``, ``zeta``, ``Omega``, ``damping``).
    tau : array_like
        Dimensionless times of the samples.
    X, V : array_like
        X and X' at those times.

    Returns
    -------
    ndarray of shape (N, n)
        F_i of the N pairs (``params.gear.n_pairs``) at the n samples.

    References
    ----------
    .. [1] "Bifurcation and chaos analysis for a spur gear pair system with friction" (the paper), eqs. (14)
           and (16).
    """
    return _forces(params, _pair_stiffness(params, phase_of(tau, params.Omega)), _backlash(params, X), V)


def _hermite(t):
    """The cubic Hermite basis h00, h10, h01, h11 at t in [0, 1] (Hairer, Norsett & Wanner I, Sec. II.6)."""
    return 2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t, -2 * t**3 + 3 * t**2, t**3 - t**2


def _forcing(p, u):
    """Fm + Fa Omega^2 cos(2 pi u + phi), the load of eq. (17) at mesh phase u."""
    return p.Fm + p.Fa * p.Omega**2 * np.cos(2 * np.pi * u + p.phi)


def _nodes(params, tau, X, V):
    """Integration nodes: the samples plus every mesh breakpoint of the run, as a node with the coefficients
    just before the jump and one just after (a breakpoint on a sample, e.g. u = 0, adds only the node
    before: the sample itself takes the value after the jump). Returns (tau, X, V, u) with u the phase
    used for the coefficients (offset by 1e-12 mesh periods to the side of the jump)."""
    T = 2 * np.pi / params.Omega
    bp = np.asarray(params.gear.mesh_breakpoints, dtype=float)
    n0, n1 = int(np.floor(tau[0] / T)), int(np.ceil(tau[-1] / T))
    tb = ((np.arange(n0, n1 + 1)[:, None] + bp[None, :]) * T).ravel()
    tb = tb[(tb > tau[0] + 1e-9 * T) & (tb <= tau[-1] + 1e-9 * T)]
    j = np.clip(np.searchsorted(tau, tb), 1, tau.size - 1)          # first sample at or after tb
    on = np.abs(tau[j] - tb) <= 1e-9 * T                             # on a sample: only the node before
    k = j - 1                                                        # else inside (tau[k], tau[k + 1])
    h = tau[k + 1] - tau[k]
    t = np.where(on, 1.0, (tb - tau[k]) / h)
    A = rhs(tau, np.vstack([X, V]), params)[1]
    h00, h10, h01, h11 = _hermite(t)
    xb = h00 * X[k] + h * h10 * V[k] + h01 * X[k + 1] + h * h11 * V[k + 1]
    vb = h00 * V[k] + h * h10 * A[k] + h01 * V[k + 1] + h * h11 * A[k + 1]
    tb = np.where(on, tau[j], tb)
    ub = phase_of(tb, params.Omega)
    mid = ~on
    all_t = np.concatenate([tau, tb, tb[mid]])
    # order at equal times: the node before the jump, then the sample or the node after it
    rank = np.concatenate([np.ones(tau.size), np.zeros(tb.size), np.ones(mid.sum())])
    order = np.lexsort((rank, all_t))
    u = np.concatenate([phase_of(tau, params.Omega), ub - 1e-12, ub[mid] + 1e-12])
    return (all_t[order], np.concatenate([X, xb, xb[mid]])[order], np.concatenate([V, vb, vb[mid]])[order],
            u[order])


def _whole_periods(response):
    tau = np.asarray(response.tau, dtype=float)
    Q = int(response.samples_per_period)
    n = (tau.size - 1) // Q * Q + 1
    if n < Q + 1 or not np.all(np.isfinite(response.X[:n])):
        raise ValueError("energy: the response needs at least one whole recorded mesh period of finite samples")
    return slice(0, n)


def friction_power(response) -> dict:
    """The power of tooth friction in the mesh over the whole recorded mesh periods of a response.

    P_f = sum_i lambda_i mu F_i (omega_2 l_2i - omega_1 l_1i) (module docstring; eqs. (7), (9), (10), (12)
    [1]_), with the flanks sliding at the nominal speeds (omega_1 = Omega omega_n / z_1, paper Sec. 2.1) and
    F_i the pair forces of ``pair_forces`` in N. It is <= 0 for the "dissipative" friction model and >= 0
    for the printed "paper" sign (docs/model.md).

    Parameters
    ----------
    response : Response
        A result of ``simulate`` with at least one whole recorded mesh period of finite samples.

    Returns
    -------
    dict
        ``mean_W`` (the mean over the periods [W]; < 0 dissipated, > 0 injected), ``input_W`` (the nominal
        input power F r_b1 omega_1, F = Fm b_n k_m), ``loss_fraction`` = -mean_W / input_W (the mesh loss:
        1 - efficiency at the nominal load), and the series ``tau``, ``P_W``.

    Raises
    ------
    ValueError
        When the response has no whole recorded mesh period of finite samples.

    References
    ----------
    .. [1] "Bifurcation and chaos analysis for a spur gear pair system with friction" (the paper), Sec. 2.1 and
           eqs. (7), (9), (10), (12).
    """
    p = response.params
    sl = _whole_periods(response)
    tau, X, V = response.tau[sl], response.X[sl], response.V[sl]
    u = phase_of(tau, p.Omega)
    phys = p.physical()
    scale = phys["k_m_N_per_m"] * p.b_n                      # force unit k_m b_n [N]
    w1 = p.Omega * phys["omega_n_rad_s"] / p.gear.z1         # pinion speed [rad/s]
    g = p.gear
    lam = _friction.direction(g, u, p.friction)
    F = _forces(p, _pair_stiffness(p, u), _backlash(p, X), V) * scale
    P = np.zeros(tau.size)
    for i in range(g.n_pairs):
        s = np.minimum(g.local_coordinate(u, i), g.contact_ratio)
        P -= lam[i] * p.mu * F[i] * _friction.sliding_velocity(g, s, w1)
    mean = float(np.trapezoid(P, tau) / (tau[-1] - tau[0]))
    P_in = phys["mean_force_N"] * g.rb1 * w1
    return {"mean_W": mean, "input_W": float(P_in), "loss_fraction": -mean / P_in if P_in else np.nan,
            "tau": tau, "P_W": P}


#: 3-point Gauss-Legendre nodes on [0, 1] and weights (Abramowitz & Stegun 25.4.29).
_GAUSS_S = 0.5 + 0.5 * np.sqrt(0.6) * np.array([-1.0, 0.0, 1.0])
_GAUSS_W = np.array([5.0, 8.0, 5.0]) / 18.0


def _step_quadrature(params, steps):
    """Quadrature over the integrator's pieces (module docstring): (X, V, u, w) at the Gauss points of every
    piece, u the mesh phase, w the weights (sum w f ~ the integral of f dtau), and (V at the first node, V at
    the last)."""
    tau, X, V = (np.asarray(steps[k], dtype=float) for k in ("tau", "X", "V"))
    T = 2 * np.pi / params.Omega
    h = np.diff(tau)
    keep = h > 0.0                                   # a crossing on a step node adds a piece of length 0
    ia = np.flatnonzero(keep)
    ib = ia + 1
    h = h[keep]
    ua = phase_of(tau[ia], params.Omega) % 1.0
    ub = ua + h / T                                  # the piece's end in the same mesh cycle as its start

    def accel(u, x, v):
        K, D = coefficients(params, u % 1.0)
        return _forcing(params, u) - 2.0 * params.zeta * D * v - K * _backlash(params, x)

    eps = 1e-12                                      # the coefficients on the piece's side of a breakpoint
    Aa = accel(ua + eps, X[ia], V[ia])
    Ab = accel(ub - eps, X[ib], V[ib])
    s = _GAUSS_S[None, :]
    h00, h10, h01, h11 = _hermite(s)
    hc = h[:, None]
    Xq = h00 * X[ia, None] + hc * h10 * V[ia, None] + h01 * X[ib, None] + hc * h11 * V[ib, None]
    Vq = h00 * V[ia, None] + hc * h10 * Aa[:, None] + h01 * V[ib, None] + hc * h11 * Ab[:, None]
    uq = ua[:, None] + s * (hc / T)
    w = hc * _GAUSS_W[None, :]
    return Xq.ravel(), Vq.ravel(), uq.ravel(), w.ravel(), (V[0], V[-1])


def energy_balance(response) -> dict:
    """The work balance of the relative motion over the recorded mesh periods: every term of eq. (17).

    Eq. (17) [1]_ multiplied by X' and integrated over the recorded periods gives Delta(X'^2/2) =
    W_forcing + W_damping + W_stiffness + W_friction + residual, where W_friction = -int sum_i (eta_i - 1)
    F_i X' dtau is the part of the stiffness and damping terms due to friction and the residual measures the
    quadrature and integration error (module docstring). With the integrator's own steps (the fast method's
    ``Response.steps``) the works are 3-point Gauss-Legendre sums [3]_ on each piece between step nodes and
    located crossings, X and X' there by cubic Hermite interpolation [2]_, so the residual falls at the
    scheme's order; without them (the reference method) the trapezoid rule on the uniform samples with every
    mesh breakpoint added as two nodes, first order across the backlash crossings.

    Parameters
    ----------
    response : Response
        A result of ``simulate`` (``steps`` used when it has them), else with at least one whole recorded
        mesh period of finite samples.

    Returns
    -------
    dict
        Dimensionless works: ``kinetic`` = Delta(X'^2/2), ``forcing``, ``damping`` (the friction-free part,
        2 zeta D0 with eta = 1), ``stiffness`` (friction-free), ``friction`` (the part of both due to
        eta_i - 1) and ``residual`` = kinetic - (forcing + damping + stiffness + friction); ``scale`` (the
        largest term, to judge the residual by) and ``quadrature``: "steps" or "samples".

    Raises
    ------
    ValueError
        Without steps, when the response has no whole recorded mesh period of finite samples.

    References
    ----------
    .. [1] "Bifurcation and chaos analysis for a spur gear pair system with friction" (the paper), eqs. (14) and
           (17).
    .. [2] E. Hairer, S. P. Norsett and G. Wanner, "Solving Ordinary Differential Equations I", Sec. II.6
           (dense output by Hermite interpolation).
    .. [3] M. Abramowitz and I. A. Stegun, "Handbook of Mathematical Functions", 25.4.29 (Gauss-Legendre nodes
           and weights).
    """
    p = response.params
    steps = getattr(response, "steps", None)
    if steps is not None and len(steps["tau"]) > 1:
        X, V, u, w, (v_start, v_end) = _step_quadrature(p, steps)
        quad = "steps"
        forcing = _forcing(p, u) * V
    else:
        sl = _whole_periods(response)
        tau, X, V, u = _nodes(p, response.tau[sl], response.X[sl], response.V[sl])
        w = None
        v_start, v_end = V[0], V[-1]
        quad = "samples"
        forcing = (p.Fm + p.Fa * p.Omega**2 * np.cos(p.Omega * tau + p.phi)) * V
    k = _pair_stiffness(p, u)
    eta = _friction.eta(p.gear, p.mu, u, p.friction)
    fX = _backlash(p, X)
    d = _damping_weights(p)
    D0 = 1.0 if p.damping == "constant" else d * p.gear.n_pairs
    Fpair = _forces(p, k, fX, V)
    integrand = {
        "forcing": forcing,
        "damping": -2.0 * p.zeta * D0 * V * V,
        "stiffness": -np.sum(k, axis=0) * fX * V,
        "friction": -np.sum((eta - 1.0) * Fpair, axis=0) * V,
    }
    if w is None:
        out = {name: float(np.trapezoid(f, tau)) for name, f in integrand.items()}
    else:
        out = {name: float(np.dot(w, f)) for name, f in integrand.items()}
    out["kinetic"] = float(0.5 * (v_end ** 2 - v_start ** 2))
    out["residual"] = out["kinetic"] - sum(out[k] for k in integrand)
    out["scale"] = max(abs(v) for k, v in out.items() if k != "residual")
    out["quadrature"] = quad
    return out
