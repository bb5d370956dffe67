"""``python -m gearlib state``: the motion state, impact state, largest Lyapunov exponent and dynamic factor at
one point, with the point in both forms (dimensionless and in engineering units).

Every parameter defaults to ``paper_params(--load)`` (Omega = 1 there, the paper's value for the damping
and backlash sections), so ``state --load light --b 0.1`` needs no other option; or, with ``--gear FILE``, to
the file's operating point (``state --gear examples/stage_31_62_m4.toml --rpm 3000 --json``)."""
from __future__ import annotations

import json
import sys

from ..engine.settings import METHODS, PERIODS, STEPS_PER_PERIOD, TRANSIENT
from .options import add_param_options, add_solver_options, json_number, params_from_args, steps_arg


def state_report(params, method="fast", transient=TRANSIENT, periods=PERIODS, x0=0.0, v0=0.0,
                 steps_per_period=STEPS_PER_PERIOD, tol=None) -> dict:
    """The classified state of one parameter point: what ``python -m gearlib state --json`` prints.

    Motion label ("P5", "chaos", "quasi-periodic", "diverged"), period, impact state, largest Lyapunov exponent,
    the dynamic load extremes and the transient run, from ``engine.simulate_state``. ``transient="auto"``: the
    periods the fast kernel's adaptive transient needs at this point (``engine.auto_transient``: until its
    Poincare sequence has converged, at most 500), then the chosen method with that transient (for the fast
    method the same bits as ``sweep(..., transient="auto")``).

    Parameters
    ----------
    params : Params
        The point.
    method : {"fast", "reference"}, default "fast"
        The integrator.
    transient : int or "auto", default 500
        Mesh periods discarded.
    periods : int, default 200
        Mesh periods recorded.
    x0, v0 : float, default 0.0
        The initial state.
    steps_per_period : int, default 256
        RK4 steps per mesh period of the fast method.
    tol : float, optional
        The fast method's steps per period chosen for that tolerance on the final-state error
        (``engine.accuracy``; instead of ``steps_per_period``).

    Returns
    -------
    dict
        ``motion``, ``period``, ``impact``, ``lle``, ``Fk_min``, ``Fk_max``, ``x_min``, ``x_max``, ``status``,
        ``message``, ``transient``, ``dimensionless`` (Omega, zeta, b, mu, Fm, Fa, phi, b_n), ``physical``
        (rpm, frequencies, torque, backlash, error, the static and the largest dynamic force, the dynamic
        factor) and with ``tol`` ``steps_per_period`` and ``error_estimate``; non-finite numbers as None.

    Raises
    ------
    ValueError
        For a bad argument (naming it, its value and the allowed range).
    """
    from ..engine.simulation import simulate_state

    from ..analysis import dynamic_factor, peak_load
    from ..model.equation import static_load

    r, m = simulate_state(params, transient, periods, method, x0, v0,
                          steps_per_period=None if tol is not None else steps_per_period, tol=tol)
    f = json_number
    F0 = static_load(params)
    kv = dynamic_factor(r.Fk_min, r.Fk_max, F0)
    return {"motion": m.label, "period": m.period, "impact": m.impact, "lle": f(m.lle),
            "Fk_min": f(r.Fk_min), "Fk_max": f(r.Fk_max), "x_min": f(r.x_min), "x_max": f(r.x_max),
            "status": r.status, "message": r.message, "transient": r.transient,
            "dimensionless": {k: getattr(params, k) for k in ("Omega", "zeta", "b", "mu", "Fm", "Fa", "phi", "b_n")},
            "physical": _physical_report(params, F0, kv, peak_load(r.Fk_min, r.Fk_max, params.Fm)),
            **({"steps_per_period": r.info["steps_per_period"], "error_estimate": f(r.info["error_estimate"])}
               if tol is not None else {})}


def _physical_report(params, static, kv, Fk_peak) -> dict:
    """The ``physical`` block of ``state --json``: the point and its forces in engineering units.

    rpm, mesh_frequency_Hz, natural_frequency_Hz, resonance_rpm (Omega = 1), torque_Nm, backlash_um (total),
    error_um, nominal_force_N (T/r_b1, the mean load Fm), static_force_N (the static tooth force
    ``model.static_load``), max_dynamic_force_N (the largest dynamic load in the direction of the load,
    ``Fk_peak``), dynamic_factor (``kv``); forces are Fm, F_0 and Fk times k_m b_n (non-finite values null).
    """
    ph = params.physical()
    unit = ph["k_m_N_per_m"] * params.b_n
    f = json_number
    return {"rpm": ph["pinion_rpm"], "mesh_frequency_Hz": ph["mesh_frequency_Hz"],
            "natural_frequency_Hz": ph["natural_frequency_Hz"], "resonance_rpm": ph["resonance_rpm"],
            "torque_Nm": ph["pinion_torque_Nm"], "backlash_um": ph["backlash_um"], "error_um": ph["error_um"],
            "nominal_force_N": ph["mean_force_N"], "static_force_N": f(static * unit),
            "max_dynamic_force_N": f(Fk_peak * unit), "dynamic_factor": f(kv)}


def _run(args) -> int:
    from ..runs.sweeps import short_record_message

    p = params_from_args(args)
    msg = short_record_message(args.periods, "the motion label of this state is")
    if msg:  # as sweep warns (one period labelled P1 with no warning)
        print(f"warning: --{msg}", file=sys.stderr)
    rep = state_report(p, args.method, args.transient, args.periods, args.x0, args.v0, **steps_arg(args))
    if args.json:
        print(json.dumps(rep))
    else:
        lle = "nan" if rep["lle"] is None else f"{rep['lle']:.4f}"
        print(f"{rep['motion']}, {rep['impact']} impact, lle = {lle}, Fk in [{rep['Fk_min']}, {rep['Fk_max']}]")
        ph = rep["physical"]
        kv = "nan" if ph["dynamic_factor"] is None else f"{ph['dynamic_factor']:.3f}"
        fmax = "nan" if ph["max_dynamic_force_N"] is None else f"{ph['max_dynamic_force_N']:.1f}"
        print(f"{ph['rpm']:.1f} rpm ({ph['rpm'] / ph['resonance_rpm']:.3f} of the resonance speed "
              f"{ph['resonance_rpm']:.0f} rpm), {ph['torque_Nm']:.4g} N m, backlash {ph['backlash_um']:.4g} um: "
              f"dynamic factor K_v = {kv} (largest force {fmax} N, static {ph['static_force_N']:.1f} N)")
    return 0


def register(subparsers) -> None:
    """Add the ``state`` subcommand's parser, its options and its run function (``func``).

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The subcommands of ``cli.build_parser``.
    """
    p = subparsers.add_parser("state", help="motion state, impact state and Lyapunov exponent at one point",
                              description="Simulate one point and classify it (period-n / chaos / "
                                          "quasi-periodic / diverged, impact state, largest Lyapunov exponent, "
                                          "dynamic factor). Parameters default to paper_params(--load), or to the "
                                          "operating point of --gear FILE; --rpm, --torque-Nm, --backlash-um, "
                                          "--error-um give Omega, Fm, b, Fa in engineering units.")
    add_param_options(p)
    p.add_argument("--method", choices=METHODS, default="fast", help="integrator (default fast)")
    add_solver_options(p, tol=True)
    p.add_argument("--x0", type=float, default=0.0, help="initial X (default 0)")
    p.add_argument("--v0", type=float, default=0.0, help="initial dX/dtau (default 0)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=_run)
