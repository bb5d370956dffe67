"""``python -m gearlib orbit``: a periodic orbit by shooting (``gearlib.beyond.orbits.find_orbit``), its Poincare
points, Floquet multipliers and stability. Exit status 0 when Newton converged, 1 when it did not (the
result, with ``converged`` false and Newton's message, is printed all the same), 2 for bad arguments."""
from __future__ import annotations

import json

from .options import add_param_options, add_solver_options, json_number, params_from_args




def _orbit_report(orbit) -> dict:
    """The JSON of ``orbit --json`` (non-finite numbers as null).

    points [[X, V], ...], multipliers [[re, im], [re, im]], stable, residual, converged, message, period,
    impact, floquet_exponent, iterations.
    """
    return {"points": [[json_number(x), json_number(v)] for x, v in orbit.points],
            "multipliers": [[json_number(m.real), json_number(m.imag)] for m in orbit.multipliers],
            "stable": bool(orbit.stable), "residual": json_number(orbit.residual), "converged": bool(orbit.converged),
            "message": orbit.message, "period": int(orbit.period), "impact": orbit.impact,
            "floquet_exponent": json_number(orbit.floquet_exponent), "iterations": int(orbit.iterations)}


def _run(args) -> int:
    from ..beyond.orbits import find_orbit

    p = params_from_args(args)
    o = find_orbit(p, args.period, args.x0, args.v0, transient=args.transient, steps_per_period=args.steps)
    rep = _orbit_report(o)
    if args.json:
        print(json.dumps(rep))
    else:
        mult = ", ".join(f"{m.real:.6g}{m.imag:+.6g}j" for m in o.multipliers)
        print(f"P{o.period} orbit: {'converged' if o.converged else 'NOT converged'} ({o.message}), "
              f"residual {o.residual:.2e}, multipliers {mult}, {'stable' if o.stable else 'unstable'}, "
              f"{o.impact} impact")
        for x, v in o.points:
            print(f"  X = {x:.10g}, X' = {v:.10g}")
    return 0 if o.converged else 1


def register(subparsers) -> None:
    """Add the ``orbit`` subcommand's parser, its options and its run function (``func``).

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The subcommands of ``cli.build_parser``.
    """
    p = subparsers.add_parser("orbit", help="periodic orbit by shooting: Poincare points, Floquet multipliers",
                              description="Find a period-n orbit of the stroboscopic map by Newton's method "
                                          "(monodromy matrix from the variational equations), stable or not. "
                                          "Without --x0/--v0 the guess comes from simulation from rest.")
    add_param_options(p)
    p.add_argument("--period", type=int, required=True, help="orbit period in mesh periods (1..1024)")
    p.add_argument("--x0", type=float, help="initial guess X (default: from simulation when --v0 is not given "
                                             "either, else 0)")
    p.add_argument("--v0", type=float, help="initial guess dX/dtau (default: from simulation when --x0 is not "
                                             "given either, else 0)")
    add_solver_options(p, periods=None, auto=False)   # --transient: the simulation before the guess
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_run)
