"""Interactive exploration of the gear pair in JupyterLab: sliders over the response and a clickable
bifurcation diagram, drawn on live matplotlib canvases (ipympl).

Usage (``make lab`` opens ``notebooks/00_explore.ipynb``, which does exactly this)::

    %matplotlib widget
    from .explore import Explorer
    explorer = Explorer(load="light")      # builds the widgets and computes the first state
    explorer                               # last expression of a cell: shows the app

Controls: sliders for Omega, zeta, b, mu, Fm, Fa, phi and the initial state (x0, v0); drop-downs for the
load case (sets Fm, Fa to ``model.PAPER_LOADS``), the friction sign (``friction.FRICTION_MODELS``: the
printed one, the dissipative one, ref. 29, none), the stiffness model (``stiffness.STIFFNESS_MODELS``) and
the damping reading (``model.DAMPING_MODELS``).  Every change recomputes the response with the fast kernel
(``simulate(..., method="fast")``), classifies it (``analysis.classify`` with a largest Lyapunov exponent),
refills the four-panel figure (``plots.response_panels``: waveform, spectrum, phase diagram with the
Poincare points, dynamic load), the state line (motion label, impact state, LLE) and the load line (the
dynamic factor ``analysis.dynamic_factor`` and the forces in N).  Sliders update when released
(``continuous_update=False``); keyboard arrows on a focused slider and typing into its readout work too.

Engineering units: ``Explorer(gear="examples/stage_31_62_m4.toml")`` starts from a gear file's pair and
operating point (``model.load_gear``) instead of the paper's; the **units** toggle ("engineering") replaces
the Omega, Fm, b, Fa sliders by pinion speed [rpm], torque [N m], total backlash [um] and transmission error
[um] (``PHYSICAL_SLIDERS``: the same ranges times ``model.physical_scales``, a round step; the point is
``Params.replace_physical`` of them, so the command line ``state --gear ... --rpm ...`` gives the same bits).

The bifurcation panel sweeps a chosen parameter over a chosen range (``sweeps.sweep``, press "compute";
``plots.bifurcation`` coloured by impact state).  A click on the diagram sets that parameter to the
clicked value (rounded to its slider step, clipped to the diagram's range) and shows that point's
response; a marker line shows the value.  The marker follows the parameter's own slider, which is the
keyboard way to pick (``Explorer.pick(value)`` is the programmatic one).  While the canvas toolbar's zoom
or pan mode is on, clicks zoom / pan instead of picking.

"Reproduce this" shows the exact Python calls (``gearlib.paper_params(load).replace(...)``, ``simulate``,
``largest_lyapunov``, ``classify``) that give the displayed state, and the matching
``python -m gearlib state ... --json`` command line (same simulation; its LLE uses ``classify``'s longer
defaults).

Figures: both are built once (the response figure by ``plots.response_panels`` from a blank response,
the bifurcation figure by ``plots.new_figure``) and afterwards only refilled: an update replaces the line
data and the limits with what ``response_panels`` would draw for the new response and calls
``canvas.draw_idle()``.  The response figure has a fixed layout (``LAYOUT_IN``) and ``TICKS`` tick
intervals per axis, which halves the cost of a draw compared with the constrained layout.
Where the figures live (``Explorer(live=...)``): with ``live=None`` (default) they are put on ipympl's
widget canvas (``ipympl.backend_nbagg.Canvas``, a widget inside the app) when matplotlib's backend is
ipympl's (``%matplotlib widget``); there ``draw_idle`` asks the browser, which asks the kernel back for the
frame (rendered by Agg, sent as a PNG diff).  Otherwise (scripts, tests, bench) they stay on their Agg
canvas, where ``draw_idle`` renders at once, and the app shows a note in their place.
``live=True`` / ``False`` forces either.

Resolution of the live view (module constants, all overridable in ``Explorer(...)``): fewer periods than
the paper-figure defaults, so that one update (simulate + LLE + classify + figure) stays within ~150 ms
of compute: ``LIVE_TRANSIENT`` = 300 (default 500) discarded mesh periods, ``LIVE_PERIODS`` = 100
(default 200) recorded, and the LLE averaged over ``LIVE_LLE_PERIODS`` = 300 periods from the end state
(``classify``'s default: 200 + 600).  ``Explorer.update_timing(n)`` and ``measure_update_ms(n)`` measure
it (``make bench``: ``explore_update_ms``; on the Agg canvas, so the render is included).

Programmatic use (tests, scripts): ``explorer.sliders["Omega"].value = 1.2`` recomputes like a slider move;
``explorer.update()`` recomputes and returns the ``Motion``; ``explorer.response``, ``explorer.motion``,
``explorer.figure`` / ``explorer.canvas`` (the response Figure and its canvas), ``explorer.bif_figure`` /
``explorer.bif_canvas``, ``explorer.reproduce()``, ``explorer.compute_bifurcation(param, lo, hi, points)``
and ``explorer.pick(value)``.
"""
from __future__ import annotations

import html
import math
import time
import types
import warnings

import ipywidgets as widgets
import matplotlib
import numpy as np
from matplotlib.ticker import MaxNLocator
from matplotlib.transforms import ScaledTranslation

from . import plots
from .analysis import classify, dynamic_factor, peak_load, spectrum
from .engine.tangent import largest_lyapunov
from .engine.simulation import simulate
from .model.equation import static_load
from .model.gearfile import load_gear
from .model.params import DAMPING_MODELS, PAPER_LOADS, paper_params, physical_scales
from .model.friction import FRICTION_MODELS
from .model.stiffness import STIFFNESS_MODELS
from ._validate import choice, integer, number

#: The model drop-downs: Params field -> (choices, label, what a choice is).
MODEL_CHOICES = {"friction": (FRICTION_MODELS, "λ(t)", "friction model"),
                 "stiffness": (STIFFNESS_MODELS, "k(t)", "stiffness model"),
                 "damping": (DAMPING_MODELS, "D(t)", "damping reading")}
from .runs.sweeps import SWEEPABLE, ShortRecordWarning, sweep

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
BIFURCATION_PERIODS = 60
#: Figure sizes [in] and resolution [dpi] (576 x 384 and 736 x 240 pixels).
FIGSIZE = (7.2, 4.8)
BIF_FIGSIZE = (9.2, 3.0)
DPI = 80
#: Waveform / load window [mesh periods] and spectrum range [multiples of Omega]: response_panels' defaults.
WAVE_PERIODS = 30
FMAX = 3.0
#: Fixed layout of the response figure [in]: margins, gaps between the panels, axis-label offsets.
LAYOUT_IN = {"left": 0.62, "right": 0.15, "bottom": 0.42, "top": 0.22, "wgap": 0.78, "hgap": 0.62,
             "ylabel": 0.50, "xlabel": 0.22}
#: Tick intervals per axis of the response figure (matplotlib.ticker.MaxNLocator nbins).
TICKS = 4
#: Colour of the bifurcation diagram's marker line; size of its dots [pt] (plots.bifurcation's markersize).
MARKER_COLOR = "#2ca02c"
BIF_MARKERSIZE = 1.0
#: matplotlib backend names of ipympl (``%matplotlib widget``).
IPYMPL_BACKENDS = ("widget", "ipympl", "module://ipympl.backend_nbagg")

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
#: The units toggle: the dimensionless sliders or, for Omega, Fm, b, Fa, their engineering-unit twins.
UNITS = ("dimensionless", "engineering")
#: Engineering-unit slider name -> (the field it sets, description); range: the field's slider range times
#: ``physical_scales``, step: a round number near 1/PHYSICAL_STEPS of the range.
PHYSICAL_SLIDERS = {"rpm": ("Omega", "n [rpm]"), "torque_Nm": ("Fm", "T [N·m]"), "backlash_um": ("b", "j [µm]"),
                    "error_um": ("Fa", "e [µm]")}
PHYSICAL_STEPS = 300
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


def _snapped(name, value):
    """``value`` on the slider's step grid (min + k * step), rounded like ``_rounded``."""
    lo, _hi, step, _ = SLIDERS[name]
    return _rounded(name, lo + round((float(value) - lo) / step) * step)


def _fmt(v):
    return repr(float(v))


def _round_step(x):
    """The largest of 1, 2, 5 times a power of ten not above x (a slider step)."""
    k = 10.0 ** math.floor(math.log10(x))
    return next(m * k for m in (5, 2, 1) if m * k <= x * (1 + 1e-12))


def _on_grid(value, step):
    """``value`` rounded to a multiple of ``step`` and to the step's decimals."""
    v = round(round(float(value) / step) * step, max(0, _decimals(step)))
    return 0.0 if v == 0 else v


def _kilo(force_N):
    return "n/a" if force_N is None or not math.isfinite(force_N) else (
        f"{force_N / 1e3:.3g} kN" if abs(force_N) >= 1e3 else f"{force_N:.3g} N")


def _ipympl_active() -> bool:
    """True when matplotlib's backend is ipympl's (``%matplotlib widget``); never selects a backend."""
    return matplotlib.get_backend(auto_select=False) in IPYMPL_BACKENDS


def _widget_canvas(fig, css_class, footer):
    """Put ``fig`` on ipympl's widget canvas (with its manager and toolbar; not registered with pyplot)
    and return the canvas: no header, not resizable (the layouts are in inches), the footer (mouse
    coordinates) only if ``footer``."""
    try:
        from ipympl.backend_nbagg import Canvas, FigureManager
    except ImportError as exc:
        raise ImportError("Explorer(live=True) needs ipympl (the widget canvas), which is not installed; "
                          "live=False keeps the figures on Agg") from exc
    # HiDPI screens scale the figure's dpi from the first canvas' dpi; the figure got an Agg canvas at
    # the house style's dpi before it was set to DPI
    fig._original_dpi = fig.dpi
    canvas = Canvas(fig)
    FigureManager(canvas, 0)  # the web protocol needs a manager; the number is only a window title
    canvas.header_visible = False
    canvas.footer_visible = footer
    canvas.resizable = False
    canvas.add_class(css_class)
    return canvas


def _blank_response(params):
    """A response-shaped stand-in (two mesh periods of zeros) for building the figure once."""
    tau = np.linspace(0.0, 4 * np.pi / params.Omega, 16)
    zero = np.zeros_like(tau)
    return types.SimpleNamespace(tau=tau, X=zero, V=zero, Fk=zero, poincare=np.zeros((2, 2)),
                                 params=params, success=True)


def _fixed_layout(fig, axes):
    """Fixed margins and fixed axis-label / title positions (``LAYOUT_IN``) instead of the constrained
    layout, which (like matplotlib's placing of axis labels next to the measured tick labels) would be
    recomputed at every draw. Room is left for tick labels of up to ~6 characters."""
    W, H = fig.get_size_inches()
    m = LAYOUT_IN
    left, right = m["left"] / W, 1 - m["right"] / W
    bottom, top = m["bottom"] / H, 1 - m["top"] / H
    aw = (W * (right - left) - m["wgap"]) / 2
    ah = (H * (top - bottom) - m["hgap"]) / 2
    fig.set_layout_engine("none")
    for k, ax in enumerate(axes):  # 2 x 2, row-major like response_panels
        row, col = divmod(k, 2)
        ax.set_position([left + col * (aw + m["wgap"]) / W, bottom + (1 - row) * (ah + m["hgap"]) / H,
                         aw / W, ah / H])
        ax.xaxis.set_major_locator(MaxNLocator(TICKS))
        ax.yaxis.set_major_locator(MaxNLocator(TICKS))
        ax.yaxis.set_label_coords(0, 0.5, transform=ax.transAxes + ScaledTranslation(
            -m["ylabel"], 0, fig.dpi_scale_trans))
        ax.xaxis.set_label_coords(0.5, 0, transform=ax.transAxes + ScaledTranslation(
            0, -m["xlabel"], fig.dpi_scale_trans))
        ax.set_title(ax.get_title(loc="left"), loc="left", y=1.0, pad=plots.STYLE["axes.titlepad"])


class Explorer:
    """The interactive app: sliders over the response and a clickable bifurcation diagram (the module docstring).

    Show the app by making it the last expression of a notebook cell (or ``display(explorer.widget)``).

    Parameters
    ----------
    load : str, default "light"
        The paper's load case the controls start from (``model.PAPER_LOADS``).
    gear : str or os.PathLike, optional
        A gear file (``model.load_gear``): its pair and operating point are the start, and the load drop-down
        is off. None: the paper's pair at ``paper_params(load)``.
    units : str, default "dimensionless"
        The units toggle's start, one of ``UNITS`` ("dimensionless" or "engineering").
    transient : int, default LIVE_TRANSIENT
        Mesh periods discarded by every live update.
    periods : int, default LIVE_PERIODS
        Mesh periods recorded by every live update.
    samples_per_period : int, default LIVE_SAMPLES_PER_PERIOD
        Samples per mesh period of the live record.
    lle_transient : int, default LIVE_LLE_TRANSIENT
        Mesh periods discarded before the largest Lyapunov exponent, from the end state.
    lle_periods : int, default LIVE_LLE_PERIODS
        Averaging periods of the largest Lyapunov exponent.
    bifurcation_param : str, default "Omega"
        The bifurcation panel's parameter at the start, one of ``runs.SWEEPABLE``.
    bifurcation_points : int, default BIFURCATION_POINTS
        Values of the bifurcation panel's sweep at the start.
    bifurcation_transient : int, default BIFURCATION_TRANSIENT
        Mesh periods discarded per point of the bifurcation sweep.
    bifurcation_periods : int, default BIFURCATION_PERIODS
        Poincaré points recorded per point of the bifurcation sweep.
    live : bool, optional
        None (ipympl's widget canvas if matplotlib's backend is ipympl's), True (ipympl's canvas; needs ipympl)
        or False (Agg canvas).
    **values
        Initial slider values (Omega=..., x0=..., with units="engineering" rpm=..., torque_Nm=...,
        backlash_um=..., error_um=...) and models (friction=..., stiffness=..., damping=...).

    Attributes
    ----------
    sliders, phys_sliders : dict
        Name -> ipywidgets.FloatSlider: the dimensionless sliders and the engineering-unit ones.
    units : ipywidgets.ToggleButtons
        The units toggle.
    load, friction, stiffness, damping : ipywidgets.Dropdown
        The load case and the model drop-downs.
    state, forces, info, reproduce_html : ipywidgets.HTML
        The state line (motion label, impact, LLE), the load line (dynamic factor and forces in N), the
        parameters and timing, and "Reproduce this".
    bif_param, bif_range, bif_points, bif_button, bif_status : ipywidgets.Widget
        The bifurcation panel's controls.
    figure, bif_figure : matplotlib.figure.Figure
        The response figure and the bifurcation figure (their canvases: ``canvas``, ``bif_canvas``).
    widget : ipywidgets.VBox
        The whole app.
    params, response, motion
        The last update's ``Params``, ``Response`` and ``Motion``.
    timing : dict
        Milliseconds per stage of the last update.
    bifurcation_data : xarray.Dataset or None
        The last bifurcation sweep.

    Raises
    ------
    ValueError
        For an unknown load case, bifurcation parameter, units or initial value, a value outside its slider's
        range, an engineering-unit value without units="engineering", or parameters that ``Params`` refuses; a
        gear file's problem is its one line.
    """

    def __init__(self, load="light", *, gear=None, units="dimensionless", transient=LIVE_TRANSIENT,
                 periods=LIVE_PERIODS,
                 samples_per_period=LIVE_SAMPLES_PER_PERIOD, lle_transient=LIVE_LLE_TRANSIENT,
                 lle_periods=LIVE_LLE_PERIODS, bifurcation_param="Omega", bifurcation_points=BIFURCATION_POINTS,
                 bifurcation_transient=BIFURCATION_TRANSIENT, bifurcation_periods=BIFURCATION_PERIODS, live=None,
                 **values):
        if load not in PAPER_LOADS:
            raise ValueError(f"load={load!r} is not a paper load case, allowed: {', '.join(PAPER_LOADS)}")
        if bifurcation_param not in SWEEPABLE:
            raise ValueError(f"bifurcation_param={bifurcation_param!r} is not sweepable, allowed: "
                             f"{', '.join(SWEEPABLE)}")
        if live not in (None, True, False):
            raise ValueError(f"live={live!r} is not allowed, allowed: None (auto), True, False")
        choice("units", units, UNITS, "unit system")
        self.live = _ipympl_active() if live is None else live
        self.transient = int(transient)
        self.periods = int(periods)
        self.samples_per_period = int(samples_per_period)
        self.lle_transient = int(lle_transient)
        self.lle_periods = int(lle_periods)
        self.bifurcation_transient = int(bifurcation_transient)
        self.bifurcation_periods = int(bifurcation_periods)
        self.params = None
        self.response = None
        self.motion = None
        self.error = None
        self.timing = {}
        self.bifurcation_data = None
        self._bif_marker = None
        self._bif_status_text = ""
        self._hold = False

        if "bifurcation_record" in values:
            raise ValueError("Explorer: bifurcation_record= was renamed, use bifurcation_periods=")
        self.gear_file = None if gear is None else str(gear)
        self._file_params = None if gear is None else load_gear(gear)[1]   # ValueError: the file's one line
        base = self._file_params if gear is not None else paper_params(load)
        init = {n: getattr(base, n) for n in PARAM_NAMES}
        init.update(x0=0.0, v0=0.0)
        models = {n: values.pop(n, getattr(base, n)) for n in MODEL_CHOICES}
        unknown = set(values) - set(SLIDERS) - set(PHYSICAL_SLIDERS)
        if unknown:
            raise ValueError(f"unknown initial values {sorted(unknown)}, allowed: {', '.join(SLIDERS)}, "
                             f"{', '.join(PHYSICAL_SLIDERS)}, {', '.join(MODEL_CHOICES)}")
        if units != "engineering" and set(values) & set(PHYSICAL_SLIDERS):
            raise ValueError(f"{sorted(set(values) & set(PHYSICAL_SLIDERS))[0]}= is an engineering-unit value, "
                             "allowed with units='engineering'")
        # slider ranges: SLIDERS, the upper end raised where a gear file's point lies beyond it
        self._ranges = {n: list(r) for n, r in SLIDERS.items()}
        for n in PARAM_NAMES:
            lo, hi, step, _ = self._ranges[n]
            if init[n] > hi:
                self._ranges[n][1] = _on_grid(math.ceil(2 * init[n] / step) * step, step)
        self._scales = physical_scales(base.gear, base.b_n)
        self._phys = {}
        for name, (field, _) in PHYSICAL_SLIDERS.items():   # (lo, hi, step) of each engineering-unit slider
            lo, hi = self._ranges[field][0] * self._scales[name], self._ranges[field][1] * self._scales[name]
            step = _round_step((hi - lo) / PHYSICAL_STEPS)
            self._phys[name] = (_on_grid(math.ceil(lo / step) * step, step),
                                _on_grid(math.floor(hi / step) * step, step), step)
        phys_init = {n: _on_grid(getattr(base, f) * self._scales[n], self._phys[n][2])
                     for n, (f, _) in PHYSICAL_SLIDERS.items()}
        for name, v in values.items():
            lo, hi = self._ranges[name][:2] if name in SLIDERS else self._phys[name][:2]
            if not (isinstance(v, (int, float, np.integer, np.floating)) and lo <= v <= hi):
                raise ValueError(f"{name}={v!r} is out of the slider's range, allowed range [{lo}, {hi}]")
        init.update({k: v for k, v in values.items() if k in SLIDERS})
        phys_init.update({k: v for k, v in values.items() if k in PHYSICAL_SLIDERS})
        for n, (options, _, what) in MODEL_CHOICES.items():
            choice(n, models[n], options, what)

        style = {"description_width": "3.2em"}
        lay = widgets.Layout(width="330px")
        self.sliders = {}
        for name, (lo, hi, step, desc) in self._ranges.items():
            s = widgets.FloatSlider(value=_rounded(name, init[name]), min=lo, max=hi, step=step,
                                    description=desc, continuous_update=False,
                                    readout_format=f".{_decimals(step)}f", style=style,
                                    layout=widgets.Layout(width=lay.width))   # own layout: shown / hidden alone
            s.add_class(f"gearlib-{name}")
            self.sliders[name] = s
        self.phys_sliders = {}
        for name, (lo, hi, step) in self._phys.items():
            s = widgets.FloatSlider(value=min(max(phys_init[name], lo), hi), min=lo, max=hi, step=step,
                                    description=PHYSICAL_SLIDERS[name][1], continuous_update=False,
                                    readout_format=f".{max(0, _decimals(step))}f",
                                    style={"description_width": "4.2em"}, layout=widgets.Layout(width=lay.width))
            s.add_class(f"gearlib-{name.replace('_', '-')}")
            self.phys_sliders[name] = s
        self.units = widgets.ToggleButtons(options=list(UNITS), value=units, description="units",
                                           style={"description_width": "3.2em", "button_width": "120px"})
        self.units.add_class("gearlib-units")
        self.load = widgets.Dropdown(options=list(PAPER_LOADS), value=load, description="load",
                                     style=style, layout=lay, disabled=gear is not None)
        for n, (options, label, _) in MODEL_CHOICES.items():   # self.friction, self.stiffness, self.damping
            setattr(self, n, widgets.Dropdown(options=list(options), value=models[n], description=label,
                                              style=style, layout=lay))
        self.current_params()  # invalid initial parameters: the ValueError names the field

        self.state = widgets.HTML(layout=widgets.Layout(min_height="1.6em"))
        self.state.add_class("gearlib-state")
        self.forces = widgets.HTML(layout=widgets.Layout(min_height="1.4em"))
        self.forces.add_class("gearlib-forces")
        w_px = int(round(FIGSIZE[0] * DPI))
        self.info = widgets.HTML(layout=widgets.Layout(width=f"{w_px}px"))
        self.info.add_class("gearlib-info")
        self.reproduce_html = widgets.HTML()
        self.reproduce_html.add_class("gearlib-reproduce")

        # bifurcation controls
        lo, hi = BIFURCATION_RANGES[bifurcation_param]
        pstep = SLIDERS[bifurcation_param][2]
        self.bif_param = widgets.Dropdown(options=list(SWEEPABLE), value=bifurcation_param,
                                          description="sweep", style={"description_width": "initial"},
                                          layout=widgets.Layout(width="150px"))
        self.bif_range = widgets.FloatRangeSlider(value=(lo, hi), min=SLIDERS[bifurcation_param][0],
                                                  max=SLIDERS[bifurcation_param][1], step=pstep,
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
        self.bif_status.add_class("gearlib-bif-status")

        self._build_figures(base)

        for s in (*self.sliders.values(), *self.phys_sliders.values()):
            s.observe(self._on_control, names="value")
        self.units.observe(self._on_units, names="value")
        self.load.observe(self._on_load, names="value")
        for n in MODEL_CHOICES:
            getattr(self, n).observe(self._on_control, names="value")
        self.bif_param.observe(self._on_bif_param, names="value")
        self.bif_button.on_click(lambda _b: self.compute_bifurcation())
        self.bif_canvas.mpl_connect("button_press_event", self._on_bif_click)

        twins = {field: self.phys_sliders[name] for name, (field, _) in PHYSICAL_SLIDERS.items()}
        pair = html.escape(self.gear_file) if self.gear_file else "the paper's Table 1"
        sliders = [w for n in SLIDERS for w in ((self.sliders[n], twins[n]) if n in twins else (self.sliders[n],))]
        controls = widgets.VBox([widgets.HTML(f"<div style='font-size:11px;color:#555'>pair: {pair}</div>"),
                                 self.load, self.units, *[getattr(self, n) for n in MODEL_CHOICES], *sliders],
                                layout=widgets.Layout(width="345px", min_width="345px", flex="0 0 auto"))
        self._show_units()
        view = widgets.VBox([self.state, self.forces, self._slot(self.canvas), self.info],
                            layout=widgets.Layout(flex="0 0 auto"))
        bif = widgets.VBox([widgets.HTML("<b>Bifurcation diagram</b> (Poincaré X over a parameter; "
                                         "click on it to pick a value and see its response)"),
                            widgets.HBox([self.bif_param, self.bif_range, self.bif_points, self.bif_button]),
                            self.bif_status, self._slot(self.bif_canvas)])
        repro = widgets.VBox([widgets.HTML("<b>Reproduce this</b>"), self.reproduce_html])
        self.widget = widgets.VBox([widgets.HTML("<h3 style='margin:2px 0'>gearlib explorer</h3>"),
                                    widgets.HBox([controls, view]), bif, repro])
        self.widget.add_class("gearlib-explorer")
        self.update()

    # ------------------------------------------------------------------------------------- display
    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)

    @staticmethod
    def _slot(canvas):
        """The canvas itself if it is a widget (ipympl), else a note in its place."""
        if isinstance(canvas, widgets.DOMWidget):
            return canvas
        return widgets.HTML("<i style='color:#555'>(figure on an Agg canvas: run <code>%matplotlib widget"
                            "</code> before creating the Explorer, or pass <code>live=True</code>, to see it "
                            "here)</i>")

    def _build_figures(self, params):
        """Build both figures once (see the module docstring) and put them on their canvases."""
        fig = plots.response_panels(_blank_response(params), fmax=FMAX, figsize=FIGSIZE)
        fig.set_dpi(DPI)
        ax_w, ax_s, ax_p, ax_f = axes = fig.axes[:4]
        self._axes = axes
        self._lines = (ax_w.lines[0], ax_s.lines[0], ax_p.lines[0], ax_p.lines[1], ax_f.lines[-1])
        with plots.style():
            _fixed_layout(fig, axes)
            self._note = fig.text(0.5, 0.5, "", ha="center", va="center", color="#b00020", visible=False,
                                  bbox={"facecolor": "white", "edgecolor": "#b00020", "alpha": 0.9})
            fig.draw_without_rendering()  # tick artists made in the house style (later ones copy them)
        bif = plots.new_figure(figsize=BIF_FIGSIZE)
        bif.set_dpi(DPI)
        with plots.style():
            ax = bif.add_subplot()
            ax.text(0.5, 0.5, "press compute", transform=ax.transAxes, ha="center", va="center", color="0.5")
        self._bif_ax = ax
        if self.live:
            _widget_canvas(fig, "gearlib-response", footer=False)
            _widget_canvas(bif, "gearlib-bifurcation", footer=True)  # footer: x, y under the mouse
        self.figure, self.bif_figure = fig, bif

    @property
    def canvas(self):
        """The response figure's canvas (ipympl's widget canvas when live, else Agg)."""
        return self.figure.canvas

    @property
    def bif_canvas(self):
        """The bifurcation figure's canvas (ipympl's widget canvas when live, else Agg)."""
        return self.bif_figure.canvas

    # ------------------------------------------------------------------------------------- values
    @property
    def engineering(self) -> bool:
        """True when the units toggle shows the engineering-unit sliders."""
        return self.units.value == "engineering"

    def _show_units(self):
        """Show the dimensionless sliders of Omega, Fm, b, Fa or their engineering-unit twins (``units``)."""
        for name, (field, _) in PHYSICAL_SLIDERS.items():
            self.sliders[field].layout.display = "none" if self.engineering else None
            self.phys_sliders[name].layout.display = None if self.engineering else "none"

    def values(self) -> dict:
        """The current control values.

        Returns
        -------
        dict
            The sliders (rounded to their steps; the engineering-unit ones too), ``units``, ``load``, ``friction``,
            ``stiffness``, ``damping``.
        """
        d = {n: _rounded(n, s.value) for n, s in self.sliders.items()}
        d.update({n: _on_grid(s.value, self._phys[n][2]) for n, s in self.phys_sliders.items()})
        d.update(units=self.units.value, load=self.load.value, **{n: getattr(self, n).value for n in MODEL_CHOICES})
        return d

    def base_params(self):
        """The point the controls change: the gear file's operating point, else ``paper_params(load)``.

        Returns
        -------
        Params
            The base point.
        """
        return self._file_params if self._file_params is not None else paper_params(self.load.value)

    def current_params(self):
        """The ``Params`` of the current controls.

        ``base_params().replace(...)``, in engineering units then ``.replace_physical(...)``.

        Returns
        -------
        Params
            The point on screen.

        Raises
        ------
        ValueError
            For parameters that ``Params`` refuses.
        """
        p = self.base_params().replace(**self._changes())
        return p.replace_physical(**self._physical()) if self.engineering else p

    def _changes(self) -> dict:
        """Fields that differ from ``base_params()`` (Omega always in dimensionless units; in engineering units
        Omega, Fm, b, Fa come from ``_physical``), in a stable order."""
        v = self.values()
        base = self.base_params()
        fixed = {f for f, _ in PHYSICAL_SLIDERS.values()} if self.engineering else set()
        ch = {}
        for n in PARAM_NAMES:
            if n in fixed:
                continue
            if (n == "Omega" and not self.engineering) or v[n] != getattr(base, n):
                ch[n] = v[n]
        for n in MODEL_CHOICES:
            if v[n] != getattr(base, n):
                ch[n] = v[n]
        return ch

    def _physical(self) -> dict:
        """The engineering-unit slider values (rpm, torque_Nm, backlash_um, error_um); {} in dimensionless units."""
        if not self.engineering:
            return {}
        v = self.values()
        return {n: v[n] for n in PHYSICAL_SLIDERS}

    # ------------------------------------------------------------------------------------- update
    def update(self):
        """Recompute the response, its state and the figure for the current controls.

        Invalid parameters are shown in the state line instead.

        Returns
        -------
        Motion or None
            The state (``analysis.classify``); None if the parameters are invalid.
        """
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
        self.forces.value = self._forces_html(p, r)
        self.show_response(r)
        t4 = time.perf_counter()
        self.timing = {"simulate_ms": (t1 - t0) * 1e3, "lle_ms": (t2 - t1) * 1e3,
                       "classify_ms": (t3 - t2) * 1e3, "figure_ms": (t4 - t3) * 1e3,
                       "total_ms": (t4 - t0) * 1e3, "cpu_ms": (time.process_time() - c0) * 1e3}
        self._sync_marker()
        self.info.value = self._info_html(p, r)
        self.reproduce_html.value = ("<pre style='font-size:11px;line-height:1.3;white-space:pre-wrap;"
                                     "margin:0'>" + html.escape(self.reproduce()) + "</pre>")
        self.state.value = self._state_html(m)  # last: once the state shows, so does the rest of the text
        return m

    def show_response(self, r):
        """Refill the response figure with a response and request a redraw (``draw_idle``).

        What ``plots.response_panels(r)`` draws: lines and limits. A failed run shows what it recorded and its
        message; a run without samples leaves the lines empty.

        Parameters
        ----------
        r : Response
            The response.
        """
        ax_w, ax_s, ax_p, ax_f = self._axes
        l_w, l_s, l_p, l_pc, l_f = self._lines
        tau, X, V, Fk = (np.asarray(a, dtype=float) for a in (r.tau, r.X, r.V, r.Fk))
        Omega = r.params.Omega
        if tau.size >= 2:
            n_rec = (tau[-1] - tau[0]) * Omega / (2 * np.pi)
            wave = plots.last_periods_mask(tau, min(WAVE_PERIODS, max(1, int(round(n_rec)))), Omega)
            tw = tau[wave]
            bad = np.flatnonzero(~np.isfinite(X))
            n_ok = bad[0] if bad.size else len(X)  # spectrum of the finite leading part
            try:
                freq, amp = spectrum(tau[:n_ok], X[:n_ok], Omega)
            except ValueError:  # too short for one period
                freq, amp = np.array([0.0, FMAX]), np.full(2, np.nan)
            sel = freq <= FMAX * 1.0001
            pc = np.asarray(r.poincare, dtype=float).reshape(-1, 2)
            pc = pc[np.all(np.isfinite(pc), axis=1)]
            l_w.set_data(tw, X[wave])
            l_s.set_data(freq[sel], amp[sel])
            l_p.set_data(X, V)
            l_pc.set_data(pc[:, 0], pc[:, 1])
            if len(pc):
                l_pc.set_markersize(plots.poincare_markersize(pc))
            l_f.set_data(tw, Fk[wave])
            ax_w.set_xlim(tw[0], tw[-1])
            ax_f.set_xlim(tw[0], tw[-1])
            ax_s.set_autoscaley_on(True)
            for ax in self._axes:
                ax.relim()
                ax.autoscale_view()
            if np.any(np.isfinite(amp[sel])):
                ax_s.set_ylim(bottom=0)
        else:
            for line in self._lines:
                line.set_data([], [])
        if r.success:
            self._note.set_visible(False)
        else:
            self._note.set_text(r.message or "integration failed")
            self._note.set_visible(True)
        self.canvas.draw_idle()

    @staticmethod
    def state_text(m) -> str:
        """One-line state: motion label, impact state, largest Lyapunov exponent.

        Parameters
        ----------
        m : Motion
            The state (``analysis.classify``).

        Returns
        -------
        str
            "label | impact: ... | LLE: ... per τ".
        """
        lle = "n/a" if not math.isfinite(m.lle) else f"{m.lle:+.4f}"
        impact = "n/a" if m.impact is None else m.impact
        return f"{m.label} | impact: {impact} | LLE: {lle} per τ"

    def _state_html(self, m):
        color = {"periodic": "#1f5fa8", "chaotic": "#c4232b", "quasi-periodic": "#e08a12"}.get(m.kind, "#555")
        label, rest = self.state_text(m).split(" | ", 1)
        return (f"<div style='font-size:15px'><b style='color:{color}'>{html.escape(label)}</b>"
                f"<span> | {html.escape(rest)}</span></div>")

    def load_text(self, p=None, r=None) -> str:
        """One-line loads of the displayed state.

        The dynamic factor K_v (``analysis.dynamic_factor``), the largest dynamic force, the static tooth force
        and the nominal force T/r_b1 in N, the speed in rpm.

        Parameters
        ----------
        p : Params, optional
            The point (default: the last update's).
        r : Response, optional
            Its response (default: the last update's).

        Returns
        -------
        str
            The line.
        """
        p = self.params if p is None else p
        r = self.response if r is None else r
        ph = p.physical()
        unit = ph["k_m_N_per_m"] * p.b_n
        F0 = static_load(p)
        kv = dynamic_factor(r.Fk_min, r.Fk_max, F0)
        peak = peak_load(r.Fk_min, r.Fk_max, p.Fm) * unit
        kv_text = "n/a" if not math.isfinite(kv) else f"{kv:.3f}"
        return (f"K_v = {kv_text} | largest force {_kilo(peak)}, static {_kilo(F0 * unit)}, nominal "
                f"{_kilo(ph['mean_force_N'])} | {ph['pinion_rpm']:.0f} rpm, {ph['pinion_torque_Nm']:.4g} N·m")

    def _forces_html(self, p, r):
        return f"<div style='font-size:13px'>{html.escape(self.load_text(p, r))}</div>"

    def _on_units(self, change):
        """The units toggle: the other sliders show the current point (snapped to their steps), then update."""
        p = self.params if self.params is not None else self.base_params()
        self._hold = True
        try:
            for name, (field, _) in PHYSICAL_SLIDERS.items():
                if change["new"] == "engineering":
                    lo, hi, step = self._phys[name]
                    self.phys_sliders[name].value = min(max(_on_grid(getattr(p, field) * self._scales[name], step),
                                                            lo), hi)
                else:
                    lo, hi = self._ranges[field][:2]
                    self.sliders[field].value = min(max(_snapped(field, getattr(p, field)), lo), hi)
        finally:
            self._hold = False
        self._show_units()
        self.update()

    def _info_html(self, p, r):
        t = self.timing
        msg = "" if r.success else f"<span style='color:#b00020'>{html.escape(r.message)}</span><br>"
        drawn = "; the frame is drawn when the browser asks" if self.live else ""
        return (f"<div style='font-size:11px;color:#555'>{msg}Fm/Fa = "
                f"{(p.Fm / p.Fa) if p.Fa else math.inf:.3g}; fast kernel, transient {self.transient}, "
                f"{self.periods} recorded periods, LLE over {self.lle_periods}; update "
                f"{t['total_ms']:.0f} ms (simulate {t['simulate_ms']:.0f}, LLE {t['lle_ms']:.0f}, classify "
                f"{t['classify_ms']:.0f}, figure {t['figure_ms']:.0f}{drawn})</div>")

    def _on_control(self, change):
        if not self._hold:
            self.update()

    def _on_load(self, change):
        loads = PAPER_LOADS[change["new"]]
        self._hold = True
        try:
            for n in ("Fm", "Fa"):
                self.sliders[n].value = _rounded(n, loads[n])
            for name, (field, _) in PHYSICAL_SLIDERS.items():
                if field in loads:
                    self.phys_sliders[name].value = _on_grid(loads[field] * self._scales[name], self._phys[name][2])
        finally:
            self._hold = False
        self.update()

    # ------------------------------------------------------------------------------------- timing
    def update_timing(self, n=5, values=None) -> dict:
        """Median milliseconds per stage over n updates.

        Omega takes the ``values`` in turn (default n distinct values over 0.35 ... 2.45, periodic and chaotic
        states), so every update computes and draws new data (in engineering units the rpm slider at those
        Omega). On the Agg canvas figure_ms includes the render; on ipympl's the render follows the browser's
        request and is not counted. Restores Omega.

        Parameters
        ----------
        n : int, default 5
            Updates.
        values : sequence of float, optional
            Omega values.

        Returns
        -------
        dict
            ``simulate_ms``, ``lle_ms``, ``classify_ms``, ``figure_ms``, ``total_ms`` (wall-clock) and ``cpu_ms``
            (the process' CPU time, less sensitive to other load on the machine).
        """
        if values is None:
            values = np.round(np.linspace(0.35, 2.45, max(int(n), 2)), 2)
        values = [float(v) for v in values]
        slider = self.phys_sliders["rpm"] if self.engineering else self.sliders["Omega"]
        scale = self._scales["rpm"] if self.engineering else 1.0
        keep = slider.value
        runs = []
        self._hold = True
        try:
            for i in range(int(n)):
                slider.value = _on_grid(values[i % len(values)] * scale, slider.step)
                self.update()
                runs.append(dict(self.timing))
            slider.value = keep
        finally:
            self._hold = False
        self.update()
        return {k: float(np.median([r[k] for r in runs])) for k in runs[0]} if runs else {}

    # ------------------------------------------------------------------------------------- reproduce
    def reproduce_python(self) -> str:
        """Python lines that compute exactly the displayed state.

        Returns
        -------
        str
            The lines.
        """
        ch = self._changes()
        v = self.values()
        args = ", ".join(f"{k}={_fmt(x) if isinstance(x, float) else repr(x)}" for k, x in ch.items())
        phys = ", ".join(f"{k}={_fmt(x)}" for k, x in self._physical().items())
        base = (f"gearlib.load_gear({self.gear_file!r})[1]" if self.gear_file
                else f"gearlib.paper_params({v['load']!r})")
        point = base + (f".replace({args})" if args else "") + (f".replace_physical({phys})" if phys else "")
        lines = [
            "import gearlib",
            f"p = {point}",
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
        """The ``python -m gearlib state`` command line for the current settings.

        Model names and the initial state only when they differ from the defaults.

        Returns
        -------
        str
            The command line.
        """
        v = self.values()
        base = self.base_params()
        fixed = {f for f, _ in PHYSICAL_SLIDERS.values()} if self.engineering else set()
        opts = [f"--{n} {_fmt(v[n])}" for n in PARAM_NAMES if n not in fixed]
        opts += [f"--{n.replace('_', '-')} {_fmt(x)}" for n, x in self._physical().items()]
        opts += [f"--{n} {v[n]}" for n in MODEL_CHOICES if v[n] != getattr(base, n)]
        opts += [f"--{n} {_fmt(v[n])}" for n in ("x0", "v0") if v[n] != 0.0]
        where = f"--gear {self.gear_file}" if self.gear_file else f"--load {v['load']}"
        return (f"python -m gearlib state {where} {' '.join(opts)} --method fast "
                f"--transient {self.transient} --periods {self.periods} --json")

    def reproduce(self) -> str:
        """"Reproduce this": the Python calls and the command line for the current settings.

        Returns
        -------
        str
            ``reproduce_python()`` and ``reproduce_cli()`` with comments.
        """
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

    def _sweep(self, params, name, values, x0, v0):
        """The one sweep call of the explorer (fast kernel, every point from (x0, v0)). The diagram shows
        Poincare points coloured by impact state, not motion labels, so its short record is not warned
        about (``sweeps.ShortRecordWarning``)."""
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ShortRecordWarning)
            return sweep(params, name, values, transient=self.bifurcation_transient,
                         periods=self.bifurcation_periods, x0=x0, v0=v0, progress=False)

    def compute_bifurcation(self, param=None, lo=None, hi=None, points=None):
        """Sweep a parameter and draw the bifurcation diagram.

        The sweep (``sweeps.sweep``, start="zero", fast kernel) starts every point from the current initial
        state; the diagram (``plots.bifurcation``) is coloured by impact state, with the marker line at the
        parameter's current value. Nothing is changed when an argument is refused.

        Parameters
        ----------
        param : str, optional
            The parameter, one of ``runs.SWEEPABLE`` (default: the drop-down's).
        lo, hi : float, optional
            The range (default: the range slider's), inside the parameter's slider, ``lo < hi``.
        points : int, optional
            Values, in the points box's [5, 5001].

        Returns
        -------
        xarray.Dataset or None
            The sweep; None (and why in ``bif_status``) for an empty range or invalid parameters.

        Raises
        ------
        ValueError
            For a parameter that is not sweepable, ``lo`` or ``hi`` outside the parameter's slider or not
            ``lo < hi``, or ``points`` outside [5, 5001].
        """
        if param is not None and param not in SWEEPABLE:
            raise ValueError(f"param={param!r} is not sweepable, allowed: {', '.join(SWEEPABLE)}")
        name = self.bif_param.value if param is None else param
        if lo is not None or hi is not None:
            rmin, rmax = (self.bif_range.min, self.bif_range.max) if param is None else SLIDERS[name][:2]
            cur = self.bif_range.value if param is None else BIFURCATION_RANGES[name]
            for label, v in (("lo", lo), ("hi", hi)):
                if v is not None:
                    try:
                        number(label, v, rmin, rmax)
                    except ValueError as exc:
                        raise ValueError(f"{exc} (the {name} slider)") from None
            new = (cur[0] if lo is None else lo, cur[1] if hi is None else hi)
            if not new[0] < new[1]:
                raise ValueError(f"lo={new[0]!r} must be below hi={new[1]!r}")
        if points is not None:
            points = integer("points", points, self.bif_points.min, self.bif_points.max)
        if param is not None:
            self.bif_param.value = param
        if lo is not None or hi is not None:
            self.bif_range.value = new
        if points is not None:
            self.bif_points.value = points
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
            t0 = time.perf_counter()
            ds = self._sweep(p, name, np.linspace(lo, hi, n), v["x0"], v["v0"])
            elapsed = time.perf_counter() - t0
            fig, ax = self.bif_figure, self._bif_ax
            with plots.style():
                ax.clear()
                plots.bifurcation(ds, param=name, color_by="impact", ax=ax, markersize=BIF_MARKERSIZE)
                self._bif_marker = ax.axvline(self._current(name), color=MARKER_COLOR, lw=1.2, alpha=0.9)
                fig.set_layout_engine("constrained")
                fig.draw_without_rendering()  # lay out once for these tick labels, then keep it
                fig.set_layout_engine("none")
            self.bifurcation_data = ds
            self._bif_status_text = (f"{n} values of {name} in [{lo:g}, {hi:g}], transient "
                                     f"{self.bifurcation_transient}, {self.bifurcation_periods} Poincaré points "
                                     f"each, from (x0, v0) = ({v['x0']:g}, {v['v0']:g}); {elapsed:.2f} s")
            self._sync_marker(force=True)
            return ds
        finally:
            self.bif_button.disabled = False

    def pick(self, value):
        """Set the swept parameter of the bifurcation diagram to a value and show that point's response.

        As a click on the diagram at x = value does: the value goes on its slider's step grid, clipped to the
        diagram's range. Needs a computed diagram.

        Parameters
        ----------
        value : float
            The parameter's value.

        Returns
        -------
        Motion or None
            The point's state (``update``).

        Raises
        ------
        ValueError
            Without a diagram, or for a value that is not a finite number.
        """
        if self.bifurcation_data is None:
            raise ValueError("pick: no bifurcation diagram yet, call compute_bifurcation() first")
        if not (isinstance(value, (int, float, np.integer, np.floating)) and math.isfinite(value)):
            raise ValueError(f"pick: value={value!r} is not a finite number")
        name = self.bifurcation_data.attrs["name"]
        lo, hi = self._bif_range()
        val = _rounded(name, min(max(_snapped(name, value), lo), hi))
        twin = self._twin(name)
        if twin is not None:    # engineering units: the twin slider takes the value in its units
            step = self._phys[twin][2]
            if _on_grid(self.phys_sliders[twin].value, step) != _on_grid(val * self._scales[twin], step):
                self.phys_sliders[twin].value = _on_grid(val * self._scales[twin], step)
        elif _rounded(name, self.sliders[name].value) != val:
            self.sliders[name].value = val  # -> update() -> _sync_marker()
        return self.motion

    def _twin(self, field):
        """The engineering-unit slider that sets ``field`` while the toggle shows engineering units, else None."""
        if not self.engineering:
            return None
        return next((n for n, (f, _) in PHYSICAL_SLIDERS.items() if f == field), None)

    def _current(self, name):
        """The value of parameter ``name`` on screen: its slider's, or the point's when a twin sets it."""
        if self._twin(name) is not None and self.params is not None:
            return float(getattr(self.params, name))
        return _rounded(name, self.sliders[name].value)

    def _bif_range(self):
        ds = self.bifurcation_data
        name = ds.attrs["name"]
        return float(ds[name].min()), float(ds[name].max())

    def _on_bif_click(self, event):
        """button_press_event on the bifurcation canvas: a left click in the axes picks its x value
        (not while the toolbar's zoom / pan mode is on)."""
        toolbar = getattr(event.canvas, "toolbar", None)
        if (event.inaxes is not self._bif_ax or event.button != 1 or event.xdata is None
                or self.bifurcation_data is None or (toolbar is not None and toolbar.mode)):
            return
        self.pick(float(event.xdata))

    def _sync_marker(self, force=False):
        """Move the diagram's marker line to the swept parameter's current value (redraw if it moved)."""
        if self.bifurcation_data is None:
            return
        name = self.bifurcation_data.attrs["name"]
        val = self._current(name)
        lo, hi = self._bif_range()
        inside = lo <= val <= hi
        if not force and list(self._bif_marker.get_xdata()) == [val, val] \
                and self._bif_marker.get_visible() == inside:
            return
        self._bif_marker.set_xdata([val, val])
        self._bif_marker.set_visible(inside)
        sym = plots.PARAM_SYMBOLS.get(name, name)
        where = f"marker at {sym} = {val:g}" if inside else f"{sym} = {val:g} is outside the diagram"
        self.bif_status.value = (f"<span style='font-size:11px;color:#555'>{self._bif_status_text}; "
                                 f"<b>{html.escape(where)}</b></span>")
        self.bif_canvas.draw_idle()


# ----------------------------------------------------------------------------------------- timing
def measure_update_ms(n=5, explorer=None, **kwargs) -> float:
    """Median compute time [ms] of one explorer update at the live default resolution.

    Simulate + LLE + classify + figure refill and Agg render, over ``n`` updates with different Omega
    (``Explorer.update_timing``). Builds a headless ``Explorer(live=False, **kwargs)`` unless given one (its
    first update compiles / loads the kernels and is not counted).

    Parameters
    ----------
    n : int, default 5
        Updates.
    explorer : Explorer, optional
        The explorer to time.
    **kwargs
        Arguments of the ``Explorer`` built without one.

    Returns
    -------
    float
        The median ``total_ms``.
    """
    if explorer is None:
        kwargs.setdefault("live", False)
        explorer = Explorer(**kwargs)
    explorer.update()  # warm-up (kernel caches, first draw)
    return explorer.update_timing(n)["total_ms"]
