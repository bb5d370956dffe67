"""Regression pin of the quick-mode reproduction scorecard (not a correctness test).

The notebooks check the scorecard only in ways that hold whatever the score (every statement evaluated,
a cause for every mismatch, the report written). The score itself is pinned here, apart from them, so that a
change that moves it unintentionally - in the model, the kernels, the classification, the diagnosis or the
statements table - fails `make test`, while a change meant to move it says so in one place.

How the pinned values were obtained: ``scorecard.evaluate(quick=True)`` with ``paper_params`` (the
scorecard's own on-disk cache off, GEARLIB_NO_CACHE=1), on branch ``notebooks`` at the commit that added this
file; the same numbers were the recorded quick-mode summary of 01_validation.ipynb before
(``scorecard: 47/59 statements matched (79.7%)``). An intended change of the score re-pins MATCHED and
MISMATCHED in the same commit as the change, with the reason in the commit message.

The cache is turned off so that the pin is computed from the code under test, not read back from a file;
the quick scorecard takes about 1.5 s uncached on the 2-core machine (numba kernels already compiled).
"""
from gearlib import scorecard

#: matched statements of the quick scorecard, out of all statements of paper_statements.csv
MATCHED = 47
#: ids of the statements the quick scorecard does not match
MISMATCHED = {"B08", "B11", "B15", "B17", "B18", "O08", "O13", "O16", "O17", "Z07", "Z08", "Z14"}


def test_quick_scorecard_is_pinned(monkeypatch):
    monkeypatch.setenv("GEARLIB_NO_CACHE", "1")
    rows = scorecard.evaluate(quick=True)
    assert len(rows) == len(scorecard.load_statements())
    matched, total = scorecard.score(rows)
    mismatched = {r["id"] for r in scorecard.mismatches(rows)}
    assert (matched, mismatched) == (MATCHED, MISMATCHED), (
        f"quick scorecard moved: {scorecard.summary(rows)}, mismatched {sorted(mismatched)}; "
        f"newly mismatched {sorted(mismatched - MISMATCHED)}, newly matched {sorted(MISMATCHED - mismatched)}. "
        "If the change is intended, re-pin MATCHED and MISMATCHED in the same commit.")
    assert matched + len(mismatched) == total
