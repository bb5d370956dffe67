"""Interactive exploration of the gear pair in JupyterLab (ipywidgets): live sliders over the response and
the bifurcation diagram.

Usage (``make lab`` opens ``notebooks/00_explore.ipynb``, which does exactly this)::

    from gearlib.explore import Explorer
    explorer = Explorer(load="light")      # builds the widgets and computes the first state
    explorer                               # last expression of a cell: shows the app

Controls: sliders for Omega, zeta, b, mu, Fm, Fa, phi and the initial state (x0, v0); drop-downs for the
load case (sets Fm, Fa to ``model.PAPER_LOADS``), the stiffness model (``stiffness.STIFFNESS_MODELS``) and
the damping reading (``model.DAMPING_MODELS``).  Every change recomputes the response with the fast kernel
(``simulate(..., method="fast")``), classifies it (``analysis.classify`` with a largest Lyapunov exponent)
and redraws the four-panel figure (``plots.response_panels``: waveform, spectrum, phase diagram with the
Poincare points, dynamic load) and the state line (motion label, impact state, LLE).  Sliders update when
released (``continuous_update=False``); keyboard arrows on a focused slider and typing into its readout
work too.

The bifurcation panel sweeps a chosen parameter over a chosen range (``sweeps.sweep``, press "compute");
the "pick" slider under the diagram sets that parameter to a value of the diagram, draws a marker line
there and shows that point's response.  (Clicking on the diagram itself would need ipympl or ipyevents,
which are not in the environment; the pick slider does the same.)

"Reproduce this" shows the exact Python calls (``gearlib.paper_params(load).replace(...)``, ``simulate``,
``largest_lyapunov``, ``classify``) that give the displayed state, and the matching
``python -m gearlib state ... --json`` command line (same simulation; its LLE uses ``classify``'s longer
defaults).

Resolution of the live view (module constants, all overridable in ``Explorer(...)``): the live view uses
fewer periods than the paper-figure defaults so that one update (simulate + LLE + classify + figure) stays
within ~150 ms of compute: ``LIVE_TRANSIENT`` = 300 (default 500) discarded mesh periods,
``LIVE_PERIODS`` = 100 (default 200) recorded, and the LLE averaged over ``LIVE_LLE_PERIODS`` = 300
periods from the end state (``classify``'s default: 200 + 600). The figure is built once and then only
refilled and partly redrawn (``_ResponseView``), with 4 ticks per axis.
``Explorer.update_timing(n)`` and ``measure_update_ms(n)`` measure it (``make bench``: ``explore_update_ms``).

Programmatic use (tests, scripts): ``explorer.sliders["Omega"].value = 1.2`` recomputes like a slider move;
``explorer.update()`` recomputes and returns the ``Motion``; ``explorer.response``, ``explorer.motion``,
``explorer.figure`` (the matplotlib Figure), ``explorer.image.value`` (its PNG bytes),
``explorer.reproduce()`` and ``explorer.compute_bifurcation(param, lo, hi, points)``.

Also: ``python -m gearlib.explore [PATH]`` writes the notebook (default ``notebooks/00_explore.ipynb``,
without outputs) from ``notebook()``.
"""
from __future__ import annotations

import html
import io
import math
import sys
import time

import numpy as np
import ipywidgets as widgets
from matplotlib.ticker import MaxNLocator

from .analysis import classify, spectrum
from .engine import largest_lyapunov
from .integrate import simulate
from .model import DAMPING_MODELS, PAPER_LOADS, paper_params
from . import plots as _plots
from .plots import bifurcation as _bifurcation_figure
from .plots import response_panels
from .stiffness import STIFFNESS_MODELS
from .sweeps import SWEEPABLE, sweep

__all__ = ["Explorer", "measure_update_ms", "notebook", "write_notebook", "SLIDERS", "BIFURCATION_RANGES",
           "LIVE_TRANSIENT", "LIVE_PERIODS", "LIVE_SAMPLES_PER_PERIOD", "LIVE_LLE_TRANSIENT",
           "LIVE_LLE_PERIODS"]

#: Live-view resolution (see the module docstring): mesh periods discarded / recorded, samples per period.
LIVE_TRANSIENT = 300
LIVE_PERIODS = 100
LIVE_SAMPLES_PER_PERIOD = 64
#: Largest Lyapunov exponent of the live view: transient and averaging periods from the end state.
LIVE_LLE_TRANSIENT = 0
LIVE_LLE_PERIODS = 300
#: Bifurcation panel defaults: points, discarded and recorded periods per point.
BIFURCATION_POINTS = 201
BIFURCATION_TRANSIENT = 300
BIFURCATION_RECORD = 60
#: Response figure size [in] and resolution [dpi] of the PNG shown in the app.
FIGSIZE = (7.2, 4.8)
BIF_FIGSIZE = (9.2, 3.0)
DPI = 80
#: Waveform / load window of the response figure [mesh periods] (as plots.response_panels).
WAVE_PERIODS = 30
FMAX = 3.0
#: Fixed layout of the live figure [in]: margins, gaps between the panels, axis-label offsets.
LAYOUT_IN = {"left": 0.62, "right": 0.15, "bottom": 0.42, "top": 0.22, "wgap": 0.78, "hgap": 0.62,
             "ylabel": 0.50, "xlabel": 0.22}
#: Tick intervals per axis of the live figure (matplotlib.ticker.MaxNLocator nbins).
TICKS = 4

#: Slider name -> (min, max, step, description). Values are rounded to the step's decimals.
SLIDERS = {
    "Omega": (0.05, 3.0, 0.01, "Ω"),
    "zeta": (0.0, 0.3, 0.001, "ζ"),
    "b": (0.0, 3.0, 0.01, "b"),
    "mu": (0.0, 0.3, 0.005, "μ"),
    "Fm": (0.0, 0.5, 0.005, "Fm"),
    "Fa": (0.0, 0.5, 0.005, "Fa"),
    "phi": (-3.14, 3.14, 0.01, "φ"),
    "x0": (-3.0, 3.0, 0.01, "X(0)"),
    "v0": (-3.0, 3.0, 0.01, "Ẋ(0)"),
}
PARAM_NAMES = ("Omega", "zeta", "b", "mu", "Fm", "Fa", "phi")
#: Default bifurcation range per sweepable parameter (the paper's ranges where it has one).
BIFURCATION_RANGES = {"Omega": (0.1, 3.0), "zeta": (0.01, 0.2), "b": (0.1, 2.5), "mu": (0.0, 0.2),
                      "Fm": (0.02, 0.4), "Fa": (0.02, 0.4), "phi": (-3.14, 3.14)}


def _decimals(step):
    s = f"{step:.10f}".rstrip("0")
    return len(s.split(".")[1]) if "." in s else 0


def _rounded(name, value):
    """Slider value rounded to the slider's step decimals (what is computed and what is printed)."""
    v = round(float(value), _decimals(SLIDERS[name][2]))
    return 0.0 if v == 0 else v  # no -0.0


def _fmt(v):
    return repr(float(v))


def _limits(*arrays, pad=0.05, include=None):
    """(lo, hi) of the finite values with a relative margin (matplotlib's default 5 %)."""
    vals = [np.asarray(a, dtype=float).ravel() for a in arrays]
    vals = np.concatenate(vals) if vals else np.empty(0)
    if include is not None:
        vals = np.append(vals, include)
    vals = vals[np.isfinite(vals)]
    if vals.size == 0:
        return -1.0, 1.0
    lo, hi = float(vals.min()), float(vals.max())
    span = hi - lo
    if span <= 0:
        span = max(abs(lo), 1.0) * 0.1
        return lo - span, hi + span
    return lo - pad * span, hi + pad * span


def _n_distinct(points, rtol=1e-4):
    scale = np.ptp(points, axis=0)
    scale = np.where(scale > 0, scale, 1.0)
    return len(np.unique(np.round(points / (scale * rtol)), axis=0))


def _png(fig) -> bytes:
    """Draw a matplotlib Figure (Agg canvas) and return it as PNG bytes."""
    fig.canvas.draw()
    return _encode_png(fig)


def _encode_png(fig) -> bytes:
    """The Agg canvas' current pixels as PNG bytes (RGB, fast zlib level)."""
    from PIL import Image

    rgb = np.ascontiguousarray(np.asarray(fig.canvas.buffer_rgba())[..., :3])
    buf = io.BytesIO()
    Image.fromarray(rgb).save(buf, format="PNG", compress_level=1)
    return buf.getvalue()


class _TextCache:
    """Cache of rendered text lines for one Agg renderer, installed as its ``draw_text``.

    Since matplotlib 3.11 every text draw lays the string out and renders it glyph by glyph, about 1 ms
    per tick label here, which made the tick labels most of an update. A line of text (no mathtext, not
    rotated) is rendered once per string, font, colour and pixel position (SUBPIXEL) with the renderer's own
    ``draw_text`` onto a small transparent ``RendererAgg``, and afterwards composited with ``draw_image``
    (identical up to the rounding of its position to 1/SUBPIXEL pixel). Anything else goes to the
    original ``draw_text``."""

    PAD = 3
    SUBPIXEL = 1
    MAX_ENTRIES = 4000

    def __init__(self, renderer):
        self.renderer = renderer
        self.original = renderer.draw_text
        self.cache = {}

    def __call__(self, gc, x, y, s, prop, angle, ismath=False, mtext=None):
        if ismath or angle != 0 or not s:
            return self.original(gc, x, y, s, prop, angle, ismath=ismath, mtext=mtext)
        Q = self.SUBPIXEL
        ix, fx = divmod(round(x * Q), Q)  # y counts down from the top here
        iy, fy = divmod(round(y * Q), Q)
        key = (s, hash(prop), tuple(gc.get_rgb()), gc.get_alpha(), gc.get_antialiased(), fx, fy)
        hit = self.cache.get(key)
        if hit is None:
            if len(self.cache) >= self.MAX_ENTRIES:
                self.cache.clear()
            hit = self.cache[key] = self._render(gc, s, prop, fx / self.SUBPIXEL, fy / self.SUBPIXEL, mtext)
        patch, x0, y0 = hit
        # the patch's top-left corner goes to (ix - x0, iy - y0); draw_image takes left, bottom (y up)
        self.renderer.draw_image(gc, ix - x0, self.renderer.height - (iy - y0) - patch.shape[0], patch)

    def _render(self, gc, s, prop, fx, fy, mtext):
        from matplotlib.backends.backend_agg import RendererAgg

        w, h, d = self.renderer.get_text_width_height_descent(s, prop, False)
        P = self.PAD
        scratch = RendererAgg(int(math.ceil(w)) + 2 * P + 2, int(math.ceil(h)) + 2 * P + 2, self.renderer.dpi)
        scratch.clear()
        x0, y0 = P, P + int(math.ceil(h - d))  # baseline start inside the patch
        RendererAgg.draw_text(scratch, gc, x0 + fx, y0 + fy, s, prop, 0, ismath=False, mtext=mtext)
        patch = np.ascontiguousarray(np.asarray(scratch.buffer_rgba())[::-1])  # draw_image: bottom row first
        return patch, x0, y0


class _ResponseView:
    """The four-panel figure of ``plots.response_panels``, built once and then refilled in place.

    Building the figure and its constrained layout, and drawing its text, cost more than the whole
    simulation, so: the figure is built once by ``response_panels`` (title-less), given a fixed layout
    (``LAYOUT_IN``, axis labels and panel titles at fixed places) and fewer ticks (``TICKS``); each update
    replaces only the line data and the limits, with the same quantities ``response_panels`` draws
    (waveform and load over the last ``WAVE_PERIODS`` periods, spectrum up to ``FMAX``, phase diagram with
    the Poincare points); and the static parts (background, frames, panel titles, axis labels) are drawn
    once into a cached background, over which an update draws only the lines and the ticks (blitting),
    whose labels come from a cache of rendered text (``_TextCache``).
    ``fig`` stays a complete Figure (``fig.savefig`` draws everything). A response that does not fit the
    template (diverged, too short, no Poincare points) is drawn by ``response_panels`` from scratch, with
    the title and the solver message.
    """

    def __init__(self, figsize=FIGSIZE, dpi=DPI):
        self.figsize = figsize
        self.dpi = dpi
        self.fig = None
        self.template = False
        self._bg = None

    @staticmethod
    def _fits(r):
        if not r.success or r.tau.size < 8 or not np.all(np.isfinite(r.X)):
            return False
        pc = np.asarray(r.poincare, dtype=float).reshape(-1, 2)
        return bool(np.all(np.isfinite(pc), axis=1).any())

    def render(self, r, title) -> bytes:
        """Draw response ``r``; returns the PNG bytes."""
        if not (self.fig is not None and self.template and self._fits(r)):
            self._build(r, title)
            if not self.template:
                return _png(self.fig)
        self._fill(r)
        return self._blit_png()

    # ---------------------------------------------------------------------------------- building
    def _build(self, r, title):
        self._bg = None
        self.template = False
        if not self._fits(r):
            self.fig = response_panels(r, title=title, figsize=self.figsize)
            self.fig.set_dpi(self.dpi)
            return
        fig = response_panels(r, figsize=self.figsize)
        fig.set_dpi(self.dpi)
        self.fig = fig
        ax_w, ax_s, ax_p, ax_f = fig.axes[:4]
        if len(ax_p.lines) < 2 or not ax_w.lines or not ax_s.lines or len(ax_f.lines) < 2:
            return  # pragma: no cover - response_panels changed its structure: plain figure
        self.axes = (ax_w, ax_s, ax_p, ax_f)
        self.lines = (ax_w.lines[0], ax_s.lines[0], ax_p.lines[0], ax_p.lines[1], ax_f.lines[-1])
        for ax in self.axes:  # fewer tick labels: text is most of the drawing time
            ax.xaxis.set_major_locator(MaxNLocator(TICKS))
            ax.yaxis.set_major_locator(MaxNLocator(TICKS))
        self._fixed_layout(fig)
        self.template = True

    def _fixed_layout(self, fig):
        """Fixed margins and fixed axis-label / title positions instead of the constrained layout, which
        (like matplotlib's placing of axis labels next to the measured tick labels) would otherwise be
        recomputed at every draw. Room is left for tick labels of up to ~6 characters."""
        from matplotlib.transforms import ScaledTranslation

        W, H = fig.get_size_inches()
        m = LAYOUT_IN
        left, right = m["left"] / W, 1 - m["right"] / W
        bottom, top = m["bottom"] / H, 1 - m["top"] / H
        aw = (W * (right - left) - m["wgap"]) / 2
        ah = (H * (top - bottom) - m["hgap"]) / 2
        fig.set_layout_engine("none")
        for k, ax in enumerate(self.axes):  # 2 x 2, row-major like response_panels
            row, col = divmod(k, 2)
            ax.set_position([left + col * (aw + m["wgap"]) / W, bottom + (1 - row) * (ah + m["hgap"]) / H,
                             aw / W, ah / H])
        with _plots.style():
            for ax in self.axes:
                ax.yaxis.set_label_coords(0, 0.5, transform=ax.transAxes + ScaledTranslation(
                    -m["ylabel"], 0, fig.dpi_scale_trans))
                ax.xaxis.set_label_coords(0.5, 0, transform=ax.transAxes + ScaledTranslation(
                    0, -m["xlabel"], fig.dpi_scale_trans))
                ax.set_title(ax.get_title(loc="left"), loc="left", y=1.0, pad=_plots.STYLE["axes.titlepad"])

    def _static_texts(self):
        out = []
        for ax in self.axes:
            out += [c for c in ax.get_children() if type(c).__name__ == "Text" and c.get_text()
                    and c not in (ax.xaxis.label, ax.yaxis.label)]
            out += [ax.xaxis.label, ax.yaxis.label]
        return out

    def _dynamic(self, ax):
        return sorted(ax.lines, key=lambda a: a.get_zorder()) + [ax.xaxis, ax.yaxis]

    def _capture_background(self):
        """Draw everything but the lines and the axes' ticks once; keep the pixels."""
        fig = self.fig
        hidden = [a for ax in self.axes for a in self._dynamic(ax) if a.get_visible()]
        for a in hidden:
            a.set_visible(False)
        try:
            fig.canvas.draw()
            for ax in self.axes:  # the axis labels are drawn by the (hidden) Axis: draw them here
                ax.draw_artist(ax.xaxis.label)
                ax.draw_artist(ax.yaxis.label)
        finally:
            for a in hidden:
                a.set_visible(True)
        self._bg = fig.canvas.copy_from_bbox(fig.bbox)

    # ---------------------------------------------------------------------------------- drawing
    def _blit_png(self) -> bytes:
        if self._bg is None:
            self._capture_background()
        fig = self.fig
        renderer = fig.canvas.get_renderer()  # (a new one after e.g. savefig at another dpi)
        if not isinstance(getattr(renderer, "draw_text", None), _TextCache):
            renderer.draw_text = _TextCache(renderer)
        static = [t for t in self._static_texts() if t.get_visible()]
        for t in static:
            t.set_visible(False)
        try:
            fig.canvas.restore_region(self._bg)
            for ax in self.axes:
                for a in self._dynamic(ax):
                    ax.draw_artist(a)
                for sp in ax.spines.values():
                    ax.draw_artist(sp)
        finally:
            for t in static:
                t.set_visible(True)
        return _encode_png(fig)

    def _fill(self, r):
        ax_w, ax_s, ax_p, ax_f = self.axes
        l_w, l_s, l_p, l_pc, l_f = self.lines
        tau, X, V, Fk = r.tau, r.X, r.V, r.Fk
        Omega = r.params.Omega
        period = 2 * np.pi / Omega
        n_rec = (tau[-1] - tau[0]) / period
        nw = min(WAVE_PERIODS, max(1, int(round(n_rec))))
        start = tau[-1] - nw * period
        wave = tau >= start - 1e-9 * max(1.0, abs(start))
        tw = tau[wave]
        # (a) waveform
        l_w.set_data(tw, X[wave])
        ax_w.set_xlim(tw[0], tw[-1])
        ax_w.set_ylim(*_limits(X[wave]))
        # (b) spectrum
        freq, amp = spectrum(tau, X, Omega)
        sel = freq <= FMAX * 1.0001
        l_s.set_data(freq[sel], amp[sel])
        ax_s.set_xlim(0, FMAX)
        ax_s.set_ylim(0, _limits(amp[sel], include=0.0)[1])
        # (c) phase diagram + Poincare points
        pc = np.asarray(r.poincare, dtype=float).reshape(-1, 2)
        pc = pc[np.all(np.isfinite(pc), axis=1)]
        l_p.set_data(X, V)
        nd = _n_distinct(pc)
        l_pc.set_data(pc[:, 0], pc[:, 1])
        l_pc.set_markersize(4.5 if nd <= 32 else (2.0 if nd <= 500 else 1.2))
        ax_p.set_xlim(*_limits(X, pc[:, 0]))
        ax_p.set_ylim(*_limits(V, pc[:, 1]))
        # (d) dynamic load
        l_f.set_data(tw, Fk[wave])
        ax_f.set_xlim(tw[0], tw[-1])
        ax_f.set_ylim(*_limits(Fk[wave], include=0.0))


class Explorer:
    """Explorer(load="light", *, transient=LIVE_TRANSIENT, periods=LIVE_PERIODS,
    samples_per_period=LIVE_SAMPLES_PER_PERIOD, lle_transient=LIVE_LLE_TRANSIENT,
    lle_periods=LIVE_LLE_PERIODS, bifurcation_param="Omega", bifurcation_points=BIFURCATION_POINTS,
    bifurcation_transient=BIFURCATION_TRANSIENT, bifurcation_record=BIFURCATION_RECORD, **values)

    The interactive app (see the module docstring). ``values`` set initial slider values (Omega=..., x0=...,
    stiffness=..., damping=...). Show it by making it the last expression of a notebook cell (or
    ``display(explorer.widget)``). Attributes: ``sliders`` (name -> FloatSlider), ``load``, ``stiffness``,
    ``damping`` (Dropdowns), ``state`` (HTML: motion label, impact, LLE), ``info`` (HTML: parameters and
    timing), ``image`` (Image: the response figure as PNG), ``figure`` (its matplotlib Figure),
    ``reproduce_html`` (HTML), the bifurcation widgets ``bif_param``, ``bif_range``, ``bif_points``,
    ``bif_button``, ``bif_image``, ``bif_pick``; results ``params``, ``response``, ``motion``, ``timing``
    (ms per stage of the last update), ``bifurcation_data`` (the sweep Dataset).
    """

    def __init__(self, load="light", *, transient=LIVE_TRANSIENT, periods=LIVE_PERIODS,
                 samples_per_period=LIVE_SAMPLES_PER_PERIOD, lle_transient=LIVE_LLE_TRANSIENT,
                 lle_periods=LIVE_LLE_PERIODS, bifurcation_param="Omega", bifurcation_points=BIFURCATION_POINTS,
                 bifurcation_transient=BIFURCATION_TRANSIENT, bifurcation_record=BIFURCATION_RECORD, **values):
        if load not in PAPER_LOADS:
            raise ValueError(f"load={load!r} is not a paper load case, allowed: {', '.join(PAPER_LOADS)}")
        if bifurcation_param not in SWEEPABLE:
            raise ValueError(f"bifurcation_param={bifurcation_param!r} is not sweepable, allowed: "
                             f"{', '.join(SWEEPABLE)}")
        self.transient = int(transient)
        self.periods = int(periods)
        self.samples_per_period = int(samples_per_period)
        self.lle_transient = int(lle_transient)
        self.lle_periods = int(lle_periods)
        self.bifurcation_transient = int(bifurcation_transient)
        self.bifurcation_record = int(bifurcation_record)
        self.params = None
        self.response = None
        self.motion = None
        self.error = None
        self.timing = {}
        self.bifurcation_data = None
        self._bif_fig = None
        self._bif_marker = None
        self._hold = False
        self._view = _ResponseView()

        base = paper_params(load)
        init = {n: getattr(base, n) for n in PARAM_NAMES}
        init.update(x0=0.0, v0=0.0)
        stiffness = values.pop("stiffness", base.stiffness)
        damping = values.pop("damping", base.damping)
        unknown = set(values) - set(SLIDERS)
        if unknown:
            raise ValueError(f"unknown initial values {sorted(unknown)}, allowed: {', '.join(SLIDERS)}, "
                             "stiffness, damping")
        init.update(values)

        style = {"description_width": "3.2em"}
        lay = widgets.Layout(width="330px")
        self.sliders = {}
        for name, (lo, hi, step, desc) in SLIDERS.items():
            s = widgets.FloatSlider(value=_rounded(name, init[name]), min=lo, max=hi, step=step,
                                    description=desc, continuous_update=False,
                                    readout_format=f".{_decimals(step)}f", style=style, layout=lay)
            s.add_class(f"gearlib-{name}")
            s.observe(self._on_slider, names="value")
            self.sliders[name] = s
        self.load = widgets.Dropdown(options=list(PAPER_LOADS), value=load, description="load",
                                     style=style, layout=lay)
        self.stiffness = widgets.Dropdown(options=list(STIFFNESS_MODELS), value=stiffness,
                                          description="k(t)", style=style, layout=lay)
        self.damping = widgets.Dropdown(options=list(DAMPING_MODELS), value=damping, description="D(t)",
                                        style=style, layout=lay)
        self.load.observe(self._on_load, names="value")
        self.stiffness.observe(self._on_slider, names="value")
        self.damping.observe(self._on_slider, names="value")

        self.state = widgets.HTML(layout=widgets.Layout(min_height="1.6em"))
        self.state.add_class("gearlib-state")
        w_px, h_px = (int(round(x * DPI)) for x in FIGSIZE)
        bw_px, bh_px = (int(round(x * DPI)) for x in BIF_FIGSIZE)
        self.info = widgets.HTML(layout=widgets.Layout(width=f"{w_px}px"))
        self.info.add_class("gearlib-info")
        # explicit pixel size: a VBox would otherwise stretch (and blur) the image to its own width
        self.image = widgets.Image(format="png", layout=widgets.Layout(
            width=f"{w_px}px", height=f"{h_px}px", align_self="flex-start", object_fit="contain"))
        self.image.add_class("gearlib-response")
        self.reproduce_html = widgets.HTML()
        self.reproduce_html.add_class("gearlib-reproduce")

        # bifurcation panel
        lo, hi = BIFURCATION_RANGES[bifurcation_param]
        pmin, pmax, pstep, _ = SLIDERS[bifurcation_param]
        self.bif_param = widgets.Dropdown(options=list(SWEEPABLE), value=bifurcation_param,
                                          description="sweep", style={"description_width": "initial"},
                                          layout=widgets.Layout(width="150px"))
        self.bif_range = widgets.FloatRangeSlider(value=(lo, hi), min=pmin, max=pmax, step=pstep,
                                                  description="range", continuous_update=False,
                                                  readout_format=f".{_decimals(pstep)}f", style=style,
                                                  layout=widgets.Layout(width="360px"))
        self.bif_points = widgets.BoundedIntText(value=int(bifurcation_points), min=5, max=5001,
                                                 description="points", style=style,
                                                 layout=widgets.Layout(width="140px"))
        self.bif_button = widgets.Button(description="compute", button_style="primary",
                                         tooltip="sweep the parameter over the range (fast kernel)")
        self.bif_button.add_class("gearlib-bif-compute")
        self.bif_status = widgets.HTML("<i>press compute for the bifurcation diagram</i>")
        self.bif_image = widgets.Image(format="png", layout=widgets.Layout(
            width=f"{bw_px}px", height=f"{bh_px}px", align_self="flex-start", object_fit="contain"))
        self.bif_image.add_class("gearlib-bifurcation")
        self.bif_pick = widgets.FloatSlider(value=lo, min=lo, max=hi, step=pstep, description="pick",
                                            continuous_update=False, disabled=True,
                                            readout_format=f".{_decimals(pstep)}f", style=style,
                                            layout=widgets.Layout(width=f"{bw_px}px"))
        self.bif_pick.add_class("gearlib-bif-pick")
        self.bif_param.observe(self._on_bif_param, names="value")
        self.bif_button.on_click(lambda _b: self.compute_bifurcation())
        self.bif_pick.observe(self._on_pick, names="value")

        controls = widgets.VBox([self.load, self.stiffness, self.damping,
                                 *[self.sliders[n] for n in SLIDERS]],
                                layout=widgets.Layout(width="345px", min_width="345px", flex="0 0 auto"))
        view = widgets.VBox([self.state, self.image, self.info], layout=widgets.Layout(flex="0 0 auto"))
        bif = widgets.VBox([widgets.HTML("<b>Bifurcation diagram</b> (Poincaré X over a parameter; "
                                         "pick a value to see its response)"),
                            widgets.HBox([self.bif_param, self.bif_range, self.bif_points, self.bif_button]),
                            self.bif_status, self.bif_image, self.bif_pick])
        repro = widgets.VBox([widgets.HTML("<b>Reproduce this</b>"), self.reproduce_html])
        self.widget = widgets.VBox([widgets.HTML("<h3 style='margin:2px 0'>gearlib explorer</h3>"),
                                    widgets.HBox([controls, view]), bif, repro])
        self.widget.add_class("gearlib-explorer")
        self.update()

    # ------------------------------------------------------------------------------------- display
    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)

    @property
    def figure(self):
        """The matplotlib Figure of the response panels (refilled in place by every update)."""
        return self._view.fig

    # ------------------------------------------------------------------------------------- values
    def values(self) -> dict:
        """Current control values: the sliders (rounded to their steps), load, stiffness, damping."""
        d = {n: _rounded(n, s.value) for n, s in self.sliders.items()}
        d.update(load=self.load.value, stiffness=self.stiffness.value, damping=self.damping.value)
        return d

    def current_params(self):
        """The ``Params`` of the current controls (``paper_params(load).replace(...)``); may raise ValueError."""
        return paper_params(self.load.value).replace(**self._changes())

    def _changes(self) -> dict:
        """Fields that differ from ``paper_params(load)`` (Omega always), in a stable order."""
        v = self.values()
        base = paper_params(v["load"])
        ch = {}
        for n in PARAM_NAMES:
            if n == "Omega" or v[n] != getattr(base, n):
                ch[n] = v[n]
        for n in ("stiffness", "damping"):
            if v[n] != getattr(base, n):
                ch[n] = v[n]
        return ch

    # ------------------------------------------------------------------------------------- update
    def update(self):
        """Recompute the response, its state and the figure for the current controls; returns the
        ``Motion`` (None if the parameters are invalid: the message is shown in the state line)."""
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            p = self.current_params()
        except ValueError as exc:
            self.error = str(exc)
            self.motion = None
            self.state.value = (f"<span style='color:#b00020'><b>invalid parameters:</b> "
                                f"{html.escape(str(exc))}</span>")
            return None
        self.error = None
        v = self.values()
        r = simulate(p, self.transient, self.periods, method="fast", x0=v["x0"], v0=v["v0"],
                     samples_per_period=self.samples_per_period)
        t1 = time.perf_counter()
        if r.success:
            lle = largest_lyapunov(p, x0=r.final_state[0], v0=r.final_state[1], transient=self.lle_transient,
                                   periods=self.lle_periods)
        else:
            lle = math.nan
        t2 = time.perf_counter()
        m = classify(r, lle=lle)
        t3 = time.perf_counter()
        self.params, self.response, self.motion = p, r, m
        self.image.value = self._view.render(r, self._title(p, m))
        t4 = time.perf_counter()
        self.timing = {"simulate_ms": (t1 - t0) * 1e3, "lle_ms": (t2 - t1) * 1e3,
                       "classify_ms": (t3 - t2) * 1e3, "figure_ms": (t4 - t3) * 1e3,
                       "total_ms": (t4 - t0) * 1e3, "cpu_ms": (time.process_time() - c0) * 1e3}
        self.info.value = self._info_html(p, r)
        self.reproduce_html.value = ("<pre style='font-size:11px;line-height:1.3;white-space:pre-wrap;"
                                     "margin:0'>" + html.escape(self.reproduce()) + "</pre>")
        self.state.value = self._state_html(m)  # last: once the state shows, so does everything else
        return m

    @staticmethod
    def state_text(m) -> str:
        """One-line state: motion label, impact state, largest Lyapunov exponent."""
        lle = "n/a" if not math.isfinite(m.lle) else f"{m.lle:+.4f}"
        impact = "n/a" if m.impact is None else m.impact
        return f"{m.label} | impact: {impact} | LLE: {lle} per τ"

    def _state_html(self, m):
        color = {"periodic": "#1f5fa8", "chaotic": "#c4232b", "quasi-periodic": "#e08a12"}.get(m.kind, "#555")
        return (f"<div style='font-size:15px'><b style='color:{color}'>{html.escape(m.label)}</b>"
                f"<span> | impact: {html.escape(str(m.impact))} | LLE: "
                f"{'n/a' if not math.isfinite(m.lle) else f'{m.lle:+.4f}'} per τ</span></div>")

    @staticmethod
    def _title(p, m):
        return (f"Ω = {p.Omega:g}, ζ = {p.zeta:g}, b = {p.b:g}, μ = {p.mu:g}, Fm/Fa = "
                f"{(p.Fm / p.Fa) if p.Fa else math.inf:.3g}:  {m.label}, {m.impact or 'n/a'}")

    def _info_html(self, p, r):
        t = self.timing
        msg = "" if r.success else f"<span style='color:#b00020'>{html.escape(r.message)}</span><br>"
        return (f"<div style='font-size:11px;color:#555'>{msg}Fm/Fa = "
                f"{(p.Fm / p.Fa) if p.Fa else math.inf:.3g}; fast kernel, transient {self.transient}, "
                f"{self.periods} recorded periods, LLE over {self.lle_periods}; update "
                f"{t['total_ms']:.0f} ms (simulate {t['simulate_ms']:.0f}, LLE {t['lle_ms']:.0f}, classify "
                f"{t['classify_ms']:.0f}, figure {t['figure_ms']:.0f})</div>")

    def _on_slider(self, change):
        if self._hold:
            return
        self.update()
        if change is not None and change.get("owner") is self.sliders.get(self.bif_param.value):
            self._sync_marker()

    def _on_load(self, change):
        loads = PAPER_LOADS[change["new"]]
        self._hold = True
        try:
            for n in ("Fm", "Fa"):
                self.sliders[n].value = _rounded(n, loads[n])
        finally:
            self._hold = False
        self.update()

    # ------------------------------------------------------------------------------------- timing
    def update_timing(self, n=5, values=None) -> dict:
        """update_timing(n=5, values=None) -> dict of median milliseconds per stage over n updates
        (simulate_ms, lle_ms, classify_ms, figure_ms, total_ms: wall-clock; cpu_ms: the process' CPU
        time, less sensitive to other load on the machine); Omega takes the ``values`` in turn (default n
        distinct values over 0.35 ... 2.45, periodic and chaotic states), so every update computes and draws
        new data. Restores Omega."""
        if values is None:
            values = np.round(np.linspace(0.35, 2.45, max(int(n), 2)), 2)
        values = [float(v) for v in values]
        keep = self.sliders["Omega"].value
        runs = []
        self._hold = True
        try:
            for i in range(int(n)):
                self.sliders["Omega"].value = values[i % len(values)]
                self.update()
                runs.append(dict(self.timing))
            self.sliders["Omega"].value = keep
        finally:
            self._hold = False
        self.update()
        return {k: float(np.median([r[k] for r in runs])) for k in runs[0]} if runs else {}

    # ------------------------------------------------------------------------------------- reproduce
    def reproduce_python(self) -> str:
        """Python lines that compute exactly the displayed state."""
        ch = self._changes()
        v = self.values()
        args = ", ".join(f"{k}={_fmt(x) if isinstance(x, float) else repr(x)}" for k, x in ch.items())
        lines = [
            "import gearlib",
            f"p = gearlib.paper_params({v['load']!r}).replace({args})",
            f"r = gearlib.simulate(p, transient={self.transient}, periods={self.periods}, method=\"fast\", "
            f"x0={_fmt(v['x0'])}, v0={_fmt(v['v0'])}, samples_per_period={self.samples_per_period})",
            f"lle = gearlib.largest_lyapunov(p, x0=r.final_state[0], v0=r.final_state[1], "
            f"transient={self.lle_transient}, periods={self.lle_periods})",
            "m = gearlib.classify(r, lle=lle)",
            "print(m.label, m.impact, m.lle)",
        ]
        if self.motion is not None:
            lines[-1] += f"  # {self.motion.label} {self.motion.impact} {self.motion.lle:.6g}"
        return "\n".join(lines)

    def reproduce_cli(self) -> str:
        """The ``python -m gearlib state`` command line for the current settings (model names and the
        initial state only when they differ from the defaults)."""
        v = self.values()
        base = paper_params(v["load"])
        opts = [f"--{n} {_fmt(v[n])}" for n in PARAM_NAMES]
        opts += [f"--{n} {v[n]}" for n in ("stiffness", "damping") if v[n] != getattr(base, n)]
        opts += [f"--{n} {_fmt(v[n])}" for n in ("x0", "v0") if v[n] != 0.0]
        return (f"python -m gearlib state --load {v['load']} {' '.join(opts)} --method fast "
                f"--transient {self.transient} --periods {self.periods} --json")

    def reproduce(self) -> str:
        """"Reproduce this": the Python calls and the command line for the current settings."""
        return ("# Python: exactly the live view's computation\n" + self.reproduce_python()
                + "\n\n# command line: the same simulation; it takes the LLE with classify's defaults (200 + "
                  "600 periods\n# from the end state), so close to a bifurcation its label can differ from "
                  f"the live view's ({self.lle_periods})\n" + self.reproduce_cli())

    # ------------------------------------------------------------------------------------- bifurcation
    def _on_bif_param(self, change):
        name = change["new"]
        pmin, pmax, pstep, _ = SLIDERS[name]
        lo, hi = BIFURCATION_RANGES[name]
        r = self.bif_range
        r.min, r.max = min(r.min, pmin), max(r.max, pmax)
        r.step = pstep
        r.readout_format = f".{_decimals(pstep)}f"
        r.value = (lo, hi)
        r.min, r.max = pmin, pmax

    def compute_bifurcation(self, param=None, lo=None, hi=None, points=None):
        """compute_bifurcation(param=None, lo=None, hi=None, points=None) -> xarray.Dataset

        Sweep ``param`` (default: the drop-down's) over [lo, hi] (default: the range slider's) at ``points``
        values from the current initial state (``sweeps.sweep``, start="zero", fast kernel), draw the
        diagram (``plots.bifurcation``, coloured by impact state) and enable the pick slider."""
        if param is not None:
            self.bif_param.value = param
        if lo is not None or hi is not None:
            cur = self.bif_range.value
            self.bif_range.value = (cur[0] if lo is None else lo, cur[1] if hi is None else hi)
        if points is not None:
            self.bif_points.value = int(points)
        name = self.bif_param.value
        lo, hi = (_rounded(name, x) for x in self.bif_range.value)
        n = int(self.bif_points.value)
        if hi <= lo:
            self.bif_status.value = "<span style='color:#b00020'>empty range</span>"
            return None
        try:
            p = self.current_params()
        except ValueError as exc:
            self.bif_status.value = f"<span style='color:#b00020'>{html.escape(str(exc))}</span>"
            return None
        self.bif_status.value = f"<i>computing {n} points ...</i>"
        self.bif_button.disabled = True
        try:
            v = self.values()
            values = np.linspace(lo, hi, n)
            t0 = time.perf_counter()
            ds = sweep(p, name, values, transient=self.bifurcation_transient, periods=self.bifurcation_record,
                       x0=v["x0"], v0=v["v0"], progress=False)
            elapsed = time.perf_counter() - t0
            self.bifurcation_data = ds
            fig = _bifurcation_figure(ds, param=name, color_by="impact", figsize=BIF_FIGSIZE)
            fig.set_dpi(DPI)
            ax = fig.axes[0]
            self._bif_marker = ax.axvline(v[name] if name in v else lo, color="#2ca02c", lw=1.2, alpha=0.9)
            self._bif_fig = fig
            fig.canvas.draw()
            fig.set_layout_engine("none")
            step = SLIDERS[name][2]
            self._hold = True
            try:
                pk = self.bif_pick
                pk.min, pk.max = min(pk.min, lo), max(pk.max, hi)
                pk.step = step
                pk.readout_format = f".{_decimals(step)}f"
                pk.value = float(np.clip(v[name], lo, hi))
                pk.min, pk.max = lo, hi
                pk.description = f"pick {SLIDERS[name][3]}"
                pk.disabled = False
            finally:
                self._hold = False
            self._sync_marker()
            self.bif_status.value = (f"<span style='font-size:11px;color:#555'>{n} values of {name} in "
                                     f"[{lo:g}, {hi:g}], transient {self.bifurcation_transient}, "
                                     f"{self.bifurcation_record} Poincaré points each, from (x0, v0) = "
                                     f"({v['x0']:g}, {v['v0']:g}); {elapsed:.2f} s</span>")
            return ds
        finally:
            self.bif_button.disabled = False

    def _on_pick(self, change):
        if self._hold or self.bifurcation_data is None:
            return
        name = self.bifurcation_data.attrs.get("name", self.bif_param.value)
        val = _rounded(name, change["new"])
        if _rounded(name, self.sliders[name].value) != val:
            self.sliders[name].value = val  # -> update() and _sync_marker() via _on_slider
        else:
            self._sync_marker()

    def _sync_marker(self):
        """Move the diagram's marker line (and the pick slider) to the swept parameter's current value."""
        if self._bif_fig is None or self.bifurcation_data is None:
            return
        name = self.bifurcation_data.attrs.get("name", self.bif_param.value)
        val = _rounded(name, self.sliders[name].value)
        self._bif_marker.set_xdata([val, val])
        lo, hi = float(self.bifurcation_data[name].min()), float(self.bifurcation_data[name].max())
        self._bif_marker.set_visible(lo <= val <= hi)
        if lo <= val <= hi and abs(self.bif_pick.value - val) > 1e-12:
            self._hold = True
            try:
                self.bif_pick.value = val
            finally:
                self._hold = False
        self.bif_image.value = _png(self._bif_fig)


# ----------------------------------------------------------------------------------------- timing
def measure_update_ms(n=5, explorer=None, **kwargs) -> float:
    """measure_update_ms(n=5, explorer=None, **kwargs) -> float

    Median compute time [ms] of one explorer update (simulate + LLE + classify + figure to PNG) at the live
    default resolution, over ``n`` updates with different Omega (``Explorer.update_timing``). Builds a
    headless ``Explorer(**kwargs)`` (its first update compiles / loads the kernels and is not counted)."""
    ex = explorer if explorer is not None else Explorer(**kwargs)
    ex.update()  # warm-up (figure template, kernel caches)
    return ex.update_timing(n)["total_ms"]


# ----------------------------------------------------------------------------------------- notebook
NOTEBOOK_PATH = "notebooks/00_explore.ipynb"

_INTRO = """\
# gearlib explorer

Move a slider and the gear pair's motion is recomputed at once (fast compiled kernel): the four panels show
the time-domain waveform, the spectrum, the phase diagram with the Poincaré points and the dynamic load; the
line above them gives the motion state (period-*n*, chaos, quasi-periodic), the impact state and the
largest Lyapunov exponent. Sliders update when released; a focused slider also takes the arrow keys, and
its number can be typed over.

Below the response: the bifurcation diagram for a chosen parameter and range (press **compute**); the
**pick** slider moves the marker line over the diagram and shows that point's response. **Reproduce this**
gives the exact `gearlib` calls and the command line for the state on screen.

Everything lives in `gearlib.explore` (`Explorer`); this notebook only starts it."""

_PARAMETERS = """\
import os

quick = os.environ.get("GEARLIB_QUICK") == "1"  # reduced resolution (make test)
load = "light"                                 # "light" (Fm/Fa = 0.5) or "heavy" (Fm/Fa = 2)
bifurcation_param = "Omega"                    # one of Omega, zeta, b, mu, Fm, Fa, phi
bifurcation_points = 41 if quick else 201"""

_APP = """\
from gearlib.explore import Explorer

explorer = Explorer(load=load, bifurcation_param=bifurcation_param, bifurcation_points=bifurcation_points)
explorer.compute_bifurcation()
explorer"""

_REPRO_MD = """\
The state on screen, as code (the same text as **Reproduce this** in the app, at the time this cell runs):"""

_REPRO = """\
print(explorer.reproduce())
explorer.timing"""


def notebook():
    """notebook() -> nbformat.NotebookNode: the explorer notebook (no outputs; one cell tagged
    ``parameters`` for papermill)."""
    import nbformat

    nb = nbformat.v4.new_notebook()
    nb.cells = [
        nbformat.v4.new_markdown_cell(_INTRO),
        nbformat.v4.new_code_cell(_PARAMETERS, metadata={"tags": ["parameters"]}),
        nbformat.v4.new_code_cell(_APP),
        nbformat.v4.new_markdown_cell(_REPRO_MD),
        nbformat.v4.new_code_cell(_REPRO),
    ]
    for i, c in enumerate(nb.cells):
        c["id"] = f"explore-{i}"
    nb.metadata = {
        "kernelspec": {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"},
        "language_info": {"name": "python"},
    }
    return nb


def write_notebook(path=NOTEBOOK_PATH):
    """Write ``notebook()`` to ``path`` (nbformat v4, no outputs)."""
    import nbformat

    nbformat.write(notebook(), str(path))
    return path


if __name__ == "__main__":  # python -m gearlib.explore [PATH]
    print(write_notebook(sys.argv[1] if len(sys.argv) > 1 else NOTEBOOK_PATH))
