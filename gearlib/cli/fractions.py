"""``python -m gearlib fractions``: the basin fractions of the attractors along a parameter
(``gearlib.beyond.basins.fractions``), optionally written to netCDF. A long run like ``sweep`` (``--store``,
``--scheduler``, Ctrl-C, ``--out`` checked first and written atomically; docs/runs.md)."""
from __future__ import annotations

import json

from ..beyond.settings import BASIN_PERIODS, BASIN_TRANSIENT, FRACTION_FIELDS, FRACTION_SAMPLES
from .._validate import integer
from .options import add_param_options, add_run_options, add_solver_options, params_from_args, run_long


def _run(args) -> int:
    import numpy as np

    from ..beyond.basins import fractions
    from ..beyond.fractions import fraction_report

    p = params_from_args(args)
    values = np.linspace(args.start, args.stop, integer("--num", args.num, 1, 10**6))

    def compute():
        return fractions(p, args.param, values, samples=args.samples, box=(args.x_range, args.v_range),
                         seed=args.seed, transient=args.transient, periods=args.periods, tol=args.tol,
                         store=args.store,
                         scheduler=args.scheduler, chunk=args.chunk, progress=not args.quiet)

    def report(ds):
        rep = fraction_report(ds)
        if args.json:
            print(json.dumps(rep))
            return 0
        name = rep["param"]
        where = f", written to {args.out}" if args.out else ""
        print(f"basin fractions of {rep['samples']} starts along {name} ({len(rep['values'])} values{where})")
        for v in rep["values"]:
            parts = [f"{a['label']} #{a['id']} {100 * a['fraction']:.1f} +- {100 * a['stderr']:.1f} %"
                     for a in sorted(v["attractors"], key=lambda a: -a["fraction"])]
            print(f"  {name} = {v[name]:.6g}: " + ", ".join(parts))
        for e in rep["events"]:
            print(f"  {e['kind']} of attractor #{e['id']} at {name} = {e[name]:.6g}")
        return 0

    return run_long(args, compute, report)


def register(subparsers) -> None:
    """Add the ``fractions`` subcommand's parser, its options and its run function (``func``).

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The subcommands of ``cli.build_parser``.
    """
    p = subparsers.add_parser("fractions", help="basin fractions of the attractors along a parameter",
                              description="At every value of --param, map the same --samples random initial "
                                          "states to their attractors (early stopping) and give each "
                                          "attractor's fraction with its standard error; attractors keep one "
                                          "id along the values.")
    add_param_options(p)
    p.add_argument("--param", default="Omega", choices=FRACTION_FIELDS,
                   help="the parameter swept (default Omega)")
    p.add_argument("--start", type=float, required=True, help="first value")
    p.add_argument("--stop", type=float, required=True, help="last value")
    p.add_argument("--num", type=int, default=31, help="number of values (default 31)")
    p.add_argument("--samples", type=int, default=FRACTION_SAMPLES,
                   help=f"random initial states per value, the same at every value (default {FRACTION_SAMPLES})")
    p.add_argument("--seed", type=int, default=0, help="seed of the initial states (default 0)")
    p.add_argument("--x-range", type=float, nargs=2, default=(-3.0, 3.0), metavar=("LO", "HI"),
                   help="initial X range (default -3 3)")
    p.add_argument("--v-range", type=float, nargs=2, default=(-3.0, 3.0), metavar=("LO", "HI"),
                   help="initial dX/dtau range (default -3 3)")
    add_solver_options(p, transient=BASIN_TRANSIENT, periods=BASIN_PERIODS, steps=None, auto=False, tol=True)
    add_run_options(p, "fractions")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_run)
