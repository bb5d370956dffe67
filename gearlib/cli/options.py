"""Options shared by the subcommands: the gear file, the load case, the model parameters (dimensionless or in
engineering units) and the model readings; the options of long runs (``--out``, ``--force``, ``--store``,
``--scheduler``, ``--chunk``, ``--quiet``) and ``run_long``, the frame every long-running subcommand runs in.

Every parameter option defaults to ``paper_params(--load)`` (the value is filled in after parsing, so
``--load heavy`` changes the defaults of Fm and Fa), or with ``--gear FILE`` to the file's operating point
(``model.load_gear``); ``--help`` shows those defaults and the allowed ranges (``model.FLOAT_FIELDS``, the one
table of ranges). ``--rpm``, ``--torque-Nm``, ``--backlash-um``, ``--error-um`` give Omega, Fm, b, Fa in
engineering units (``model.physical_fields``); giving both forms of one quantity is an error.
"""
from __future__ import annotations

import argparse
import math
import os
import sys

from ..model.params import DAMPING_MODELS, FLOAT_FIELDS, PAPER_LOADS, PHYSICAL_FIELDS, paper_params, physical_fields
from ..model.friction import FRICTION_MODELS
from ..model.stiffness import STIFFNESS_MODELS
from ..analysis import MAX_PERIOD
from ..engine.settings import AUTO, PERIODS, STEPS_PER_PERIOD, TOL_RANGE, TRANSIENT, transient_arg
from .._validate import interval
from . import CLIError

#: Parameter options and their meaning (the fields of ``Params`` a user sets from the command line).
PARAM_HELP = {
    "Omega": "mesh frequency ratio omega/omega_n",
    "zeta": "damping ratio",
    "b": "half backlash (dimensionless, b_c/b_n)",
    "mu": "friction coefficient",
    "Fm": "mean load (dimensionless)",
    "Fa": "transmission error amplitude (dimensionless)",
    "phi": "excitation phase [rad]",
}
#: Model-reading options and their choices.
MODEL_OPTIONS = {"stiffness": STIFFNESS_MODELS, "friction": FRICTION_MODELS, "damping": DAMPING_MODELS}
#: The engineering-unit options (``model.PHYSICAL_FIELDS``): dest -> the field it sets.
PHYSICAL_OPTIONS = {name: field for name, (field, _what, _unit) in PHYSICAL_FIELDS.items()}



def json_number(v):
    """A number for ``--json``: a float, or None for a missing or non-finite one (JSON has no NaN).

    Parameters
    ----------
    v : float or None
        The number.

    Returns
    -------
    float or None
        ``float(v)``, or None.
    """
    return None if v is None or not math.isfinite(v) else float(v)

def _option_name(name) -> str:
    """The command-line option of a parameter or physical name: "--torque-Nm" for torque_Nm, "--Omega"."""
    return "--" + name.replace("_", "-")


class _Given(argparse.Action):
    """store, and record that the option was given (``<dest>_given``), for options with a default."""

    def __call__(self, parser, namespace, values, option_string=None):
        setattr(namespace, self.dest, values)
        setattr(namespace, f"{self.dest}_given", True)


def _default_text(name):
    vals = {load: getattr(paper_params(load), name) for load in PAPER_LOADS}
    if len(set(vals.values())) == 1:
        return f"{next(iter(vals.values()))!r}"
    return ", ".join(f"{v!r} {load}" for load, v in vals.items())


def _add_load_option(p):
    p.add_argument("--load", choices=tuple(PAPER_LOADS), default="light", action=_Given,
                   help="paper load case: its parameters are the defaults of the options below (default light)")


def _add_gear_option(p):
    p.add_argument("--gear", metavar="FILE",
                   help="gear file (TOML; examples/*.toml): the pair and its operating point, the defaults of the "
                        "options below instead of the paper's Table 1 pair at paper_params(--load)")


def add_param_options(p, skip=(), engineering=True, physical=tuple(PHYSICAL_OPTIONS)):
    """Add the parameter options: --gear, --load, one per ``PARAM_HELP`` field, the engineering units, the readings.

    --gear (with ``engineering``), --load, one option per ``PARAM_HELP`` field (except ``skip``), the
    ``physical`` engineering-unit options (with ``engineering``) and the model readings (``MODEL_OPTIONS``);
    each help shows the default (``paper_params(--load)``) and the allowed range (``model.FLOAT_FIELDS``).

    Parameters
    ----------
    p : argparse.ArgumentParser
        The subcommand's parser.
    skip : tuple of str, default ()
        ``PARAM_HELP`` fields that get no option.
    engineering : bool, default True
        Whether --gear and the engineering-unit options are added.
    physical : tuple of str, default tuple(PHYSICAL_OPTIONS)
        The engineering-unit options added.
    """
    if engineering:
        _add_gear_option(p)
    _add_load_option(p)
    for name, text in PARAM_HELP.items():
        if name in skip:
            continue
        lo, hi, lo_open = FLOAT_FIELDS[name]
        p.add_argument(f"--{name}", type=float, metavar="X",
                       help=f"{text}; range {interval(lo, hi, lo_open)} (default: paper_params(load): "
                            f"{_default_text(name)})")
    for name in physical if engineering else ():
        field, what, unit = PHYSICAL_FIELDS[name]
        p.add_argument(_option_name(name), dest=name, type=float, metavar="X",
                       help=f"{what} [{unit}], instead of --{field} (converted with the gear's k_m, m_e and "
                            f"b_n: model.physical_fields)")
    for name, allowed in MODEL_OPTIONS.items():
        p.add_argument(f"--{name}", choices=allowed, metavar="NAME",
                       help=f"{name} model, one of {', '.join(allowed)} (default: {_default_text(name)})")


def changed_fields(args) -> dict:
    """The Params fields given on the command line.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.

    Returns
    -------
    dict
        {field: value} of the parameter and model-reading options given (None = not given).
    """
    names = tuple(PARAM_HELP) + tuple(MODEL_OPTIONS)
    return {k: getattr(args, k) for k in names if getattr(args, k, None) is not None}


def _physical_changes(args) -> dict:
    """The engineering-unit options given on the command line ({name: value}).

    A name whose field is also given is refused (CLIError).
    """

    given = {k: getattr(args, k) for k in PHYSICAL_OPTIONS if getattr(args, k, None) is not None}
    for name in given:
        field = PHYSICAL_OPTIONS[name]
        if getattr(args, field, None) is not None:
            raise CLIError(f"{_option_name(name)} and --{field} give the same quantity "
                           f"({PHYSICAL_FIELDS[name][1]}): give one of them")
    return given


def _base_params(args):
    """The point the options change: the operating point of ``--gear FILE``, else ``paper_params(--load)``.

    ``model.load_gear``; ``--gear`` with an explicit ``--load`` is refused (CLIError).
    """

    if getattr(args, "gear", None):
        if getattr(args, "load_given", False):
            raise CLIError(f"--load picks a paper load case and --gear {args.gear} gives its own operating point: "
                           "give one of them")
        from ..model.gearfile import load_gear

        return load_gear(args.gear)[1]
    return paper_params(args.load)


def params_from_args(args):
    """The Params of the command line: the base point with every given option applied, validated.

    ``_base_params(args)`` (the operating point of ``--gear FILE``, else ``paper_params(--load)``) with the
    dimensionless options, and the engineering-unit ones converted with the gear and b_n of that point
    (``model.physical_fields``).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.

    Returns
    -------
    Params
        The point.

    Raises
    ------
    ValueError
        Naming the field or the physical name of a value out of range.
    CLIError
        Both forms of one quantity given, or --gear with an explicit --load.
    """
    physical = _physical_changes(args)
    base = _base_params(args)
    return base.replace(**changed_fields(args), **physical_fields(base.gear, base.b_n, **physical))


# ----------------------------------------------------------------------------- long runs
def add_run_options(p, what="results"):
    """Add --out, --force, --store, --scheduler, --chunk and --quiet (the options ``run_long`` reads).

    Parameters
    ----------
    p : argparse.ArgumentParser
        The subcommand's parser.
    what : str, default "results"
        What --out holds, as its help says it.
    """
    p.add_argument("--out", metavar="PATH", help=f"netCDF file for the {what} (written to a temporary file "
                   "beside it and renamed into place when complete)")
    p.add_argument("--force", action="store_true", help="overwrite an existing complete --out")
    p.add_argument("--store", metavar="PATH",
                   help="checkpoint store (a zarr directory): every finished chunk is kept there, and the "
                        "same command run again resumes, computing only the missing chunks")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="Dask scheduler address (tcp://host:8786): run the chunks on its workers (default: "
                        "this machine, all cores)")
    p.add_argument("--chunk", type=int, metavar="N",
                   help="points per chunk (default: sized for about 0.5 s a chunk; an existing --store keeps the "
                        "chunk size it was made with)")
    p.add_argument("--quiet", action="store_true", help="no progress bar (the bar goes to stderr, one step per chunk)")


def _exit_code(code):
    """Flush and, when an abandoned chunk still runs in the kernel thread, leave at once (os._exit)."""
    from ..runs import executor

    sys.stdout.flush()
    sys.stderr.flush()
    if code != 0 and executor.kernel_busy():
        os._exit(code)
    return code


def run_long(args, compute, report) -> int:
    """The frame of a long run of the CLI: checks first, then compute, write --out atomically and report.

    Check --out (missing directory, a directory, no permission, an existing complete file without --force)
    and the --store path before computing, hold the lock of --out for the whole run, ``ds = compute()``, write
    --out atomically, ``report(ds)``. On SIGINT / SIGTERM (``executor.Interrupted``): with --store the finished
    chunks are in the store; without, the finished points are written to --out with ``complete = 0``; one line
    says how to resume, exit code 128 + signal (130 for Ctrl-C). A second Ctrl-C stops at once (exit 130).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options (those of ``add_run_options``).
    compute : callable
        ``compute() -> xarray.Dataset``: the run.
    report : callable
        ``report(ds) -> int``: prints the summary, returns the exit code.

    Returns
    -------
    int
        The exit code: ``report``'s, 128 + signal when interrupted, 1 when a chunk failed on the cluster.

    Raises
    ------
    CLIError
        For --out and --store on one path.
    """
    from ..runs import executor, files, store

    if getattr(args, "chunk", None) is not None and args.chunk < 1:
        raise CLIError(f"--chunk={args.chunk} is out of range, allowed: an integer >= 1")
    out = files.check_directory(args.out, "--out") if args.out is not None else None  # --out '': refused
    if args.store is not None:
        st = files.check_directory(args.store, "--store") if isinstance(args.store, str) else None
        if out is not None and st == out:
            raise CLIError(f"--out {args.out} and --store {args.store} are one path; --out is a netCDF file, "
                           f"--store a directory: use two paths")
        store.check_path(args.store, "--store")
    if args.scheduler is not None:
        executor.check_address(args.scheduler)  # a bad address at once, before anything is computed
    lock = files.lock(out, "--out").acquire() if out else None
    code = None
    try:
        if out:
            files.check_output(out, force=args.force)
            files.import_netcdf_writer()
        try:
            ds = compute()
        except executor.Interrupted as exc:
            code = 128 + exc.signum
            r = exc.result
            if args.store:
                msg = f"{exc}; they are in the store {args.store}: run the same command again to resume"
            elif out and r is not None and r.points_done > 0 and exc.dataset is not None:
                try:
                    files.write_netcdf(exc.dataset, out)
                    msg = (f"{exc}; they are written to {args.out} (complete = 0); add --store PATH to make "
                           f"the run resumable")
                except KeyboardInterrupt:
                    msg = f"{exc}; interrupted again while writing {args.out}, which was left as it was"
            else:
                msg = f"{exc}; nothing written{'' if out else ' (no --out)'}; add --store PATH to make the " \
                      f"run resumable"
            print(msg, file=sys.stderr)
            return code
        except KeyboardInterrupt:
            code = 130
            print("interrupted", file=sys.stderr)
            return code
        except executor.ChunkFailed as exc:
            code = 1
            kept = f"; the finished chunks are in the store {args.store}" if args.store else ""
            print(f"error: {' '.join(str(exc).split())}{kept}", file=sys.stderr)
            return code
        if out:
            try:
                files.write_netcdf(ds, out)
            except KeyboardInterrupt as exc:
                code = 130
                what = (f"interrupted after writing {args.out}, which is complete" if getattr(exc, "written", False)
                        else f"interrupted while writing {args.out}, which was left as it was")
                again = "; the store keeps every chunk: run the same command again" if args.store else ""
                print(f"{what}{again}", file=sys.stderr)
                return code
        code = report(ds)
        return code
    finally:
        if lock is not None:
            lock.release()
        if code:
            _exit_code(code)


def _transient_option(text):
    """argparse type of ``--transient``: an integer >= 0 or "auto"."""
    try:
        return transient_arg(text if text == AUTO else int(text))
    except ValueError as e:
        raise argparse.ArgumentTypeError(f"{text!r}: an integer >= 0 or {AUTO!r}") from e


def add_solver_options(p, *, transient=TRANSIENT, periods=PERIODS, steps=STEPS_PER_PERIOD, auto=True, tol=False):
    """Add --transient, --periods, --steps and optionally --tol, each with its default in the help.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The subcommand's parser.
    transient : int, default 500
        The default of ``--transient`` (mesh periods discarded).
    periods : int or None, default 200
        The default of ``--periods`` (recorded; None: no such option).
    steps : int or None, default 256
        The default of ``--steps`` (RK4 steps per mesh period; None: no such option).
    auto : bool, default True
        Whether ``--transient`` also takes 'auto': each point until its Poincare points have converged to a
        periodic orbit, at most ``transient``.
    tol : bool, default False
        Whether ``--tol`` is added: a tolerance on the final-state error instead of --steps (giving both is an
        error, exit 2; ``steps_arg`` gives what the API takes).
    """
    if auto:
        p.add_argument("--transient", type=_transient_option, default=transient,
                       help=f"transient mesh periods, or 'auto': each point until its Poincare points have "
                            f"converged to a periodic orbit, at most {TRANSIENT} (default {transient})")
    else:
        p.add_argument("--transient", type=int, default=transient,
                       help=f"transient mesh periods (default {transient})")
    if periods is not None:
        p.add_argument("--periods", type=int, default=periods,
                       help=f"recorded mesh periods (default {periods}; below {2 * MAX_PERIOD} = 2 x the longest "
                            "period the classifier looks for, labels are unreliable)")
    if tol and steps not in (None, STEPS_PER_PERIOD):
        raise ValueError(f"steps={steps}: beside --tol the default of --steps is the library's, {STEPS_PER_PERIOD}")
    g = p.add_mutually_exclusive_group() if tol else p
    if steps is not None:
        # beside --tol the default is None (the library's default, STEPS_PER_PERIOD): argparse lets two exclusive
        # options through when one's value is its default object (`--steps 256 --tol 1e-6`: int('256') is 256)
        g.add_argument("--steps", type=int, default=None if tol else steps,
                       help=f"RK4 steps per mesh period, at least (more at small Omega; default {steps})")
    if tol:
        lo, hi = TOL_RANGE
        g.add_argument("--tol", type=float, metavar="TOL",
                       help=f"tolerance on the final-state error relative to the orbit's size, in [{lo:g}, {hi:g}], "
                            f"instead of --steps: each point's steps per period chosen from an error estimate")


def steps_arg(args) -> dict:
    """The API's arguments of the parsed --steps / --tol.

    They exclude each other; an option not given is None (the library's default).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.

    Returns
    -------
    dict
        {"steps_per_period": ..., "tol": ...}.
    """
    return {"steps_per_period": getattr(args, "steps", None), "tol": getattr(args, "tol", None)}


def refuse_fixed(args, *names) -> None:
    """Refuse an option that fixes a parameter the run varies.

    ``sweep --param Omega --Omega 1.0`` silently ignored the 1.0; so did ``--rpm`` beside ``--param Omega``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.
    *names : str
        The parameters the run varies: fields of ``Params`` or their engineering-unit names
        (``PHYSICAL_OPTIONS``).

    Raises
    ------
    CLIError
        Naming the option that fixes one of them, in either form.
    """
    for name in names:
        field = PHYSICAL_OPTIONS.get(name, name)
        for opt in (field, *(p for p, f in PHYSICAL_OPTIONS.items() if f == field)):
            value = getattr(args, opt, None)
            if (opt in PARAM_HELP or opt in PHYSICAL_OPTIONS) and value is not None:
                raise CLIError(f"{_option_name(opt)} {value!r} fixes the value of a parameter this run varies "
                               f"({name}); drop {_option_name(opt)}")
