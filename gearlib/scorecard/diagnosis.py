"""Diagnosis: the likely cause of each mismatch, as one line.

``plan(batch, long_batch, row, setup, info)`` returns a small object per mismatched statement. Building it
wants the diagnostic points (in ``batch``, or in ``long_batch``, the batch with ``LONG_TRANSIENT_FACTOR``
times the transient); after both batches have run, its ``cause()`` writes the line. What is looked for:

* a failing point value (``StateCause``): a longer transient from rest (slow convergence), the other
  ``INITIAL_STATES`` (a coexisting attractor), a +-``SCAN_HALF_WIDTH`` scan (a shifted window);
  a failing range: a scan of the range (a shifted boundary); weak chaos (0 < LLE < threshold) and tori
  (LLE ~ 0) are named;
* a stated state that does not occur (``ContainsCause``): a widened range and other initial states inside;
* Fig. 5 (``KsCause``, ``Fig5OrderCause``): the damping reading, the order over ``FIG5_OMEGAS``;
* a count or a comparison (``WindowsCause``, ``CompareCause``): the numbers.
"""
from __future__ import annotations

import numpy as np

from ..analysis import LLE_CHAOS_THRESHOLD, MAX_PERIOD
from .batch import Spec, fig5_specs, point_spec
from .judging import counts, matches, short, span_text
from .settings import FIG5_OMEGAS, INITIAL_STATES, SCAN_HALF_WIDTH
from .statements import fmt, loads, rounded, tokens, values

__all__ = ["plan", "KsCause", "Fig5OrderCause", "CompareCause", "WindowsCause", "ContainsCause", "StateCause"]


class _Cause:
    """Base: keeps the batches, the statement, its set-up and the judging's ``info``; ``request()`` wants the
    diagnostic points (nothing by default), ``cause()`` writes the line once the batches have run."""

    def __init__(self, batch, long_batch, row, setup, info):
        self.batch, self.long_batch, self.row, self.setup, self.info = batch, long_batch, row, setup, info
        self.res = batch.res
        self.request()

    def request(self):
        pass

    def spec(self, v) -> Spec:
        """The point of the statement's (first) load at value ``v`` of its swept field."""
        return point_spec(self.batch.base_of, self.setup, self.row, loads(self.row)[0], v)

    def state(self, key, batch=None):
        return (batch or self.batch).get(key)


class KsCause(_Cause):
    """Fig. 5a: mu = 0 is not Kahraman & Singh (1991); with the 'paper' damping reading it cannot be."""

    def cause(self):
        rel = self.info["ks"]["rel"]
        if self.setup("light").damping == "paper":
            return ("damping reading 'paper' (2 zeta (eta1 + eta2) X', eq. 17 as printed) is 4 zeta X' at "
                    f"mu = 0, not K&S's 2 zeta X' (difference {rel:.2g} of peak-to-peak)")
        return f"difference {rel:.2g} of peak-to-peak: the mu = 0 model is not the K&S form"


class Fig5OrderCause(_Cause):
    """Fig. 5b: the peak-to-peak order X > P or P > Y at the other ``FIG5_OMEGAS`` (light load)."""

    def request(self):
        specs = fig5_specs(self.batch.base_of, self.setup)
        self.grid = {om: {k: self.batch.want(Spec(s.base, "Omega", rounded(om)), motion=False)
                          for k, s in specs.items()} for om in FIG5_OMEGAS}

    def cause(self):
        a, b = ("X", "P") if self.row["stated"] == "X > P" else ("P", "Y")
        hold = [om for om in FIG5_OMEGAS if self.state(self.grid[om][a]).ptp > self.state(self.grid[om][b]).ptp]
        d = self.info["ptp"]
        return (f"friction changes the peak-to-peak by only {(d[a] - d[b]) / d[b]:+.2%} at the nominal set-up; "
                f"{a} > {b} holds at {len(hold)}/{len(FIG5_OMEGAS)} of Omega = "
                f"{', '.join(fmt(o) for o in FIG5_OMEGAS)} (light): the order depends on the unprinted "
                "Fig. 5 operating point")


class CompareCause(_Cause):
    """Sec. 3.2: chaos is not more frequent under light load."""

    def cause(self):
        fr = self.info["frac"]
        return f"chaos is not more frequent under light load ({fr['light']:.0%} vs {fr['heavy']:.0%} of the sweep)"


class WindowsCause(_Cause):
    """Conclusion: fewer separate chaos windows than stated, at the sweep's step."""

    def cause(self):
        row = self.row
        step = (row["hi"] - row["lo"]) / (self.res.sweep_size(row["n"]) - 1)
        return (f"only {len(self.info['windows'])} separate chaos windows at a step of {step:.3g} (stated at "
                f"least {row['stated']})")


class ContainsCause(_Cause):
    """A stated state that occurs nowhere in the sweep: looked for in the range widened by half its width on
    both sides, and from ``INITIAL_STATES`` at 5 values inside."""

    def request(self):
        lo, hi = self.row["lo"], self.row["hi"]
        w = 0.5 * (hi - lo)
        self.wide = [rounded(v) for v in np.linspace(lo - w, hi + w, 2 * self.res.sweep_size(self.row["n"])) if v > 0]
        self.wide_keys = [self.batch.want(self.spec(v), motion=True) for v in self.wide]
        self.probes = [rounded(v) for v in np.linspace(lo, hi, 7)[1:-1]]
        self.probe_keys = {v: [self.batch.want(self.spec(v), x0, v0, motion=True) for x0, v0 in INITIAL_STATES]
                           for v in self.probes}

    def _one(self, tok):
        row, param = self.row, self.row["param"]
        fake = dict(row, stated=tok)
        hit_w = [v for v, k in zip(self.wide, self.wide_keys) if matches(fake, self.state(k))]
        hit_p = [(v, s) for v in self.probes for s, k in zip(INITIAL_STATES, self.probe_keys[v])
                 if matches(fake, self.state(k))]
        if hit_p:
            v, s = hit_p[0]
            return (f"{tok}: coexisting attractor, reached at {span_text(param, [v])} from "
                    f"(x0,v0)=({fmt(s[0])},{fmt(s[1])})")
        if hit_w:
            near = min(hit_w, key=lambda x: min(abs(x - row["lo"]), abs(x - row["hi"])))
            return f"{tok}: found just outside the range, at {span_text(param, [near])}"
        return (f"{tok}: not found in [{fmt(self.wide[0])}, {fmt(self.wide[-1])}] nor from "
                f"{len(INITIAL_STATES)} other initial states inside")

    def cause(self):
        return "; ".join(self._one(tok) for tok in self.info["missing"])


class StateCause(_Cause):
    """A point, range or sweep statement failing at some values. At the first three failing values: the
    other ``INITIAL_STATES`` and a longer transient; a single point value is also scanned over
    +-``SCAN_HALF_WIDTH``, a range over ``res.range_scan`` values."""

    def request(self):
        row, motion = self.row, self.row["kind"] == "motion"
        self.fails = self.info["fails"]
        self.fail_vals = [v for v, _ in self.fails][:3]
        self.start_keys = {v: [self.batch.want(self.spec(v), x0, v0, motion=motion) for x0, v0 in INITIAL_STATES]
                           for v in self.fail_vals}
        self.long_keys = {v: self.long_batch.want(self.spec(v), motion=motion) for v in self.fail_vals}
        self.single = row["check"] == "point" and len(row["value"]) == 1
        if self.single:
            v0 = row["value"][0]
            self.scan = [rounded(v0 * (1 + d)) for d in np.linspace(-SCAN_HALF_WIDTH, SCAN_HALF_WIDTH,
                                                                    self.res.scan_points) if abs(d) > 1e-12]
        elif row["check"] == "range":
            self.scan = [rounded(v) for v in np.linspace(row["lo"], row["hi"], self.res.range_scan)]
        else:
            self.scan = []
        self.scan_keys = [self.batch.want(self.spec(v), motion=motion) for v in self.scan]

    def coexisting(self):
        """[(value, initial states reaching the stated state)] at the failing values."""
        out = []
        for v in self.fail_vals:
            hits = [s for s, k in zip(INITIAL_STATES, self.start_keys[v]) if matches(self.row, self.state(k))]
            if hits:
                out.append((v, hits))
        return out

    def slow(self):
        """The failing values where the stated state is reached after the longer transient (from rest)."""
        return [v for v in self.fail_vals if matches(self.row, self.state(self.long_keys[v], self.long_batch))]

    def weak(self):
        """Remark for a failing point read as quasi-periodic (no period, LLE below the chaos threshold)."""
        w = [(v, p) for v, p in self.fails if p.label == "quasi-periodic"]
        if self.row["kind"] != "motion" or not w:
            return ""
        (v, p), param = w[0], self.row["param"]
        if "chaos" in tokens(self.row["stated"]) and p.lle > 0:
            return (f"; at {param}={fmt(v)} weakly chaotic: 0 < LLE = {p.lle:.3f} < threshold "
                    f"{LLE_CHAOS_THRESHOLD:g} (read as quasi-periodic)")
        return (f"; at {param}={fmt(v)} no period up to {MAX_PERIOD} and LLE = {p.lle:.3f} ~ 0: a torus "
                "(quasi-periodic), neither periodic nor chaotic")

    def cause(self):
        co, sl = self.coexisting(), self.slow()
        return (self._single_cause(co, sl) if self.single else self._many_cause(co, sl)) + self.weak()

    def _single_cause(self, co, sl):
        row, param, stated = self.row, self.row["param"], self.row["stated"]
        got = short(row, self.fails[0][1])
        if sl:
            return (f"slow transient: {stated} after {self.long_batch.res.transient} transient periods from rest "
                    f"({got} after {self.res.transient})")
        if co:
            hits = co[0][1]
            return (f"coexisting attractor: {stated} reached from (x0,v0)=({fmt(hits[0][0])},{fmt(hits[0][1])}) "
                    f"({len(hits)}/{len(INITIAL_STATES)} other initial states); from rest: {got}")
        v0 = row["value"][0]
        hit = [v for v, k in zip(self.scan, self.scan_keys) if matches(row, self.state(k))]
        if hit:
            near = min(hit, key=lambda x: (abs(x - v0), x))
            return (f"{stated} found nearby, at {param}={fmt(near)} ({(near - v0) / v0:+.1%}) instead; at "
                    f"{fmt(v0)}: {got}")
        seen = counts([short(row, self.state(k)) for k in self.scan_keys])
        return (f"{stated} reached neither from {len(INITIAL_STATES)} other initial states nor within "
                f"+-{SCAN_HALF_WIDTH:.0%} of {param}={fmt(v0)} (seen: {seen})")

    def _many_cause(self, co, sl):
        row, param, stated = self.row, self.row["param"], self.row["stated"]
        if row["check"] == "range":
            pts = [self.state(k) for k in self.scan_keys]
            ok = [matches(row, p) for p in pts]
            bad = [v for v, o in zip(self.scan, ok) if not o]
            bad_states = sorted({short(row, p) for p, o in zip(pts, ok) if not o})
            shifted = bad and (bad[0] == self.scan[0] or bad[-1] == self.scan[-1])
            parts = [f"{stated} at {sum(ok)}/{len(self.scan)} values of a {len(self.scan)}-point scan; fails at "
                     f"{len(bad)} in {span_text(param, bad) if bad else 'none'} ({', '.join(bad_states) or '-'})"
                     + (": boundary shifted" if shifted else "")]
        elif row["check"] == "all":
            bad = [v for v, _ in self.fails]
            parts = [f"fails at {len(bad)}/{len(values(row, self.res))} values, {span_text(param, bad)} "
                     f"({counts([short(row, p) for _, p in self.fails])})"]
        else:  # a list of point values
            parts = ["fails at " + ", ".join(f"{param}={fmt(v)} ({short(row, p)})" for v, p in self.fails)]
        t_long = self.long_batch.res.transient
        if sl:
            parts.append(f"slow transient: {stated} after {t_long} transient periods at "
                         + ", ".join(f"{param}={fmt(v)}" for v in sl))
        if co:
            parts.append("coexisting attractor: " + "; ".join(
                f"{stated} at {param}={fmt(v)} from (x0,v0)=({fmt(h[0][0])},{fmt(h[0][1])})" for v, h in co))
        elif not sl:
            parts.append(f"not reached from {len(INITIAL_STATES)} other initial states nor after {t_long} "
                         "transient periods at " + ", ".join(fmt(v) for v in self.fail_vals))
        return "; ".join(parts)


def plan(batch, long_batch, row, setup, info):
    """plan(batch, long_batch, row, setup, info) -> an object whose ``cause()`` is the one-line cause of the
    mismatch of ``row`` (its diagnostic points are wanted now; run both batches before calling it)."""
    chk = row["check"]
    if chk == "fig5":
        cls = KsCause if row["stated"] == "equals K&S" else Fig5OrderCause
    else:
        cls = {"compare": CompareCause, "windows": WindowsCause, "contains": ContainsCause}.get(chk, StateCause)
    return cls(batch, long_batch, row, setup, info)
