"""Attractors matched from one parameter value to the next, so that one attractor keeps one id along a sweep
(``fractions``), and the births and deaths that leaves.

At every value the attractors are found afresh (``attractors``), each with a local index. The local
attractors of neighbouring values are paired greedily (Attractors.jl's ``MatchBySSSetDistance``: pairs
sorted, the first pair taken and both removed from the pool), by three kinds of evidence, strongest first:

1. **the continued orbit**: both are the orbit a continued branch (``continuation.Branch``) passes through at
   their values (the seed on the branch's stable orbit reached them);
2. **the seed**: the state carried from attractor a at the previous value (a point of a's Poincare set)
   reached b at this value: b is where a went (a persists, or a has died and its basin now belongs to b:
   then the pair loses to b's own predecessor, whose set is closer);
3. **the distance** of their Poincare sets (``attractors._set_distance``: the symmetric mean
   nearest-neighbour distance) below MATCH_RTOL of the largest spread of the sets of the sweep.

Within a kind the closer pair wins. An attractor of this value left unpaired is born here (a new id), one
of the previous value left unpaired has died here; an id is never given again (an attractor that reappears
after a gap gets a new one: Attractors.jl's ``use_vanished = false``). Matching by seeds is what the
continuation of a global attractor does in Attractors.jl's ``AttractorSeedContinueMatch`` (seeds from the
previous attractors), used here as evidence of identity and not only to find the attractors; the seeds do
not count in the fractions.
"""
from __future__ import annotations

import numpy as np

from .attractors import _set_distance, _spread

#: Largest distance of two Poincare sets paired by distance alone, as a fraction of the largest spread of
#: the sets of the sweep.
MATCH_RTOL = 0.1
#: What an event is.
EVENT_KINDS = ("birth", "death")


def pair(prev, cur, scale) -> dict:
    """The attractors of this value paired with those of the previous one by the rule of the module docstring.

    Pairs by the continued orbit, then the seed, then the distance of the Poincare sets (below MATCH_RTOL of
    ``scale``), greedily, the closer pair first within a kind (Attractors.jl's ``MatchBySSSetDistance``).

    Parameters
    ----------
    prev, cur : list of dict
        The local attractors of the previous value and of this one: ``set`` ((m, 2) Poincare set), ``seeds``
        (set of local indices of the previous value whose seed reached it; ignored for ``prev``), ``branch``
        (the branch whose orbit reached it, -1).
    scale : float
        The largest spread of the sets of the sweep.

    Returns
    -------
    dict
        {local index at this value: local index at the previous value}.
    """
    cand = []
    for b, c in enumerate(cur):
        for a, p in enumerate(prev):
            d = _set_distance(p["set"], c["set"]) if len(p["set"]) and len(c["set"]) else np.inf
            if c["branch"] >= 0 and c["branch"] == p["branch"]:
                kind = 0
            elif a in c["seeds"]:
                kind = 1
            elif d <= MATCH_RTOL * scale:
                kind = 2
            else:
                continue
            cand.append((kind, d, b, a))
    cand.sort()
    out, used = {}, set()
    for _, _, b, a in cand:
        if b in out or a in used:
            continue
        out[b] = a
        used.add(a)
    return out


def match(steps) -> tuple:
    """The global id of every local attractor along a sweep, and the births and deaths.

    Parameters
    ----------
    steps : list of list of dict
        One list per parameter value of its local attractors (dicts as in ``pair``).

    Returns
    -------
    ids : list of list of int
        One list per value: the global id of each local attractor (an id is never given again).
    events : list of tuple
        (kind, id, step index) in sweep order, kind one of EVENT_KINDS (a birth at the first value where the
        attractor is found, a death at the first value where it is gone; the attractors of the first value are
        born nowhere).
    """
    scale = _spread([a["set"] for s in steps for a in s if len(a["set"])])
    ids, events, nxt = [], [], 0
    for i, cur in enumerate(steps):
        if i == 0:
            ids.append(list(range(len(cur))))
            nxt = len(cur)
            continue
        m = pair(steps[i - 1], cur, scale)
        row = []
        for b in range(len(cur)):
            if b in m:
                row.append(ids[i - 1][m[b]])
            else:
                row.append(nxt)
                events.append(("birth", nxt, i))
                nxt += 1
        for a, g in enumerate(ids[i - 1]):
            if a not in m.values():
                events.append(("death", g, i))
        ids.append(row)
    events.sort(key=lambda e: (e[2], EVENT_KINDS.index(e[0]), e[1]))
    return ids, events
