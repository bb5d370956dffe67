"""Integration of one parameter point: ``simulate`` (the reference ``solve_ivp`` integrator or the fast
compiled RK4 kernel through ``run_batch``) and ``simulate_state``: the point simulated and classified, as
``python -m gearlib state`` and the scorecard's ``reproduce`` run it.

Solver settings are named constants (``engine.settings``); results carry a status and a message like
scipy's ``OdeResult`` instead of raising.
"""
from __future__ import annotations

import numpy as np

from .._validate import choice, integer, number
from ..analysis import classify
from ..model.equation import dynamic_load
from ..model.params import Params
from .accuracy import solver_steps, steps_for_tol
from .adaptive import auto_transient
from .batch import run_batch, transient_arg
from .points import check_state
from .reference import REF_ATOL, REF_RTOL, _reference
from .response import STATUS_MESSAGES, Response
from .settings import AUTO, H_MAX, METHODS, PERIODS, SAMPLES_PER_PERIOD, TRANSIENT


def _fast(params, transient, periods, x0, v0, Q, S, tol=None):
    r = run_batch([params], [x0], [v0], transient=transient, periods=periods, steps_per_period=S,
                  samples_per_period=Q, series_periods=periods, tol=tol)
    info = {"steps_per_period": int(r["steps_per_period"][0])}  # more than asked: the step bound in tau
    if tol is not None:
        info.update(tol=tol, error_estimate=float(r["error_estimate"][0]), order=float(r["order"][0]))
    elif info["steps_per_period"] != S:
        info["steps_raised"] = (f"steps_per_period={S} gives steps longer than H_MAX={H_MAX} in tau at "
                                f"Omega={params.Omega:g}: the step bound raised it to {info['steps_per_period']}")
    return (r["poincare_X"][0], r["poincare_V"][0], r["extremes"][0], int(r["status"][0]), r["final"][0],
            r["series_X"][0], r["series_V"][0], info)


def _steps(params, transient, periods, x0, v0, S):
    """The integrator's step nodes and located crossings over the recorded periods (``kernels.trace_point``
    from (x0, v0), the state at the start of the recording, i.e. after ``transient`` periods: the bits of
    the run): {"tau", "X", "V", "crossing" (bool)}, or None where the trajectory diverged."""
    from .. import kernels as _k
    from .points import point_arrays
    from .tables import step_tables

    grid, K, D, C, Sn = step_tables(params, S)
    arrays = point_arrays([params])
    cap = periods * (S + 16) + 1
    while True:
        u, x, v = np.empty(cap), np.empty(cap), np.empty(cap)
        kind = np.empty(cap, np.int64)
        n = _k.trace_point(x0, v0, *arrays, grid, K, D, C, Sn, 0, periods, u, x, v, kind)
        if n != -1:
            break
        cap = periods * S * (_k.MAX_CROSSINGS_PER_STEP + 1) + 1
    if n < 0:
        return None
    T = 2 * np.pi / params.Omega
    return {"tau": (u[:n] + transient) * T, "X": x[:n], "V": v[:n], "crossing": kind[:n] == _k.NODE_CROSSING}


def simulate(params: Params, transient: int = TRANSIENT, periods: int = PERIODS, method: str = "reference",
             x0: float = 0.0, v0: float = 0.0, *, samples_per_period: int = SAMPLES_PER_PERIOD,
             steps_per_period: int | None = None, rtol: float = REF_RTOL, atol: float = REF_ATOL,
             tol: float | None = None) -> Response:
    """Integrate eq. (17) for one parameter point: a transient, then the recorded mesh periods.

    From (X, X') = (x0, v0) at tau = 0 (mesh phase 0: engagement of pair 0) for ``transient`` mesh periods,
    then ``periods`` more recorded [1]_.

    ``method="reference"``: scipy ``solve_ivp`` (DOP853, rtol, atol) segment by segment between the mesh
    breakpoints, each segment split further at the located backlash crossings |X| = b (terminal events), so
    no solver step straddles a jump or a kink. ``method="fast"``: the phase-aligned compiled RK4 kernel with
    ``steps_per_period`` steps per mesh period (``gearlib.kernels``), or with the steps per period chosen for
    a final-state error of at most ``tol`` relative to the orbit's size (``engine.accuracy``; not both). The
    fast method's response also gives the integrator's own step nodes and located crossings of the
    recorded periods (``Response.steps``, traced when first asked for), which ``model.energy`` integrates over. A diverging run returns
    status 1 and a message, with the data recorded up to the divergence.

    Parameters
    ----------
    params : Params
        The parameters.
    transient : int, default 500
        Mesh periods discarded (``engine.TRANSIENT``).
    periods : int, default 200
        Mesh periods recorded (``engine.PERIODS``).
    method : {"reference", "fast"}, default "reference"
        The integrator.
    x0, v0 : float, default 0.0
        The initial state.
    samples_per_period : int, default 64
        Uniform samples per mesh period (``engine.SAMPLES_PER_PERIOD``).
    steps_per_period : int, optional
        The fast method's RK4 steps per mesh period (default 256).
    rtol, atol : float, default 1e-10, 1e-12
        The reference method's tolerances.
    tol : float, optional
        The fast method's tolerance instead of ``steps_per_period``.

    Returns
    -------
    Response
        The motion; ``info`` holds the steps per period used (``steps_per_period``; where the step bound in tau
        raised them, ``steps_raised`` says so), with ``tol`` also ``tol``, ``error_estimate`` and ``order`` (the
        measured order of the estimate); the reference method's ``rtol`` and ``atol``.

    Raises
    ------
    ValueError
        For a bad argument (naming it, its value and the allowed range), ``tol`` with the reference method, or
        more than 5e7 samples.

    References
    ----------
    .. [1] "Bifurcation and chaos analysis for a spur gear pair system with friction" (the paper), eq. (17).
    """
    if not isinstance(params, Params):
        raise ValueError(f"params={params!r} must be a gearlib.Params")
    transient = integer("transient", transient, 0, 10**7)
    periods = integer("periods", periods, 1, 10**6)
    Q = integer("samples_per_period", samples_per_period, 4, 4096)
    S, tol = solver_steps(steps_per_period, tol)
    x0, v0 = check_state(x0, v0)
    choice("method", method, METHODS, "method")
    if tol is not None and method != "fast":
        raise ValueError(f"tol={tol!r} is for method='fast' (the reference integrator takes rtol and atol)")
    if periods * Q > 5e7:
        raise ValueError(f"periods*samples_per_period={periods * Q} is too large, allowed up to 5e7 samples")
    info = {}
    if method == "fast":
        pX, pV, ext, status, fin, sX, sV, info = _fast(params, transient, periods, x0, v0, Q, S, tol)
        xmin, xmax, fkmin, fkmax = ext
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
                   x0: float = 0.0, v0: float = 0.0, *, steps_per_period: int | None = None,
                   tol: float | None = None) -> tuple:
    """One point simulated and classified, as ``python -m gearlib state`` runs it.

    ``simulate`` with ``method``, then ``analysis.classify`` of the response (``cli.state.state_report``; the
    scorecard's ``diagnosis.reproduce``). ``transient="auto"``: the periods the fast kernel's adaptive
    transient needs at this point (``engine.auto_transient``: until its Poincare sequence has converged, at
    most 500), then ``method`` with that transient (``Response.transient``; for the fast method the same bits
    as ``sweep(..., transient="auto")``).

    Parameters
    ----------
    params : Params
        The parameters.
    transient : int or "auto", default 500
        Mesh periods discarded.
    periods : int, default 200
        Mesh periods recorded.
    method : {"reference", "fast"}, default "fast"
        The integrator.
    x0, v0 : float, default 0.0
        The initial state.
    steps_per_period : int, optional
        RK4 steps per mesh period (default 256).
    tol : float, optional
        As in ``simulate`` (the adaptive transient runs at the chosen steps).

    Returns
    -------
    response : Response
        The motion.
    motion : analysis.Motion
        Its label.

    Raises
    ------
    ValueError
        For a bad argument.
    """
    transient = transient_arg(transient)
    S, tol = solver_steps(steps_per_period, tol)
    if transient == AUTO:
        if tol is not None:
            S = int(steps_for_tol([params], [x0], [v0], tol)["steps_per_period"][0])
        transient = int(auto_transient([params], [x0], [v0], steps_per_period=S)[0])
    r = simulate(params, transient, periods, method=method, x0=x0, v0=v0,
                 steps_per_period=None if tol is not None else S, tol=tol)
    return r, classify(r)
