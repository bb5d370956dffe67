"""Matplotlib figures from gearlib results (the paper's figure types).

Every plotting function takes results only (numpy arrays, a ``Response``-like object with the fields
listed in ``docs/design.md``, or the ``xarray.Dataset`` of a sweep) and *returns* a
:class:`matplotlib.figure.Figure`.  Nothing here calls ``plt.show`` or ``savefig``, touches pyplot's
figure registry or changes global rcParams: figures are plain ``Figure`` objects with an Agg canvas,
built inside a small local style context (:data:`STYLE`).  Use :func:`save` to write them to disk.

Functions and the paper figures they mirror:

* :func:`response_panels` - Figs. 8-17, 20-24, 29-39 (waveform, spectrum, phase + Poincare, load)
* :func:`bifurcation` - Figs. 6, 18, 26, 28 (Poincare X versus a control parameter)
* :func:`spectrum_3d` - Figs. 7, 19, 27 (3-D waterfall of spectra)
* :func:`stiffness_sketch` - Fig. 2 (pair and total mesh stiffness over the mesh cycle)
* :func:`backlash_sketch` - Fig. 3 (backlash function f(X))
* :func:`dynamic_loads` - Fig. 25 (several dynamic-load curves)
* :func:`waveform_comparison` - Fig. 5 (overlaid time-domain waveforms)
* :func:`parameter_map` - no paper figure; 2-D map of motion / impact categories
"""

from __future__ import annotations

import contextlib
import os
from typing import Mapping

import numpy as np
import matplotlib as mpl
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from . import analysis as _analysis
from . import files
from .analysis import IMPACT_STATES

__all__ = [
    "STYLE",
    "IMPACT_STATES",
    "IMPACT_COLORS",
    "poincare_markersize",
    "PARAM_SYMBOLS",
    "style",
    "new_figure",
    "save",
    "response_panels",
    "bifurcation",
    "spectrum_3d",
    "stiffness_sketch",
    "backlash_sketch",
    "dynamic_loads",
    "waveform_comparison",
    "parameter_map",
]

# --------------------------------------------------------------------------------------------------
# style
# --------------------------------------------------------------------------------------------------

#: rcParams applied (locally, via :func:`style`) while a figure is built and saved.
STYLE = {
    "font.family": "DejaVu Sans",
    "font.size": 9.0,
    "axes.titlesize": 9.0,
    "axes.labelsize": 9.0,
    "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0,
    "legend.fontsize": 8.0,
    "figure.titlesize": 10.0,
    "mathtext.fontset": "dejavusans",
    "axes.linewidth": 0.8,
    "axes.titlepad": 4.0,
    "axes.labelpad": 2.5,
    "axes.grid": False,
    "axes.unicode_minus": True,
    "axes.formatter.useoffset": False,
    "xtick.direction": "in",
    "ytick.direction": "in",
    "xtick.top": True,
    "ytick.right": True,
    "xtick.major.size": 3.0,
    "ytick.major.size": 3.0,
    "xtick.minor.size": 1.5,
    "ytick.minor.size": 1.5,
    "xtick.major.width": 0.7,
    "ytick.major.width": 0.7,
    "lines.linewidth": 0.9,
    "lines.markersize": 3.0,
    "legend.frameon": False,
    "legend.handlelength": 1.8,
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "pdf.fonttype": 42,
    "ps.fonttype": 42,
    "image.cmap": "viridis",
}

#: Colours of the impact states (paper Section 2.1: states I, II, III; names ``analysis.IMPACT_STATES``).
IMPACT_COLORS = {
    "none": "#1f5fa8",
    "single-sided": "#e08a12",
    "double-sided": "#c4232b",
    "unknown": "#8c8c8c",
}

#: Axis symbols for the sweep parameters.
PARAM_SYMBOLS = {
    "Omega": "Ω",
    "omega": "Ω",
    "zeta": "ζ",
    "b": "b",
    "mu": "μ",
    "phi": "φ",
    "Fm": "Fm",
    "Fa": "Fa",
}

_LINE = "#1a1a1a"  # main curve colour
_POINCARE = "#d62728"  # Poincare dots
_ZERO = "#7f7f7f"  # zero / reference lines


@contextlib.contextmanager
def style(**overrides):
    """``style(**overrides)``: context manager applying :data:`STYLE` (plus overrides) locally.

    Uses :func:`matplotlib.rc_context`, so global rcParams are restored on exit.
    """
    rc = dict(STYLE)
    rc.update(overrides)
    with mpl.rc_context(rc):
        yield


def new_figure(figsize=(6.4, 4.0), layout="constrained", **kwargs) -> Figure:
    """``new_figure(figsize=(6.4, 4.0), layout="constrained", **kwargs) -> Figure``.

    A pyplot-free :class:`~matplotlib.figure.Figure` with an Agg canvas attached (so
    ``fig.canvas.draw()`` renders).  Call inside :func:`style` to get the house style.
    """
    fig = Figure(figsize=figsize, layout=layout, **kwargs)
    FigureCanvasAgg(fig)
    return fig



def _figure_axes(ax, figsize):
    """(figure, axes): a new Agg figure with one axes, or the given axes and its figure."""
    if ax is None:
        fig = new_figure(figsize=figsize)
        return fig, fig.add_subplot()
    return ax.figure, ax

def save(fig: Figure, path_without_ext, formats=("png", "pdf"), dpi=150, close=True):
    """``save(fig, path_without_ext, formats=("png", "pdf"), dpi=150, close=True) -> list[str]``.

    Create the parent folder, write ``path_without_ext.<fmt>`` for each format (each to a temporary file
    beside it, renamed into place: ``files.atomic_path``) and close the
    figure (release its canvas; pyplot figures are also removed from pyplot's registry).
    Returns the written paths.
    """
    base = os.fspath(path_without_ext)
    for fmt in formats:  # tolerate a path given with one of the extensions
        if base.endswith("." + fmt):
            base = base[: -len(fmt) - 1]
            break
    folder = os.path.dirname(base)
    if folder:
        os.makedirs(folder, exist_ok=True)
    paths = []
    with style():
        for fmt in formats:
            path = f"{base}.{fmt}"
            with files.atomic_path(path) as tmp:  # a kill mid-write leaves the old file or the new one
                fig.savefig(tmp, format=fmt, dpi=dpi)
            paths.append(path)
    if close:
        _close(fig)
    return paths


def _close(fig):
    try:  # only touches pyplot if the figure came from pyplot
        import matplotlib._pylab_helpers as helpers

        for manager in list(helpers.Gcf.get_all_fig_managers()):
            if manager.canvas.figure is fig:
                helpers.Gcf.destroy(manager)
    except Exception:  # pragma: no cover - defensive
        pass
    fig.clear()


# --------------------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------------------


def _symbol(param) -> str:
    if param is None:
        return "parameter"
    return PARAM_SYMBOLS.get(str(param), str(param))


def _panel_label(ax, letter, text=None):
    title = f"({letter})" if not text else f"({letter}) {text}"
    ax.set_title(title, loc="left")


def _omega_of(response):
    """Mesh frequency Omega of a Response: from params, else from u(tau)."""
    params = getattr(response, "params", None)
    for name in ("Omega", "omega", "Om"):
        val = getattr(params, name, None) if params is not None else None
        if val is None:
            val = getattr(response, name, None)
        if val is not None:
            try:
                return float(val)
            except (TypeError, ValueError):
                pass
    u = getattr(response, "u", None)
    tau = np.asarray(response.tau, dtype=float)
    if u is not None and len(tau) > 1:
        u = np.asarray(u, dtype=float)
        return float(2 * np.pi * (u[-1] - u[0]) / (tau[-1] - tau[0]))
    raise ValueError("cannot determine Omega: response has neither params.Omega nor u")


def _tail(tau, n_periods, Omega):
    """Boolean mask of the last n_periods mesh periods of tau."""
    tau = np.asarray(tau, dtype=float)
    if n_periods is None:
        return np.ones(len(tau), dtype=bool)
    start = tau[-1] - n_periods * 2 * np.pi / Omega
    return tau >= start - 1e-9 * max(1.0, abs(start))


def _canonical_impact(value) -> str:
    """Map impact labels in any reasonable encoding to IMPACT_STATES (or 'unknown')."""
    value = getattr(value, "value", value) if not isinstance(value, (str, bytes)) else value
    if isinstance(value, bytes):
        value = value.decode()
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
        return IMPACT_STATES[int(value)] if 0 <= int(value) < len(IMPACT_STATES) else "unknown"
    if isinstance(value, (float, np.floating)):
        if np.isfinite(value) and float(value).is_integer() and 0 <= value < len(IMPACT_STATES):
            return IMPACT_STATES[int(value)]
        return "unknown"
    s = str(value).strip().lower().replace("_", "-").replace(" ", "-")
    if s.startswith("impact."):
        s = s[len("impact."):]
    if "double" in s or s in ("iii", "state-iii", "3"):
        return "double-sided"
    if "single" in s or s in ("ii", "state-ii"):
        return "single-sided"
    if s in ("none", "no", "no-impact", "i", "state-i", "0"):
        return "none"
    return "unknown"


def poincare_markersize(points) -> float:
    """poincare_markersize(points) -> marker size [pt] for Poincare points: big for the few points of a
    periodic orbit (``analysis.n_distinct`` <= 32), small for the clouds of chaos."""
    nd = _analysis.n_distinct(points)
    return 4.5 if nd <= 32 else (2.0 if nd <= 500 else 1.2)


def _backlash_of(ds, param, b):
    if b is not None:
        return b
    if param == "b" and "b" in ds.coords:
        return ds["b"].values
    if "b" in ds.attrs:
        return float(ds.attrs["b"])
    if "b" in ds.variables and ds["b"].ndim == 0:
        return float(ds["b"].values)
    for key in ("params", "base_params"):
        obj = ds.attrs.get(key)
        if isinstance(obj, Mapping) and "b" in obj:
            return float(obj["b"])
    return 1.0  # the paper's nominal backlash


# --------------------------------------------------------------------------------------------------
# (1) four-panel response figure
# --------------------------------------------------------------------------------------------------


def response_panels(response, title=None, n_periods_wave=None, fmax=3.0, figsize=(7.2, 5.2),
                    spectrum=None):
    """``response_panels(response, title=None, n_periods_wave=None, fmax=3.0, figsize=(7.2, 5.2),
    spectrum=None) -> Figure``.

    The paper's four-panel response figure (Figs. 8-17, 20-24, 29-39):
    (a) time-domain waveform X(τ) over the last ``n_periods_wave`` mesh periods (default: the last
    30, or the whole record if shorter); (b) amplitude spectrum of X over the whole record, frequency
    in multiples of Ω (axis ``ω/Ω``, up to ``fmax``), from :func:`gearlib.analysis.spectrum`;
    (c) phase diagram X versus Ẋ over the whole record with the Poincaré points
    (``response.poincare``) drawn over it as dots; (d) dynamic load Fk(τ) over the same window as (a)
    with a horizontal zero line.

    ``response``: any object with ``tau``, ``X``, ``V``, ``Fk``, ``poincare`` and either
    ``params.Omega`` or the mesh phase ``u`` (see docs/design.md).  ``title``: figure title (e.g. the
    parameter value and the motion / impact state).  ``spectrum``: optional precomputed
    ``(freq_over_Omega, amplitude)`` to use instead of computing it.
    """
    tau = np.asarray(response.tau, dtype=float)
    X = np.asarray(response.X, dtype=float)
    V = np.asarray(response.V, dtype=float)
    Fk = np.asarray(response.Fk, dtype=float)
    Omega = _omega_of(response)
    period = 2 * np.pi / Omega
    n_rec = (tau[-1] - tau[0]) / period if len(tau) > 1 else 0.0
    if n_periods_wave is None:
        n_periods_wave = min(30, max(1, int(round(n_rec))))
    wave = _tail(tau, n_periods_wave, Omega)

    with style():
        fig = new_figure(figsize=figsize)
        axs = fig.subplots(2, 2)
        ax_w, ax_s, ax_p, ax_f = axs.ravel()

        # (a) waveform
        ax_w.plot(tau[wave], X[wave], color=_LINE, lw=0.8)
        ax_w.set_xlabel("τ")
        ax_w.set_ylabel("X")
        ax_w.set_xlim(tau[wave][0], tau[wave][-1])
        _panel_label(ax_w, "a", "Time-domain waveform")

        # (b) spectrum
        freq = amp = None
        if spectrum is not None:
            freq, amp = (np.asarray(a, dtype=float) for a in spectrum)
        else:
            bad = np.flatnonzero(~np.isfinite(X))
            n_ok = bad[0] if bad.size else len(X)  # finite leading part (a diverged run stops there)
            try:
                freq, amp = _analysis.spectrum(tau[:n_ok], X[:n_ok], Omega)
            except ValueError:  # too short for one period, etc.
                ax_s.text(0.5, 0.5, "no spectrum", transform=ax_s.transAxes, ha="center",
                          va="center", color=_ZERO)
        if freq is None:
            freq, amp = np.array([0.0, fmax]), np.full(2, np.nan)
        sel = freq <= fmax * 1.0001
        ax_s.plot(freq[sel], amp[sel], color=_LINE, lw=0.8)
        ax_s.set_xlim(0, fmax)
        if np.any(np.isfinite(amp[sel])):
            ax_s.set_ylim(bottom=0)
        ax_s.set_xlabel("ω/Ω")
        ax_s.set_ylabel("Amplitude")
        _panel_label(ax_s, "b", "Frequency plot")

        # (c) phase diagram + Poincare map
        ax_p.plot(X, V, color=_LINE, lw=0.4, alpha=0.85)
        pc = np.asarray(getattr(response, "poincare", np.empty((0, 2))), dtype=float).reshape(-1, 2)
        pc = pc[np.all(np.isfinite(pc), axis=1)]
        if len(pc):
            ms = poincare_markersize(pc)
            ax_p.plot(pc[:, 0], pc[:, 1], ls="none", marker="o", ms=ms, mew=0, color=_POINCARE,
                      label="Poincaré", zorder=3)
        ax_p.set_xlabel("X")
        ax_p.set_ylabel("Ẋ")
        _panel_label(ax_p, "c", "Phase diagram and Poincaré map")

        # (d) dynamic load
        ax_f.axhline(0.0, color=_ZERO, lw=0.7, ls="--", zorder=0)
        ax_f.plot(tau[wave], Fk[wave], color=_LINE, lw=0.8)
        ax_f.set_xlim(tau[wave][0], tau[wave][-1])
        ax_f.set_xlabel("τ")
        ax_f.set_ylabel("Fk")
        _panel_label(ax_f, "d", "Dynamic load")

        success = getattr(response, "success", True)
        if title is not None or not success:
            text = "" if title is None else str(title)
            if not success:
                msg = getattr(response, "message", "") or "integration failed"
                text = f"{text}  [{msg}]" if text else f"[{msg}]"
            fig.suptitle(text)
    return fig


# --------------------------------------------------------------------------------------------------
# (2) bifurcation diagram
# --------------------------------------------------------------------------------------------------


def _bifurcation_data(data, param):
    """-> (param_name, values (n,), P (n, m), ds or None)."""
    import xarray as xr
    if isinstance(data, xr.Dataset):
        if "poincare_X" not in data:
            raise KeyError("dataset has no 'poincare_X' variable")
        pX = data["poincare_X"]
        if param is None:
            others = [d for d in pX.dims if d != "sample"]
            if len(others) != 1:
                raise ValueError(f"cannot infer the parameter dimension from {pX.dims}; pass param=")
            param = others[0]
        sample_dims = [d for d in pX.dims if d != param]
        pX = pX.transpose(param, *sample_dims)
        P = np.asarray(pX.values, dtype=float).reshape(pX.sizes[param], -1)
        values = np.asarray(data[param].values, dtype=float)
        return param, values, P, data
    if isinstance(data, (tuple, list)) and len(data) == 2:
        values, P = data
        values = np.asarray(values, dtype=float).ravel()
        P = np.asarray(P, dtype=float)
        if P.ndim == 1:
            P = P[:, None]
        if P.shape[0] != len(values) and P.ndim == 2 and P.shape[1] == len(values):
            P = P.T
        if P.shape[0] != len(values):
            raise ValueError(f"poincare_X shape {P.shape} does not match {len(values)} values")
        return param, values, P.reshape(len(values), -1), None
    raise TypeError("bifurcation() needs an xarray.Dataset or a (values, poincare_X) tuple")


def bifurcation(ds, param=None, color_by=None, ax=None, markersize=0.3, impact=None, b=None,
                figsize=(6.4, 3.6), ylim=None, rasterized=True):
    """``bifurcation(ds, param=None, color_by=None, ax=None, markersize=0.3, impact=None, b=None,
    figsize=(6.4, 3.6), ylim=None, rasterized=True) -> Figure``.

    Bifurcation diagram (paper Figs. 6, 18, 26, 28): the Poincaré-section displacements X versus
    the control parameter, one dot per Poincaré point.

    ``ds``: a sweep ``xarray.Dataset`` with ``poincare_X`` of dims (param, "sample") (NaN padding
    allowed) and, for colouring, ``impact`` (param) or ``x_min``/``x_max`` (param); or a plain tuple
    ``(values, poincare_X_2d)`` with ``poincare_X_2d`` of shape (len(values), n_samples).
    ``param``: the parameter's name (inferred from the dataset's non-"sample" dim); the x label is
    its symbol ("Ω", "ζ", "b", "μ").  ``color_by="impact"`` colours points by impact state with one
    legend entry per state present ("none", "single-sided", "double-sided"); states come from
    ``impact`` (explicit per-value labels, strings or 0/1/2), else ``ds.impact``, else from
    ``x_min``/``x_max`` and the backlash ``b`` (default: the swept ``b``, ``ds.attrs["b"]``, else 1).
    ``ax``: draw into an existing axes (its figure is returned).  ``markersize`` in points.
    """
    param, values, P, data = _bifurcation_data(ds, param)
    n, m = P.shape
    xs = np.repeat(values, m)
    ys = P.ravel()

    states = None
    if color_by is not None:
        if color_by != "impact":
            raise ValueError(f"color_by must be None or 'impact', not {color_by!r}")
        if impact is not None:
            states = np.array([_canonical_impact(v) for v in np.asarray(impact, dtype=object).ravel()])
        elif data is not None and "impact" in data:
            states = np.array([_canonical_impact(v)
                               for v in np.asarray(data["impact"].values, dtype=object).ravel()])
        elif data is not None and "x_min" in data and "x_max" in data:
            codes = _analysis.impact_codes(data["x_min"].values, data["x_max"].values, _backlash_of(data, param, b))
            states = _analysis.impact_names(codes, "unknown")
        else:
            raise ValueError("color_by='impact' needs an 'impact' or 'x_min'/'x_max' variable "
                             "(or impact=...)")
        if len(states) != n:
            raise ValueError(f"{len(states)} impact labels for {n} parameter values")
        states = np.repeat(states, m)

    ok = np.isfinite(xs) & np.isfinite(ys)
    with style():
        fig, ax = _figure_axes(ax, figsize)
        common = dict(ls="none", marker="o", ms=markersize, mew=markersize * 0.6,
                      rasterized=rasterized)
        if states is None:
            ax.plot(xs[ok], ys[ok], color=_LINE, mec=_LINE, **common)
        else:
            handles = []
            order = [s for s in (*IMPACT_STATES, "unknown") if np.any(states[ok] == s)]
            for s in order:
                sel = ok & (states == s)
                color = IMPACT_COLORS[s]
                ax.plot(xs[sel], ys[sel], color=color, mec=color, **common)
                handles.append(Line2D([], [], ls="none", marker="o", ms=5, color=color, label=s))
            ax.legend(handles=handles, title="impact", loc="best", handletextpad=0.3,
                      borderaxespad=0.4, markerscale=1.0)
        finite_v = values[np.isfinite(values)]
        if finite_v.size > 1:
            ax.set_xlim(finite_v.min(), finite_v.max())
        if ylim is not None:
            ax.set_ylim(*ylim)
        ax.set_xlabel(_symbol(param))
        ax.set_ylabel("X")
    return fig


# --------------------------------------------------------------------------------------------------
# (3) 3-D spectrum waterfall
# --------------------------------------------------------------------------------------------------


def spectrum_3d(values, freqs, amplitude, param="Omega", fmax=3.0, max_lines=150, cmap="viridis",
                figsize=(6.4, 4.8), elev=24.0, azim=-58.0, linewidth=0.45):
    """``spectrum_3d(values, freqs, amplitude, param="Omega", fmax=3.0, max_lines=150,
    cmap="viridis", figsize=(6.4, 4.8), elev=24.0, azim=-58.0, linewidth=0.45) -> Figure``.

    3-D frequency-spectrum waterfall (paper Figs. 7, 19, 27): one amplitude spectrum per parameter
    value, drawn as a line in (ω/Ω, parameter, amplitude) space.  ``values`` (n,); ``freqs`` in
    multiples of Ω, (m,) shared or (n, m) per value; ``amplitude`` (n, m).  Frequencies above
    ``fmax`` are cut; at most ``max_lines`` evenly spaced parameter values are drawn.
    The output of :func:`gearlib.analysis.spectrum_3d` plugs in directly:
    ``spectrum_3d(*analysis.spectrum_3d(ds), param="Omega")``.
    """
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the 3d projection)

    values = np.asarray(values, dtype=float).ravel()
    amplitude = np.asarray(amplitude, dtype=float)
    freqs = np.asarray(freqs, dtype=float)
    if amplitude.ndim != 2 or amplitude.shape[0] != len(values):
        raise ValueError(f"amplitude must be (len(values), n_freq); got {amplitude.shape}")
    if freqs.ndim == 1:
        freqs = np.broadcast_to(freqs, amplitude.shape)
    if freqs.shape != amplitude.shape:
        raise ValueError(f"freqs shape {freqs.shape} does not match amplitude {amplitude.shape}")
    n = len(values)
    idx = np.arange(n)
    if max_lines is not None and n > max_lines:
        idx = np.unique(np.round(np.linspace(0, n - 1, int(max_lines))).astype(int))

    with style():
        fig = new_figure(figsize=figsize, layout=None)
        ax = fig.add_subplot(projection="3d")
        colormap = mpl.colormaps[cmap] if isinstance(cmap, str) else cmap
        vmin, vmax = np.nanmin(values), np.nanmax(values)
        span = (vmax - vmin) or 1.0
        zmax = 0.0
        for i in idx:
            f, a = freqs[i], amplitude[i]
            sel = np.isfinite(f) & np.isfinite(a) & (f >= 0) & (f <= fmax * 1.0001)
            if not sel.any():
                continue
            zmax = max(zmax, float(np.max(a[sel])))
            ax.plot(f[sel], np.full(sel.sum(), values[i]), a[sel], lw=linewidth,
                    color=colormap(0.9 * (values[i] - vmin) / span))
        ax.set_xlim(0, fmax)
        ax.set_ylim(vmin, vmax if vmax > vmin else vmin + 1)
        ax.set_zlim(0, zmax * 1.05 if zmax > 0 else 1)
        ax.set_xlabel("ω/Ω")
        ax.set_ylabel(_symbol(param))
        ax.set_zlabel("Amplitude")
        ax.view_init(elev=elev, azim=azim)
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            axis.pane.set_facecolor((1, 1, 1, 0))
            axis.pane.set_edgecolor("0.75")
            axis._axinfo["grid"].update(linewidth=0.3, color="0.85")
        ax.set_box_aspect((1.0, 1.5, 0.7), zoom=1.02)
        fig.subplots_adjust(left=0.0, right=0.97, bottom=0.0, top=1.0)
    return fig


# --------------------------------------------------------------------------------------------------
# (4) sketches: stiffness (Fig. 2) and backlash (Fig. 3)
# --------------------------------------------------------------------------------------------------


def stiffness_sketch(u, pair_k, mesh_k=None, labels=None, figsize=(6.4, 3.0), ax=None):
    """``stiffness_sketch(u, pair_k, mesh_k=None, labels=None, figsize=(6.4, 3.0), ax=None)
    -> Figure``.

    Fig. 2 style sketch of the mesh stiffness over the mesh cycle: each pair's k_i(u)/k_m
    (``pair_k`` of shape (N, len(u)), e.g. from ``stiffness.pair_stiffness``) and the total mesh
    stiffness ``mesh_k`` (default: the sum of the pairs) versus ``u`` = t / Tm (pass ~2-3 mesh
    periods).  ``labels``: legend names of the pairs (default "pair 1", "pair 2", ...).
    """
    u = np.asarray(u, dtype=float).ravel()
    pair_k = np.atleast_2d(np.asarray(pair_k, dtype=float))
    if pair_k.shape[1] != len(u) and pair_k.shape[0] == len(u):
        pair_k = pair_k.T
    if mesh_k is None:
        mesh_k = pair_k.sum(axis=0)
    mesh_k = np.asarray(mesh_k, dtype=float).ravel()
    if labels is None:
        labels = [f"pair {i + 1}" for i in range(pair_k.shape[0])]
    styles = ["-", "--", "-.", ":"]
    colors = ["#1f5fa8", "#e08a12", "#2a9d4b", "#8e44ad"]
    with style():
        fig, ax = _figure_axes(ax, figsize)
        for i, k in enumerate(pair_k):
            k = np.where(k > 0, k, np.nan)  # out of contact: leave the line open (as in Fig. 2)
            ax.plot(u, k, ls=styles[i % 4], color=colors[i % 4], lw=1.0, label=labels[i])
        ax.plot(u, mesh_k, color=_LINE, lw=1.5, label="total mesh")
        ax.axhline(1.0, color=_ZERO, lw=0.6, ls=":", zorder=0)
        ax.set_xlim(u[0], u[-1])
        ax.set_ylim(bottom=0)
        ax.set_xlabel("t / Tm")
        ax.set_ylabel("k / k$_m$")
        ax.legend(loc="upper right", ncol=min(4, pair_k.shape[0] + 1))
        top = np.nanmax(mesh_k)
        ax.set_ylim(0, top * 1.28)
    return fig


def backlash_sketch(b=1.0, regions=True, figsize=(3.6, 3.0), xmax=None):
    """``backlash_sketch(b=1.0, regions=True, figsize=(3.6, 3.0), xmax=None) -> Figure``.

    Fig. 3: the backlash function f(X) = X - b (X > b), 0 (|X| ≤ b), X + b (X < -b), eq. (3), with
    the dead zone ±b marked.  ``regions=True`` names the three branches (drive-side contact,
    separation, back-side contact); the impact states I/II/III of Section 2.1 are which branches a
    motion visits (I: one side only; II: drive side and the dead zone; III: both sides).
    """
    b = float(b)
    xmax = 3.0 * b if xmax is None else float(xmax)
    x = np.linspace(-xmax, xmax, 601)
    f = np.where(x > b, x - b, np.where(x < -b, x + b, 0.0))
    with style(**{"xtick.top": False, "ytick.right": False}):
        fig = new_figure(figsize=figsize)
        ax = fig.add_subplot()
        ax.axhline(0, color=_ZERO, lw=0.6)
        ax.axvline(0, color=_ZERO, lw=0.6)
        ax.axvspan(-b, b, color="0.92", zorder=0, lw=0)
        for s in (-b, b):
            ax.axvline(s, color=_ZERO, lw=0.7, ls="--")
        ax.plot(x, f, color=_LINE, lw=1.6)
        ax.set_xticks([-b, 0, b], ["−b", "0", "b"])
        ax.set_yticks([])
        ax.set_xlim(-xmax, xmax)
        ylim = xmax - b
        ax.set_ylim(-ylim * 1.1, ylim * 1.1)
        ax.set_xlabel("X")
        ax.set_ylabel("f(X)")
        if regions:
            kw = dict(fontsize=7.5, ha="center", va="center", color="0.25")
            ax.text(0.5 * (b + xmax), -0.45 * ylim, "contact\n(drive side)", **kw)
            ax.text(0, 0.45 * ylim, "separation\n|X| ≤ b", **kw)
            ax.text(-0.5 * (b + xmax), 0.45 * ylim, "contact\n(back side)", **kw)
    return fig


# --------------------------------------------------------------------------------------------------
# (5) overlays: dynamic loads (Fig. 25) and waveform comparison (Fig. 5)
# --------------------------------------------------------------------------------------------------

_OVERLAY_STYLES = [
    dict(color="#1a1a1a", ls="-"),
    dict(color="#d62728", ls="--"),
    dict(color="#1f5fa8", ls="-."),
    dict(color="#2a9d4b", ls=":"),
    dict(color="#8e44ad", ls="-"),
    dict(color="#e08a12", ls="--"),
]


def _tau_y(obj, field):
    """(tau, y) from a Response-like object or a (tau, y) pair."""
    if isinstance(obj, (tuple, list)) and len(obj) == 2:
        return np.asarray(obj[0], dtype=float), np.asarray(obj[1], dtype=float)
    return np.asarray(obj.tau, dtype=float), np.asarray(getattr(obj, field), dtype=float)


def _overlay(curves, field, ylabel, n_periods, zero_line, figsize, ax, lw):
    with style():
        fig, ax = _figure_axes(ax, figsize)
        if zero_line:
            ax.axhline(0.0, color=_ZERO, lw=0.7, ls="--", zorder=0)
        lo, hi = np.inf, -np.inf
        for i, (label, obj) in enumerate(curves):
            tau, y = _tau_y(obj, field)
            if n_periods is not None:
                try:
                    mask = _tail(tau, n_periods, _omega_of(obj))
                except (AttributeError, ValueError):
                    mask = np.ones(len(tau), dtype=bool)
                tau, y = tau[mask], y[mask]
            ax.plot(tau, y, lw=lw, label=str(label), **_OVERLAY_STYLES[i % len(_OVERLAY_STYLES)])
            if len(tau):
                lo, hi = min(lo, tau[0]), max(hi, tau[-1])
        if np.isfinite(lo) and hi > lo:
            ax.set_xlim(lo, hi)
        ax.set_xlabel("τ")
        ax.set_ylabel(ylabel)
        if curves:  # above the axes: never hides the curves
            ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=min(len(curves), 4),
                      borderaxespad=0.2)
    return fig


def dynamic_loads(responses, labels=None, n_periods=None, figsize=(6.4, 3.2), ax=None, lw=0.9):
    """``dynamic_loads(responses, labels=None, n_periods=None, figsize=(6.4, 3.2), ax=None, lw=0.9)
    -> Figure``.

    Fig. 25 style: several dynamic-load curves Fk(τ) on one axes with a horizontal zero line.
    ``responses``: Response-like objects (``tau``, ``Fk``) or ``(tau, Fk)`` pairs; ``labels``: one
    legend label per curve (e.g. "ζ = 0.01"); ``n_periods``: show only the last n mesh periods.
    """
    responses = list(responses)
    if labels is None:
        labels = [f"{i + 1}" for i in range(len(responses))]
    if len(labels) != len(responses):
        raise ValueError("one label per response")
    return _overlay(list(zip(labels, responses)), "Fk", "Fk", n_periods, True, figsize, ax, lw)


def waveform_comparison(curves, n_periods=None, ylabel="X", figsize=(6.4, 3.2), ax=None, lw=0.9):
    """``waveform_comparison(curves, n_periods=None, ylabel="X", figsize=(6.4, 3.2), ax=None,
    lw=0.9) -> Figure``.

    Fig. 5 style overlay of time-domain waveforms.  ``curves``: dict label -> ``(tau, X)`` (or a
    Response-like object, whose ``X`` is used); drawn in insertion order with distinct colours and
    line styles.  ``n_periods``: last n mesh periods only (needs Response-like entries).
    """
    if isinstance(curves, Mapping):
        items = list(curves.items())
    else:
        items = list(curves)
    return _overlay(items, "X", ylabel, n_periods, False, figsize, ax, lw)


# --------------------------------------------------------------------------------------------------
# (6) 2-D category map
# --------------------------------------------------------------------------------------------------


def _edges(c):
    c = np.asarray(c, dtype=float)
    if len(c) == 1:
        return np.array([c[0] - 0.5, c[0] + 0.5])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])


def parameter_map(values_x, values_y, labels_2d, param_x="Omega", param_y="zeta", categories=None,
                  colors=None, figsize=(6.4, 4.0), ax=None, legend_title=None):
    """``parameter_map(values_x, values_y, labels_2d, param_x="Omega", param_y="zeta",
    categories=None, colors=None, figsize=(6.4, 4.0), ax=None, legend_title=None) -> Figure``.

    2-D map of discrete categories (motion type such as "P1", "P2", "chaos", or impact state) over
    two parameters; not a paper figure.  ``labels_2d`` has shape (len(values_x), len(values_y))
    (``labels_2d[i, j]`` belongs to ``values_x[i]``, ``values_y[j]``, the layout of a 2-D sweep
    Dataset with dims (x, y)).  ``categories``: display order (default: impact states first if the
    labels are impact states, else sorted unique labels); ``colors``: dict category -> colour.
    """
    vx = np.asarray(values_x, dtype=float).ravel()
    vy = np.asarray(values_y, dtype=float).ravel()
    lab = np.asarray(labels_2d, dtype=object)
    if lab.shape != (len(vx), len(vy)):
        raise ValueError(f"labels_2d shape {lab.shape} != (len(values_x), len(values_y)) = "
                         f"({len(vx)}, {len(vy)})")
    lab = np.vectorize(lambda v: str(getattr(v, "name", v)), otypes=[object])(lab)
    present = list(dict.fromkeys(lab.ravel().tolist()))
    if categories is None:
        if all(p in IMPACT_STATES or p == "unknown" for p in present):
            categories = [s for s in (*IMPACT_STATES, "unknown") if s in present]
        else:
            categories = sorted(present)
    categories = [str(c) for c in categories] + [p for p in present if p not in map(str, categories)]
    if colors is None:
        colors = {}
    palette = list(mpl.colormaps["tab10"].colors)
    cols = []
    for i, c in enumerate(categories):
        cols.append(colors.get(c, IMPACT_COLORS.get(c, palette[i % len(palette)])))
    index = {c: i for i, c in enumerate(categories)}
    codes = np.vectorize(lambda v: index[v], otypes=[float])(lab)

    with style():
        fig, ax = _figure_axes(ax, figsize)
        cmap = mpl.colors.ListedColormap(cols)
        norm = mpl.colors.BoundaryNorm(np.arange(len(categories) + 1) - 0.5, len(categories))
        ax.pcolormesh(_edges(vx), _edges(vy), codes.T, cmap=cmap, norm=norm, shading="flat",
                      rasterized=True)
        ax.set_xlabel(_symbol(param_x))
        ax.set_ylabel(_symbol(param_y))
        handles = [Patch(facecolor=cols[i], edgecolor="none", label=c)
                   for i, c in enumerate(categories) if c in present]
        ax.legend(handles=handles, title=legend_title, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                  borderaxespad=0.0)
    return fig
