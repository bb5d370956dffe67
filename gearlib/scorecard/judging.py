"""Judging: a statement and the computed states of its points -> the computed text and whether it matches.

``judge(batch, row, setup) -> (computed, match, info)``; ``info`` carries what the diagnosis of a mismatch
(``diagnosis``) starts from (the failing values, the missing states, ...). The helpers ``matches``,
``got`` and ``short`` read one point's ``batch.State`` for a statement.
"""
from __future__ import annotations

import math

from .batch import fig5_specs, point_spec
from .settings import KS_REL_TOL
from .statements import fmt, loads, tokens, values

__all__ = ["judge", "matches", "got", "short", "present", "windows", "span_text", "counts", "ks"]


def matches(row, pt) -> bool:
    """matches(row, pt) -> whether the state of one point is the state ``row`` states ('P2 or P4' matches
    either; 'periodic' any period; 'never double-sided' none or single-sided)."""
    st = row["stated"]
    if row["kind"] == "impact":
        if st == "never double-sided":
            return pt.impact in ("none", "single-sided")
        return pt.impact == st
    return any((tok == "periodic" and pt.label.startswith("P")) or tok == pt.label for tok in tokens(st))


def got(row, pt) -> str:
    """got(row, pt) -> the computed state as text: the impact state, or the label (with the LLE for chaos and
    quasi-periodic motion)."""
    if row["kind"] == "impact":
        return pt.impact
    if pt.label in ("chaos", "quasi-periodic"):
        return f"{pt.label} (LLE {pt.lle:.3f})"
    return pt.label


def short(row, pt) -> str:
    """short(row, pt) -> the impact state or the motion label of a point."""
    return pt.impact if row["kind"] == "impact" else pt.label


def present(pt) -> set:
    """present(pt) -> the labels a point counts as in 'contains' / 'windows' ('P2' is also 'periodic')."""
    return {pt.label, "periodic"} if pt.label.startswith("P") else {pt.label}


def windows(vals, labels) -> list:
    """windows(vals, labels) -> contiguous runs of 'chaos' in a sweep, as a list of (first, last) values."""
    out, start, prev = [], None, None
    for v, lab in zip(vals, labels):
        if lab == "chaos":
            start = v if start is None else start
            prev = v
        elif start is not None:
            out.append((start, prev))
            start = None
    if start is not None:
        out.append((start, prev))
    return out


def span_text(param, vals) -> str:
    """span_text(param, vals) -> 'b=0.22' or 'b=0.22..0.27' (smallest..largest)."""
    vals = sorted(vals)
    if len(vals) == 1:
        return f"{param}={fmt(vals[0])}"
    return f"{param}={fmt(vals[0])}..{fmt(vals[-1])}"


def counts(labels) -> str:
    """counts(labels) -> 'P2: 7, P4: 2' (most frequent first, ties by name)."""
    c = {}
    for lab in labels:
        c[lab] = c.get(lab, 0) + 1
    return ", ".join(f"{k}: {c[k]}" for k in sorted(c, key=lambda k: (-c[k], k)))


_KS_CACHE = {}


def ks(setup, res) -> dict:
    """ks(setup, res) -> dict(max_abs, rel, ptp): the mu = 0 model against Kahraman & Singh (1991) (Fig. 5a,
    ``validation.compare_ks``) over ``res.ks_periods`` mesh periods, light load; memoised."""
    from ..validation import compare_ks
    p = setup("light")
    key = (p, res.ks_periods, res.steps_per_period)
    if key not in _KS_CACHE:
        c = compare_ks(p, periods=res.ks_periods, steps_per_period=res.steps_per_period)
        _KS_CACHE[key] = {k: c[k] for k in ("max_abs", "rel", "ptp")}
        if len(_KS_CACHE) > 256:
            _KS_CACHE.pop(next(iter(_KS_CACHE)))
    return _KS_CACHE[key]


def _fig5(batch, row, setup):
    if row["stated"] == "equals K&S":
        c = ks(setup, batch.res)
        return (f"max|X-X_KS| = {c['max_abs']:.2g} ({c['rel']:.2g} of peak-to-peak) over "
                f"{batch.res.ks_periods} periods", bool(c["rel"] < KS_REL_TOL), {"ks": c})
    pts = {k: batch.get((spec, 0.0, 0.0)) for k, spec in fig5_specs(batch.base_of, setup).items()}
    a, b = ("X", "P") if row["stated"] == "X > P" else ("P", "Y")
    pa, pb = pts[a].ptp, pts[b].ptp
    rel = (pa - pb) / pb if pb > 0 else math.nan
    return (f"peak-to-peak {a}={pa:.4f}, {b}={pb:.4f} ({a} {'>' if pa > pb else '<='} {b}, {rel:+.2%})",
            bool(pa > pb), {"ptp": {k: v.ptp for k, v in pts.items()}})


def _states(batch, row, setup, load, vals):
    return [batch.get((point_spec(batch.base_of, setup, row, load, v), 0.0, 0.0)) for v in vals]


def judge(batch, row, setup):
    """judge(batch, row, setup) -> (computed, match, info) for one statement, from the states ``batch`` holds
    (``batch.request`` wanted them, ``Batch.run`` computed them)."""
    chk = row["check"]
    if chk == "fig5":
        return _fig5(batch, row, setup)
    vals = values(row, batch.res)
    if chk == "compare":
        frac = {}
        for load in ("light", "heavy"):
            labs = [p.label for p in _states(batch, row, setup, load, vals)]
            frac[load] = sum(lab == "chaos" for lab in labs) / len(labs)
        return (f"chaotic fraction light {frac['light']:.0%}, heavy {frac['heavy']:.0%} ({len(vals)} values)",
                frac["light"] > frac["heavy"], {"frac": frac})
    pts = _states(batch, row, setup, loads(row)[0], vals)
    if chk == "windows":
        win = windows(vals, [p.label for p in pts])
        txt = "; ".join(f"{fmt(a)}" if a == b else f"{fmt(a)}-{fmt(b)}" for a, b in win)
        return (f"{len(win)} chaos windows ({txt or 'none'}; {len(vals)} values)", len(win) >= int(row["stated"]),
                {"windows": win})
    if chk == "contains":
        seen = set().union(*(present(p) for p in pts))
        missing = [t for t in tokens(row["stated"]) if t not in seen]
        return (f"{counts([p.label for p in pts])} (of {len(vals)} values)", not missing,
                {"missing": missing, "vals": vals})
    ok = [matches(row, p) for p in pts]
    fails = [(v, p) for v, p, o in zip(vals, pts, ok) if not o]
    if chk == "point" and len(vals) == 1:
        return got(row, pts[0]), ok[0], {"fails": fails, "vals": vals}
    if all(ok):
        where = {"point": "values", "range": "interior points", "all": "values"}[chk]
        return f"{'/'.join(sorted({short(row, p) for p in pts}))} at all {len(vals)} {where}", True, {"fails": []}
    listed = "; ".join(f"{fmt(v)}: {got(row, p)}" for v, p in fails[:4])
    more = f"; +{len(fails) - 4} more" if len(fails) > 4 else ""
    return f"{len(vals) - len(fails)}/{len(vals)} match; {listed}{more}", False, {"fails": fails, "vals": vals}
