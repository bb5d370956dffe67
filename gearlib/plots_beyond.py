"""Figures of the "beyond the paper" results: branches of periodic orbits over bifurcation diagrams, their
multipliers, forward/backward sweeps, basins of attraction, 2-D motion / exponent / impact maps and the
operating map. Results in, ``matplotlib.figure.Figure`` out, built with ``plots.style`` / ``plots.new_figure``
(pyplot-free, nothing global changed); save with ``plots.save``.
"""
from __future__ import annotations

import re

import matplotlib as mpl
import numpy as np
from matplotlib.lines import Line2D

from . import plots
from .analysis import LLE_CHAOS_THRESHOLD, motion_label
from .plots import PARAM_SYMBOLS

__all__ = ["branches_over", "multipliers", "hysteresis", "basin_plot", "motion_classes", "motion_map_plot",
           "lle_map_plot", "impact_map_plot", "operating_map_plot", "CLASS_COLORS"]

#: Colours of the motion classes (periods 1..8 from a qualitative palette; non-periodic motions dark).
CLASS_COLORS = {"P1": "#4c72b0", "P2": "#55a868", "P3": "#c44e52", "P4": "#8172b2", "P5": "#ccb974",
                "P6": "#64b5cd", "P7": "#dd8452", "P8": "#937860", "other periodic": "#da8bc3",
                "quasi-periodic": "#8c8c8c", "chaos": "#1a1a1a", "diverged": "#ff00ff", "n/a": "#ffffff"}
_PERIOD_COLORS = list(mpl.colormaps["tab10"].colors)


def _sym(name):
    return PARAM_SYMBOLS.get(name, name)


def _period_color(n):
    return _PERIOD_COLORS[int(np.log2(n)) % 10] if n & (n - 1) == 0 else _PERIOD_COLORS[(n + 4) % 10]


def branches_over(sweep_ds, branches, bifurcations=(), param=None, ax=None, figsize=(6.4, 3.8), title=None,
                  unstable_reach=0.05):
    """branches_over(sweep_ds, branches, bifurcations=(), param=None, ax=None, figsize=(6.4, 3.8), title=None,
    unstable_reach=0.05) -> Figure

    The brute-force bifurcation diagram of a sweep (``plots.bifurcation``, grey dots) with the continued
    branches over it: the X of each Poincare point of each orbit against the parameter, solid where the
    orbit is stable, dashed where not (up to ``unstable_reach`` of the axis range from the stable part),
    one colour per period; located bifurcation points as circles."""
    fig = plots.bifurcation(sweep_ds, param=param, ax=ax, figsize=figsize, markersize=0.5)
    ax = fig.axes[0] if ax is None else ax
    lo, hi = ax.get_xlim()
    reach = unstable_reach * abs(hi - lo)
    with plots.style():
        for line in ax.lines:
            line.set_color("#b0b0b0")
            line.set_markeredgecolor("#b0b0b0")
        seen = {}
        for br in branches:
            if len(br) < 2:
                continue
            c = _period_color(br.period)
            st = br.stable
            if st.any():   # unstable solutions within ``reach`` (in the parameter) of a stable one
                near = np.abs(br.values[:, None] - br.values[st][None, :]).min(axis=1) <= reach
            else:
                near = np.zeros(len(br), bool)
            uns = ~st & near
            uns_ext = uns | np.r_[uns[1:], False] | np.r_[False, uns[:-1]]   # joined to stable neighbours
            for k in range(br.period):
                y = br.points[:, k, 0]
                ax.plot(br.values, np.where(st, y, np.nan), "-", color=c, lw=1.0)
                ax.plot(br.values, np.where(uns_ext, y, np.nan), "--", color=c, lw=0.7)
            seen.setdefault(br.period, c)
        for b in bifurcations:
            ax.plot([b.value], [b.state[0]], "o", mfc="none", mec="k", ms=5, mew=0.8)
        handles = [Line2D([], [], color=c, label=motion_label("periodic", n)) for n, c in sorted(seen.items())]
        handles += [Line2D([], [], color="k", ls="--", label="unstable"),
                    Line2D([], [], ls="none", marker="o", mfc="none", mec="k", label="bifurcation")]
        ax.legend(handles=handles, loc="best", ncol=2, fontsize=7)
        ax.set_xlim(lo, hi)
        if title:
            ax.set_title(title, loc="left")
    return fig


def multipliers(branches, ax=None, figsize=(6.4, 3.0), title=None):
    """multipliers(branches, ax=None, figsize=(6.4, 3.0), title=None) -> Figure: the two Floquet multipliers
    of every branch against the parameter (real: both; a complex pair: its real part, where the two real
    ones meet), with the lines +1 and -1 where a real one leaves the unit circle (a complex pair never
    does here: its modulus is sqrt(det M) < 1)."""
    with plots.style():
        fig = plots.new_figure(figsize=figsize) if ax is None else ax.figure
        ax = fig.add_subplot() if ax is None else ax
        for br in branches:
            if len(br) < 2:
                continue
            m = br.multipliers
            pair = np.abs(m[:, 0].imag) > 1e-12
            lo = np.where(pair, m[:, 0].real, m.real.min(axis=1))
            hi = np.where(pair, m[:, 0].real, m.real.max(axis=1))
            c = _period_color(br.period)
            ax.plot(br.values, lo, color=c, lw=0.9, label=motion_label("periodic", br.period))
            ax.plot(br.values, hi, color=c, lw=0.9)
        for v in (1, -1):
            ax.axhline(v, color="#7f7f7f", lw=0.6, ls=":")
        ax.set_ylim(-1.6, 1.6)
        ax.set_xlabel(_sym(branches[0].name) if branches else "parameter")
        ax.set_ylabel("Floquet multipliers (real part)")
        h, lab = ax.get_legend_handles_labels()
        uniq = dict(zip(lab, h))
        ax.legend(uniq.values(), uniq.keys(), ncol=4, fontsize=7, loc="lower left")
        if title:
            ax.set_title(title, loc="left")
    return fig


def hysteresis(forward, backward, param, ax=None, figsize=(6.4, 3.6), title=None):
    """hysteresis(forward, backward, param, ax=None, figsize=(6.4, 3.6), title=None) -> Figure: Poincare X
    of a sweep with start="continue-forward" (blue) and one with "continue-backward" (orange) over each
    other: where they differ the attractors coexist, and the jumps show where each path leaves its branch."""
    with plots.style():
        fig = plots.new_figure(figsize=figsize) if ax is None else ax.figure
        ax = fig.add_subplot() if ax is None else ax
        for ds, c, lab, ms in ((forward, "#1f77b4", "increasing", 1.6), (backward, "#ff7f0e", "decreasing", 0.8)):
            X = ds["poincare_X"].transpose(param, ...).values
            v = np.repeat(ds[param].values, X.shape[1])
            ax.plot(v, X.ravel(), ls="none", marker="o", ms=ms, mew=0, color=c, rasterized=True)
            ax.plot([], [], ls="none", marker="o", ms=4, color=c, label=f"{_sym(param)} {lab}")
        ax.set_xlabel(_sym(param))
        ax.set_ylabel("X")
        ax.legend(loc="best")
        if title:
            ax.set_title(title, loc="left")
    return fig


def basin_plot(ds, ax=None, figsize=(5.2, 4.2), title=None):
    """basin_plot(ds, ax=None, figsize=(5.2, 4.2), title=None) -> Figure: the basins of a ``basins.basins``
    Dataset (one colour per attractor, legend with motion and share of initial states) with each
    attractor's Poincare points on top (white-edged markers)."""
    names = [f"{m} ({100 * f:.0f} %)" for m, f in zip(ds.motion.values, ds.fraction.values)]
    lab = np.asarray(names, dtype=object)[ds.attractor.values]
    palette = ["#4c72b0", "#dd8452", "#55a868", "#c44e52", "#8172b2", "#937860", "#da8bc3", "#8c8c8c"]
    colors = {n: palette[i % len(palette)] for i, n in enumerate(names)}
    fig = plots.parameter_map(ds.X0.values, ds.V0.values, lab, param_x="X0", param_y="V0", categories=names,
                              colors=colors, figsize=figsize, ax=ax, legend_title="attractor")
    ax = fig.axes[0] if ax is None else ax
    with plots.style():
        for i, n in enumerate(names):
            ax.plot(ds.points_X.values[i], ds.points_V.values[i], ls="none", marker="o", ms=3.5, mfc=colors[n],
                    mec="white", mew=0.6)
        ax.set_xlabel("initial X")
        ax.set_ylabel("initial X'")
        if title:
            ax.set_title(title, loc="left")
    return fig


def motion_classes(labels, max_periods: int = 8) -> np.ndarray:
    """motion_classes(labels, max_periods=8) -> labels mapped to classes: the periods P1..P8 kept, longer
    periods "other periodic", the non-periodic labels as they are."""
    lab = np.asarray(labels, dtype=object)

    def cls(s):
        m = re.fullmatch(r"P(\d+)", str(s))
        if m:
            return str(s) if int(m.group(1)) <= max_periods else "other periodic"
        return str(s)
    return np.vectorize(cls, otypes=[object])(lab)


def _class_order(present):
    per = sorted((c for c in present if re.fullmatch(r"P\d+", c)), key=lambda c: int(c[1:]))
    rest = [c for c in ("other periodic", "quasi-periodic", "chaos", "diverged", "n/a") if c in present]
    return per + rest + [c for c in present if c not in per and c not in rest]


def motion_map_plot(ds, ax=None, figsize=(6.4, 4.0), title=None):
    """motion_map_plot(ds, ax=None, figsize=(6.4, 4.0), title=None) -> Figure: a ``maps.motion_map``
    Dataset's motion classes (``motion_classes``), a discrete colour each (``CLASS_COLORS``)."""
    x, y = ds.attrs["x"], ds.attrs["y"]
    xd, yd = ds["motion"].dims
    cl = motion_classes(ds["motion"].values)
    fig = plots.parameter_map(ds[xd].values, ds[yd].values, cl, param_x=x, param_y=y,
                              categories=_class_order(set(cl.ravel())), colors=CLASS_COLORS, figsize=figsize, ax=ax,
                              legend_title="motion")
    if title:
        with plots.style():
            fig.axes[0].set_title(title, loc="left")
    return fig


def lle_map_plot(ds, ax=None, figsize=(6.4, 4.0), title=None, vmax=0.1):
    """lle_map_plot(ds, ax=None, figsize=(6.4, 4.0), title=None, vmax=0.1) -> Figure: the largest Lyapunov
    exponent of a map (diverging colours around 0, clipped at +-vmax; the chaos threshold 0.01 contoured)."""
    xd, yd = ds["lle"].dims
    with plots.style():
        fig = plots.new_figure(figsize=figsize) if ax is None else ax.figure
        ax = fig.add_subplot() if ax is None else ax
        m = ax.pcolormesh(ds[xd].values, ds[yd].values, ds["lle"].values.T, cmap="RdBu_r", vmin=-vmax, vmax=vmax,
                          shading="nearest", rasterized=True)
        ax.contour(ds[xd].values, ds[yd].values, ds["lle"].values.T, [LLE_CHAOS_THRESHOLD], colors="k",
                   linewidths=0.5)
        fig.colorbar(m, ax=ax, label="largest Lyapunov exponent (per unit τ)")
        ax.set_xlabel(_sym(ds.attrs["x"]))
        ax.set_ylabel(_sym(ds.attrs["y"]))
        if title:
            ax.set_title(title, loc="left")
    return fig


def impact_map_plot(ds, ax=None, figsize=(6.4, 4.0), title=None):
    """impact_map_plot(ds, ...) -> Figure: the impact state of every cell (``plots.IMPACT_COLORS``)."""
    xd, yd = ds["impact"].dims
    lab = np.where(ds["impact"].values == "n/a", "unknown", ds["impact"].values)
    fig = plots.parameter_map(ds[xd].values, ds[yd].values, lab, param_x=ds.attrs["x"], param_y=ds.attrs["y"],
                              figsize=figsize, ax=ax, legend_title="impact")
    if title:
        with plots.style():
            fig.axes[0].set_title(title, loc="left")
    return fig


OPERATING = {"periodic": "#cfe3f3", "periodic, double-sided impact": "#f4a582",
             "non-periodic": "#6b6b6b", "chaos": "#1a1a1a", "chaos, double-sided impact": "#b2182b"}


def operating_map_plot(ds, ax=None, figsize=(6.4, 4.0), title=None):
    """operating_map_plot(ds, ax=None, figsize=(6.4, 4.0), title=None) -> Figure: an ``maps.operating_map``
    over pinion speed [rpm] and backlash [um]: periodic operation light, double-sided impact (back-flank
    contact) red, chaos black (dark red with double-sided impact), other non-periodic motion grey."""
    chaos, double = ds["chaos"].values, ds["double_sided"].values
    periodic = ds["kind"].values == "periodic"
    lab = np.where(chaos, np.where(double, "chaos, double-sided impact", "chaos"),
                   np.where(periodic, np.where(double, "periodic, double-sided impact", "periodic"), "non-periodic"))
    fig = plots.parameter_map(ds.rpm.values, ds.backlash_um.values, lab, param_x="rpm", param_y="backlash_um",
                              categories=list(OPERATING), colors=OPERATING, figsize=figsize, ax=ax,
                              legend_title=f"torque {ds.attrs['torque_Nm']:.4g} N·m")
    with plots.style():
        a = fig.axes[0] if ax is None else ax
        a.set_xlabel("pinion speed [rpm]")
        a.set_ylabel("total backlash [µm]")
        if title:
            a.set_title(title, loc="left")
    return fig
