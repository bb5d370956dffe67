"""Command line interface: ``python -m gearlib <subcommand> ...`` (also the ``gearlib`` console script).

One module per subcommand in this package, listed in ``SUBCOMMANDS`` (the order of ``--help``). Each defines
``register(subparsers)``, which adds its parser and sets ``func`` (a callable taking the parsed
``argparse.Namespace`` and returning an exit code) with ``parser.set_defaults(func=...)``. A subcommand
module imports at its top only what its options need (the light settings modules: ``engine.settings``,
``runs.settings``, ``beyond.settings``, the model's tables) and its machinery inside ``func``, so that
building the parser imports no numba, xarray, pandas or matplotlib and ``--help`` answers at once
(``tests/package/test_layout.py``). To add a subcommand, add a module and its name to ``SUBCOMMANDS``
(a name with "-" lives in the module with "_": ``operating-map`` in ``operating_map``).
Options shared by several subcommands (the model parameters, with defaults from ``paper_params(--load)``)
are in ``options``.

Errors: bad arguments and invalid values exit with status 2 and print one line ``error: <message>`` on
stderr (no usage dump, no traceback); Ctrl-C exits 130 with one line (long runs keep their finished work
and say how to resume: ``options.run_long``).
"""
from __future__ import annotations

import argparse
import contextlib
import errno
import importlib
import os
import re
import signal
import sys
import threading
import warnings

__all__ = ["main", "program", "build_parser", "CLIError", "subcommand_modules", "SUBCOMMANDS"]

#: The subcommands, each a module of this package (the name with "-" as "_"), in the order of ``--help``.
SUBCOMMANDS = ("geometry", "state", "sweep", "orbit", "scorecard", "bifurcations", "basins", "fractions", "map",
               "operating-map", "bench", "compile")


class CLIError(Exception):
    """An error reported to the user as one ``error: ...`` line (exit status 2)."""


#: What argparse takes for a negative number rather than an option: every float form (``-1e7``, ``-1E-3``,
#: ``-.5``, ``-inf``), where its own matcher takes ``-1`` and ``-1.5`` only and read ``--Fm -1e7`` as an
#: option ("expected one argument").
NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE)


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line on stderr (``error: <message>``), exit status 2, and which
    reads every negative float (``NEGATIVE_NUMBER``) as a value."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER  # argparse's own (a private attribute) knows -1, -1.5

    def error(self, message):
        raise CLIError(message)


def subcommand_modules() -> list:
    """The modules of ``SUBCOMMANDS``, in that order.

    Returns
    -------
    list of module
        One per subcommand (a name with "-" in the module with "_").
    """
    return [importlib.import_module(f"{__name__}.{name.replace('-', '_')}") for name in SUBCOMMANDS]


def build_parser() -> argparse.ArgumentParser:
    """The parser of ``python -m gearlib`` with every subcommand of this package registered.

    Building it imports nothing heavy (each subcommand module imports its machinery in its run function).

    Returns
    -------
    argparse.ArgumentParser
        The parser; its errors are one ``error: ...`` line (exit status 2).
    """
    parser = _Parser(prog="python -m gearlib",
                     description="gearlib: spur gear pair with friction, backlash and time-varying mesh stiffness")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for m in subcommand_modules():
        m.register(sub)
    return parser


def _one_line(message) -> str:
    return " ".join(str(message).split())


def honour_sigint() -> None:
    """Make SIGINT raise KeyboardInterrupt again if the process inherited it ignored.

    A program started in the background by a non-interactive shell (``cmd &`` in a script, many CI runners)
    inherits SIGINT ignored (POSIX, "Signal Concepts"), and Python then installs no KeyboardInterrupt handler
    (Python docs, ``signal``: "SIGINT is translated into a KeyboardInterrupt exception if the parent process has
    not changed it"). The command line promises that SIGINT stops a run within 2 s and keeps its finished chunks
    (docs/runs.md), so it restores Python's handler; the library itself (``executor``, ``files``) leaves an
    ignored SIGINT ignored, as its caller chose.
    """
    if threading.current_thread() is threading.main_thread() and signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)


def program(argv=None) -> None:
    """``python -m gearlib`` and the ``gearlib`` script: exit with the status of ``main(argv)``; never returns.

    A run stopped by a signal (status 128 + signum: 130 for Ctrl-C) has written and closed its files and
    released its locks by the time ``main`` returns; it then flushes stdout and stderr and leaves at once
    (``os._exit``) instead of waiting for the interpreter's teardown, which after a sweep (numba's thread pool,
    dask, HDF5) took 0.5-0.8 s on the 2-core AVX2 host (0.03 s with ``os._exit``): a third of the 2 s a stop
    may take. Other statuses exit as usual (``sys.exit``). Only the program does this; ``main`` called from
    Python returns its status.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default ``sys.argv[1:]``).
    """
    code = int(main(argv) or 0)
    if code > 128:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    sys.exit(code)


def _show_warning(message, category, filename, lineno, file=None, line=None):
    """``warnings.showwarning`` of the command line: one ``warning: <message>`` line on stderr."""
    print(f"warning: {_one_line(message)}", file=sys.stderr)


def _stdout_failed(exc) -> int:
    """Report a failed write to stdout (a full device, a closed pipe) as one line, exit status 1. Later
    writes and the interpreter's last flush go to the null device, so no "Exception ignored" follows."""
    with contextlib.suppress(OSError, ValueError):
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, sys.stdout.fileno())
        os.close(null)
    print(f"error: cannot write the output to stdout ({exc.strerror or exc})", file=sys.stderr)
    return 1


def main(argv=None) -> int:
    """Parse the arguments, run the subcommand and return its exit status.

    A process that has not imported numpy or numba yet (``python -m gearlib``) first gets the environment of
    ``make`` where it is not set (``gearlib._environment``: numpy's AVX-512 paths off, numba's wide vectors on
    an AVX-512 host), so its results have the bits, and its kernels the cache, of ``make``'s runs.
    Argument and value errors print ``error: <message>`` (one line) on stderr and return 2; a Python warning
    raised while the subcommand runs is one line ``warning: <message>``; output that cannot be written to
    stdout (``> /dev/full``) is one ``error:`` line and status 1; Ctrl-C in a subcommand without a long-run
    frame is one line, status 130.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status.
    """
    honour_sigint()
    from .. import _environment

    _environment.apply_numpy()   # before the parser imports numpy: the bits of `make` (docs/design.md)
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if getattr(args, "func", None) is None:
            parser.print_help(sys.stderr)
            return 2
        _environment.apply_numba()   # before a subcommand imports numba: make's vectors and kernel cache
        with warnings.catch_warnings():
            warnings.showwarning = _show_warning
            code = int(args.func(args) or 0)
        try:
            sys.stdout.flush()
        except OSError as exc:
            return _stdout_failed(exc)
        return code
    except (CLIError, ValueError) as exc:
        print(f"error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # a subcommand without a long-run frame (run_long): one line, exit 130
        print("interrupted", file=sys.stderr)
        return 130
    except OSError as exc:  # a write that failed while the subcommand ran (stdout, or a file)
        if exc.errno == errno.EPIPE or (exc.errno == errno.ENOSPC and not getattr(exc, "filename", None)
                                        and _stdout_is_broken()):
            return _stdout_failed(exc)
        where = f" ({exc.filename})" if getattr(exc, "filename", None) else ""
        print(f"error: {_one_line(exc.strerror or exc)}{where}", file=sys.stderr)
        return 1


def _stdout_is_broken() -> bool:
    """True when stdout cannot take a write now (flushing a byte fails)."""
    try:
        sys.stdout.write("\n")
        sys.stdout.flush()
    except OSError:
        return True
    return False
