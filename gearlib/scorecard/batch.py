"""The points every statement needs, de-duplicated and run through the engine in one batch per table group.

A point is a ``Spec`` (the set-up's Params with the swept field replaced by a value) started from (x0, v0).
``Batch.want`` collects points, ``Batch.run`` integrates the pending ones with ``engine.run_batch`` and
``engine.lyapunov_many`` (one call per group of shared coefficient tables, ``engine.groups``; each group one
``engine.Points``, validated at once, so no Params is built per point) and ``Batch.get`` returns a point's ``State``.

The state of a point, from the paper's initial state X = X' = 0 (Secs. 3.2-3.4): Poincare points over
``record`` periods after ``transient`` periods; the period by ``analysis.detect_period``; for a point without
a period whose motion label is needed, the largest Lyapunov exponent (from the final state, over
``lle_periods``) and the label by ``analysis.decide`` (the rule of ``classify`` / ``sweep_labels``); the
impact state from the integrator's extremes (``analysis.impact_state``). A point ``decide`` leaves
unresolved (``analysis.unresolved``: no period, |LLE| <= threshold) is continued for
``analysis.MARGINAL_EXTENSION`` x transient periods and classified again, with an exponent averaged over
MARGINAL_EXTENSION x ``lle_periods``: next to a period doubling the orbit converges too slowly for the first
record, and at very low damping a periodic orbit's exponent (about -zeta) is inside the threshold band.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ..analysis import (MARGINAL_EXTENSION, MAX_PERIOD, PERIOD_RTOL, Motion, decide, detect_period, impact_state,
                        unresolved)
from ..engine import POINT_FIELDS, Points, groups, lyapunov_many, run_batch
from ..model import FLOAT_FIELDS, Params
from ..validate import number
from .statements import loads, values

__all__ = ["Spec", "State", "Batch", "SetupMemo", "point_spec", "fig5_specs", "request"]


class Spec(NamedTuple):
    """Spec(base, name, value): the Params ``base`` with the field ``name`` replaced by ``value`` (``name``
    None: ``base`` itself). Hashable: with its initial state, the key of a point. Reads as a Params (``spec.b``
    is the value where b is swept, else ``base.b``), so ``engine.groups`` groups specs by their tables."""
    base: Params
    name: str | None
    value: float | None

    def __getattr__(self, f):
        return self.value if f == self.name else getattr(self.base, f)


@dataclass(frozen=True)
class State:
    """State(kind, label, impact, lle, x_min, x_max): the computed state of one point.

    kind: ``analysis.decide``'s kind, "diverged", or None when the motion was not needed (label "?");
    label: "P3", "chaos", "quasi-periodic", "diverged" or "?"; impact: "none", "single-sided",
    "double-sided" or "n/a" (diverged)."""
    kind: str | None
    label: str
    impact: str
    lle: float
    x_min: float
    x_max: float

    @property
    def ptp(self):
        return self.x_max - self.x_min


_DIVERGED = State("diverged", "diverged", "n/a", math.nan, math.nan, math.nan)


class SetupMemo:
    """SetupMemo(): ``setup(load, **changes)`` once per set-up function, load and changes."""

    def __init__(self):
        self._memo = {}

    def __call__(self, setup, load, **changes) -> Params:
        key = (id(setup), load, tuple(sorted(changes.items())))
        hit = self._memo.get(key)
        if hit is None or hit[0] is not setup:   # the set-up is kept, so its id is not reused
            hit = self._memo[key] = (setup, setup(load, **changes))
        return hit[1]


def point_spec(base_of, setup, row, load, v) -> Spec:
    """point_spec(base_of, setup, row, load, v) -> Spec of statement ``row`` at value ``v`` of its swept field
    (range: ``model.FLOAT_FIELDS``; ValueError names the statement). mu enters the coefficient tables, so a
    mu value is a set-up of its own, ``setup(load, mu=v)``; ``base_of`` is a ``SetupMemo``."""
    name = row["param"]
    lo, hi, lo_open = FLOAT_FIELDS[name]
    try:
        v = number(name, v, lo, hi, lo_open=lo_open)
    except ValueError as exc:
        raise ValueError(f"statement {row['id']}: {exc}") from None
    if name == "mu":
        return Spec(base_of(setup, load, mu=v), None, None)
    return Spec(base_of(setup, load), name, v)


def fig5_specs(base_of, setup) -> dict:
    """fig5_specs(base_of, setup) -> {"X": proposed model, "P": friction-free, "Y": ref. 29 friction} (Fig. 5b,
    light load)."""
    return {"X": Spec(base_of(setup, "light"), None, None),
            "P": Spec(base_of(setup, "light", mu=0.0, friction="none"), None, None),
            "Y": Spec(base_of(setup, "light", friction="ref29"), None, None)}


def request(batch, row, setup) -> None:
    """request(batch, row, setup): want every point statement ``row`` is judged on (the motion label only for
    motion statements; the Fig. 5a comparison integrates by itself, ``validation.compare_ks``)."""
    if row["check"] == "fig5":
        if row["stated"] != "equals K&S":
            for spec in fig5_specs(batch.base_of, setup).values():
                batch.want(spec, motion=False)
        return
    for load in loads(row):
        for v in values(row, batch.res):
            batch.want(point_spec(batch.base_of, setup, row, load, v), motion=row["kind"] == "motion")


def _points(specs):
    """The specs split by shared coefficient tables (``engine.groups``): list of (Points, index array)."""
    out = []
    for group, idx in groups(specs):
        arrays = {f: np.array([getattr(s, f) for s in group], dtype=float) for f in POINT_FIELDS}
        out.append((Points.of(group[0].base, **arrays), idx))
    return out


class Batch:
    """Batch(res, base_of=None): points collected by ``want``, integrated by ``run``, read by ``get``.

    ``res`` is the ``Resolution``; ``base_of`` the ``SetupMemo`` shared by the batches of one evaluation."""

    def __init__(self, res, base_of=None):
        self.res = res
        self.base_of = base_of if base_of is not None else SetupMemo()
        self.done = {}
        self.pending = {}

    def want(self, spec, x0=0.0, v0=0.0, motion=True):
        """want(spec, x0=0.0, v0=0.0, motion=True) -> key: the point is computed by the next ``run`` unless
        known (again if its motion label is now needed and was not computed)."""
        key = (spec, float(x0), float(v0))
        if key in self.done:
            if motion and self.done[key].label == "?":
                self.pending[key] = True
        else:
            self.pending[key] = self.pending.get(key, False) or motion
        return key

    def get(self, key) -> State:
        return self.done[key]

    def run(self) -> None:
        """Integrate every pending point, then continue the unresolved ones (``analysis.unresolved``)."""
        if not self.pending:
            return
        keys = list(self.pending)
        need_motion = [self.pending[k] for k in keys]
        self.pending = {}
        X0 = np.array([k[1] for k in keys])
        V0 = np.array([k[2] for k in keys])
        states, final = self._classify(keys, X0, V0, need_motion, self.res.transient, self.res.lle_periods)
        self.done.update(zip(keys, states))
        idx = [i for i, k in enumerate(keys) if unresolved(self.done[k].kind)]
        if idx:
            again, _ = self._classify([keys[i] for i in idx], final[idx, 0], final[idx, 1], [True] * len(idx),
                                      MARGINAL_EXTENSION * self.res.transient,
                                      MARGINAL_EXTENSION * self.res.lle_periods)
            for i, st in zip(idx, again):
                if st.label != "diverged":   # else keep the first classification
                    self.done[keys[i]] = st

    def _classify(self, keys, X0, V0, need_motion, transient, lle_periods):
        """One pass from (X0, V0): ``transient`` periods, ``res.record`` recorded. Returns (states, final)."""
        S, P = self.res.steps_per_period, len(keys)
        tables = _points([k[0] for k in keys])
        out = {"poincare_X": np.empty((P, self.res.record)), "poincare_V": np.empty((P, self.res.record)),
               "extremes": np.empty((P, 4)), "status": np.empty(P, np.int64), "final": np.empty((P, 2))}
        for pts, idx in tables:
            r = run_batch(pts, X0[idx], V0[idx], transient=transient, periods=self.res.record, steps_per_period=S)
            for name, a in out.items():
                a[idx] = r[name]
        pX, pV, ext, status = out["poincare_X"], out["poincare_V"], out["extremes"], out["status"]
        period = [None if status[i] != 0 else
                  detect_period(np.column_stack([pX[i], pV[i]]), max_period=MAX_PERIOD, rtol=PERIOD_RTOL)
                  for i in range(P)]
        lle = np.full(P, np.nan)
        todo = np.array([status[i] == 0 and period[i] is None and need_motion[i] for i in range(P)], dtype=bool)
        for pts, idx in tables:
            sel = todo[idx]
            if sel.any():
                fin = out["final"][idx[sel]]
                lle[idx[sel]] = lyapunov_many(pts.take(np.flatnonzero(sel)), fin[:, 0], fin[:, 1], transient=0,
                                              periods=lle_periods, steps_per_period=S)
        states = []
        for i, spec in enumerate(k[0] for k in keys):
            if status[i] != 0 or not np.all(np.isfinite(ext[i, :2])):
                states.append(_DIVERGED)
                continue
            if period[i] is not None:
                kind, label = "periodic", f"P{period[i]}"
            elif need_motion[i]:
                kind, per, _ = decide(np.column_stack([pX[i], pV[i]]), lle[i], k01=False)
                label = Motion(kind, per).label
            else:
                kind, label = None, "?"
            imp = impact_state(ext[i, 0], ext[i, 1], spec.b)
            states.append(State(kind, label, str(imp), float(lle[i]), float(ext[i, 0]), float(ext[i, 1])))
        return states, out["final"]
