"""Shared pytest set-up: headless matplotlib (Agg) for every test, SIGINT raising KeyboardInterrupt in the
test process, and the quick scorecard's JSON object computed once per test session (the scorecard tests of
several files read it)."""
import json
import os
import subprocess
import sys
import tempfile
from functools import lru_cache

os.environ.setdefault("MPLBACKEND", "Agg")
# The Makefile runs every command with numpy's AVX-512 code paths off (docs/design.md, "Reproducibility"): with
# them on, an AVX-512 host computes the coefficient tables with other last bits and the pinned and
# bit-identity tests see other trajectories. A bare `pytest` gets the same environment here, before numpy is
# first imported (it reads the variable then); the subprocesses of the tests inherit it.
# The same for numba's wide vectors on an AVX-512 host (the kernels then load from the cache `make` compiled).
# One rule for the Makefile, this file and the command line: gearlib._environment (it imports neither).
from gearlib import _environment  # noqa: E402

_environment.apply_numpy()
_environment.apply_numba()

import matplotlib  # noqa: E402

matplotlib.use("Agg")

# The interrupt tests send SIGINT to this process (and to CLI subprocesses, which restore the handler
# themselves). A test run started in the background by a non-interactive shell inherits SIGINT ignored;
# Python's default (KeyboardInterrupt) is what those tests and users start from.
from gearlib.cli import honour_sigint  # noqa: E402

honour_sigint()


#: The option sets of ``python -m gearlib scorecard --quick --json`` the suite reads (the pin: the paper's sign;
#: the evidence tests: both signs).
SCORECARD_OPTIONS = ((), ("--friction", "dissipative"))


@lru_cache(maxsize=None)
def _quick_scorecards() -> dict:
    """{options: object} for every option set of SCORECARD_OPTIONS, computed side by side: one subprocess
    each with one numba thread (the results do not depend on the thread count). The scorecard is mostly
    serial Python and small batches: on the 2-core AVX2 host the two took 63 + 64 s one after the other
    with two threads each, and 58 s side by side (before the diagnosis ran scipy's RK45 only where needed:
    110 + 154 s and 148 s). All are waited for before any is used, so nothing runs beside the tests that
    come after."""
    env = dict(os.environ, GEARLIB_CACHE="write", NUMBA_NUM_THREADS="1")
    runs = {}
    for options in SCORECARD_OPTIONS:
        out, err = tempfile.TemporaryFile("w+"), tempfile.TemporaryFile("w+")
        p = subprocess.Popen([sys.executable, "-m", "gearlib", "scorecard", "--quick", "--json", *options],
                             stdout=out, stderr=err, text=True, env=env)
        runs[options] = (p, out, err)
    try:
        for p, _, _ in runs.values():
            p.wait(timeout=900)
    finally:
        for p, _, _ in runs.values():
            if p.poll() is None:
                p.kill()
    objs = {}
    for options, (p, out, err) in runs.items():
        out.seek(0)
        err.seek(0)
        assert p.returncode == 0, (options, err.read())
        objs[options] = json.loads(out.read())
    return objs


def quick_scorecard_json(*options) -> dict:
    """The object of ``python -m gearlib scorecard --quick --json *options`` (one of SCORECARD_OPTIONS),
    computed in a subprocess from the code under test (GEARLIB_CACHE=write: the disk cache is never read,
    the rows are written to it for the notebooks of the same ``make test``), once per session."""
    assert options in SCORECARD_OPTIONS, f"{options} is not in conftest.SCORECARD_OPTIONS"
    return _quick_scorecards()[options]
