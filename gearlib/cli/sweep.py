"""``python -m gearlib sweep``: a one-parameter sweep (bifurcation data) written to netCDF."""
from __future__ import annotations

import json

import numpy as np

from ..engine import PERIODS, START_MODES, STEPS_PER_PERIOD, TRANSIENT
from ..sweeps import KEEP_MODES, SWEEPABLE, sweep
from . import CLIError
from .options import add_param_options, params_from_args
from .state import transient_option

ORDER = 30


def _run(args) -> int:
    if args.num < 1:
        raise CLIError(f"--num={args.num} is out of range, allowed: an integer >= 1")
    p = params_from_args(args)
    values = np.linspace(args.start, args.stop, args.num)
    ds = sweep(p, args.param, values, transient=args.transient, periods=args.periods,
               steps_per_period=args.steps, start=args.init, keep=args.keep, lle=args.lle,
               progress=False if args.quiet else None)
    if args.out:
        ds.to_netcdf(args.out)
    counts = {k: int((ds.impact.values == k).sum()) for k in np.unique(ds.impact.values)}
    summary = {"param": args.param, "num": int(args.num), "elapsed_s": ds.attrs["elapsed_s"],
               "diverged": int((ds.status.values != 0).sum()), "impact_counts": counts, "out": args.out}
    print(json.dumps(summary))
    return 0


def register(subparsers) -> None:
    """Register ``sweep``."""
    p = subparsers.add_parser("sweep", help="one-parameter sweep (bifurcation data) to netCDF",
                              description="Sweep one parameter with the fast kernel and write the xarray "
                                          "Dataset (Poincare points, extremes, impact, status) to netCDF. "
                                          "The other parameters default to paper_params(--load).")
    add_param_options(p)
    p.add_argument("--param", required=True, help=f"parameter to sweep ({', '.join(SWEEPABLE)})")
    p.add_argument("--start", type=float, required=True, help="first value")
    p.add_argument("--stop", type=float, required=True, help="last value")
    p.add_argument("--num", type=int, default=1000, help="number of values (default 1000)")
    p.add_argument("--transient", type=transient_option, default=TRANSIENT,
                   help=f"transient mesh periods, or 'auto': each point until its Poincare points have converged "
                        f"to a periodic orbit, at most {TRANSIENT} (default {TRANSIENT})")
    p.add_argument("--periods", type=int, default=PERIODS, help=f"recorded mesh periods (default {PERIODS})")
    p.add_argument("--record", type=int, help="renamed: use --periods")
    p.add_argument("--steps", type=int, default=STEPS_PER_PERIOD,
                   help=f"RK4 steps per mesh period (default {STEPS_PER_PERIOD})")
    p.add_argument("--init", choices=START_MODES, default="zero", help="initial state of each point (default zero)")
    p.add_argument("--keep", choices=KEEP_MODES, default="poincare", help="what to keep (default poincare)")
    p.add_argument("--lle", action="store_true", help="also compute the largest Lyapunov exponent per point")
    p.add_argument("--out", help="netCDF output file")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_checked)


def _checked(args) -> int:
    if args.record is not None:
        raise CLIError("--record was renamed, use --periods")
    return _run(args)
