"""Integration of one parameter point: ``simulate`` (reference scipy ``solve_ivp`` or the fast compiled RK4
kernel through ``gearlib.engine``) and its ``Response``; ``simulate_state``: the point simulated and
classified, as ``python -m gearlib state`` and the scorecard's ``reproduce`` run it.

Solver settings are named module constants; results carry a status and a message like scipy's
``OdeResult`` instead of raising.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.polynomial import chebyshev as _cheb

from . import engine as _engine
from .analysis import classify
from .engine import PERIODS, STEPS_PER_PERIOD, TRANSIENT
from .kernels import DIVERGENCE_LIMIT
from .model import Params, coefficients, dynamic_load, phase_of
from .validate import choice, integer, number

__all__ = ["simulate", "simulate_state", "Response", "METHODS", "REF_METHOD", "REF_RTOL", "REF_ATOL", "SAMPLES_PER_PERIOD"]

METHODS = ("reference", "fast")
#: Reference integrator: scipy solve_ivp method and tolerances.
REF_METHOD = "DOP853"
REF_RTOL = 1e-10
REF_ATOL = 1e-12
#: Uniform output samples per mesh period in a Response.
SAMPLES_PER_PERIOD = 64
#: Degree of the per-segment Chebyshev representation of K(u), D(u) used by the reference RHS.
REF_CHEB_DEGREE = 40

STATUS_MESSAGES = {0: "The integration finished successfully.",
                   1: "The trajectory diverged (|X| or |X'| exceeded the divergence limit); "
                      "the recorded data stop there.",
                   -1: "The reference solver failed."}


@dataclass
class Response:
    """The result of ``simulate``: uniform samples over the recorded periods, the Poincare points (X, X'
    once per mesh period, first row at the end of the transient), the extremes over the integrator's own
    steps (for impact states), a status (0 ok, 1 diverged, -1 solver failure) and a message."""

    tau: np.ndarray
    X: np.ndarray
    V: np.ndarray
    Fk: np.ndarray
    poincare: np.ndarray
    x_min: float
    x_max: float
    Fk_min: float
    Fk_max: float
    status: int
    message: str
    params: Params
    method: str
    transient: int
    periods: int
    samples_per_period: int
    final_state: tuple
    info: dict = field(default_factory=dict)
    _lle: float | None = field(default=None, repr=False, compare=False)

    @property
    def success(self) -> bool:
        return self.status == 0

    @property
    def lle(self) -> float:
        """Largest Lyapunov exponent per unit tau of the recorded motion: ``engine.largest_lyapunov`` from
        the final state (LLE_TRANSIENT + LLE_PERIODS mesh periods, 256 steps per period), computed on first
        access and kept; NaN for a run that did not succeed. ``analysis.classify`` reads it."""
        if self._lle is None:
            self._lle = (_engine.largest_lyapunov(self.params, *self.final_state) if self.success
                         else math.nan)
        return self._lle

    @property
    def u(self) -> np.ndarray:
        """Mesh phase of each sample (mesh periods)."""
        return phase_of(self.tau, self.params.Omega)

    def __repr__(self):
        return (f"Response(method={self.method!r}, status={self.status}, n={self.tau.size}, "
                f"x=[{self.x_min:.4g}, {self.x_max:.4g}], Fk=[{self.Fk_min:.4g}, {self.Fk_max:.4g}])")


# ----------------------------------------------------------------------------- fast method
def _fast(params, transient, periods, x0, v0, Q, S):
    r = _engine.run_batch([params], [x0], [v0], transient=transient, periods=periods, steps_per_period=S,
                          samples_per_period=Q, series_periods=periods)
    return (r["poincare_X"][0], r["poincare_V"][0], r["extremes"][0], int(r["status"][0]), r["final"][0],
            r["series_X"][0], r["series_V"][0], int(r["steps_per_period"][0]))


# ----------------------------------------------------------------------------- reference method
def _segment_fits(params, edges):
    """Chebyshev fits of K(u), D(u) on each smooth segment (values at the ends taken inside the segment)."""
    fits = []
    n = REF_CHEB_DEGREE + 1
    for ua, ub in zip(edges[:-1], edges[1:]):
        xk = np.cos(np.pi * (np.arange(n) + 0.5) / n)  # Chebyshev nodes, all strictly inside (-1, 1)
        u = 0.5 * (ua + ub) + 0.5 * (ub - ua) * xk
        K, D = coefficients(params, u)
        fits.append((ua, ub, _cheb.chebfit(xk, K, REF_CHEB_DEGREE), _cheb.chebfit(xk, D, REF_CHEB_DEGREE)))
    return fits


def _reference(params, transient, periods, x0, v0, Q, rtol, atol):
    from scipy.integrate import solve_ivp  # on first use: `import gearlib` stays light (~0.3 s less)

    p = params
    T = 2 * np.pi / p.Omega
    edges = np.append(p.gear.mesh_breakpoints, 1.0)
    fits = _segment_fits(p, edges)
    b, z2, A, Om, ph, Fm = p.b, 2 * p.zeta, p.Fa * p.Omega**2, p.Omega, p.phi, p.Fm
    region_f = {1: (lambda x: x - b), 0: (lambda x: 0.0), -1: (lambda x: x + b)}

    def make_rhs(fit, per, r):
        ua, ub, cK, cD = fit
        fr = region_f[r]
        t0 = (per + ua) * T
        scale = 2.0 / ((ub - ua) * T)

        def f(t, y):
            xi = (t - t0) * scale - 1.0  # local Chebyshev coordinate of this segment
            xi = min(1.0, max(-1.0, xi))
            Kt = _cheb.chebval(xi, cK)
            Dt = _cheb.chebval(xi, cD)
            return (y[1], Fm + A * math.cos(Om * t + ph) - z2 * Dt * y[1] - Kt * fr(y[0]))
        return f

    def ev_factory(target, direction):
        def ev(t, y):
            return y[0] - target
        ev.terminal = True
        ev.direction = direction
        return ev

    events_for = {1: [ev_factory(b, -1)], -1: [ev_factory(-b, 1)], 0: [ev_factory(b, 1), ev_factory(-b, -1)]}
    next_region = {1: [0], -1: [0], 0: [1, -1]}
    if b == 0.0:  # no dead zone: f(X) = X everywhere, nothing to locate
        region_f = {r: (lambda x: x) for r in (1, 0, -1)}
        events_for = {1: [], 0: [], -1: []}

    y = np.array([x0, v0], dtype=float)
    r = _k_region(y[0], y[1], b)
    pts = np.full((periods, 2), np.nan)
    tq = (np.arange(periods * Q) / Q + transient) * T
    sX = np.full(tq.size, np.nan)
    sV = np.full(tq.size, np.nan)
    xmin, xmax = np.inf, -np.inf
    status, nfev, ncross = 0, 0, 0
    for per in range(transient + periods):
        rec = per >= transient
        if rec:
            pts[per - transient] = y
        for fit in fits:
            ta, tb = (per + fit[0]) * T, (per + fit[1]) * T
            t = ta
            while t < tb:
                sol = solve_ivp(make_rhs(fit, per, r), (t, tb), y, method=REF_METHOD, rtol=rtol, atol=atol,
                                events=events_for[r], dense_output=rec)
                nfev += sol.nfev
                if sol.status == -1:
                    status = -1
                    break
                t_end = sol.t[-1]
                if rec:
                    xmin = min(xmin, sol.y[0].min())
                    xmax = max(xmax, sol.y[0].max())
                    m = (tq >= t) & (tq < t_end) if t_end < tb else (tq >= t) & (tq < tb)
                    if m.any():
                        yy = sol.sol(tq[m])
                        sX[m], sV[m] = yy[0], yy[1]
                        xmin = min(xmin, yy[0].min())
                        xmax = max(xmax, yy[0].max())
                y = sol.y[:, -1].copy()
                if sol.status == 1:  # crossed |X| = b: switch region and go on from the crossing
                    k = next(i for i, te in enumerate(sol.t_events) if te.size)
                    r = next_region[r][k]
                    y = sol.y_events[k][0].copy()
                    ncross += 1
                    if rec:
                        xmin, xmax = min(xmin, y[0]), max(xmax, y[0])
                t = t_end
            if status:
                break
        if status == 0 and not (np.all(np.isfinite(y)) and np.all(np.abs(y) < DIVERGENCE_LIMIT)):
            status = 1
        if status:
            if rec:
                pts[per - transient + 1:] = np.nan
            break
    return pts[:, 0], pts[:, 1], np.array([xmin, xmax]), status, y, sX, sV, {"nfev": nfev, "crossings": ncross}


def _k_region(x, v, b):
    """Region of the backlash function at (x, v); on a boundary the side the velocity points to."""
    if x > b or (x == b and v > 0):
        return 1
    if x < -b or (x == -b and v < 0):
        return -1
    return 0


# ----------------------------------------------------------------------------- public API
def simulate(params: Params, transient: int = TRANSIENT, periods: int = PERIODS, method: str = "reference",
             x0: float = 0.0, v0: float = 0.0, *, samples_per_period: int = SAMPLES_PER_PERIOD,
             steps_per_period: int = STEPS_PER_PERIOD, rtol: float = REF_RTOL, atol: float = REF_ATOL) -> Response:
    """simulate(params, transient=500, periods=200, method="reference", x0=0.0, v0=0.0, *,
    samples_per_period=64, steps_per_period=256, rtol=1e-10, atol=1e-12) -> Response

    Integrate eq. (17) from (X, X') = (x0, v0) at tau = 0 (mesh phase 0: engagement of pair 0) for
    ``transient`` mesh periods, then record ``periods`` more.

    ``method="reference"``: scipy ``solve_ivp`` (DOP853, rtol, atol) segment by segment between the mesh
    breakpoints, each segment split further at the located backlash crossings |X| = b (terminal events), so
    no solver step straddles a jump or a kink.  ``method="fast"``: the phase-aligned compiled RK4 kernel
    with ``steps_per_period`` steps per mesh period (``gearlib.kernels``).
    A diverging run returns status 1 and a message, with the data recorded up to the divergence.
    """
    if not isinstance(params, Params):
        raise ValueError(f"params={params!r} must be a gearlib.Params")
    transient = integer("transient", transient, 0, 10**7)
    periods = integer("periods", periods, 1, 10**6)
    Q = integer("samples_per_period", samples_per_period, 4, 4096)
    S = integer("steps_per_period", steps_per_period, 8, 65536)
    x0, v0 = _engine.check_state(x0, v0)
    choice("method", method, METHODS, "method")
    if periods * Q > 5e7:
        raise ValueError(f"periods*samples_per_period={periods * Q} is too large, allowed up to 5e7 samples")
    info = {}
    if method == "fast":
        pX, pV, ext, status, fin, sX, sV, used = _fast(params, transient, periods, x0, v0, Q, S)
        xmin, xmax, fkmin, fkmax = ext
        info["steps_per_period"] = used   # S, or more at small Omega (the step bound in tau, docs/engine.md)
    else:
        rtol = number("rtol", rtol, 0, 1, lo_open=True, hi_open=True)
        atol = number("atol", atol, 0, 1, lo_open=True, hi_open=True)
        pX, pV, ext, status, fin, sX, sV, info = _reference(params, transient, periods, x0, v0, Q, rtol, atol)
        xmin, xmax = ext
        fkmin = fkmax = np.nan
        info.update(rtol=rtol, atol=atol)
    T = 2 * np.pi / params.Omega
    tau = (np.arange(periods * Q) / Q + transient) * T
    good = np.isfinite(sX)
    if status != 0:  # keep only what was recorded before the divergence
        n_ok = int(np.argmin(good)) if not good.all() else good.size
        tau, sX, sV = tau[:n_ok], sX[:n_ok], sV[:n_ok]
        keep = np.isfinite(pX)
        pX, pV = pX[keep], pV[keep]
    Fk = dynamic_load(params, tau, sX) if tau.size else np.empty(0)
    if method == "reference" and status == 0:
        # load extremes: samples, plus zero when the dead zone was reached (f = 0 exactly there)
        fkmin, fkmax = float(Fk.min()), float(Fk.max())
        if xmin <= params.b and xmax >= -params.b:
            fkmin, fkmax = min(fkmin, 0.0), max(fkmax, 0.0)
    return Response(tau=tau, X=sX, V=sV, Fk=Fk, poincare=np.column_stack([pX, pV]), x_min=float(xmin),
                    x_max=float(xmax), Fk_min=float(fkmin), Fk_max=float(fkmax), status=int(status),
                    message=STATUS_MESSAGES[int(status)], params=params, method=method, transient=transient,
                    periods=periods, samples_per_period=Q, final_state=(float(fin[0]), float(fin[1])), info=info)


def simulate_state(params: Params, transient=TRANSIENT, periods: int = PERIODS, method: str = "fast",
                   x0: float = 0.0, v0: float = 0.0, *, steps_per_period: int = STEPS_PER_PERIOD) -> tuple:
    """simulate_state(params, transient=500, periods=200, method="fast", x0=0.0, v0=0.0, *,
    steps_per_period=256) -> (Response, analysis.Motion)

    One point as ``python -m gearlib state`` runs it (``cli.state.state_report``; the scorecard's
    ``diagnosis.reproduce``): ``simulate`` with ``method``, then ``analysis.classify`` of the response.
    ``transient="auto"``: the periods the fast kernel's adaptive transient needs at this point
    (``engine.auto_transient``: until its Poincare sequence has converged, at most 500), then ``method`` with
    that transient (``Response.transient``; for the fast method the same bits as ``sweep(...,
    transient="auto")``)."""
    transient = _engine.transient_arg(transient)
    if transient == _engine.AUTO:
        transient = int(_engine.auto_transient([params], [x0], [v0], steps_per_period=steps_per_period)[0])
    r = simulate(params, transient, periods, method=method, x0=x0, v0=v0, steps_per_period=steps_per_period)
    return r, classify(r)
