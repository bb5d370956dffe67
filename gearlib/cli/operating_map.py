"""``python -m gearlib operating-map``: the engineer's operating map of a gear pair (``beyond.operating``) over
pinion speed [rpm] x total backlash [um] (or x pinion torque [N m]) and its summary: for every row the rpm
intervals that run periodic P1, without double-sided impact, with a dynamic factor below ``--max-kv``, and the
worst cell.

    python -m gearlib operating-map --gear examples/stage_31_62_m4.toml --rpm 500:6000:60 \\
        --backlash-um 20:200:20 --torque-Nm 300 --json

A long run like ``map`` (docs/runs.md): ``--store`` keeps every finished chunk and the same command resumes,
``--scheduler`` runs the chunks on Dask workers, Ctrl-C keeps the finished cells, ``--out`` is checked before
anything is computed and written atomically; ``--png`` draws the map with its safe region outlined."""
from __future__ import annotations

import json

from ..beyond.settings import MAX_KV
from ..engine.settings import LLE_PERIODS, LLE_TRANSIENT
from . import CLIError
from .options import add_param_options, add_run_options, add_solver_options, params_from_args, run_long


def _value_or_range(text):
    """argparse type of --rpm, --backlash-um, --torque-Nm: one number "300" or a range "start:stop:num".

    A range gives num >= 2 values from start to stop, both included: float or (start, stop, num).
    """
    import argparse

    parts = text.split(":")
    try:
        if len(parts) == 1:
            return float(parts[0])
        if len(parts) == 3:
            start, stop, num = float(parts[0]), float(parts[1]), int(parts[2])
            if num >= 2 and start != stop:
                return start, stop, num
    except ValueError:
        pass
    raise argparse.ArgumentTypeError(f"{text!r}: one number (300) or start:stop:num with num >= 2 and start != stop "
                                     "(500:6000:60)")


def _values(spec):
    import numpy as np

    return np.linspace(*spec) if isinstance(spec, tuple) else spec


def _run(args) -> int:
    if isinstance(args.rpm, float):
        raise CLIError(f"--rpm={args.rpm!r} is one value, allowed: a range start:stop:num (the speed axis)")
    ranges = [n for n in ("backlash_um", "torque_Nm") if isinstance(getattr(args, n), tuple)]
    if len(ranges) != 1:
        raise CLIError("give one of --backlash-um, --torque-Nm as a range start:stop:num (the second axis) and the "
                       f"other as one value (or leave it to the gear file); got {len(ranges)} ranges")
    if not (0 < args.max_kv < float("inf")):   # also NaN: no cell would be safe
        raise CLIError(f"--max-kv={args.max_kv!r} is out of range, allowed: a finite number > 0")
    import argparse

    axis = {ranges[0]: _values(getattr(args, ranges[0]))}
    point = argparse.Namespace(**vars(args))   # the base point: the axes left out, the fixed value kept
    point.rpm = None
    setattr(point, ranges[0], None)
    p = params_from_args(point)   # the gear file or the paper's pair, with --error-um, --zeta, ... applied
    from ..beyond import operating

    def compute():
        return operating.operating_map(_values(args.rpm), params=p, transient=args.transient, periods=args.periods,
                                       lle_transient=args.lle_transient, lle_periods=args.lle_periods,
                                       tol=args.tol, store=args.store, scheduler=args.scheduler, chunk=args.chunk,
                                       progress=not args.quiet, **axis)

    def report(ds):
        rep = operating.operating_report(ds, args.max_kv)
        if args.png:
            from .. import plots

            fig = plots.operating_map_plot(ds, max_kv=args.max_kv,
                                           title=f"{args.gear or 'paper Table 1 pair'}")
            plots.save(fig, args.png, formats=("png",))
        if args.json:
            rep.update(out=args.out, png=args.png, gear=args.gear)
            print(json.dumps(rep))
            return 0
        y = rep["y"]
        fixed_name = "torque_Nm" if y == "backlash_um" else "backlash_um"
        unit = {"backlash_um": "um", "torque_Nm": "N m"}
        print(f"{args.gear or 'paper Table 1 pair'}: {rep['cells']} cells, {fixed_name.split('_')[0]} "
              f"{rep[fixed_name]:.4g} {unit[fixed_name]}; resonance (Omega = 1) at {rep['resonance_rpm']:.0f} rpm"
              f"{', written to ' + args.out if args.out else ''}")
        print(f"safe (P1, no double-sided impact, K_v < {args.max_kv:g}): rpm intervals per {y.split('_')[0]}")
        for row in rep["safe"]:
            spans = ", ".join(f"{lo:.0f}-{hi:.0f}" if lo != hi else f"{lo:.0f}" for lo, hi in row["rpm"]) or "none"
            print(f"  {row[y]:10.4g} {unit[y]:4s}  {spans}")
        w = rep["worst"]
        if w is not None:
            print(f"worst cell: {w['rpm']:.0f} rpm, {w[y]:.4g} {unit[y]}: {w['motion']}, {w['impact']} impact, "
                  f"K_v = {w['dynamic_factor']:.3f} (largest force {w['max_dynamic_force_N']:.0f} N)")
        if rep["diverged"]:
            print(f"{rep['diverged']} cells diverged")
        return 0

    return run_long(args, compute, report)


def register(subparsers) -> None:
    """Add the ``operating-map`` subcommand's parser, its options and its run function (``func``).

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The subcommands of ``cli.build_parser``.
    """
    p = subparsers.add_parser(
        "operating-map", help="operating map in engineering units (rpm x backlash or torque) with its safe windows",
        description="Motion, Lyapunov exponent, impact state and dynamic factor of every cell of pinion speed x "
                    "total backlash (or x pinion torque) of a gear pair (--gear FILE, default the paper's Table 1 "
                    "pair), each cell as `state` computes it; then for every row the rpm intervals that are periodic "
                    "P1 without double-sided impact and with a dynamic factor below --max-kv, and the worst cell.")
    add_param_options(p, skip=("Omega", "b", "Fm"), physical=("error_um",))
    p.add_argument("--rpm", type=_value_or_range, required=True, metavar="START:STOP:NUM",
                   help="pinion speeds [rpm], num values from start to stop")
    p.add_argument("--backlash-um", dest="backlash_um", type=_value_or_range, metavar="X|START:STOP:NUM",
                   help="total backlash [um]: a range (the second axis) or one value (default: the gear file's)")
    p.add_argument("--torque-Nm", dest="torque_Nm", type=_value_or_range, metavar="X|START:STOP:NUM",
                   help="pinion torque [N m]: a range (the second axis) or one value (default: the gear file's)")
    p.add_argument("--max-kv", type=float, default=MAX_KV,
                   help=f"a safe cell's dynamic factor is below this (default {MAX_KV})")
    add_solver_options(p, steps=None, tol=True)
    p.add_argument("--lle-transient", type=int, default=LLE_TRANSIENT,
                   help=f"Lyapunov transient periods of non-periodic cells (default {LLE_TRANSIENT}, as state)")
    p.add_argument("--lle-periods", type=int, default=LLE_PERIODS,
                   help=f"Lyapunov averaging periods of non-periodic cells (default {LLE_PERIODS}, as state)")
    add_run_options(p, "operating map")
    p.add_argument("--png", metavar="PATH", help="also draw the map (safe region outlined) to this PNG file")
    p.add_argument("--json", action="store_true", help='print one JSON object {"safe": [...], "worst": {...}, ...}')
    p.set_defaults(func=_run)
