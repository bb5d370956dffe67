"""Reproduction scorecard: every motion and impact state the paper's text states, checked against gearlib.

The statements live in ``gearlib/data/paper_statements.csv`` (one row per statement of Secs. 3.1-3.4 and the
Conclusion, both loads; ``load_statements``). Each row names the swept parameter (the other parameters are
the section's set-up, which ``gearlib.paper_params`` provides: Sec. 3.2 mu = zeta = 0.07, b = 1; Sec. 3.3
mu = 0.07, Omega = 1, b = 1; Sec. 3.4 zeta = mu = 0.07, Omega = 1), a value (or a ``;``-list of values) or a
range [lo, hi], the kind of check and the stated quantity:

``point``     the state at the value(s); every value must match.
``range``     the state at ``Resolution.range_points`` evenly spaced interior points of (lo, hi); all must
              match.
``all``       a sweep of [lo, hi] (``n`` values at publication resolution); every value must match
              ("never double-sided", "periodic only", "always P1").
``contains``  a sweep of [lo, hi]; every listed state ("P2 and P4") must occur somewhere.
``windows``   a sweep of [lo, hi]; at least ``stated`` separate chaos windows.
``compare``   the chaotic fraction of a sweep is larger under light than under heavy load.
``fig5``      Fig. 5: mu = 0 equals Kahraman & Singh (1991) (``gearlib.validation``), and the peak-to-peak
              order of the proposed model X, the friction-free P and the ref. 29 model Y.

States are computed with the fast kernel (``kernels.run_points``) from the paper's initial state
X = X' = 0: Poincare points over ``record`` periods after ``transient`` periods (record >= 128 so periods up
to ``analysis.MAX_PERIOD`` = 64 are detectable), the period by ``analysis.detect_period``, the largest
Lyapunov exponent (``integrate.lyapunov_many``, from the final state) for every point without a period, the
label by the same rule as ``analysis.classify`` / ``sweep_labels``, and the impact state from the
integrator's extremes x_min, x_max (``analysis.impact_state``). A point first labelled quasi-periodic (no
period, |LLE| <= threshold) is continued for ``MARGINAL_EXTENSION`` x transient periods and classified
again, with an exponent averaged over ``MARGINAL_EXTENSION`` x ``lle_periods`` periods: next to a period
doubling the orbit converges too slowly for the first record, and at very low damping a periodic orbit's
exponent (about -zeta) is itself inside the threshold band. All points of an evaluation (of several
set-ups at once, for the parameter identification) go into one ``run_points`` call and one
``lyapunov_many`` call per group of shared coefficient tables; points are de-duplicated.

For every mismatch a second batch looks for a likely cause: a longer transient at the failing value (slow
convergence), other initial states there (a coexisting attractor), nearby parameter values (a shifted
window), a scan of a failing range (a shifted boundary), a widened range for a state that does not occur;
weak chaos (0 < LLE < threshold) and tori (LLE ~ 0) are named. The table's ``note`` column adds a
hand-written remark where the text itself is vague; it is appended to the cause of a mismatch.

Everything is deterministic: the same set-up and resolution give the same rows and the same text.

Entry points: ``evaluate``, ``evaluate_many``, ``summary``, ``to_markdown``, ``to_frame``, ``section_rows``,
``write_report``, ``identify``, ``reading_setup``, ``load_statements``, ``PUBLICATION``, ``QUICK``.
"""
from __future__ import annotations

import csv
import dataclasses
import math
import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .analysis import (LLE_CHAOS_THRESHOLD, MAX_PERIOD, PERIOD_RTOL, decide, detect_period,
                       impact_state)
from .engine import lyapunov_many, run_batch
from .geometry import paper_gear
from .model import DAMPING_MODELS, PAPER_LOADS, paper_params
from .stiffness import STIFFNESS_MODELS

__all__ = ["DATA_PATH", "FIELDS", "CHECKS", "Resolution", "PUBLICATION", "QUICK", "INITIAL_STATES",
           "load_statements", "evaluate", "evaluate_many", "summary", "score", "to_frame", "to_markdown",
           "section_rows", "mismatches", "write_report", "reading_setup", "identify", "best_reading",
           "IDENTIFICATION_GRID", "BORE_RATIOS", "KS_REL_TOL", "resolution", "SECTION_PARAM"]

DATA_PATH = Path(__file__).with_name("data") / "paper_statements.csv"
FIELDS = ("id", "section", "figure", "load", "kind", "param", "value", "lo", "hi", "check", "n", "stated",
          "statement", "quote", "note")
CHECKS = ("point", "range", "all", "contains", "windows", "compare", "fig5")
KINDS = ("motion", "impact", "model")
LOADS = ("light", "heavy", "both")
SECTIONS = ("3.1", "3.2", "3.3", "3.4", "4")
PARAMS = ("Omega", "zeta", "b", "mu")
IMPACTS = ("none", "single-sided", "double-sided", "never double-sided")
FIG5 = ("equals K&S", "X > P", "P > Y")
#: Section titles used by the report.
SECTION_TITLES = {"3.1": "3.1 Model validation (Fig. 5)", "3.2": "3.2 Rotational speed Omega",
                  "3.3": "3.3 Damping ratio zeta", "3.4": "3.4 Gear backlash b", "4": "4 Conclusion"}

#: Other initial states tried at a failing value (coexisting attractors), as (X0, X'0).
INITIAL_STATES = ((-1.5, -1.0), (-1.5, 1.0), (0.5, -1.0), (0.5, 1.0), (1.5, -1.0), (1.5, 1.0), (3.0, -1.0),
                  (3.0, 1.0))
#: Relative half-width of the scan around a failing point value (nearby window).
SCAN_HALF_WIDTH = 0.08
#: Diagnosis: a failing point is also run with this many times the transient (slow convergence).
LONG_TRANSIENT_FACTOR = 4
#: Every point first labelled quasi-periodic (no period, |LLE| <= threshold) is continued for this many times
#: the transient and classified again (``_Engine._extend_marginal``): slow convergence is not a torus.
MARGINAL_EXTENSION = 8
#: Fig. 5a: largest |X - X_KS| relative to the peak-to-peak of X_KS accepted as "equal".
KS_REL_TOL = 1e-4
#: Omega values of the Fig. 5b robustness check reported with a mismatch.
FIG5_OMEGAS = (0.3, 0.5, 0.8, 1.0, 1.2, 1.5, 2.0)


@dataclass(frozen=True)
class Resolution:
    """Resolution(transient=500, record=256, steps_per_period=256, range_points=5, sweep_factor=1.0,
    lle_periods=200, scan_points=33, range_scan=21, ks_periods=30)

    Mesh periods discarded / recorded per point, RK4 steps per mesh period, interior points per range,
    fraction of the table's sweep sizes ``n``, Lyapunov averaging periods, points of the diagnostic scans
    and mesh periods of the Fig. 5a comparison."""

    transient: int = 500
    record: int = 256
    steps_per_period: int = 256
    range_points: int = 5
    sweep_factor: float = 1.0
    lle_periods: int = 200
    scan_points: int = 33
    range_scan: int = 21
    ks_periods: int = 30

    def sweep_size(self, n):
        return max(3, int(round((int(n) - 1) * self.sweep_factor)) + 1)


#: Publication resolution (the notebooks' default) and the quick resolution (CI, identification).
PUBLICATION = Resolution()
QUICK = Resolution(transient=300, record=128, steps_per_period=128, range_points=3, sweep_factor=0.5,
                   lle_periods=100, scan_points=17, range_scan=11, ks_periods=10)


# ----------------------------------------------------------------------------------------- statements
def _floats(text):
    text = (text or "").strip()
    return tuple(float(t) for t in text.split(";") if t.strip()) if text else ()


def _opt_float(text):
    text = (text or "").strip()
    return float(text) if text else None


def _tokens(stated):
    """'P2 or P4' -> ('P2', 'P4'); 'P2 and P4' -> ('P2', 'P4')."""
    return tuple(t.strip() for t in re.split(r"\s+(?:or|and)\s+", stated.strip()) if t.strip())


def _valid_motion(tok):
    return bool(re.fullmatch(r"P[1-9][0-9]*", tok)) or tok in ("chaos", "periodic", "quasi-periodic")


def _validate(row):
    sid = row["id"]
    bad = lambda msg: ValueError(f"statement {sid}: {msg}")  # noqa: E731
    if row["section"] not in SECTIONS:
        raise bad(f"section={row['section']!r}, allowed: {', '.join(SECTIONS)}")
    if row["kind"] not in KINDS:
        raise bad(f"kind={row['kind']!r}, allowed: {', '.join(KINDS)}")
    if row["load"] not in LOADS:
        raise bad(f"load={row['load']!r}, allowed: {', '.join(LOADS)}")
    if row["param"] not in PARAMS:
        raise bad(f"param={row['param']!r}, allowed: {', '.join(PARAMS)}")
    chk = row["check"]
    if chk not in CHECKS:
        raise bad(f"check={chk!r}, allowed: {', '.join(CHECKS)}")
    if chk == "point" and not row["value"]:
        raise bad("a point statement needs a value")
    if chk in ("range", "all", "contains", "windows", "compare"):
        if row["lo"] is None or row["hi"] is None or not row["lo"] < row["hi"]:
            raise bad(f"check={chk!r} needs lo < hi, got lo={row['lo']!r}, hi={row['hi']!r}")
    if chk in ("all", "contains", "windows", "compare") and not row["n"]:
        raise bad(f"check={chk!r} needs the sweep size n")
    st = row["stated"]
    if chk == "fig5":
        if st not in FIG5:
            raise bad(f"stated={st!r}, allowed for fig5: {', '.join(FIG5)}")
    elif chk == "windows":
        if not st.isdigit():
            raise bad(f"stated={st!r} must be the least number of chaos windows")
    elif chk == "compare":
        if st != "chaos light > heavy":
            raise bad(f"stated={st!r}, allowed for compare: 'chaos light > heavy'")
    elif row["kind"] == "impact":
        if st not in IMPACTS:
            raise bad(f"stated={st!r}, allowed impact states: {', '.join(IMPACTS)}")
    elif row["kind"] == "motion":
        if not all(_valid_motion(t) for t in _tokens(st)):
            raise bad(f"stated={st!r}: motion states are P<n>, chaos, periodic, joined by 'or' / 'and'")
    for f in ("statement", "quote"):
        if not row[f]:
            raise bad(f"empty {f}")


def load_statements(path=None) -> list:
    """load_statements(path=None) -> list of dicts

    The statement table (default ``DATA_PATH``) with ``value`` a tuple of floats, ``lo``/``hi`` floats or
    None and ``n`` an int or None; every row validated (ValueError names the statement and the field)."""
    path = Path(path) if path is not None else DATA_PATH
    with open(path, newline="", encoding="utf-8") as fh:
        reader = csv.DictReader(fh)
        missing = [f for f in FIELDS if f not in (reader.fieldnames or ())]
        if missing:
            raise ValueError(f"{path}: missing columns {', '.join(missing)}")
        rows = []
        for raw in reader:
            row = {f: (raw.get(f) or "").strip() for f in FIELDS}
            row["value"] = _floats(row["value"])
            row["lo"], row["hi"] = _opt_float(row["lo"]), _opt_float(row["hi"])
            row["n"] = int(row["n"]) if row["n"] else None
            _validate(row)
            rows.append(row)
    ids = [r["id"] for r in rows]
    dup = sorted({i for i in ids if ids.count(i) > 1})
    if dup:
        raise ValueError(f"{path}: duplicate statement ids {', '.join(dup)}")
    return rows


# ----------------------------------------------------------------------------------------- engine
@dataclass(frozen=True)
class _Point:
    label: str          # "P3", "chaos", "quasi-periodic", "diverged" ("?" if the motion was not needed)
    impact: str         # "none", "single-sided", "double-sided", "n/a"
    lle: float
    x_min: float
    x_max: float

    @property
    def ptp(self):
        return self.x_max - self.x_min


def _rv(v):
    """Rounded float for stable keys and labels."""
    return float(f"{float(v):.10g}")


def _fmt(v):
    return f"{_rv(v):g}"


def _label(pts, lle):
    """Motion label ("P3", "chaos", "quasi-periodic") of Poincare points, given the LLE: the rule of
    ``analysis.classify`` (``analysis._decide``), without the 0-1 test where a finite LLE decides."""
    kind, per, _ = decide(pts, lle, LLE_CHAOS_THRESHOLD, PERIOD_RTOL, MAX_PERIOD, k01=False)
    return f"P{per}" if kind == "periodic" else ("chaos" if kind == "chaotic" else kind)


class _Fields:
    """The fields the sweep kernel reads (per point: ``integrate.point_arrays``; per table group:
    ``integrate.step_tables``), for a base Params with one field replaced."""
    __slots__ = ("Omega", "zeta", "b", "Fm", "Fa", "phi", "gear", "stiffness", "friction", "damping", "mu")

    def __init__(self, base, name, value):
        for f in self.__slots__:
            setattr(self, f, getattr(base, f))
        if name is not None:
            setattr(self, name, float(value))


def _params_of(spec):
    base, name, value = spec
    return base if name is None else base.replace(**{name: value})


class _Engine:
    """Collects points, runs them in one batch per coefficient-table group, caches the results.

    A point is ((base Params, name, value), x0, v0): the set-up's Params with the swept field ``name``
    replaced by ``value`` (name None: the base itself), started from (x0, v0). Building a validated Params
    per point would cost more than integrating it, so the swept value replaces the field directly (the
    kernels only read Omega, zeta, b, Fm, Fa, phi per point)."""

    def __init__(self, res: Resolution):
        self.res = res
        self.done = {}
        self.pending = {}

    def want(self, spec, x0=0.0, v0=0.0, motion=True):
        key = (spec, float(x0), float(v0))
        if key in self.done:
            if motion and self.done[key].label == "?":
                self.pending[key] = True
        else:
            self.pending[key] = self.pending.get(key, False) or motion
        return key

    def get(self, key):
        return self.done[key]

    def run(self):
        if not self.pending:
            return
        res = self.res
        keys = list(self.pending)
        need_motion = [self.pending[k] for k in keys]
        self.pending = {}
        fields = [_Fields(*k[0]) for k in keys]
        X0 = np.array([k[1] for k in keys])
        V0 = np.array([k[2] for k in keys])
        points, final = self._classify(keys, fields, X0, V0, need_motion, res.transient, res.lle_periods)
        for key, pt in zip(keys, points):
            self.done[key] = pt
        self._extend_marginal(keys, fields, final)

    def _classify(self, keys, fields, X0, V0, need_motion, transient, lle_periods):
        """One batch from (X0, V0): ``transient`` periods, then ``res.record`` recorded; the period of every
        point, the Lyapunov exponent (over ``lle_periods``, from the final state) where a motion label is
        needed and no period was found, the label and the impact state. Returns (list of _Point, final)."""
        res = self.res
        S = res.steps_per_period
        P = len(keys)
        out = run_batch(fields, X0, V0, transient=transient, periods=res.record, steps_per_period=S)
        pX, pV, ext, status, final = (out["poincare_X"], out["poincare_V"], out["extremes"], out["status"],
                                      out["final"])
        period = [None] * P
        lle_idx = []
        for i in range(P):
            if status[i] != 0:
                continue
            period[i] = detect_period(np.column_stack([pX[i], pV[i]]), max_period=MAX_PERIOD, rtol=PERIOD_RTOL)
            if period[i] is None and need_motion[i]:
                lle_idx.append(i)
        lle = np.full(P, np.nan)
        if lle_idx:  # one call; it groups the points by their tables
            plist = [_params_of(keys[i][0]) for i in lle_idx]
            lle[lle_idx] = lyapunov_many(plist, final[lle_idx, 0], final[lle_idx, 1], transient=0,
                                          periods=lle_periods, steps_per_period=S)
        points = []
        for i in range(P):
            if status[i] != 0 or not np.all(np.isfinite(ext[i, :2])):
                points.append(_Point("diverged", "n/a", math.nan, math.nan, math.nan))
                continue
            imp = impact_state(ext[i, 0], ext[i, 1], fields[i].b)
            if period[i] is not None:
                label = f"P{period[i]}"
            elif need_motion[i]:
                label = _label(np.column_stack([pX[i], pV[i]]), lle[i])
            else:
                label = "?"
            points.append(_Point(label, str(imp), float(lle[i]), float(ext[i, 0]), float(ext[i, 1])))
        return points, final

    def _extend_marginal(self, keys, fields, final):
        """A point without a period and with |LLE| <= LLE_CHAOS_THRESHOLD is either on a torus or still
        converging to a periodic orbit whose Floquet multiplier lies close to the unit circle (next to a
        period doubling: |mu| = 0.995 leaves 8 % of a deviation after 500 periods). Such points are continued
        from their final state for MARGINAL_EXTENSION x transient more periods and classified again from
        the new record: a converged orbit gets its period; otherwise the LLE is estimated again over
        MARGINAL_EXTENSION x lle_periods periods (its statistical error ~ 1/(periods T) shrinks by that
        factor), so a torus stays quasi-periodic and weak chaos near the threshold is decided on a more
        precise exponent rather than on a second draw of the same precision."""
        idx = [i for i, k in enumerate(keys) if self.done[k].label == "quasi-periodic"]
        if not idx:
            return
        res = self.res
        points, _ = self._classify([keys[i] for i in idx], [fields[i] for i in idx], final[idx, 0], final[idx, 1],
                                   [True] * len(idx), MARGINAL_EXTENSION * res.transient,
                                   MARGINAL_EXTENSION * res.lle_periods)
        for i, pt in zip(idx, points):
            if pt.label != "diverged":  # else keep the first classification
                self.done[keys[i]] = pt


# ----------------------------------------------------------------------------------------- matching
def _matches(row, pt: _Point) -> bool:
    st = row["stated"]
    if row["kind"] == "impact":
        if st == "never double-sided":
            return pt.impact in ("none", "single-sided")
        return pt.impact == st
    for tok in _tokens(st):
        if tok == "periodic" and pt.label.startswith("P"):
            return True
        if tok == pt.label:
            return True
    return False


def _got(row, pt: _Point) -> str:
    if row["kind"] == "impact":
        return pt.impact
    if pt.label in ("chaos", "quasi-periodic"):
        return f"{pt.label} (LLE {pt.lle:.3f})"
    return pt.label


def _short(row, pt):
    return pt.impact if row["kind"] == "impact" else pt.label


def _present(row, pt):
    """Labels of a point as used by 'contains' / 'windows'."""
    return {pt.label, "periodic"} if pt.label.startswith("P") else {pt.label}


def _values(row, res):
    chk = row["check"]
    lo, hi = row["lo"], row["hi"]
    if chk == "point":
        return [_rv(v) for v in row["value"]]
    if chk == "range":
        m = res.range_points
        return [_rv(lo + (hi - lo) * k / (m + 1)) for k in range(1, m + 1)]
    if chk in ("all", "contains", "windows", "compare"):
        return [_rv(v) for v in np.linspace(lo, hi, res.sweep_size(row["n"]))]
    return []


def _loads(row):
    return ("light", "heavy") if row["load"] == "both" else (row["load"],)


_BASE_MEMO = {}
#: Allowed ranges of the swept fields (as ``Params`` validates them).
_RANGES = {"Omega": (0.0, 1e3), "zeta": (0.0, 10.0), "b": (0.0, 1e6), "mu": (0.0, 1.0)}


def _base(setup, load, **changes):
    """setup(load, **changes), memoised per set-up function."""
    key = (id(setup), load, tuple(sorted(changes.items())))
    hit = _BASE_MEMO.get(key)
    if hit is None or hit[0] is not setup:
        hit = (setup, setup(load, **changes))
        _BASE_MEMO[key] = hit
        if len(_BASE_MEMO) > 4096:
            _BASE_MEMO.clear()
    return hit[1]


def _pt_params(setup, row, load, v):
    """Point spec (base Params of the section set-up, swept field, value)."""
    name = row["param"]
    lo, hi = _RANGES[name]
    if not (lo <= v <= hi) or (name == "Omega" and v == 0):
        raise ValueError(f"statement {row['id']}: {name}={v!r} is out of range, allowed range [{lo}, {hi}]")
    if name == "mu":  # mu enters the coefficient tables: a Params of its own
        return (_base(setup, load, mu=v), None, None)
    return (_base(setup, load), name, v)


def _fig5_params(setup):
    return {"X": (_base(setup, "light"), None, None),
            "P": (_base(setup, "light", mu=0.0, friction="none"), None, None),
            "Y": (_base(setup, "light", friction="ref29"), None, None)}


def _request(eng, row, setup):
    motion = row["kind"] == "motion"
    if row["check"] == "fig5":
        if row["stated"] != "equals K&S":
            for p in _fig5_params(setup).values():
                eng.want(p, motion=False)
        return
    for load in _loads(row):
        for v in _values(row, eng.res):
            eng.want(_pt_params(setup, row, load, v), motion=motion)


def _windows(values, labels):
    """Contiguous runs of 'chaos' in a sweep -> list of (first, last) values."""
    out, start, prev = [], None, None
    for v, lab in zip(values, labels):
        if lab == "chaos":
            start = v if start is None else start
            prev = v
        elif start is not None:
            out.append((start, prev))
            start = None
    if start is not None:
        out.append((start, prev))
    return out


def _span_text(param, vals):
    vals = sorted(vals)
    sym = {"Omega": "Omega", "zeta": "zeta", "b": "b", "mu": "mu"}[param]
    if len(vals) == 1:
        return f"{sym}={_fmt(vals[0])}"
    return f"{sym}={_fmt(vals[0])}..{_fmt(vals[-1])}"


def _counts(labels):
    c = {}
    for lab in labels:
        c[lab] = c.get(lab, 0) + 1
    return ", ".join(f"{k}: {c[k]}" for k in sorted(c, key=lambda k: (-c[k], k)))


_KS_CACHE = {}


def _ks(setup, res):
    from .validation import compare_ks
    p = setup("light")
    key = (p, res.ks_periods, res.steps_per_period)
    if key not in _KS_CACHE:
        c = compare_ks(p, periods=res.ks_periods, steps_per_period=res.steps_per_period)
        _KS_CACHE[key] = {k: c[k] for k in ("max_abs", "rel", "ptp")}
        if len(_KS_CACHE) > 256:
            _KS_CACHE.pop(next(iter(_KS_CACHE)))
    return _KS_CACHE[key]


def _judge(eng, row, setup):
    """-> (computed, match, info) for one statement."""
    res = eng.res
    chk, param = row["check"], row["param"]
    if chk == "fig5":
        if row["stated"] == "equals K&S":
            c = _ks(setup, res)
            ok = bool(c["rel"] < KS_REL_TOL)
            return (f"max|X-X_KS| = {c['max_abs']:.2g} ({c['rel']:.2g} of peak-to-peak) over "
                    f"{res.ks_periods} periods", ok, {"ks": c})
        pts = {k: eng.get((p, 0.0, 0.0)) for k, p in _fig5_params(setup).items()}
        a, b = ("X", "P") if row["stated"] == "X > P" else ("P", "Y")
        pa, pb = pts[a].ptp, pts[b].ptp
        ok = bool(pa > pb)
        rel = (pa - pb) / pb if pb > 0 else math.nan
        return (f"peak-to-peak {a}={pa:.4f}, {b}={pb:.4f} ({a} {'>' if pa > pb else '<='} {b}, {rel:+.2%})", ok,
                {"ptp": {k: v.ptp for k, v in pts.items()}})
    vals = _values(row, res)
    if chk == "compare":
        frac = {}
        for load in ("light", "heavy"):
            labs = [eng.get((_pt_params(setup, row, load, v), 0.0, 0.0)).label for v in vals]
            frac[load] = sum(lab == "chaos" for lab in labs) / len(labs)
        ok = frac["light"] > frac["heavy"]
        return (f"chaotic fraction light {frac['light']:.0%}, heavy {frac['heavy']:.0%} ({len(vals)} values)", ok,
                {"frac": frac})
    load = _loads(row)[0]
    pts = [eng.get((_pt_params(setup, row, load, v), 0.0, 0.0)) for v in vals]
    if chk == "windows":
        labs = [p.label for p in pts]
        win = _windows(vals, labs)
        need = int(row["stated"])
        txt = "; ".join(f"{_fmt(a)}" if a == b else f"{_fmt(a)}-{_fmt(b)}" for a, b in win)
        return (f"{len(win)} chaos windows ({txt or 'none'}; {len(vals)} values)", len(win) >= need,
                {"windows": win})
    if chk == "contains":
        need = _tokens(row["stated"])
        seen = set().union(*(_present(row, p) for p in pts))
        missing = [t for t in need if t not in seen]
        comp = f"{_counts([p.label for p in pts])} (of {len(vals)} values)"
        return comp, not missing, {"missing": missing, "vals": vals}
    ok = [_matches(row, p) for p in pts]
    fails = [(v, p) for v, p, o in zip(vals, pts, ok) if not o]
    if chk == "point" and len(vals) == 1:
        return _got(row, pts[0]), ok[0], {"fails": fails, "vals": vals}
    if all(ok):
        shorts = sorted({_short(row, p) for p in pts})
        where = {"point": "values", "range": "interior points", "all": "values"}[chk]
        return f"{'/'.join(shorts)} at all {len(vals)} {where}", True, {"fails": []}
    listed = "; ".join(f"{_fmt(v)}: {_got(row, p)}" for v, p in fails[:4])
    more = f"; +{len(fails) - 4} more" if len(fails) > 4 else ""
    return f"{len(vals) - len(fails)}/{len(vals)} match; {listed}{more}", False, {"fails": fails, "vals": vals}


# ----------------------------------------------------------------------------------------- diagnosis
def _diag_plan(eng, row, setup, info, eng_long=None):
    """Request the diagnostic points of one mismatched statement; return a closure that writes the cause."""
    res = eng.res
    chk, param = row["check"], row["param"]
    motion = row["kind"] == "motion"
    if chk == "fig5":
        if row["stated"] == "equals K&S":
            p = setup("light")
            ks = info["ks"]

            def cause():
                if p.damping == "paper":
                    return ("damping reading 'paper' (2 zeta (eta1 + eta2) X', eq. 17 as printed) is 4 zeta X' at "
                            f"mu = 0, not K&S's 2 zeta X' (difference {ks['rel']:.2g} of peak-to-peak)")
                return f"difference {ks['rel']:.2g} of peak-to-peak: the mu = 0 model is not the K&S form"
            return cause
        grid = {}
        for om in FIG5_OMEGAS:
            f5 = {k: (spec[0], "Omega", _rv(om)) for k, spec in _fig5_params(setup).items()}
            grid[om] = {k: eng.want(q, motion=False) for k, q in f5.items()}
        a, b = ("X", "P") if row["stated"] == "X > P" else ("P", "Y")

        def cause():
            hold = [om for om in FIG5_OMEGAS if eng.get(grid[om][a]).ptp > eng.get(grid[om][b]).ptp]
            d = info["ptp"]
            return (f"friction changes the peak-to-peak by only {(d[a] - d[b]) / d[b]:+.2%} at the nominal set-up; "
                    f"{a} > {b} holds at {len(hold)}/{len(FIG5_OMEGAS)} of Omega = "
                    f"{', '.join(_fmt(o) for o in FIG5_OMEGAS)} (light): the order depends on the unprinted "
                    "Fig. 5 operating point")
        return cause
    if chk == "compare":
        fr = info["frac"]
        return lambda: (f"chaos is not more frequent under light load ({fr['light']:.0%} vs {fr['heavy']:.0%} of the "
                        "sweep)")
    if chk == "windows":
        win = info["windows"]
        step = (row["hi"] - row["lo"]) / (res.sweep_size(row["n"]) - 1)
        return lambda: (f"only {len(win)} separate chaos windows at a step of {step:.3g} (stated at least "
                        f"{row['stated']})")
    load = _loads(row)[0]
    mk = lambda v: _pt_params(setup, row, load, v)  # noqa: E731
    if chk == "contains":
        lo, hi = row["lo"], row["hi"]
        w = 0.5 * (hi - lo)
        n = 2 * res.sweep_size(row["n"])
        wide = [_rv(v) for v in np.linspace(lo - w, hi + w, n) if v > 0]
        wkeys = [eng.want(mk(v), motion=True) for v in wide]
        probe_vals = [_rv(v) for v in np.linspace(lo, hi, 7)[1:-1]]
        pkeys = {v: [eng.want(mk(v), x0, v0, motion=True) for x0, v0 in INITIAL_STATES] for v in probe_vals}
        missing = info["missing"]

        def cause():
            parts = []
            for tok in missing:
                fake = dict(row, stated=tok)
                hit_w = [v for v, k in zip(wide, wkeys) if _matches(fake, eng.get(k))]
                hit_p = [(v, s) for v in probe_vals for s, k in zip(INITIAL_STATES, pkeys[v])
                         if _matches(fake, eng.get(k))]
                if hit_p:
                    v, s = hit_p[0]
                    parts.append(f"{tok}: coexisting attractor, reached at {_span_text(param, [v])} from "
                                 f"(x0,v0)=({_fmt(s[0])},{_fmt(s[1])})")
                elif hit_w:
                    near = min(hit_w, key=lambda x: min(abs(x - lo), abs(x - hi)))
                    parts.append(f"{tok}: found just outside the range, at {_span_text(param, [near])}")
                else:
                    parts.append(f"{tok}: not found in [{_fmt(wide[0])}, {_fmt(wide[-1])}] nor from "
                                 f"{len(INITIAL_STATES)} other initial states inside")
            return "; ".join(parts)
        return cause
    # point / range / all: failing values
    fails = info["fails"]
    fail_vals = [v for v, _ in fails][:3]
    pkeys = {v: [eng.want(mk(v), x0, v0, motion=motion) for x0, v0 in INITIAL_STATES] for v in fail_vals}
    lkeys = {v: eng_long.want(mk(v), motion=motion) for v in fail_vals} if eng_long is not None else {}
    scan = []
    if chk == "point" and len(row["value"]) == 1:
        v0_ = row["value"][0]
        scan = [_rv(v0_ * (1 + d)) for d in np.linspace(-SCAN_HALF_WIDTH, SCAN_HALF_WIDTH, res.scan_points)
                if abs(d) > 1e-12]
    elif chk == "range":
        scan = [_rv(v) for v in np.linspace(row["lo"], row["hi"], res.range_scan)]
    skeys = [eng.want(mk(v), motion=motion) for v in scan]

    def coexist():
        out = []
        for v in fail_vals:
            hits = [s for s, k in zip(INITIAL_STATES, pkeys[v]) if _matches(row, eng.get(k))]
            if hits:
                out.append((v, hits))
        return out

    def weak():
        """Remark for a failing point read as quasi-periodic (no period, LLE below the chaos threshold)."""
        w = [(v, p) for v, p in fails if p.label == "quasi-periodic"]
        if row["kind"] != "motion" or not w:
            return ""
        v, p = w[0]
        if "chaos" in _tokens(row["stated"]) and p.lle > 0:
            return (f"; at {param}={_fmt(v)} weakly chaotic: 0 < LLE = {p.lle:.3f} < threshold "
                    f"{LLE_CHAOS_THRESHOLD:g} (read as quasi-periodic)")
        return (f"; at {param}={_fmt(v)} no period up to {MAX_PERIOD} and LLE = {p.lle:.3f} ~ 0: a torus "
                "(quasi-periodic), neither periodic nor chaotic")

    def slow():
        """Failing values where the stated state is reached after a longer transient (from rest)."""
        return [v for v in fail_vals if v in lkeys and _matches(row, eng_long.get(lkeys[v]))]

    def cause():
        return _cause() + weak()

    def _cause():
        co = coexist()
        sl = slow()
        stated = row["stated"]
        t_long = eng_long.res.transient if eng_long is not None else 0
        if chk == "point" and len(row["value"]) == 1:
            got = _short(row, fails[0][1])
            if sl:
                return (f"slow transient: {stated} after {t_long} transient periods from rest ({got} after "
                        f"{res.transient})")
            if co:
                v, hits = co[0]
                return (f"coexisting attractor: {stated} reached from (x0,v0)=({_fmt(hits[0][0])},{_fmt(hits[0][1])}) "
                        f"({len(hits)}/{len(INITIAL_STATES)} other initial states); from rest: {got}")
            hit = [v for v, k in zip(scan, skeys) if _matches(row, eng.get(k))]
            v0_ = row["value"][0]
            if hit:
                near = min(hit, key=lambda x: (abs(x - v0_), x))
                return (f"{stated} found nearby, at {param}={_fmt(near)} ({(near - v0_) / v0_:+.1%}) instead; at "
                        f"{_fmt(v0_)}: {got}")
            seen = _counts([_short(row, eng.get(k)) for k in skeys])
            return (f"{stated} reached neither from {len(INITIAL_STATES)} other initial states nor within "
                    f"+-{SCAN_HALF_WIDTH:.0%} of {param}={_fmt(v0_)} (seen: {seen})")
        parts = []
        if chk == "range":
            pts = [eng.get(k) for k in skeys]
            ok = [_matches(row, p) for p in pts]
            bad = [v for v, o in zip(scan, ok) if not o]
            bad_states = sorted({_short(row, p) for p, o in zip(pts, ok) if not o})
            parts.append(f"{stated} at {sum(ok)}/{len(scan)} values of a {len(scan)}-point scan; fails at "
                         f"{len(bad)} in {_span_text(param, bad) if bad else 'none'} ({', '.join(bad_states) or '-'})"
                         + (": boundary shifted" if bad and (bad[0] == scan[0] or bad[-1] == scan[-1]) else ""))
        elif chk == "all":
            bad = [v for v, _ in fails]
            parts.append(f"fails at {len(bad)}/{len(_values(row, res))} values, {_span_text(param, bad)} "
                         f"({_counts([_short(row, p) for _, p in fails])})")
        else:  # a list of point values
            parts.append("fails at " + ", ".join(f"{param}={_fmt(v)} ({_short(row, p)})" for v, p in fails))
        if sl:
            parts.append(f"slow transient: {stated} after {t_long} transient periods at "
                         + ", ".join(f"{param}={_fmt(v)}" for v in sl))
        if co:
            parts.append("coexisting attractor: " + "; ".join(
                f"{stated} at {param}={_fmt(v)} from (x0,v0)=({_fmt(h[0][0])},{_fmt(h[0][1])})" for v, h in co))
        elif not sl:
            parts.append(f"not reached from {len(INITIAL_STATES)} other initial states nor after {t_long} "
                         "transient periods at " + ", ".join(_fmt(v) for v in fail_vals))
        return "; ".join(parts)
    return cause


# ----------------------------------------------------------------------------------------- evaluation
def resolution(quick=False, **changes) -> Resolution:
    """resolution(quick=False, **changes) -> ``QUICK`` or ``PUBLICATION`` with some fields changed."""
    return dataclasses.replace(QUICK if quick else PUBLICATION, **changes)


def _resolution(quick, resolution):
    if resolution is not None:
        if not isinstance(resolution, Resolution):
            raise ValueError(f"resolution={resolution!r} must be a gearlib.scorecard.Resolution")
        return resolution
    return QUICK if quick else PUBLICATION


def evaluate_many(setups, quick=False, *, resolution=None, statements=None, diagnose=True) -> list:
    """evaluate_many(setups, quick=False, *, resolution=None, statements=None, diagnose=True) -> list of lists

    ``evaluate`` for several set-up functions at once: every point of every set-up goes into the same
    batched kernel calls (so set-ups sharing a stiffness/damping/friction reading share the tables)."""
    res = _resolution(quick, resolution)
    stmts = load_statements() if statements is None else list(statements)
    for s in stmts:
        _validate(s)
    setups = [paper_params if s is None else s for s in setups]
    eng = _Engine(res)
    eng_long = _Engine(dataclasses.replace(res, transient=LONG_TRANSIENT_FACTOR * res.transient))
    for setup in setups:
        for row in stmts:
            _request(eng, row, setup)
    eng.run()
    out = []
    plans = []
    for setup in setups:
        rows = []
        for row in stmts:
            computed, match, info = _judge(eng, row, setup)
            r = {"id": row["id"], "section": row["section"], "figure": row["figure"], "load": row["load"],
                 "param": row["param"],
                 "statement": row["statement"], "stated": row["stated"], "computed": computed,
                 "match": bool(match), "cause": "", "note": row["note"], "quote": row["quote"]}
            rows.append(r)
            if not match and diagnose:
                plans.append((r, _diag_plan(eng, row, setup, info, eng_long)))
        out.append(rows)
    if plans:
        eng.run()
        eng_long.run()
        for r, cause in plans:
            txt = cause()
            r["cause"] = txt + (f" (note: {r['note']})" if r["note"] else "")
    return out


def evaluate(setup=None, quick=False, *, resolution=None, statements=None, diagnose=True) -> list:
    """evaluate(setup=None, quick=False, *, resolution=None, statements=None, diagnose=True) -> list of dicts

    Evaluate every statement (default: ``load_statements()``) for the set-up function ``setup(load,
    **changes) -> Params`` (default ``gearlib.paper_params``; see ``reading_setup``): ``setup(load)`` is the
    section set-up, whose swept field (Omega, zeta or b) the scorecard replaces by each checked value; mu
    and the Fig. 5 variants (friction="none" / "ref29") go through ``setup(load, **changes)``. At publication
    resolution (``PUBLICATION``) or ``quick`` (``QUICK``), or an explicit ``resolution``.
    Returns one dict per statement: id, section, figure, load, statement, stated, computed, match (bool),
    cause (one line for every mismatch when ``diagnose``; '' for matches), note (hand-written remark from
    the table), quote. Deterministic."""
    key = _cache_key(quick, resolution, diagnose) if (setup is None and statements is None) else None
    rows = _cache_load(key)
    if rows is None:
        rows = evaluate_many([setup], quick, resolution=resolution, statements=statements, diagnose=diagnose)[0]
        _cache_store(key, rows)
    return rows


#: Folder of the on-disk cache of ``evaluate()`` results for the default set-up (``make figures`` and the
#: notebooks evaluate the same scorecard several times). The key hashes every source file of the package,
#: the statement table and the resolution, so any change recomputes. GEARLIB_NO_CACHE=1 disables it.
CACHE_DIR = Path(__file__).resolve().parents[1] / "build" / "cache"


def _cache_key(quick, resolution, diagnose):
    import hashlib
    import os

    if os.environ.get("GEARLIB_NO_CACHE"):
        return None
    h = hashlib.sha256()
    for f in sorted(Path(__file__).parent.rglob("*")):
        if f.suffix in (".py", ".csv") and "__pycache__" not in f.parts:
            h.update(f.name.encode())
            h.update(f.read_bytes())
    h.update(repr((bool(quick), resolution, bool(diagnose))).encode())
    return h.hexdigest()[:24]


def _cache_load(key):
    import json

    if key is None:
        return None
    f = CACHE_DIR / f"scorecard-{key}.json"
    try:
        return json.loads(f.read_text())
    except (OSError, ValueError):
        return None


def _cache_store(key, rows):
    import json

    if key is None:
        return
    try:
        CACHE_DIR.mkdir(parents=True, exist_ok=True)
        tmp = CACHE_DIR / f".scorecard-{key}.tmp"
        tmp.write_text(json.dumps(rows))
        tmp.replace(CACHE_DIR / f"scorecard-{key}.json")
    except OSError:
        pass


# ----------------------------------------------------------------------------------------- output
def score(rows):
    """score(rows) -> (matched, total)."""
    return sum(bool(r["match"]) for r in rows), len(rows)


def summary(rows) -> str:
    """summary(rows) -> 'scorecard: 38/45 statements matched (84.4%)'."""
    m, n = score(rows)
    return f"scorecard: {m}/{n} statements matched ({100.0 * m / n if n else 0.0:.1f}%)"


def to_frame(rows):
    """to_frame(rows) -> pandas.DataFrame with the rows' columns."""
    import pandas as pd
    return pd.DataFrame(list(rows))


#: The swept parameter of each results section (Conclusion rows join the section of their parameter).
SECTION_PARAM = {"3.1": "mu", "3.2": "Omega", "3.3": "zeta", "3.4": "b"}


def section_rows(rows, section, conclusion=True):
    """section_rows(rows, section, conclusion=True) -> the rows of one section ('3.1' ... '3.4', or '4' /
    'Conclusion'). With ``conclusion`` (default) the Conclusion's statements about the section's swept
    parameter (Omega for 3.2, zeta for 3.3, b for 3.4) are included after the section's own rows."""
    sec = "4" if str(section).lower().startswith("conc") else str(section)
    own = [r for r in rows if r["section"] == sec]
    if conclusion and sec in SECTION_PARAM:
        own += [r for r in rows if r["section"] == "4" and r.get("param") == SECTION_PARAM[sec]]
    return own


def mismatches(rows):
    """mismatches(rows) -> the rows that do not match."""
    return [r for r in rows if not r["match"]]


def _cell(x):
    s = "" if x is None else str(x)
    return s.replace("|", "\\|").replace("\n", " ")


def to_markdown(rows, columns=("id", "figure", "load", "statement", "computed", "match", "cause")) -> str:
    """to_markdown(rows, columns=(...)) -> a markdown table of dicts (a ``match`` column shown as 'yes' /
    '**no**', floats with 4 significant digits, NaN empty)."""
    lines = ["| " + " | ".join(columns) + " |", "|" + "|".join("---" for _ in columns) + "|"]
    for r in rows:
        cells = []
        for c in columns:
            v = r.get(c, "")
            if c == "match":
                v = "yes" if v else "**no**"
            elif isinstance(v, float):
                v = "" if math.isnan(v) else f"{v:.4g}"
            cells.append(_cell(v))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _table_markdown(table):
    if table is None:
        return ""
    recs = table.to_dict("records") if hasattr(table, "to_dict") else list(table)
    return to_markdown(recs, columns=tuple(recs[0].keys())) if recs else ""


def write_report(rows, path="reports/reproduction.md", identification=None, title="Reproduction scorecard",
                 setup_text=None, resolution_text=None) -> str:
    """write_report(rows, path="reports/reproduction.md", identification=None, ...) -> path

    Markdown report: the summary line, one table per section, the list of mismatches with their causes
    and (optional) the parameter-identification table (DataFrame or list of dicts). No timestamps: the
    same rows give the same file."""
    out = [f"# {title}", "", summary(rows), ""]
    if setup_text:
        out += [f"Set-up: {setup_text}", ""]
    if resolution_text:
        out += [f"Resolution: {resolution_text}", ""]
    out += ["Statements: `gearlib/data/paper_statements.csv` (quotes of the paper's text); evaluation: "
            "`gearlib.scorecard.evaluate`.", ""]
    for sec in SECTIONS:
        sr = section_rows(rows, sec, conclusion=False)
        if not sr:
            continue
        m, n = score(sr)
        out += [f"## {SECTION_TITLES[sec]} ({m}/{n})", "", to_markdown(sr), ""]
    mm = mismatches(rows)
    out += [f"## Mismatches ({len(mm)})", ""]
    out += [f"- **{r['id']}** {r['statement']}: computed {r['computed']}. Likely cause: {r['cause']}" for r in mm]
    if not mm:
        out.append("none")
    out.append("")
    if identification is not None:
        out += ["## Parameter identification", "", _table_markdown(identification), ""]
    text = "\n".join(out)
    folder = os.path.dirname(os.fspath(path))
    if folder:
        os.makedirs(folder, exist_ok=True)
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(text)
    return os.fspath(path)


# ----------------------------------------------------------------------------------------- identification
#: Candidate readings scored by ``identify``.
IDENTIFICATION_GRID = {
    "damping": DAMPING_MODELS,
    "stiffness": STIFFNESS_MODELS,
    "Fm": (0.06, 0.08, 0.1, 0.12, 0.15, 0.2),
    "phi": (0.0, 0.5 * math.pi, math.pi, 1.5 * math.pi),
}
#: Bore ratios (bore radius / root radius, ``GearPair.bore_ratio``; not given by the paper) for the optional
#: bore-ratio stage of ``identify``: ``identify(grid={"bore_ratio": BORE_RATIOS})``. Off by default.
BORE_RATIOS = (0.3, 0.4, 0.5, 0.6, 0.7, 0.8)
#: Printed force ratios Fm/Fa of the two loads.
FORCE_RATIO = {load: v["Fm"] / v["Fa"] for load, v in PAPER_LOADS.items()}


def reading_setup(damping="mean", stiffness="potential-energy", Fm=0.1, phi=0.0, bore_ratio=None):
    """reading_setup(damping="mean", stiffness="potential-energy", Fm=0.1, phi=0.0, bore_ratio=None)
    -> setup(load, **changes)

    A set-up function for ``evaluate``: ``paper_params(load)`` with the given damping reading, stiffness
    model, mean load Fm (Fa = Fm / (Fm/Fa), the printed ratio 0.5 light, 2 heavy), excitation phase and,
    unless None, the gear's bore ratio (``paper_gear().replace(bore_ratio=...)``; it changes the shape of
    the potential-energy pair stiffness)."""
    if damping not in DAMPING_MODELS:
        raise ValueError(f"damping={damping!r}, allowed: {', '.join(DAMPING_MODELS)}")
    if stiffness not in STIFFNESS_MODELS:
        raise ValueError(f"stiffness={stiffness!r}, allowed: {', '.join(STIFFNESS_MODELS)}")
    extra = {} if bore_ratio is None else {"gear": paper_gear().replace(bore_ratio=float(bore_ratio))}

    def setup(load, **changes):
        base = paper_params(load)
        p = base.replace(damping=damping, stiffness=stiffness, Fm=float(Fm), Fa=float(Fm) / FORCE_RATIO[load],
                         phi=float(phi), **extra)
        return p.replace(**changes) if changes else p
    setup.reading = {"damping": damping, "stiffness": stiffness, "Fm": float(Fm), "phi": float(phi)}
    if bore_ratio is not None:
        setup.reading["bore_ratio"] = float(bore_ratio)
    return setup


def _phi_text(phi):
    k = phi / (0.5 * math.pi)
    return {0: "0", 1: "pi/2", 2: "pi", 3: "3pi/2"}.get(int(round(k)), f"{phi:.3g}") if abs(k - round(k)) < 1e-9 \
        else f"{phi:.3g}"


def _bore_matters(stiffness, bore_ratio):
    """Whether the bore ratio changes the normalised pair stiffness of a stiffness model (it does not for
    the models that only use k_m and the contact ratio, e.g. 'rectangular', 'constant')."""
    from .stiffness import pair_stiffness
    u = np.linspace(0.0, 2.0, 101)
    g0 = paper_gear()
    return not np.allclose(pair_stiffness(g0, stiffness, u),
                           pair_stiffness(g0.replace(bore_ratio=float(bore_ratio)), stiffness, u), rtol=1e-9, atol=0)


def identify(quick=True, *, resolution=None, grid=None, top=2, robustness=0.05, statements=None):
    """identify(quick=True, *, resolution=None, grid=None, top=2, robustness=0.05, statements=None)
    -> pandas.DataFrame

    Staged search of the candidate readings (``IDENTIFICATION_GRID``, overridable by ``grid``) scored by
    the scorecard (no diagnosis), each stage one batched evaluation:

    1. every damping reading x stiffness model at Fm = 0.1, phi = 0;
    2. the Fm scale (Fm/Fa fixed at the printed ratios) for the ``top`` best so far;
    3. the excitation phase phi for the ``top`` best so far;
    4. (optional, only if ``grid`` has a ``"bore_ratio"`` tuple, e.g. ``BORE_RATIOS``) the gear's bore
       ratio for the ``top`` best so far (the other rows keep the default gear, bore ratio 0.5);
    5. robustness of the ``top`` best: the score at Fm * (1 -+ ``robustness``), reported as ``score_nbhd``
       (mean score [%] over Fm * (1 - r, 1, 1 + r)); these neighbours are not candidates themselves.

    Rows: stage, damping, stiffness, Fm, Fa_light, phi, [bore_ratio, with stage 4 only,] matched, total,
    score [%], score_nbhd (NaN where not computed), sorted by score (ties: earlier stage, then grid order). ``best_reading`` picks the
    best-supported reading from it (the best ``score_nbhd``).
    ``table.attrs``: ``never_matched`` (ids no evaluated reading reproduces, neighbours included),
    ``best_unmatched`` (ids the top-scoring reading misses), ``reproduced_by`` (for every id, the
    candidate readings that reproduce it, with their scores, in evaluation order) and ``evaluated`` (readings scored).
    """
    import pandas as pd
    res = _resolution(quick, resolution)
    g = dict(IDENTIFICATION_GRID, **(grid or {}))
    stmts = load_statements() if statements is None else list(statements)
    scored = {}
    matched = {}
    order = []

    def run(readings):
        new = [r for r in dict.fromkeys(readings) if r not in scored]
        if new:
            rows = evaluate_many([reading_setup(*r) for r in new], resolution=res, statements=stmts,
                                 diagnose=False)
            for r, rr in zip(new, rows):
                scored[r] = score(rr)
                matched[r] = {x["id"] for x in rr if x["match"]}
        return new

    def ranked():
        return sorted(order, key=lambda r: (-scored[r][0], stage[r], order.index(r)))

    stage = {}

    def candidates(st, readings):
        for r in run(readings):
            stage[r] = st
            order.append(r)

    fm0 = 0.1 if 0.1 in g["Fm"] else g["Fm"][0]
    ph0 = g["phi"][0]
    candidates(1, [(d, s, fm0, ph0) for d in g["damping"] for s in g["stiffness"]])
    candidates(2, [(d, s, fm, ph) for d, s, _, ph in ranked()[:top] for fm in g["Fm"]])
    candidates(3, [(d, s, fm, ph) for d, s, fm, _ in ranked()[:top] for ph in g["phi"]])
    bores = tuple(float(x) for x in (g.get("bore_ratio") or ()))
    if bores:
        br0 = paper_gear().bore_ratio  # the default gear: the reading already scored, no 5th element
        candidates(4, [(d, s, fm, ph) if br == br0 or not _bore_matters(s, br) else (d, s, fm, ph, br)
                       for d, s, fm, ph, *_ in ranked()[:top] for br in bores])
    nb = {}
    if robustness:
        best = ranked()[:top]
        near = {r: [(r[0], r[1], _rv(r[2] * (1 + k * robustness))) + tuple(r[3:]) for k in (-1, 1)] for r in best}
        run([q for qs in near.values() for q in qs])
        for r, qs in near.items():
            nb[r] = round(100.0 * np.mean([scored[q][0] / scored[q][1] for q in [r] + qs]), 1)
    bore_of = lambda r: r[4] if len(r) > 4 else paper_gear().bore_ratio  # noqa: E731
    recs = []
    for r in ranked():
        m, n = scored[r]
        rec = {"stage": stage[r], "damping": r[0], "stiffness": r[1], "Fm": r[2],
               "Fa_light": _rv(r[2] / FORCE_RATIO["light"]), "phi": _phi_text(r[3])}
        if bores:
            rec["bore_ratio"] = bore_of(r)
        rec.update({"matched": m, "total": n, "score": round(100.0 * m / n, 1), "score_nbhd": nb.get(r, math.nan)})
        recs.append(rec)
    table = pd.DataFrame(recs)
    ids = [r["id"] for r in stmts]
    anyone = set().union(*matched.values()) if matched else set()
    best = ranked()[0] if order else None
    table.attrs["never_matched"] = [i for i in ids if i not in anyone]
    table.attrs["best_unmatched"] = [i for i in ids if best is not None and i not in matched[best]]
    table.attrs["evaluated"] = len(scored)
    lab = lambda r: (f"{r[0]}/{r[1]}/Fm={_fmt(r[2])}/phi={_phi_text(r[3])}"  # noqa: E731
                     + (f"/bore={_fmt(r[4])}" if len(r) > 4 else ""))
    table.attrs["reproduced_by"] = {i: [(lab(r), round(100.0 * scored[r][0] / scored[r][1], 1)) for r in order
                                        if i in matched[r]] for i in ids}
    return table


def best_reading(table) -> dict:
    """best_reading(identify_table) -> dict(damping=, stiffness=, Fm=, phi=) (phi in rad; plus bore_ratio=
    if the table has the optional bore-ratio column), accepted by ``reading_setup(**best)``.

    The best-supported reading: among the rows whose ``score_nbhd`` (mean score over the Fm neighbourhood)
    was computed, the one with the highest ``score_nbhd`` (ties: the higher score, then table order), so a
    reading that wins by a statement or two only at one exact Fm does not beat one that holds up around it;
    without ``score_nbhd`` values, the top row."""
    cand = table[table["score_nbhd"].notna()] if "score_nbhd" in table else table.iloc[:0]
    if len(cand):
        order = sorted(range(len(cand)), key=lambda i: (-float(cand["score_nbhd"].iloc[i]),
                                                         -float(cand["score"].iloc[i]), i))
        r = cand.iloc[order[0]]
    else:
        r = table.iloc[0]
    phi = {"0": 0.0, "pi/2": 0.5 * math.pi, "pi": math.pi, "3pi/2": 1.5 * math.pi}.get(str(r["phi"]))
    out = {"damping": str(r["damping"]), "stiffness": str(r["stiffness"]), "Fm": float(r["Fm"]),
           "phi": float(r["phi"]) if phi is None else phi}
    if "bore_ratio" in table:
        out["bore_ratio"] = float(r["bore_ratio"])
    return out
