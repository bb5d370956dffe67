"""``python -m gearlib scorecard``: every state the paper's text states, checked against gearlib.

Without options the set-up is ``paper_params`` (the statements' own loads and section set-ups); every
reading option changes the set-up of every statement (``scorecard.setup_of``): ``--friction ref29``,
``--damping paper``, ``--stiffness rectangular``, ``--Fm 0.12`` (Fa then follows the printed ratio
Fm/Fa = 0.5 light, 2 heavy, unless ``--Fa`` is given), ... ``--load`` only picks the load case whose values
the ``reading`` of ``--json`` lists. Output: the report text (markdown), or with ``--json`` one JSON object
(``scorecard_json``). Progress goes to stderr, nothing but the report or the object to stdout.
"""
from __future__ import annotations

import dataclasses
import json
import sys
import time

from .options import add_param_options, changed_fields

ORDER = 40

#: The keys of every statement of the JSON object, in order.
STATEMENT_KEYS = ("id", "kind", "stated", "computed", "match", "cause", "evidence")


def _jsonable(v):
    return v if isinstance(v, (bool, int, float, str)) or v is None else dataclasses.asdict(v)


def reading_of(setup, load) -> dict:
    """reading_of(setup, load) -> {field: value} of every Params field of ``setup(load)`` that differs from
    ``paper_params(load)`` (``setup`` None: the paper's set-up, {})."""
    from ..model import paper_params

    if setup is None:
        return {}
    p, ref = setup(load), paper_params(load)
    return {f.name: _jsonable(getattr(p, f.name)) for f in dataclasses.fields(p)
            if getattr(p, f.name) != getattr(ref, f.name)}


def scorecard_json(rows, statements, reading) -> dict:
    """scorecard_json(rows, statements, reading) -> {"matched", "total", "reading", "statements": [...]}

    ``rows`` from ``scorecard.evaluate``, ``statements`` the table they were evaluated from (for each row's
    kind: motion, impact or model). Per statement: id, kind, stated, computed, match (bool), cause (None for
    a match), evidence (None: not computed yet)."""
    from ..scorecard import score

    kind = {s["id"]: s["kind"] for s in statements}
    matched, total = score(rows)
    return {"matched": matched, "total": total, "reading": dict(reading),
            "statements": [{"id": r["id"], "kind": kind[r["id"]], "stated": r["stated"], "computed": r["computed"],
                            "match": bool(r["match"]), "cause": None if r["match"] else r["cause"],
                            "evidence": None} for r in rows]}


def _setup_text(fields):
    if not fields:
        return "paper_params(load) (the statements' loads and section set-ups)"
    given = ", ".join(f"{k}={v!r}" for k, v in fields.items())
    ratio = " (Fa follows the printed Fm/Fa: 0.5 light, 2 heavy)" if "Fm" in fields and "Fa" not in fields else ""
    return f"paper_params(load) with {given}{ratio}"


def _run(args) -> int:
    from .. import scorecard as sc

    fields = changed_fields(args)
    setup = sc.setup_of(**fields) if fields else None   # ValueError -> one-line error in main()
    statements = sc.load_statements()
    res = sc.QUICK if args.quick else sc.PUBLICATION
    print(f"scorecard: {len(statements)} statements at {'quick' if args.quick else 'publication'} resolution "
          "...", file=sys.stderr, flush=True)
    t0 = time.perf_counter()
    rows = sc.evaluate(setup, resolution=res)
    print(f"{sc.summary(rows)} in {time.perf_counter() - t0:.1f} s",
          file=sys.stderr, flush=True)
    if args.json:
        print(json.dumps(scorecard_json(rows, statements, reading_of(setup, args.load))))
    else:
        print(sc.report_text(rows, setup_text=_setup_text(fields), resolution_text=repr(res)))
    return 0


def register(subparsers) -> None:
    """Register ``scorecard``."""
    p = subparsers.add_parser(
        "scorecard", help="check every state the paper's text states (reproduction scorecard)",
        description="Evaluate the statement table (gearlib/data/paper_statements.csv) and print the report, or "
                    "one JSON object with --json. A given parameter or model option changes the set-up of every "
                    "statement (with --Fm and no --Fa, Fa follows the printed ratio Fm/Fa = 0.5 light, 2 heavy); "
                    "--load only picks the load whose values the JSON 'reading' lists.")
    add_param_options(p)
    p.add_argument("--quick", action="store_true",
                   help="reduced resolution (scorecard.QUICK: shorter runs, coarser sweeps)")
    p.add_argument("--json", action="store_true",
                   help="print one JSON object: matched, total, reading, statements")
    p.set_defaults(func=_run)
