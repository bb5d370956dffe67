"""Evaluation: every statement for one or several set-ups -> one row per statement (computed, match, cause).

The order of work: every statement of every set-up wants its points (``batch.request``), one batch run
(``Batch.run``: one kernel call per group of shared coefficient tables, all set-ups together), judging
(``judging.judge``), then for the mismatches the diagnostic points (``diagnosis.plan``) in a second run of
the same batch and of the batch with ``LONG_TRANSIENT_FACTOR`` times the transient, and the causes. The
rows of the default set-up are cached on disk (``cache``). Everything is deterministic: the same set-up and
resolution give the same rows and the same text.
"""
from __future__ import annotations

import dataclasses

from ..model import paper_params
from . import cache, statements as _table
from .batch import Batch, SetupMemo, request
from .diagnosis import plan
from .judging import judge
from .settings import LONG_TRANSIENT_FACTOR, resolve
from .statements import load_statements, validate_row

__all__ = ["evaluate", "evaluate_many", "ROW_FIELDS"]

#: The keys of every row, in order.
ROW_FIELDS = ("id", "section", "figure", "load", "param", "statement", "stated", "computed", "match", "cause",
              "note", "quote")


def _row(row, computed, match):
    return {"id": row["id"], "section": row["section"], "figure": row["figure"], "load": row["load"],
            "param": row["param"], "statement": row["statement"], "stated": row["stated"], "computed": computed,
            "match": bool(match), "cause": "", "note": row["note"], "quote": row["quote"]}


def evaluate_many(setups, quick=False, *, resolution=None, statements=None, diagnose=True) -> list:
    """evaluate_many(setups, quick=False, *, resolution=None, statements=None, diagnose=True) -> list of lists

    ``evaluate`` for several set-up functions at once (None: ``paper_params``): every point of every set-up
    goes into the same batched kernel calls (so set-ups sharing a stiffness/damping/friction reading share
    the coefficient tables)."""
    res = resolve(quick, resolution)
    stmts = load_statements() if statements is None else list(statements)
    for s in stmts:
        validate_row(s)
    setups = [paper_params if s is None else s for s in setups]
    memo = SetupMemo()
    batch = Batch(res, memo)
    long_batch = Batch(dataclasses.replace(res, transient=LONG_TRANSIENT_FACTOR * res.transient), memo)
    for setup in setups:
        for row in stmts:
            request(batch, row, setup)
    batch.run()
    out, plans = [], []
    for setup in setups:
        rows = []
        for row in stmts:
            computed, match, info = judge(batch, row, setup)
            rows.append(_row(row, computed, match))
            if not match and diagnose:
                plans.append((rows[-1], plan(batch, long_batch, row, setup, info)))
        out.append(rows)
    if plans:
        batch.run()
        long_batch.run()
        for r, p in plans:
            r["cause"] = p.cause() + (f" (note: {r['note']})" if r["note"] else "")
    return out


def evaluate(setup=None, quick=False, *, resolution=None, statements=None, diagnose=True) -> list:
    """evaluate(setup=None, quick=False, *, resolution=None, statements=None, diagnose=True) -> list of dicts

    Evaluate every statement (default: ``load_statements()``) for the set-up function ``setup(load,
    **changes) -> Params`` (default ``gearlib.paper_params``; see ``reading_setup``): ``setup(load)`` is the
    section set-up, whose swept field (Omega, zeta or b) the scorecard replaces by each checked value; mu
    and the Fig. 5 variants (friction="none" / "ref29") go through ``setup(load, **changes)``. At publication
    resolution (``PUBLICATION``) or ``quick`` (``QUICK``), or an explicit ``resolution``.
    Returns one dict per statement (keys ``ROW_FIELDS``): id, section, figure, load, param, statement,
    stated, computed, match (bool), cause (one line for every mismatch when ``diagnose``; '' for matches),
    note (hand-written remark from the table, appended to the cause), quote. Deterministic."""
    default = setup is None and statements is None
    key = cache.cache_key(resolve(quick, resolution), diagnose, _table.DATA_PATH) if default else None
    rows = cache.load(key)
    if rows is None:
        rows = evaluate_many([setup], quick, resolution=resolution, statements=statements, diagnose=diagnose)[0]
        cache.store(key, rows)
    return rows
