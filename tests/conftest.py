"""Shared pytest set-up: headless matplotlib (Agg) for every test, SIGINT raising KeyboardInterrupt in the
test process, and the quick scorecard's JSON object computed once per test session (the scorecard tests of
several files read it)."""
import json
import os
import subprocess
import sys
from functools import lru_cache

os.environ.setdefault("MPLBACKEND", "Agg")

import matplotlib  # noqa: E402

matplotlib.use("Agg")

# The interrupt tests send SIGINT to this process (and to CLI subprocesses, which restore the handler
# themselves). A test run started in the background by a non-interactive shell inherits SIGINT ignored;
# Python's default (KeyboardInterrupt) is what those tests and users start from.
from gearlib.cli import honour_sigint  # noqa: E402

honour_sigint()


@lru_cache(maxsize=None)
def quick_scorecard_json(*options) -> dict:
    """The object of ``python -m gearlib scorecard --quick --json *options``, computed in a subprocess from the
    code under test (GEARLIB_CACHE=write: the disk cache is never read, the rows are written to it for the
    notebooks of the same ``make test``), once per session and option set."""
    env = dict(os.environ, GEARLIB_CACHE="write")
    out = subprocess.run([sys.executable, "-m", "gearlib", "scorecard", "--quick", "--json", *options],
                         capture_output=True, text=True, timeout=900, env=env)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)
