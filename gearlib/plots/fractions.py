"""The stacked fraction diagram: the share of random initial states reaching each attractor along a
parameter (``beyond.basins.fractions``), under the brute-force diagram from rest with the continued branches.
Results in, ``Figure`` out."""
from __future__ import annotations

import numpy as np

from .branches import branches_over
from .helpers import _symbol
from .style import new_figure, style

#: Colours of the attractors, by id (cycled).
FRACTION_COLORS = ["#4c72b0", "#dd8452", "#55a868", "#c44e52", "#8172b2", "#937860", "#da8bc3", "#8c8c8c",
                   "#ccb974", "#64b5cd"]


def _labels_along(ds, a, most=4) -> str:
    """The labels attractor ``a`` has along the sweep, in order, each once ('chaos, P4, P2')."""
    seen = []
    for lab in ds.label.values[:, a]:
        if lab and lab not in seen:
            seen.append(str(lab))
    return ", ".join(seen[:most]) + (", ..." if len(seen) > most else "")


def fraction_diagram(ds, sweep=None, branches=(), axes=None, figsize=(6.4, 5.2), title=None, min_share=0.0):
    """Basin fractions stacked along a parameter, under the diagram from rest and the continued branches.

    Bottom panel: the basin fractions of a ``fractions`` Dataset stacked along its parameter, one band per
    attractor id (one colour per id, the legend lists the labels the attractor takes along the sweep and
    leaves out those whose largest share is below ``min_share``), with a black dot in the band of the
    attractor the rest state reaches. Top panel (when ``sweep`` or ``branches`` is given), on the same
    parameter axis: the brute-force diagram from rest with the continued branches over it, solid where
    stable, dashed where not (``plots.branches_over``).

    Parameters
    ----------
    ds : xarray.Dataset
        A ``beyond.basins.fractions`` result (dims: the parameter, attractor).
    sweep : xarray.Dataset, optional
        A sweep over the same parameter from rest (``runs.sweeps.sweep``), for the top panel.
    branches : sequence of beyond.continuation.Branch, default ()
        Continued branches drawn over the sweep in the top panel.
    axes : matplotlib.axes.Axes or tuple of two, optional
        (top, bottom) to draw into, or one axes for the bottom panel alone; default a new figure.
    figsize : tuple of float, default (6.4, 5.2)
        Size of a new figure [inch].
    title : str, optional
        Title of the figure (at its left).
    min_share : float, default 0.0
        Attractors whose largest fraction along the sweep is below this are left out of the legend.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (pyplot-free, Agg canvas).
    """
    name = ds.attrs["name"]
    x = ds[name].values
    F = np.nan_to_num(ds.fraction.values, nan=0.0)
    top_wanted = sweep is not None or len(branches) > 0
    with style():
        if axes is None:
            fig = new_figure(figsize=figsize)
            if top_wanted:
                top, ax = fig.subplots(2, 1, sharex=True, height_ratios=(1.0, 1.0))
            else:
                top, ax = None, fig.add_subplot()
        else:
            top, ax = (axes if isinstance(axes, (tuple, list)) else (None, axes))
            fig = ax.figure
        if top is not None and top_wanted:
            if sweep is not None:
                branches_over(sweep, list(branches), param=name, ax=top)
            else:
                _branches_alone(top, branches, name)
            top.set_xlabel("")
        base = np.zeros(x.size)
        handles = []
        for a in range(F.shape[1]):
            c = FRACTION_COLORS[a % len(FRACTION_COLORS)]
            f = F[:, a]
            band = ax.fill_between(x, base, base + f, color=c, lw=0, alpha=0.85,
                                   label=f"#{a}: {_labels_along(ds, a)}")
            if f.max() >= min_share:
                handles.append(band)
            rest = ds.from_rest.values == a
            ax.plot(x[rest], (base + f / 2)[rest], ls="none", marker="o", ms=2.2, color="k")
            base = base + f
        ax.plot([], [], ls="none", marker="o", ms=2.2, color="k", label="from rest")
        ax.set_xlim(x.min(), x.max()) if x.size > 1 else None
        ax.set_ylim(0, 1)
        ax.set_xlabel(_symbol(name))
        ax.set_ylabel(f"fraction of {ds.attrs['samples']} starts")
        h = handles + [ax.lines[-1]]
        ax.legend(handles=h, labels=[hh.get_label() for hh in h], fontsize=7, loc="upper left",
                  bbox_to_anchor=(1.01, 1.0))
        if title:
            (top if top is not None else ax).set_title(title, loc="left")
    return fig


def _branches_alone(ax, branches, name):
    """The continued branches alone (no brute-force diagram) on ``ax``: X of each orbit point against the
    parameter, solid where stable, dashed where not."""
    from .branches import _period_color

    for br in branches:
        st = br.stable
        for k in range(br.period):
            y = br.points[:, k, 0]
            ax.plot(br.values, np.where(st, y, np.nan), "-", color=_period_color(br.period), lw=1.0)
            ax.plot(br.values, np.where(~st, y, np.nan), "--", color=_period_color(br.period), lw=0.7)
    ax.set_ylabel("X")
