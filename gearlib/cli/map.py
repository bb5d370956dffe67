"""``python -m gearlib map``: motion class, largest Lyapunov exponent and impact state over two parameters
(``gearlib.beyond.maps.motion_map``), optionally written to netCDF.

A long run like ``sweep`` (``docs/runs.md``): ``--store PATH`` keeps every finished chunk of cells and the
same command resumes; ``--scheduler`` runs the chunks on Dask workers; Ctrl-C keeps the finished cells and
exits 130; ``--out`` is checked before anything is computed and written atomically."""
from __future__ import annotations

import json

import numpy as np

from ..engine.settings import LLE_PERIODS, LLE_TRANSIENT, POINT_FIELDS
from .options import (add_param_options, add_run_options, add_solver_options, json_number, params_from_args,
                      refuse_fixed, run_long)


def _map_report(ds) -> dict:
    """The JSON of ``map --json``: axes, motion, lle, impact and dynamic factor (x by y lists), counts.

    {"x", "y", "x_values", "y_values", "motion", "lle", "impact", "dynamic_factor", "counts"}; non-finite
    exponents and factors as null.
    """
    x, y = ds.attrs["x"], ds.attrs["y"]
    finite = lambda a: [[json_number(v) for v in row] for row in a.values.tolist()]  # noqa: E731
    return {"x": x, "y": y, "x_values": ds[x].values.tolist(), "y_values": ds[y].values.tolist(),
            "motion": ds.motion.values.tolist(), "lle": finite(ds.lle), "impact": ds.impact.values.tolist(),
            "dynamic_factor": finite(ds.dynamic_factor),
            "counts": {str(k): int(c) for k, c in zip(*np.unique(ds.motion.values, return_counts=True))}}


def _run(args) -> int:
    from ..beyond.maps import axis, motion_map

    refuse_fixed(args, axis(args.x, "--x")[0], axis(args.y, "--y")[0])
    p = params_from_args(args)

    def compute():
        return motion_map(p, args.x, args.y, transient=args.transient, periods=args.periods,
                          lle_transient=args.lle_transient, lle_periods=args.lle_periods, tol=args.tol, store=args.store,
                          scheduler=args.scheduler, chunk=args.chunk, progress=not args.quiet)

    def report(ds):
        if args.json:
            print(json.dumps(_map_report(ds)))
            return 0
        labels, counts = np.unique(ds.motion.values, return_counts=True)
        order = np.argsort(-counts, kind="stable")
        where = f", written to {args.out}" if args.out else ""
        print(f"{ds.attrs['x']} x {ds.attrs['y']}: {ds.motion.size} cells{where}")
        print("  " + ", ".join(f"{labels[i]} {counts[i]}" for i in order))
        return 0

    return run_long(args, compute, report)


def register(subparsers) -> None:
    """Add the ``map`` subcommand's parser, its options and its run function (``func``).

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The subcommands of ``cli.build_parser``.
    """
    p = subparsers.add_parser("map", help="2-D map of motion class, Lyapunov exponent and impact state",
                              description="Classify every cell of a grid over two parameters (each "
                                          "name:start:stop:num) from rest, as `state` does.")
    add_param_options(p)
    p.add_argument("--x", required=True, help=f"first axis name:start:stop:num, name in {', '.join(POINT_FIELDS)}")
    p.add_argument("--y", required=True, help="second axis name:start:stop:num")
    add_solver_options(p, steps=None, tol=True)
    p.add_argument("--lle-transient", type=int, default=LLE_TRANSIENT,
                   help=f"Lyapunov transient periods of non-periodic cells (default {LLE_TRANSIENT}, as state)")
    p.add_argument("--lle-periods", type=int, default=LLE_PERIODS,
                   help=f"Lyapunov averaging periods of non-periodic cells (default {LLE_PERIODS}, as state)")
    add_run_options(p, "map")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_run)
