"""``python -m gearlib sweep``: a one-parameter sweep (bifurcation data) written to netCDF.

A long run (``docs/runs.md``): ``--store PATH`` keeps every finished chunk and the same command resumes;
``--scheduler ADDRESS`` runs the chunks on Dask workers; Ctrl-C stops within ~1 s, keeps the finished work
and exits 130 with one line saying how to resume. The output path is checked before anything is computed.
The progress bar goes to stderr; stdout carries only the JSON summary. ``--param rpm`` (or torque_Nm,
backlash_um, error_um) sweeps in engineering units: the values are converted to Omega (Fm, b, Fa) with the
gear's k_m, m_e and b_n (``model.physical_fields``) and the Dataset carries both coordinates."""
from __future__ import annotations

import json
import sys
import warnings

from ..engine.settings import START_MODES
from ..runs.settings import KEEP_MODES, SWEEPABLE
from . import CLIError
from .options import (PHYSICAL_OPTIONS, add_param_options, add_run_options, add_solver_options, params_from_args,
                      refuse_fixed, run_long, steps_arg)


def _impact_counts(da) -> dict:
    """{impact state: count} of a (possibly lazy) impact DataArray, one block at a time."""
    import numpy as np

    counts = {}
    data = da.data
    blocks = [data] if isinstance(data, np.ndarray) else \
        (data.blocks[i].compute() for i in np.ndindex(*data.numblocks))
    for blk in blocks:
        vals, cnt = np.unique(np.asarray(blk), return_counts=True)
        for v, c in zip(vals, cnt):
            counts[str(v)] = counts.get(str(v), 0) + int(c)
    return dict(sorted(counts.items()))


def _run(args) -> int:
    if args.num < 1:
        raise CLIError(f"--num={args.num} is out of range, allowed: an integer >= 1")
    if args.start == args.stop and args.num > 1:  # as map refuses: --num copies of one point
        raise CLIError(f"--start = --stop = {args.start} with --num {args.num}, allowed: a range with --start != "
                       f"--stop (or --num 1)")
    refuse_fixed(args, args.param)
    import numpy as np

    from ..model.params import physical_fields
    from ..runs.sweeps import ShortRecordWarning, short_record_message, sweep

    p = params_from_args(args)
    values = np.linspace(args.start, args.stop, args.num)
    name, physical = args.param, None
    if name in PHYSICAL_OPTIONS:  # a sweep in engineering units: the values of its field, both coordinates kept
        physical, name = values, PHYSICAL_OPTIONS[name]
        values = physical_fields(p.gear, p.b_n, **{args.param: physical})[name]
    msg = short_record_message(args.periods)

    def compute():  # (after run_long's checks of the paths and the scheduler)
        if msg:
            print(f"warning: --{msg}", file=sys.stderr)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ShortRecordWarning)  # printed above, once, as one line
            ds = sweep(p, name, values, transient=args.transient, periods=args.periods,
                       **steps_arg(args), start=args.init, keep=args.keep, lle=args.lle,
                       progress=not args.quiet, store=args.store, scheduler=args.scheduler,
                       chunk=args.chunk)
        if physical is not None:
            ds = ds.assign_coords({args.param: (name, physical)})
            ds.attrs["physical_name"] = args.param
        return ds

    def report(ds):
        summary = {"param": args.param, "num": int(args.num), "elapsed_s": ds.attrs["elapsed_s"],
                   "diverged": int((ds.status != 0).sum()), "impact_counts": _impact_counts(ds.impact),
                   "out": args.out, "store": args.store}
        print(json.dumps(summary))
        return 0

    return run_long(args, compute, report)


def register(subparsers) -> None:
    """Add the ``sweep`` subcommand's parser, its options and its run function (``func``).

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The subcommands of ``cli.build_parser``.
    """
    p = subparsers.add_parser("sweep", help="one-parameter sweep (bifurcation data) to netCDF",
                              description="Sweep one parameter with the fast kernel and write the xarray "
                                          "Dataset (Poincare points, extremes, impact, status) to netCDF. "
                                          "The other parameters default to paper_params(--load). Long runs: "
                                          "--store keeps finished chunks (run again to resume), Ctrl-C keeps "
                                          "the finished work, --scheduler spreads chunks over Dask workers.")
    add_param_options(p)
    p.add_argument("--param", required=True, help=f"parameter to sweep ({', '.join(SWEEPABLE)}), or one in "
                   f"engineering units ({', '.join(PHYSICAL_OPTIONS)}: the values are converted to its field)")
    p.add_argument("--start", type=float, required=True, help="first value")
    p.add_argument("--stop", type=float, required=True, help="last value")
    p.add_argument("--num", type=int, default=1000, help="number of values (default 1000)")
    add_solver_options(p, tol=True)
    p.add_argument("--record", type=int, help="renamed: use --periods")
    p.add_argument("--init", choices=START_MODES, default="zero", help="initial state of each point (default zero)")
    p.add_argument("--keep", choices=KEEP_MODES, default="poincare", help="what to keep (default poincare)")
    p.add_argument("--lle", action="store_true", help="also compute the largest Lyapunov exponent per point")
    p.add_argument("--json", action="store_true",
                   help="print the summary as one JSON object on stdout (what sweep always prints; accepted "
                        "like the other subcommands' --json)")
    add_run_options(p, "sweep")
    p.set_defaults(func=_checked)


def _checked(args) -> int:
    if args.record is not None:
        raise CLIError("--record was renamed, use --periods")
    return _run(args)
