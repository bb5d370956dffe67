"""The attractor each initial state reaches, with early stopping: the mapper of ``basins`` and ``fractions``.

A state is integrated, checked every ``engine.AUTO_BLOCK`` mesh periods (``engine.adaptive.run_until``), and
stops as soon as its Poincare sequence (``kernels.stopping``, in this order)

* is within a radius of an attractor already known at this parameter value (**proximity**, as
  Attractors.jl's ``AttractorsViaProximity``; Datseris, Rossi & Wagemakers, "Framework for global stability
  analysis of dynamical systems", Chaos 33 (2023) 073151): then it belongs to that attractor;
* has converged to a period-n orbit (**convergence**: the rule of the adaptive transient,
  ``analysis.converged_period``, to 1e-10 of the orbit size);
* has been recurrent long enough to be called chaotic or quasi-periodic (**recurrence**: after REC_MIN
  periods its last 2 REC_HALF points are not even loosely periodic and their two halves are one cloud of the
  same extent, contracting at no lag (LAG_RATIO); cf. the finite-state machine of
  ``AttractorsViaRecurrences``, which counts revisits of grid cells: here the Poincare points themselves are
  compared, with the cloud rule below);
* or it has run ``budget`` periods: it then records ``periods`` Poincare points, as a fixed run does.

A known attractor is a Poincare set: the p points of a period-p orbit or a cloud of points. Its radius:
PROXIMITY_RTOL of max(1, the spread of the known sets) for an orbit (each of its last max(2 p, 8) points that
close, and approaching), NN_FACTOR of its mean nearest-neighbour spacing for a cloud (the mean over its last
CLOUD_HITS points), never more than SEPARATION of the distance to the nearest other known attractor
(Attractors.jl's default radius is a tenth of the smallest distance between attractors). Only states whose
sequence stops by convergence, recurrence or the budget can add attractors (``group``, the rule of
``group_attractors``). The known attractors are fixed before a batch starts (``Known``), and every rule
looks at one state's own points, so each state's result is bit-identical whatever the batch, the chunks or
the thread count.

Poincare sets are grouped into attractors by their sets, not their labels (two period-1 orbits are two
attractors):

* a periodic set (its p orbit points: the set does not depend on the phase at which the record began)
  joins an attractor of the same period whose set agrees (Hausdorff distance in the max-norm) within
  SET_RTOL of max(1, the largest spread of the sets) (an absolute floor: where every attractor is a period-1
  orbit the spread is round-off, and a relative tolerance alone split one P1 into many);
* a cloud joins a cloud attractor when the two clouds are within NN_FACTOR mean nearest-neighbour spacings
  of each other in both directions (a symmetric mean-distance criterion; cf. the Hausdorff distance used to
  compare attractors, e.g. Nusse & Yorke, "Dynamics: Numerical Explorations", 1998, Ch. 5 on basins).

Sets are assigned greedily in order (deterministic). The attractors found by states that did not settle
(recurrent, or at the budget) are checked by longer records (``recheck``): parts of one intermittent chaotic
attractor merge, and a slow approach to a settled orbit joins it. Each attractor is described
(``describe``) from one member's state at its stop: ``periods`` recorded Poincare points, the labelling rule
``analysis.decide`` with its largest Lyapunov exponent (``engine.lyapunov_many`` from the record's final
state, as ``state`` computes it) and the impact state of the record's extremes (``analysis.impact_codes``);
two attractors the labelling rule calls the same period-p orbit, with records whose limits agree within
SET_RTOL, are one (``same_orbits``: next to a flip no state settles within any budget).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import engine as _engine
from ..analysis import (CONVERGED_RTOL, CONVERGED_WINDOW, MAX_PERIOD, MOTION_KINDS, PERIOD_RTOL, PERIOD_RTOL_LOOSE,
                        decide, detect_period, impact_codes)
from ..engine.points import _take
from ..engine.settings import AUTO_BLOCK, LLE_PERIODS, LLE_TRANSIENT, STEPS_PER_PERIOD

#: Periodic sets agree within this fraction of the largest spread of the Poincare sets grouped.
SET_RTOL = 1e-3
#: Clouds: same attractor when their mutual mean nearest-neighbour distance is below this many of their own
#: mean nearest-neighbour spacings.
NN_FACTOR = 3.0
#: Proximity radius of a known periodic orbit, relative to max(1, spread of the known sets): the loose
#: period tolerance (``analysis.PERIOD_RTOL_LOOSE``), at which a sequence with a negative exponent is already
#: labelled by the orbit it converges to.
PROXIMITY_RTOL = PERIOD_RTOL_LOOSE
#: A proximity radius is at most this fraction of the distance to the nearest other known attractor.
SEPARATION = 0.1
#: Points of a sequence whose mean distance to a known cloud decides proximity to it.
CLOUD_HITS = 64
#: Recurrence: checked from this many periods on, over the last 2 REC_HALF points (the history the
#: convergence rule keeps: MAX_PERIOD + 2 MAX_PERIOD = 192), the halves' extents within EXTENT_RATIO.
REC_MIN = 200
REC_HALF = 96
EXTENT_RATIO = 0.8
#: Recurrence: no lag's mean difference may fall below this fraction from the first half to the second.
LAG_RATIO = 0.5
#: Poincare points recorded per attractor found by a state that did not settle (``recheck``).
CLOUD_RECORD = 1000
#: ``_approached``: stretches of a record whose mean distances to an orbit must fall one after the other, and
#: the least fall from the first to the last (to this fraction).
APPROACH_SEGMENTS = 8
APPROACH_DROP = 0.9
#: Largest cloud of a known attractor (``Known.of``).
KNOWN_CLOUD = 256
#: Why a state stopped (``settle``'s ``reason``).
REASONS = ("budget", "near", "converged", "recurrent", "diverged")


def _cell_period(pts):
    """The period of a record (``detect_period``: strict, else the loose tolerance on its last half, for a
    record still converging), or None."""
    p = detect_period(pts, rtol=PERIOD_RTOL)
    if p is None and len(pts) >= 8:
        p = detect_period(pts[len(pts) // 2:], rtol=PERIOD_RTOL_LOOSE)
    return p


def _orbit_set(pts, p):
    s = pts[-p:]
    return s[np.lexsort((s[:, 1], s[:, 0]))]


def _distances(a, b):
    """(len(a), len(b)) Euclidean distances between the points of two clouds."""
    return np.sqrt(((a[:, None, :] - b[None, :, :]) ** 2).sum(axis=2))


def _hausdorff(a, b) -> float:
    """The Hausdorff distance of two point sets in the max-norm (each point of one within it of a point of
    the other, for X and V): for two orbits, their sorted points' largest difference, without depending on
    the order the sort gives points of nearly equal X (a P6 next to the P3 it doubled: pairs 1e-7 apart)."""
    d = np.abs(a[:, None, :] - b[None, :, :]).max(axis=2)
    return float(max(d.min(axis=1).max(), d.min(axis=0).max()))


def _spacing(a):
    """Mean nearest-neighbour spacing of a cloud (each point's nearest other point)."""
    if len(a) < 2:
        return 0.0
    d = _distances(a, a)
    d[np.arange(len(a)), np.arange(len(a))] = np.inf
    return float(d.min(axis=1).mean())


def _finite(pts):
    pts = np.asarray(pts, dtype=float).reshape(-1, 2)
    return pts[np.all(np.isfinite(pts), axis=1)]


def _set_of(points, period=None):
    """The Poincare set of a record (n, 2), NaN rows dropped, and its period: (period, set).

    Its p orbit points sorted when it repeats with period p, else the record itself as a cloud (period 0). p is
    the record's ``_cell_period``, or for a sequence converged with repeat n (``period``: the convergence rule,
    which accepts n = 2 for a period-1 orbit still alternating by 1e-10 next to a flip) the smallest period of
    its points at PERIOD_RTOL (at most n).
    """
    pts = _finite(points)
    if period is None:
        period = _cell_period(pts) if len(pts) >= 2 else None
    elif len(pts) >= 2:   # a converged sequence repeats after n; its orbit may be shorter (next to a flip)
        period = detect_period(pts, max_period=int(period), rtol=PERIOD_RTOL) or int(period)
    if period:
        return int(period), _orbit_set(pts, int(period))
    return 0, pts


def _set_distance(a, b) -> float:
    """The max of the two directed mean nearest-neighbour distances between the Poincare sets a and b.

    0 for equal sets ((n, 2) arrays): the symmetric mean distance of the cloud rule.
    """
    d = _distances(a, b)
    return max(float(d.min(axis=1).mean()), float(d.min(axis=0).mean()))


@dataclass
class Groups:
    """Attractors grouped from Poincare sets (``group``): each attractor's set, period and first member.

    Parameters
    ----------
    sets : list, optional
        Each attractor's Poincare set (its first member's), (m, 2) arrays.
    periods : list, optional
        Each attractor's period (0: a cloud).
    spacing : list, optional
        Each cloud's mean nearest-neighbour spacing (0 for an orbit).
    first : list, optional
        Each attractor's first member (-1: a known attractor no member reached).
    scale : float, default 1.0
        The largest spread of the sets (the periodic sets are compared at SET_RTOL of it).
    """
    sets: list = field(default_factory=list)
    periods: list = field(default_factory=list)
    spacing: list = field(default_factory=list)
    first: list = field(default_factory=list)
    scale: float = 1.0

    def __len__(self):
        return len(self.sets)

    def add(self, s, p, member):
        """Add an attractor.

        Parameters
        ----------
        s : ndarray of shape (m, 2)
            Its Poincare set.
        p : int
            Its period (0: a cloud).
        member : int
            Its first member (-1: none).

        Returns
        -------
        int
            The attractor's index.
        """
        self.sets.append(s)
        self.periods.append(int(p))
        self.spacing.append(_spacing(s) if not p else 0.0)
        self.first.append(int(member))
        return len(self.sets) - 1

    def find(self, s, p) -> int:
        """The attractor the set (p, s) belongs to by the module's rule, or -1.

        A periodic set joins an attractor of the same period whose set agrees within SET_RTOL of ``scale``
        (Hausdorff distance in the max-norm); a cloud joins a cloud attractor within NN_FACTOR mean
        nearest-neighbour spacings of it in both directions.

        Parameters
        ----------
        s : ndarray of shape (m, 2)
            The Poincare set.
        p : int
            Its period (0: a cloud).

        Returns
        -------
        int
            The attractor's index, or -1.
        """
        if p:
            for k, (q, t) in enumerate(zip(self.periods, self.sets)):
                if q == p and _hausdorff(t, s) <= SET_RTOL * self.scale:
                    return k
            return -1
        own = _spacing(s)
        for k, (q, t) in enumerate(zip(self.periods, self.sets)):
            if q:
                continue
            d = _distances(s, t)
            gap = max(float(d.min(axis=1).mean()), float(d.min(axis=0).mean()))
            if gap <= NN_FACTOR * max(own, self.spacing[k]):
                return k
        return -1


def _spread(sets):
    """max(1, the largest spread (max - min of X or of V) of the sets): the scale tolerances are relative to
    (an absolute floor for attractors smaller than 1, as ``analysis.detect_period``'s max(1, spread))."""
    return max([1.0] + [float(np.ptp(s, axis=0).max()) for s in sets if len(s)])


def group(sets, periods, near=None, known=None, scale=None) -> tuple:
    """Group Poincare sets into attractors by the module's rule, greedily in order.

    ``sets[i]`` is the set of state i ((m, 2); None for a diverged state, which gets index -1) and
    ``periods[i]`` its period (p > 0: an orbit's sorted p points, 0: a cloud). With ``known``, its attractors
    are attractors 0 .. K-1 and a state with ``near[i] = k >= 0`` belongs to k.

    Parameters
    ----------
    sets : sequence of ndarray or None
        The P Poincare sets.
    periods : sequence of int
        Their periods.
    near : array_like of int, optional
        The known attractor each state stopped near (-1: none).
    known : Known, optional
        The attractors known before the states ran.
    scale : float, optional
        The spread the periodic sets are compared at (default max(1, the largest spread of every set given)).

    Returns
    -------
    index : ndarray of int, shape (P,)
        Each state's attractor (-1: diverged).
    groups : Groups
        The attractors.
    """
    K = len(known) if known is not None else 0
    g = Groups(scale=scale if scale is not None else _spread(
        [s for s in sets if s is not None] + (list(known.sets) if K else [])))
    for k in range(K):
        g.add(known.sets[k], known.periods[k], -1)
    index = np.full(len(sets), -1)
    for i, (s, p) in enumerate(zip(sets, periods)):
        if near is not None and near[i] >= 0:
            index[i] = near[i]
        elif s is None:
            continue
        else:
            k = g.find(s, p)
            index[i] = k if k >= 0 else g.add(s, p, i)
        if g.first[index[i]] < 0:
            g.first[index[i]] = i
    return index, g


def _approached(record, orbits) -> int:
    """The index of the orbit (a Poincare set of ``orbits``) the record steadily approaches, or -1.

    The mean distance of the record's points to the orbit's nearest point falls from each of APPROACH_SEGMENTS
    consecutive stretches of the record to the next (a cloud of a chaotic attractor or a torus does so by chance
    with probability 1/8! = 2.5e-5), by APPROACH_DROP over the record, and ends below SEPARATION of the distance
    between that orbit and the nearest other one (a state converging at a multiplier close to 1 in modulus,
    which neither the convergence rule nor the proximity radius catch within the budget).
    """
    q = len(record) // APPROACH_SEGMENTS
    if q < 1 or not orbits:
        return -1
    best, best_d = -1, np.inf
    for j, o in enumerate(orbits):
        d = _distances(record, np.asarray(o)).min(axis=1)
        m = [float(d[i * q:(i + 1) * q].mean()) for i in range(APPROACH_SEGMENTS)]
        sep = min((float(_distances(np.asarray(o), np.asarray(t)).min()) for i, t in enumerate(orbits) if i != j),
                  default=np.inf)
        if all(b < a for a, b in zip(m, m[1:])) and m[-1] <= APPROACH_DROP * m[0] and m[-1] <= SEPARATION * sep \
                and m[-1] < best_d:
            best, best_d = j, m[-1]
    return best


def recheck(points, index, groups, final, unsettled, *, periods: int = CLOUD_RECORD,
            steps_per_period: int = STEPS_PER_PERIOD) -> tuple:
    """The attractors whose first member did not settle, checked by long records from that member's state.

    An attractor of ``groups`` whose first member stopped by recurrence or at the budget (``unsettled[first]``)
    is checked by a record of ``periods`` Poincare points from ``final[first]``. A few hundred points of an
    intermittent chaotic attractor may cover only the part a state was in (light load, Omega = 1.74: two
    192-point clouds of one attractor 0.081 apart at spacings 0.0055 and 0.014, where 400 points after 3000
    periods are one cloud), and a state converging slowly onto an orbit (a multiplier close to +1 or -1, next
    to a fold or a flip: heavy load, Omega = 2.04) can pass for a cloud, or for an orbit of its own at the
    loose period tolerance. Each such attractor takes the set of an orbit attractor whose first member
    settled when its long record steadily approaches it (``_approached``) or repeats with its period and set
    at the loose tolerance (``_set_of``), else the set of its long record (its orbit if it repeats at
    PERIOD_RTOL, else the record as a cloud), and the attractors are grouped again in order (``group``):
    clouds that are one cloud merge, and an attractor that is, or approaches, an orbit joins that orbit's
    attractor.

    Parameters
    ----------
    points : Points or sequence of Params
        The parameter points of the states.
    index : ndarray of int
        Each state's attractor (``group``).
    groups : Groups
        The attractors.
    final : ndarray of shape (P, 2)
        Each state's state at its stop.
    unsettled : array_like of bool
        The states that stopped by recurrence or at the budget.
    periods : int, default 1000
        Poincare points of each long record (``CLOUD_RECORD``).
    steps_per_period : int, default 256
        RK4 steps per mesh period.

    Returns
    -------
    index : ndarray of int
        The new attractor of every state.
    groups : Groups
        The attractors (each one's first member: the first state of the attractors merged into it).
    integrated : int
        The periods integrated.
    """
    unsettled = np.asarray(unsettled, bool)
    redo = [k for k in range(len(groups)) if groups.first[k] >= 0 and unsettled[groups.first[k]]]
    if not redo:
        return index, groups, 0
    first = np.asarray([groups.first[k] for k in redo])
    take = _take(points, first)
    r = _engine.run_batch(take, final[first, 0], final[first, 1], transient=0, periods=periods,
                          steps_per_period=steps_per_period, warn=False)
    sets, pers = list(groups.sets), list(groups.periods)
    orbits = [k for k in range(len(groups)) if groups.periods[k] > 0 and k not in redo]
    for j, k in enumerate(redo):
        if r["status"][j] != 0:
            continue
        rec = np.column_stack([r["poincare_X"][j], r["poincare_V"][j]])
        a = _approached(rec, [groups.sets[o] for o in orbits])
        if a < 0:   # its orbit at the loose tolerance joins a settled one of the same period and set ...
            p, t = _set_of(rec)
            a = next((i for i, o in enumerate(orbits) if p and groups.periods[o] == p
                      and _hausdorff(groups.sets[o], t) <= SET_RTOL * groups.scale), -1)
        if a >= 0:
            pers[k], sets[k] = groups.periods[orbits[a]], groups.sets[orbits[a]]
        else:       # ... but is an orbit of its own only if it repeats at the strict tolerance
            p = detect_period(rec, rtol=PERIOD_RTOL)
            pers[k], sets[k] = (p, _orbit_set(rec, p)) if p else (0, rec)
    sub, g2 = group(sets, pers, scale=groups.scale)
    firsts = {}
    for k, j in enumerate(sub):
        if groups.first[k] >= 0:
            firsts[j] = min(firsts.get(j, groups.first[k]), groups.first[k])
    g2.first = [firsts.get(j, -1) for j in range(len(g2))]
    new = np.where(np.asarray(index) >= 0, sub[np.maximum(np.asarray(index), 0)], -1)
    return new, g2, len(redo) * periods


def _unsettled(res) -> np.ndarray:
    """The states of a ``settle`` result that stopped by recurrence or at the budget, bool (P,).

    ``recheck`` looks at the attractors they found.
    """
    return np.isin(res["reason"], [REASONS.index("budget"), REASONS.index("recurrent")])


def group_attractors(poincare, status):
    """Group recorded Poincare sets into attractors by the rule of the module docstring.

    Each record's period by ``_cell_period`` (strict, else the loose tolerance on its last half).

    Parameters
    ----------
    poincare : ndarray of shape (P, R, 2)
        The records.
    status : array_like of int, shape (P,)
        0 ok, else diverged (index -1).

    Returns
    -------
    index : ndarray of int, shape (P,)
        Each record's attractor.
    members : list of int
        The first cell of each attractor.
    periods : list of int
        Each attractor's period (0 if not periodic).
    """
    P = poincare.shape[0]
    ok = (np.asarray(status) == 0) & np.all(np.isfinite(poincare.reshape(P, -1)), axis=1)
    scale = _spread(poincare[ok])
    sets, periods = [], []
    for i in range(P):
        p, s = _set_of(poincare[i]) if ok[i] else (0, None)
        sets.append(s)
        periods.append(p)
    index, g = group(sets, periods, scale=scale)
    return index, g.first, g.periods


@dataclass(frozen=True)
class Known:
    """The attractors known at one parameter value before a batch starts: ``settle`` stops a state near one.

    ``Known.of(groups)`` takes the attractors of a ``Groups``.

    Parameters
    ----------
    sets : tuple of ndarray, default ()
        Each attractor's Poincare set, (m, 2).
    periods : tuple of int, default ()
        Each attractor's period (0: a cloud).
    """
    sets: tuple = ()
    periods: tuple = ()

    @classmethod
    def of(cls, groups) -> "Known":
        """The attractors of ``groups``, a cloud of more than KNOWN_CLOUD points thinned to every k-th point.

        The proximity rule compares each check's last CLOUD_HITS points with every point of a cloud.

        Parameters
        ----------
        groups : Groups
            The attractors.

        Returns
        -------
        Known
            Their sets and periods.
        """
        sets = []
        for s, p in zip(groups.sets, groups.periods):
            s = np.asarray(s, float)
            sets.append(s if p or len(s) <= KNOWN_CLOUD else s[::-(-len(s) // KNOWN_CLOUD)])
        return cls(tuple(sets), tuple(int(p) for p in groups.periods))

    def __len__(self):
        return len(self.sets)

    def arrays(self):
        """The flat form ``kernels.stopping`` reads: the points, periods, radii and points needed of each attractor.

        The radius of an orbit: PROXIMITY_RTOL of max(1, the spread of the known sets), each of its last
        max(2 p, 8) points that close; of a cloud: NN_FACTOR of its mean nearest-neighbour spacing, over its last
        CLOUD_HITS points; never more than SEPARATION of the distance to the nearest other known attractor
        (module docstring).

        Returns
        -------
        KX, KV : ndarray of float64
            The points of every attractor, one after the other.
        Kstart : ndarray of int64, shape (K + 1,)
            Attractor k's points are KX[Kstart[k]:Kstart[k + 1]].
        Kper : ndarray of int64, shape (K,)
            The periods.
        Keps : ndarray of float64, shape (K,)
            The radii.
        Khits : ndarray of int64, shape (K,)
            The points within the radius each needs.
        """
        K = len(self)
        sets = [np.asarray(s, float).reshape(-1, 2) for s in self.sets]
        pts = np.concatenate(sets) if K else np.zeros((0, 2))
        start = np.zeros(K + 1, np.int64)
        start[1:] = np.cumsum([len(s) for s in sets])
        scale = _spread(sets)
        eps = np.zeros(K)
        hits = np.zeros(K, np.int64)
        for k, s in enumerate(sets):
            sep = min((float(_distances(s, t).min()) for j, t in enumerate(sets) if j != k), default=np.inf)
            if self.periods[k]:
                eps[k] = min(PROXIMITY_RTOL * scale, SEPARATION * sep)
                hits[k] = max(CONVERGED_WINDOW, 2 * self.periods[k])
            else:
                eps[k] = min(NN_FACTOR * _spacing(s), SEPARATION * sep)
                hits[k] = CLOUD_HITS
        return (np.ascontiguousarray(pts[:, 0]), np.ascontiguousarray(pts[:, 1]), start,
                np.asarray(self.periods, np.int64).reshape(K), eps, hits)


def settle(points, x0, v0, known=None, *, budget: int, periods: int, steps_per_period: int = STEPS_PER_PERIOD) -> dict:
    """Run every state at its point until a rule of the module docstring stops it: the attractor mapper.

    At most ``budget`` mesh periods (proximity to a ``known`` attractor, convergence, recurrence;
    ``engine.adaptive.run_until`` with ``kernels.stopping.first_stop``); a state that reaches the budget then
    records ``periods`` Poincare points. Each state's result is bit-identical whatever the batch.

    Parameters
    ----------
    points : Points or sequence of Params
        The parameter points.
    x0, v0 : float or array_like
        The initial states.
    known : Known, optional
        The attractors of the proximity rule (None: none).
    budget : int
        Most mesh periods before the record.
    periods : int
        Poincare points recorded at the budget.
    steps_per_period : int, default 256
        RK4 steps per mesh period.

    Returns
    -------
    dict
        ``reason`` (P,) index into ``REASONS``; ``near`` (P,) the known attractor (-1); ``period`` (P,) (a
        converged orbit's, else 0); ``stopped`` (P,) periods run until the stop; ``integrated`` (P,) periods
        integrated (the record included); ``final`` (P, 2) the state at the stop (after the record at the
        budget); ``set_X``, ``set_V`` (P, R) the Poincare set found, R = max(2 REC_HALF, periods), NaN-padded (a
        converged orbit's last n + max(2 n, 8) points, those the convergence rule saw repeat, a recurrent
        cloud's last 2 REC_HALF, the record at the budget; none for "near"); ``status`` (P,) 0, 1 diverged.
    """
    from ..kernels.stopping import first_stop  # compiled: loaded with the mapper, not with the package

    known = known if known is not None else Known()
    KX, KV, Ks, Kp, Ke, Kh = known.arrays()
    keep = 2 * REC_HALF
    H = max(_engine.adaptive._history(), keep)   # the history run_until keeps (the same rule)
    budget = int(budget)

    def check(seqX, seqV, status, h0, t, L):
        return first_stop(seqX, seqV, status, h0, t, L, AUTO_BLOCK, budget, H, MAX_PERIOD, CONVERGED_RTOL,
                          CONVERGED_WINDOW, PERIOD_RTOL_LOOSE, KX, KV, Ks, Kp, Ke, Kh, REC_MIN, REC_HALF,
                          NN_FACTOR, EXTENT_RATIO, LAG_RATIO)

    r = _engine.adaptive.run_until(points, x0, v0, check, max_transient=budget, steps_per_period=steps_per_period,
                                   keep=keep, n_info=3)
    P = len(r["final"])
    reason = r["info"][:, 0].copy()
    reason[r["status"] != 0] = REASONS.index("diverged")
    R = max(keep, int(periods))
    SX = np.full((P, R), np.nan)
    SV = np.full((P, R), np.nan)
    period = np.where(reason == REASONS.index("converged"), r["info"][:, 2], 0)
    for i in np.flatnonzero(period > 0):   # the points the convergence rule found repeating
        n = int(period[i])
        w = min(keep, n + max(2 * n, CONVERGED_WINDOW))
        SX[i, :w], SV[i, :w] = r["kept_X"][i, keep - w:], r["kept_V"][i, keep - w:]
    rec = np.flatnonzero(reason == REASONS.index("recurrent"))
    SX[rec, :keep], SV[rec, :keep] = r["kept_X"][rec], r["kept_V"][rec]
    final = r["final"].copy()
    integrated = r["integrated"].copy()
    out_of_budget = np.flatnonzero(reason == REASONS.index("budget"))
    if out_of_budget.size and periods > 0:
        take = _take(points, out_of_budget)
        b = _engine.run_batch(take, final[out_of_budget, 0], final[out_of_budget, 1], transient=0, periods=periods,
                              steps_per_period=steps_per_period, warn=False)
        SX[out_of_budget, :periods], SV[out_of_budget, :periods] = b["poincare_X"], b["poincare_V"]
        final[out_of_budget] = b["final"]
        integrated[out_of_budget] += periods
        bad = out_of_budget[b["status"] != 0]
        reason[bad] = REASONS.index("diverged")
    status = (reason == REASONS.index("diverged")).astype(np.int64)
    near = np.where(reason == REASONS.index("near"), r["info"][:, 1], -1)
    return {"reason": reason, "near": near, "period": period, "stopped": r["stopped"], "integrated": integrated,
            "final": final, "set_X": SX, "set_V": SV, "status": status}


def _state_sets(res) -> tuple:
    """The Poincare set of every state of a ``settle`` result, for ``group``: (sets, periods, near).

    None for a diverged state or one that stopped near a known attractor.
    """
    sets, periods = [], []
    for i in range(len(res["reason"])):
        if res["status"][i] != 0 or res["near"][i] >= 0:
            sets.append(None)
            periods.append(0)
            continue
        pts = np.column_stack([res["set_X"][i], res["set_V"][i]])
        p, s = _set_of(pts, int(res["period"][i]) or None)
        sets.append(s if len(s) else None)
        periods.append(p)
    return sets, periods, np.asarray(res["near"])


def probe(points, x0, v0, *, budget: int, periods: int, steps_per_period: int = STEPS_PER_PERIOD) -> tuple:
    """The attractors the probe states reach, as the known attractors of the states that run after them.

    Each state runs with the convergence and recurrence rules alone (no attractor known yet, ``settle``), and
    the states are grouped by their Poincare sets (``group``; those found by states that did not settle
    checked by long records: ``recheck``).

    Parameters
    ----------
    points : Points or sequence of Params
        The parameter points.
    x0, v0 : float or array_like
        The probe states.
    budget : int
        Most mesh periods per state.
    periods : int
        Poincare points recorded at the budget.
    steps_per_period : int, default 256
        RK4 steps per mesh period.

    Returns
    -------
    known : Known
        The attractors found.
    integrated : int
        The periods integrated.
    """
    _, _, g, integrated = _probed(points, x0, v0, budget, periods, steps_per_period)
    return Known.of(g), integrated


def _probed(points, x0, v0, budget, periods, steps_per_period):
    """``probe``'s steps, with what the fraction mapper also needs: (settle's result, each state's attractor,
    the Groups, the periods integrated including the rechecks)."""
    r = settle(points, x0, v0, None, budget=budget, periods=periods, steps_per_period=steps_per_period)
    sets, pers, _ = _state_sets(r)
    index, g = group(sets, pers)
    index, g, extra = recheck(points, index, g, r["final"], _unsettled(r), steps_per_period=steps_per_period)
    return r, index, g, int(r["integrated"].sum()) + extra


def _merge_same(target, index):
    """Merge the attractors that ``same_orbits`` found to be one orbit into the first of them.

    Parameters
    ----------
    target : ndarray of int
        For each attractor, the first one of its orbit (``same_orbits``; itself for a first one).
    index : ndarray of int
        Each state's attractor (-1: none).

    Returns
    -------
    index : ndarray of int
        Each state's attractor among the first ones, renumbered 0, 1, ... in their order (-1 kept).
    roots : ndarray of int
        The first ones, in order (the attractors kept).
    """
    target = np.asarray(target)
    roots = np.flatnonzero(target == np.arange(target.size))
    if not target.size:
        return index, roots
    renum = np.full(target.size, -1)
    renum[roots] = np.arange(roots.size)
    return np.where(index >= 0, renum[target[np.maximum(index, 0)]], -1), roots


def describe(points, x0, v0, *, periods: int, steps_per_period: int = STEPS_PER_PERIOD) -> dict:
    """The attractors reached from some states, each described from one state at its stop.

    ``periods`` recorded Poincare points from each state, the largest Lyapunov exponent from the record's
    final state (``engine.lyapunov_many``, LLE_TRANSIENT + LLE_PERIODS periods, as ``state`` computes it), the
    labelling rule ``analysis.decide`` on the record and the impact state of its extremes
    (``analysis.impact_codes``).

    Parameters
    ----------
    points : Points or sequence of Params
        The parameter points, one per attractor.
    x0, v0 : array_like
        One state per attractor, (K,).
    periods : int
        Poincare points recorded.
    steps_per_period : int, default 256
        RK4 steps per mesh period.

    Returns
    -------
    dict
        ``record_X``, ``record_V`` (K, periods); ``lle`` (K,); ``kind`` (K,) index into
        ``analysis.MOTION_KINDS``; ``period`` (K,) (0 unless periodic); ``impact`` (K,) the
        ``analysis.impact_codes`` code (-1 diverged); ``integrated`` the periods integrated (record and
        exponent).
    """
    K = len(x0)
    out = {"record_X": np.full((K, periods), np.nan), "record_V": np.full((K, periods), np.nan),
           "lle": np.full(K, np.nan), "kind": np.full(K, MOTION_KINDS.index("diverged"), np.int64),
           "period": np.zeros(K, np.int64), "impact": np.full(K, -1, np.int64), "integrated": 0}
    if K == 0:
        return out
    r = _engine.run_batch(points, x0, v0, transient=0, periods=periods, steps_per_period=steps_per_period, warn=False)
    lle = _engine.lyapunov_many(points, r["final"][:, 0], r["final"][:, 1], transient=LLE_TRANSIENT,
                                periods=LLE_PERIODS, steps_per_period=steps_per_period)
    b = points.field("b") if hasattr(points, "field") else np.array([p.b for p in points])
    for k in range(K):
        if r["status"][k] != 0:
            continue
        kind, per, _ = decide(np.column_stack([r["poincare_X"][k], r["poincare_V"][k]]), lle[k], k01=False)
        out["kind"][k] = MOTION_KINDS.index(kind)
        out["period"][k] = per if kind == "periodic" else 0
    out["impact"] = np.where(r["status"] == 0, impact_codes(r["extremes"][:, 0], r["extremes"][:, 1], b), -1)
    out.update(record_X=r["poincare_X"], record_V=r["poincare_V"], lle=lle,
               integrated=K * (periods + LLE_TRANSIENT + LLE_PERIODS))
    return out


def _limit(record, p):
    """The limit of a record contracting onto a period-p orbit: Aitken's delta-squared extrapolation of its
    last three points of each phase, component by component (exact for a geometric approach at one real
    multiplier, the slow one next to a flip or a fold), its last p points where the record has settled."""
    if len(record) < 3 * p:
        return record[-p:]
    x0, x1, x2 = record[-3 * p:-2 * p], record[-2 * p:-p], record[-p:]
    d1, d2 = x1 - x0, x2 - x1
    den = d2 - d1
    ok = np.abs(den) > 1e-12 * np.maximum(1.0, np.abs(x2))
    return np.where(ok, x2 - d2 * d2 / np.where(ok, den, 1.0), x2)


def same_orbits(d, scale) -> np.ndarray:
    """For each attractor of a ``describe`` result, the first attractor it is the same orbit as (itself if none).

    Both labelled periodic with one period p by the labelling rule, and the limits of their records (Aitken's
    delta-squared extrapolation, ``_limit``) agree within SET_RTOL of ``scale`` (Hausdorff distance in the
    max-norm). States converging onto one orbit at a multiplier within a few thousandths of -1 (light load,
    Omega = 1.92, just past a flip: mu = -0.998 per period; heavy load, Omega = 2.05) have not settled within
    any budget, and their Poincare sets, alternating by decaying amplitudes, do not group; their labels do
    (``decide`` labels a record by the orbit it contracts onto), and so do their limits (heavy load,
    Omega = 2.05: the records of 11 such groups end 0.04 apart).

    Parameters
    ----------
    d : dict
        A ``describe`` result.
    scale : float
        The spread the limits are compared at.

    Returns
    -------
    ndarray of int, shape (K,)
        The first attractor of each one's orbit.
    """
    K = len(d["kind"])
    out = np.arange(K)
    periodic = MOTION_KINDS.index("periodic")
    limits = {}
    for k in range(K):
        p = int(d["period"][k])
        if d["kind"][k] != periodic or p <= 0:
            continue
        rec = np.column_stack([d["record_X"][k], d["record_V"][k]])
        if not np.all(np.isfinite(rec)):
            continue
        limits[k] = a = _limit(rec, p)
        for j in range(k):
            if out[j] == j and j in limits and int(d["period"][j]) == p and \
                    _hausdorff(limits[j], a) <= SET_RTOL * scale:
                out[k] = j
                break
    return out
