"""The names of motions: the kinds, the one table of labels (``motion_label``) and the result types of
the labelling rule (``Motion`` of a response, ``Decision`` of a record)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .impact import IMPACT_STATES


MOTION_KINDS = ("periodic", "quasi-periodic", "chaotic", "diverged")


def motion_label(kind, period=None) -> str:
    """motion_label(kind, period=None) -> the label of a motion: "P<period>" for kind "periodic", "chaos" for
    "chaotic", else the kind itself ("quasi-periodic", "diverged"): the one table of labels (``Motion.label``,
    ``Decision.label``, maps, basins, bifurcation paths, orbits, figures)."""
    if kind == "periodic":
        return f"P{int(period)}"
    if kind == "chaotic":
        return "chaos"
    return kind


@dataclass(frozen=True)
class Motion:
    """Motion state of one response.

    kind: "periodic" | "quasi-periodic" | "chaotic" | "diverged"; period: smallest Poincare period (int)
    or None; impact: "none" | "single-sided" | "double-sided" (None when diverged); lle: largest Lyapunov
    exponent per unit tau (nan if unknown); Fk_min, Fk_max: extremes of the dynamic load (eq. 18);
    K01: 0-1 test value (nan when not computed: it is computed only when no period was found);
    rate: where the record was still converging to the period-``period`` orbit (``decision``), the fitted
    contraction factor per mesh period of its Poincare sequence (nan otherwise).
    ``label``: "P5", "chaos", "quasi-periodic", "diverged".
    """
    kind: str
    period: int | None = None
    impact: str | None = None
    lle: float = math.nan
    Fk_min: float = math.nan
    Fk_max: float = math.nan
    K01: float = math.nan
    rate: float = math.nan

    def __post_init__(self):
        if self.kind not in MOTION_KINDS:
            raise ValueError(f"Motion.kind={self.kind!r} must be one of {MOTION_KINDS}")
        if self.impact is not None and self.impact not in IMPACT_STATES:
            raise ValueError(f"Motion.impact={self.impact!r} must be one of {IMPACT_STATES} or None")
        if self.kind == "periodic" and not (isinstance(self.period, (int, np.integer)) and self.period >= 1):
            raise ValueError(f"Motion: a periodic motion needs a period >= 1, got {self.period!r}")

    @property
    def label(self) -> str:
        return motion_label(self.kind, self.period)

    @property
    def converging(self) -> bool:
        """Whether the record was still contracting onto the orbit (the label is its limit)."""
        return math.isfinite(self.rate)


class Decision(NamedTuple):
    """Decision(kind, period, K01, rate, confirmed): the result of the labelling rule (``decision``).

    kind, period, K01 as in ``Motion``; rate: the contraction factor per mesh period where the label is the
    limit of a still-contracting record (nan otherwise); confirmed: True/False when ``multipliers`` were
    given for a still-contracting record (the orbit they belong to is stable / is not), else None."""
    kind: str
    period: int | None
    K01: float
    rate: float = math.nan
    confirmed: bool | None = None

    @property
    def label(self) -> str:
        return motion_label(self.kind, self.period)


def unresolved(kind) -> bool:
    """unresolved(kind) -> bool: True for "quasi-periodic": no period, no contraction onto an orbit and an
    exponent within the chaos bound (an invariant torus, or a record that leaves the motion open)."""
    return kind == "quasi-periodic"
