"""Analysis of responses: Poincare sections, spectra, impact states, periods, chaos tests, classification.

Every function here is a function of arrays (or of an object carrying arrays, such as ``integrate.Response``
or a sweep ``xarray.Dataset``) and knows nothing about the integrator: it never steps the equation of motion.
``classify(response)`` reads the largest Lyapunov exponent from ``response.lle`` (a ``Response`` computes it
through the engine on first access).

Conventions (``docs/design.md``): dimensionless time tau, excitation (mesh) frequency Omega, one excitation
period 2*pi/Omega in tau, Poincare section strobed at tau_n = (2*pi*n + phase)/Omega.

Named constants (module top) and why they have the values they have
-------------------------------------------------------------------
``LLE_CHAOS_THRESHOLD = 0.01`` (per unit tau), ``LLE_CHAOS_FLOOR = 0.002``, ``LLE_CHAOS_Z = 3``
    A periodic attractor of the damped gear pair has a strictly negative largest Lyapunov exponent
    (the damping term contracts phase volume: the two exponents sum to minus the mean damping coefficient,
    about -0.14 per unit tau for zeta = 0.07), a quasi-periodic attractor (an invariant torus) has 0, a
    chaotic one > 0. A motion is chaotic when its exponent exceeds ``chaos_bound``: LLE_CHAOS_FLOOR +
    LLE_CHAOS_Z x its standard error, when the error was measured (block estimates), i.e. positive beyond
    three standard errors and above a floor that no converging periodic orbit or torus reached in the
    paper's sweeps (largest block exponent of a still-converging orbit among 606 non-repeating points of six
    sweeps at both resolutions: -0.0003, light load Omega = 1.215, a P5 contracting at 0.9984 per period); for a single estimate without a measured error, LLE_CHAOS_THRESHOLD = floor + 3 x
    ``LLE_DEFAULT_ERROR`` (0.00267): the same formula, with the error chosen so that the bound is the former
    fixed threshold 0.01 (measured standard errors of 400 - 800-period block means are 0.0008 - 0.003 in
    weakly chaotic windows). Weakly chaotic windows have exponents across 0.007 - 0.016 (heavy load,
    0.0097 <= zeta <= 0.0102: block means 0.0086 - 0.0156, 2000-period estimates 0.0085 - 0.0124), so a
    fixed 0.01 alone labels them by the noise of the estimate.
``PERIOD_RTOL = 1e-6``
    Relative tolerance of ``detect_period``, scaled by the orbit size. Converged Poincare points of a
    fixed-step integrator repeat to round-off (~1e-12 relative); chaotic points differ by a sizeable
    fraction of the spread (even in banded chaos, bands are >~1e-3 of the spread wide). 1e-6 sits between.
``PERIOD_RTOL_LOOSE = 1e-3``
    Second try of ``decision`` only when no period and no contraction were found but the LLE is clearly
    negative (lle < -chaos bound): a negative exponent proves a periodic attractor, so missing
    repetition means a transient that is still converging (multiplier close to 1 in modulus near a
    bifurcation). It is applied to the last half of the points.
``K01_CHAOS_THRESHOLD = 0.5``
    Split of the 0-1 test's K (which tends to 0 for regular, 1 for chaotic dynamics); used only when no
    LLE is available (``sweep_labels`` without an ``lle`` variable, or ``lle`` = nan).
``MAX_PERIOD = 64``
    Largest period searched. Periods above it are reported as non-periodic.
``CONTRACTION_SIGNIFICANCE = 3``, ``CONTRACTION_STEADINESS = 0.5``, ``CONTRACTION_MIN_POINTS = 16``,
``CONTRACTION_MIN_CYCLES = 3``, ``CONTRACTION_FLOOR = 1e-10``
    ``contraction``: a record is still contracting onto a period-q orbit when log |P_{k+q} - P_k| falls on a
    line (geometric convergence at the orbit's multiplier), by at least 3 times its residual scatter over the
    record, at the same rate (within 50 %) in both halves, fitted over >= 16 differences (and >= 3 q: three
    iterations of the q-fold map; a spurious lag-56 "contraction" of 72 differences of a chaotic record,
    light load Omega = 1.115 at the quick resolution, is what this excludes) above 1e-10 of the orbit scale
    (converged Poincare points agree to ~1e-12: heavy load, Omega = 2.05, 20000 periods).
    Chaotic records scatter about a flat line (fall ~0.2 sigma over 256 points), a torus oscillates, a
    record settling onto a period-2q orbit slows down; converging orbits with complex multipliers oscillate
    about the line (sigma 0.3 - 0.8) while falling 2 - 6 over 256 periods (light load, b = 0.286, 0.45).
``CONVERGED_RTOL = 1e-10``, ``CONVERGED_WINDOW = 8``
    ``converged_period`` (the stopping rule of the adaptive transient, ``transient="auto"``): a sequence
    has converged to period n when each of its last max(2n, 8) points repeats the point n earlier to
    1e-10 of the orbit size. That is four orders below ``PERIOD_RTOL``: the points still move by at most
    1e-10/(1 - |rho|) for a contraction rho per n periods, below the labelling tolerance unless
    |rho| > 0.9999, i.e. unless the orbit would not have converged in thousands of periods anyway.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

__all__ = [
    "LLE_CHAOS_THRESHOLD", "PERIOD_RTOL", "PERIOD_RTOL_LOOSE", "K01_CHAOS_THRESHOLD", "MAX_PERIOD",
    "IMPACT_STATES", "MOTION_KINDS", "motion_label", "impact_names",
    "poincare_section", "spectrum", "spectrum_3d", "impact_state", "impact_codes", "detect_period",
    "zero_one_test", "Motion", "classify", "sweep_labels", "sweep_summary", "IMPACT_TEXT", "decide", "decision", "Decision", "unresolved",
    "n_distinct", "contraction", "Contraction", "chaos_bound", "LLE_CHAOS_FLOOR", "LLE_CHAOS_Z",
    "LLE_DEFAULT_ERROR", "CONTRACTION_SIGNIFICANCE", "CONTRACTION_STEADINESS", "CONTRACTION_MIN_POINTS",
    "CONTRACTION_FLOOR", "CONTRACTION_MIN_CYCLES",
    "CONVERGED_RTOL", "CONVERGED_WINDOW", "converged_period",
]

LLE_CHAOS_THRESHOLD = 0.01      # per unit dimensionless time tau (a single estimate, error unknown)
LLE_CHAOS_FLOOR = 0.002         # chaos bound with a measured error: floor + Z * error
LLE_CHAOS_Z = 3.0
LLE_DEFAULT_ERROR = (LLE_CHAOS_THRESHOLD - LLE_CHAOS_FLOOR) / LLE_CHAOS_Z
PERIOD_RTOL = 1e-6              # detect_period: tol = atol + rtol*max(1, spread)
PERIOD_RTOL_LOOSE = 1e-3        # decision: second try when lle < -chaos_bound(...)
K01_CHAOS_THRESHOLD = 0.5       # 0-1 test split when no LLE is available
MAX_PERIOD = 64
CONTRACTION_SIGNIFICANCE = 3.0  # contraction: fall of log d >= 3 x its residual scatter
CONTRACTION_STEADINESS = 0.5    # both halves fall at the same rate within 50 %
CONTRACTION_MIN_POINTS = 16     # differences fitted at least
CONTRACTION_FLOOR = 1e-10       # scaled differences below this: converged (round-off ~1e-12)
CONTRACTION_MIN_CYCLES = 3      # the record spans >= 3 iterations of the lag-fold map beyond the lag
ZERO_ONE_SEED = 20190101        # fixed seed of the random c values of the 0-1 test (reproducible K)
CONVERGED_RTOL = 1e-10          # converged_period: repeat tolerance, relative to max(1, spread)
CONVERGED_WINDOW = 8            # converged_period: at least this many repeats (and at least 2n)

IMPACT_STATES = ("none", "single-sided", "double-sided")
#: The impact states as figure titles and printed lines say them.
IMPACT_TEXT = {"none": "no impact", "single-sided": "single-sided impact", "double-sided": "double-sided impact"}
MOTION_KINDS = ("periodic", "quasi-periodic", "chaotic", "diverged")


# ---------------------------------------------------------------------------------------------------------
# Poincare section
# ---------------------------------------------------------------------------------------------------------
def poincare_section(tau, X, V, Omega, phase=0.0):
    """Strobe (X, V) at tau_n = (2*pi*n + phase)/Omega for every integer n inside [tau[0], tau[-1]].

    Between the two bracketing samples k, k+1 (h = tau[k+1] - tau[k], t = (tau_n - tau[k])/h) X is the
    cubic Hermite interpolant with end slopes V[k], V[k+1]:
        X(t) = h00 X_k + h h10 V_k + h01 X_{k+1} + h h11 V_{k+1},
        h00 = 2t^3-3t^2+1, h10 = t^3-2t^2+t, h01 = -2t^3+3t^2, h11 = t^3-t^2,
    and V is the derivative of that interpolant (error O(h^4) in X, O(h^3) in V). A section time that
    coincides with a sample returns the sample itself. The samples need not be uniform but must be
    strictly increasing.

    Returns an array of shape (n, 2): columns X, V, one row per section crossing, in time order.
    """
    tau = np.asarray(tau, dtype=float)
    X = np.asarray(X, dtype=float)
    V = np.asarray(V, dtype=float)
    if not (tau.ndim == X.ndim == V.ndim == 1 and tau.size == X.size == V.size):
        raise ValueError("poincare_section: tau, X, V must be 1-D arrays of one length, got "
                         f"{tau.shape}, {X.shape}, {V.shape}")
    if tau.size < 2:
        return np.empty((0, 2))
    if not np.all(np.diff(tau) > 0):
        raise ValueError("poincare_section: tau must be strictly increasing")
    Omega = float(Omega)
    if not (Omega > 0 and math.isfinite(Omega)):
        raise ValueError(f"poincare_section: Omega={Omega!r} must be positive and finite")
    n0 = math.ceil((tau[0] * Omega - phase) / (2 * np.pi) - 1e-9)
    n1 = math.floor((tau[-1] * Omega - phase) / (2 * np.pi) + 1e-9)
    if n1 < n0:
        return np.empty((0, 2))
    tn = (2 * np.pi * np.arange(n0, n1 + 1) + phase) / Omega
    tn = np.clip(tn, tau[0], tau[-1])                  # times within 1e-9 period of an end round onto it
    k = np.searchsorted(tau, tn, side="right") - 1
    k = np.clip(k, 0, tau.size - 2)
    h = tau[k + 1] - tau[k]
    t = (tn - tau[k]) / h
    t2, t3 = t * t, t * t * t
    h00, h10, h01, h11 = 2 * t3 - 3 * t2 + 1, t3 - 2 * t2 + t, -2 * t3 + 3 * t2, t3 - t2
    x = h00 * X[k] + h * h10 * V[k] + h01 * X[k + 1] + h * h11 * V[k + 1]
    d00, d10, d01, d11 = 6 * t2 - 6 * t, 3 * t2 - 4 * t + 1, -6 * t2 + 6 * t, 3 * t2 - 2 * t
    v = (d00 * X[k] + d01 * X[k + 1]) / h + d10 * V[k] + d11 * V[k + 1]
    return np.column_stack([x, v])


# ---------------------------------------------------------------------------------------------------------
# Spectrum
# ---------------------------------------------------------------------------------------------------------
def _window(name, n):
    if name is None or name in ("boxcar", "rect", "rectangular", "none"):
        return np.ones(n)
    if name in ("hann", "hanning"):
        # periodic Hann (DFT-even): an on-bin sine leaks exactly 1/2 into each neighbour bin, 0 beyond
        return 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(n) / n)
    from scipy.signal import get_window
    return get_window(name, n, fftbins=True)


def spectrum(tau, X, Omega, window="hann", remove_mean=True):
    """One-sided amplitude spectrum of a uniformly sampled response, frequencies in multiples of Omega.

    Returns ``(freq, amplitude)``: ``freq[k] = k/P`` in multiples of the excitation frequency Omega, P the
    number of whole excitation periods used, and ``amplitude`` normalised by the window's coherent gain,
    ``A_k = c_k |DFT(w*x)_k| / sum(w)`` with c_k = 2 (c_0 = 1 and c at Nyquist = 1), so a sine of
    amplitude A whose frequency falls on a bin shows a peak of height A (window "hann" = periodic Hann,
    "boxcar"/None = none, other names go to ``scipy.signal.get_window``).

    The samples must be uniform in tau. Only the largest whole number of excitation periods (from the
    start) is used, so that every harmonic and sub-harmonic of Omega with denominator dividing P lies on a
    bin; the exact (leakage-free) case is an integer number of samples per period, as ``Response``
    provides. ``remove_mean`` subtracts the mean before windowing (the static deflection otherwise leaks
    into the lowest bins through the window).

    Length needed: the bin width is Omega/P, so a sub-harmonic Omega/8 (period-8 motion) needs P >= 8 and
    P a multiple of 8 to sit on a bin; the Hann main lobe spans +-2 bins, so neighbouring components
    Omega/8 apart are cleanly separated only from P >= 16. Use P >= 64 (recommended) for bifurcation
    spectra and chaos (broadband spectra, transient leftovers average out).
    """
    tau = np.asarray(tau, dtype=float)
    x = np.asarray(X, dtype=float)
    if tau.ndim != 1 or x.shape != tau.shape:
        raise ValueError(f"spectrum: tau and X must be 1-D of one length, got {tau.shape}, {x.shape}")
    if tau.size < 4:
        raise ValueError("spectrum: need at least 4 samples")
    dt = (tau[-1] - tau[0]) / (tau.size - 1)
    if not (dt > 0) or not np.allclose(np.diff(tau), dt, rtol=1e-6, atol=1e-12 * max(1.0, abs(tau[-1]))):
        raise ValueError("spectrum: tau must be uniformly spaced and increasing")
    Omega = float(Omega)
    if not (Omega > 0 and math.isfinite(Omega)):
        raise ValueError(f"spectrum: Omega={Omega!r} must be positive and finite")
    T = 2 * np.pi / Omega
    spp = T / dt                                       # samples per excitation period (may be fractional)
    P = int(math.floor(tau.size / spp + 1e-9))
    if P < 1:
        raise ValueError(f"spectrum: the series spans {tau.size * dt / T:.3g} excitation periods, need >= 1")
    n = int(round(P * spp))
    n = min(n, tau.size)
    x = x[:n]
    if not np.all(np.isfinite(x)):
        raise ValueError("spectrum: X contains non-finite values")
    if remove_mean:
        x = x - x.mean()
    w = _window(window, n)
    amp = np.abs(np.fft.rfft(w * x)) / w.sum()
    amp[1:] *= 2.0
    if n % 2 == 0:
        amp[-1] /= 2.0                                  # Nyquist bin has no mirror image
    span = n * dt / T                                  # periods actually used (= P up to rounding)
    freq = np.arange(amp.size) / (P if abs(span - P) < 1e-6 * P else span)
    return freq, amp


def spectrum_3d(tau, X=None, Omega=None, param_values=None, window="hann", remove_mean=True, fmax=None,
                param=None):
    """Spectra of a stack of time series, for a 3-D (waterfall) spectrum over a swept parameter.

    Either arrays: ``tau`` (n_samples,) shared or (n_param, n_samples), ``X`` (n_param, n_samples),
    ``Omega`` scalar or (n_param,), ``param_values`` (n_param,) (default 0..n_param-1); or an
    ``xarray.Dataset`` as first argument: a ``sweeps.sweep(..., keep="series")`` result (``X_series``
    over (param, t) with the mesh-phase coordinate ``u``) or any Dataset with ``X`` and ``tau``, ``Omega``
    read as a variable/coordinate (when swept) or attribute; ``param`` names the parameter dimension
    (default: the first dimension of ``X``), whose coordinate gives ``param_values``.

    Each row goes through ``spectrum``. Frequencies are in multiples of each row's own Omega; rows whose
    frequency grid differs from the first row's (another number of periods) are linearly interpolated onto
    it. Rows with non-finite samples (diverged) give NaN amplitudes. ``fmax`` (multiples of Omega) cuts
    the frequency axis.

    Returns ``(param_values, freqs, amplitude)`` with amplitude of shape (n_param, n_freq).
    """
    if X is None and hasattr(tau, "data_vars"):
        ds = tau
        Xda = ds["X_series"] if "X_series" in ds.variables else ds["X"]
        dim = param or Xda.dims[0]
        X = Xda.transpose(dim, ...).values
        if "Omega" in ds.variables:
            Om = ds["Omega"]
            Omega = Om.transpose(dim, ...).values if dim in Om.dims else float(Om.values)
        else:
            Omega = ds.attrs["Omega"]
        if "tau" in ds.variables:
            tau = ds["tau"]
            tau = tau.transpose(dim, ...).values if dim in tau.dims else tau.values
        else:                                          # sweep datasets: mesh phase u of each sample
            u = np.asarray(ds["u"].values, dtype=float)
            tau = 2 * np.pi * u[None, :] / np.broadcast_to(np.asarray(Omega, float), (X.shape[0],))[:, None]
        if param_values is None:
            param_values = ds[dim].values if dim in ds.coords else np.arange(X.shape[0])
    X = np.atleast_2d(np.asarray(X, dtype=float))
    n_param = X.shape[0]
    tau = np.asarray(tau, dtype=float)
    if tau.ndim == 1:
        tau = np.broadcast_to(tau, X.shape)
    Omega = np.broadcast_to(np.asarray(Omega, dtype=float), (n_param,))
    param_values = np.arange(n_param) if param_values is None else np.asarray(param_values)
    if param_values.shape != (n_param,):
        raise ValueError(f"spectrum_3d: param_values has shape {param_values.shape}, expected ({n_param},)")
    freqs, rows, bad = None, [], []
    for i in range(n_param):
        if not np.all(np.isfinite(X[i])):              # diverged row: NaN amplitudes, filled in below
            bad.append(i)
            rows.append(None)
            continue
        f, a = spectrum(tau[i], X[i], Omega[i], window=window, remove_mean=remove_mean)
        if freqs is None:
            freqs = f
        elif f.shape != freqs.shape or not np.allclose(f, freqs):
            a = np.interp(freqs, f, a, right=0.0)
        rows.append(a)
    if freqs is None:
        raise ValueError("spectrum_3d: every row has non-finite values")
    rows = [np.full(freqs.size, np.nan) if r is None else r for r in rows]
    amp = np.vstack(rows)
    if fmax is not None:
        keep = freqs <= fmax + 1e-12
        freqs, amp = freqs[keep], amp[:, keep]
    return param_values, freqs, amp


# ---------------------------------------------------------------------------------------------------------
# Impact state
# ---------------------------------------------------------------------------------------------------------
def _backlash_of(params):
    for name in ("b", "backlash"):
        if hasattr(params, name):
            return float(getattr(params, name))
    raise AttributeError("impact_state: cannot find the backlash b on response.params; pass b=")


def impact_state(x_min, x_max=None, b=None):
    """Impact state from the extremes of X over the recorded motion: "none", "single-sided", "double-sided".

    Paper, Sec. 2.1 after eq. (3), with f(X) of eq. (16) (X - b for X > b, 0 for |X| <= b, X + b for
    X < -b) and the dynamic load F_k = (...) f(X) of eq. (18):
      * "none" (state I): x_min > b or x_max < -b. X never enters the backlash zone, f(X) never vanishes,
        the teeth never separate (F_k never zero).
      * "double-sided" (state III): x_min < -b and x_max > b. X passes through the whole zone, F_k
        changes sign: back-side (opposite flank) contact.
      * "single-sided" (state II): otherwise. |X| <= b at some time so f(X) (hence F_k) is exactly zero
        there, but X never passes beyond the opposite edge, so F_k never takes the opposite sign.
        Boundary cases follow from f: x_min == b exactly touches the zone (f = 0) -> single-sided;
        x_min == -b with x_max > b reaches f = 0 but not f < 0 -> single-sided. The degenerate case of a
        motion that stays inside the zone (-b <= x_min <= x_max <= b, never in contact) is also reported
        as single-sided (F_k = 0, never negative).

    Decide from the integrator's own extremes (``Response.x_min``/``x_max``, which include located
    backlash crossings), never from a tolerance on sampled F_k. Call as ``impact_state(x_min, x_max, b)``
    or ``impact_state(response)`` (b from ``response.params.b`` unless given). Arrays broadcast and give an
    array of strings. Non-finite extremes raise ValueError.
    """
    if x_max is None:
        resp = x_min
        if not (hasattr(resp, "x_min") and hasattr(resp, "x_max")):
            raise TypeError("impact_state: pass (x_min, x_max, b) or an object with x_min, x_max, params")
        x_min, x_max = resp.x_min, resp.x_max
        if b is None:
            b = _backlash_of(resp.params)
    if b is None:
        raise TypeError("impact_state: b (half backlash, dimensionless) is required")
    lo, hi, bb = np.broadcast_arrays(np.asarray(x_min, float), np.asarray(x_max, float), np.asarray(b, float))
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)) and np.all(np.isfinite(bb))):
        raise ValueError("impact_state: x_min, x_max and b must be finite (a diverged response has no state)")
    if np.any(bb < 0):
        raise ValueError("impact_state: b must be >= 0")
    codes = impact_codes(lo, hi, bb)
    if codes.ndim == 0:
        return IMPACT_STATES[int(codes)]
    return impact_names(codes)


def impact_codes(x_min, x_max, b):
    """impact_codes(x_min, x_max, b) -> int array: the index into ``IMPACT_STATES`` of every point (0 none,
    1 single-sided, 2 double-sided; the rule of ``impact_state``), -1 where the extremes are not finite (a
    diverged point). Arrays broadcast."""
    lo, hi, bb = np.broadcast_arrays(np.asarray(x_min, float), np.asarray(x_max, float), np.asarray(b, float))
    ok = np.isfinite(lo) & np.isfinite(hi)
    none = (lo > bb) | (hi < -bb)
    double = (lo < -bb) & (hi > bb)
    return np.where(ok, np.where(none, 0, np.where(double, 2, 1)), -1)


def impact_names(codes, missing="n/a") -> np.ndarray:
    """impact_names(codes, missing="n/a") -> object array: the name in ``IMPACT_STATES`` of every
    ``impact_codes`` code, ``missing`` where the code is negative (a diverged point)."""
    codes = np.asarray(codes)
    return np.where(codes >= 0, np.asarray(IMPACT_STATES, dtype=object)[np.maximum(codes, 0)], missing)


def n_distinct(points, rtol=1e-4) -> int:
    """n_distinct(points, rtol=1e-4) -> int: number of distinct rows of ``points`` (n, d), two rows being
    the same when they agree within ``rtol`` of each column's spread (a period-p orbit gives p)."""
    points = np.asarray(points, dtype=float).reshape(len(points), -1)
    scale = np.ptp(points, axis=0) if len(points) else np.ones(points.shape[1])
    scale = np.where(scale > 0, scale, 1.0)
    return len(np.unique(np.round(points / (scale * rtol)), axis=0))


# ---------------------------------------------------------------------------------------------------------
# Period detection
# ---------------------------------------------------------------------------------------------------------
def detect_period(poincare_X_V, max_period=MAX_PERIOD, rtol=PERIOD_RTOL, atol=0.0):
    """Smallest period p (in excitation periods) of a sequence of Poincare points, or None.

    ``poincare_X_V`` has shape (n, 2) (X, V) or (n,) (X only). p is the smallest integer 1 <= p <=
    min(max_period, n // 2) such that every pair of points i, i+p (i = 0..n-p-1) agrees component by
    component within
        tol_j = atol + rtol * max(1, spread_j),   spread_j = max - min of column j over all n points,
    i.e. a relative tolerance scaled by the orbit size (with an absolute floor rtol for orbits smaller
    than 1). Every point must have its repeat, so p needs n >= 2p points: detecting period 64 needs at
    least 128 points, and more points make a false period less likely (use >= 4*max_period when
    possible). Non-finite points give None.
    """
    P = np.asarray(poincare_X_V, dtype=float)
    if P.ndim == 1:
        P = P[:, None]
    if P.ndim != 2:
        raise ValueError(f"detect_period: expected shape (n, 2) or (n,), got {P.shape}")
    n = P.shape[0]
    if n < 2 or not np.all(np.isfinite(P)):
        return None
    spread = P.max(axis=0) - P.min(axis=0)
    tol = atol + rtol * np.maximum(1.0, spread)
    for p in range(1, min(int(max_period), n // 2) + 1):
        if np.all(np.abs(P[p:] - P[:-p]) <= tol):
            return p
    return None


def converged_period(X, V=None, max_period=MAX_PERIOD, rtol=CONVERGED_RTOL, window=CONVERGED_WINDOW):
    """converged_period(X, V=None, max_period=64, rtol=1e-10, window=8) -> int array (P,) (or int)

    Has a Poincare sequence converged to a periodic orbit? ``X`` (and ``V``): arrays (P, m) (or (m,)),
    row i the last m Poincare points of sequence i, oldest first. For each row: the smallest n <=
    max_period such that each of the last w = max(2 n, window) points agrees with the point n earlier,
    |p_k - p_{k-n}| <= rtol * max(1, spread) for X and for V separately (spread: max - min of the
    component over the last w + n points, as in ``detect_period``); 0 if there is none (not converged,
    not periodic, too few points for any n, or a non-finite point). The rule looks only at the row's own
    points, so a decision never depends on how sequences are batched. Compiled, written once in
    ``kernels.convergence.converged_row`` (the adaptive transient applies the same function).

    Used by the adaptive transient (``engine.run_batch(transient="auto")``): a point stops its transient
    at the first check where this is non-zero. With rtol four orders below ``PERIOD_RTOL`` a stopped
    point is labelled from converged points: the rule does not try to tell a slowly contracting sequence
    near a flip (multiplier close to -1) from a period-2n orbit; at rtol = 1e-10 such a sequence still
    moves by less than rtol / (1 - rho^2), below the labelling tolerance unless |rho| > 0.99995."""
    X = np.asarray(X, dtype=float)
    scalar = X.ndim == 1
    X = np.atleast_2d(X)
    comps = [X] if V is None else [X, np.atleast_2d(np.asarray(V, dtype=float))]
    P, m = X.shape
    if any(c.shape != (P, m) for c in comps):
        raise ValueError(f"converged_period: X and V must have one shape, got {[c.shape for c in comps]}")
    from .kernels.convergence import converged_rows
    Xc = np.ascontiguousarray(X)
    Vc = Xc if V is None else np.ascontiguousarray(comps[1])
    out = converged_rows(Xc, Vc, int(max_period), float(rtol), int(window))
    return int(out[0]) if scalar else out


# ---------------------------------------------------------------------------------------------------------
# 0-1 test for chaos
# ---------------------------------------------------------------------------------------------------------
def zero_one_test(poincare_X, n_c=100, seed=ZERO_ONE_SEED, ncut=None):
    """Gottwald-Melbourne 0-1 test for chaos, correlation method: K ~ 0 regular, K ~ 1 chaotic.

    Gottwald & Melbourne, "On the implementation of the 0-1 test for chaos", SIAM J. Appl. Dyn. Syst.
    8 (2009) 129-145. For an observable phi(j), j = 1..N (here the Poincare X values; a 2-D input uses
    column 0) and c in (pi/5, 4*pi/5):
        p_c(n) = sum_{j<=n} phi(j) cos(j c),   q_c(n) = sum_{j<=n} phi(j) sin(j c),
        M_c(n) = mean_j [(p_c(j+n) - p_c(j))^2 + (q_c(j+n) - q_c(j))^2],  n = 1..ncut (ncut = N/10),
        D_c(n) = M_c(n) - (E phi)^2 (1 - cos n c)/(1 - cos c)     (oscillatory term removed),
        K_c = corr(n, D_c(n)),   K = median over n_c values of c.
    The c values are drawn from ``numpy.random.default_rng(seed)`` with a fixed default seed, so K is
    reproducible. The median discards the few c resonant with a periodic orbit (c = 2 pi k/p).

    A constant series (period 1, spread <= 1e-9 * max(1, |mean|)) gives K = 0: there the test would only
    see round-off noise, which it would score as chaotic. Needs some hundreds of points at least; a
    period-p orbit looks random until N >> p (measured: K < 0.2 for p = 8 needs N >~ 300, for p = 16
    N >~ 1000; period 64 in 128 points gives K ~ 1), so use it on non-periodic points (``classify`` does)
    and never instead of ``detect_period``. Chaotic maps (logistic r = 4, Henon) give K > 0.99 from
    N = 100. Fewer than 20 points raise ValueError.
    """
    phi = np.asarray(poincare_X, dtype=float)
    if phi.ndim == 2:
        phi = phi[:, 0]
    phi = phi.ravel()
    N = phi.size
    if N < 20:
        raise ValueError(f"zero_one_test: need at least 20 points, got {N}")
    if not np.all(np.isfinite(phi)):
        raise ValueError("zero_one_test: non-finite values")
    if np.ptp(phi) <= 1e-9 * max(1.0, abs(phi.mean())):
        return 0.0
    ncut = max(2, N // 10) if ncut is None else int(ncut)
    rng = np.random.default_rng(seed)
    c = rng.uniform(np.pi / 5, 4 * np.pi / 5, size=n_c)
    j = np.arange(1, N + 1)
    jc = np.outer(c, j)
    p = np.cumsum(phi * np.cos(jc), axis=1)
    q = np.cumsum(phi * np.sin(jc), axis=1)
    n = np.arange(1, ncut + 1)
    M = np.empty((n_c, ncut))
    for i, nn in enumerate(n):
        dp = p[:, nn:] - p[:, :-nn]
        dq = q[:, nn:] - q[:, :-nn]
        M[:, i] = np.mean(dp * dp + dq * dq, axis=1)
    Vosc = phi.mean() ** 2 * (1 - np.cos(np.outer(c, n))) / (1 - np.cos(c))[:, None]
    D = M - Vosc
    xi = n - n.mean()
    Dc = D - D.mean(axis=1, keepdims=True)
    den = np.sqrt(np.sum(xi * xi) * np.sum(Dc * Dc, axis=1))
    Kc = np.where(den > 0, (Dc @ xi) / np.where(den > 0, den, 1.0), 0.0)
    return float(np.median(Kc))


def motion_label(kind, period=None) -> str:
    """motion_label(kind, period=None) -> the label of a motion: "P<period>" for kind "periodic", "chaos" for
    "chaotic", else the kind itself ("quasi-periodic", "diverged"): the one table of labels (``Motion.label``,
    ``Decision.label``, maps, basins, bifurcation paths, orbits, figures)."""
    if kind == "periodic":
        return f"P{int(period)}"
    if kind == "chaotic":
        return "chaos"
    return kind


# ---------------------------------------------------------------------------------------------------------
# Classification: the one labelling rule (``decision``; ``decide``, ``classify`` and ``sweep_labels`` call it)
# ---------------------------------------------------------------------------------------------------------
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


class Contraction(NamedTuple):
    """Contraction(lag, rate, decay, sigma, points, contracting): the geometric fit of the lag differences of
    a Poincare sequence (``contraction``). rate: fitted factor per mesh period (< 1: shrinking); decay: the
    fitted fall of log d over the fitted points; sigma: residual standard deviation of log d about the line;
    points: differences fitted; contracting: the rule's verdict."""
    lag: int
    rate: float
    decay: float
    sigma: float
    points: int
    contracting: bool


def _line(y):
    """Least-squares slope of y against its index, and the residual standard deviation."""
    k = np.arange(y.size, dtype=float)
    kc = k - k.mean()
    yc = y - y.mean()
    s = float(kc @ yc / (kc @ kc))
    r = yc - s * kc
    return s, float(np.sqrt(r @ r / max(1, y.size - 2)))


def contraction(points, lag, floor=CONTRACTION_FLOOR) -> Contraction | None:
    """contraction(points, lag, floor=CONTRACTION_FLOOR) -> Contraction or None

    Whether a sequence of Poincare points (n, 2) is still contracting onto a period-``lag`` orbit. With
    d_k = |(P_{k+lag} - P_k) / scale| (Euclidean norm, each column scaled by max(1, its spread), as in
    ``detect_period``), a sequence converging to a period-``lag`` orbit with Floquet multiplier mu (of the
    ``lag``-fold map) has d_k ~ C |mu|^(k/lag): log d_k falls on a line. Fitted (least squares) over the
    leading stretch of d_k above ``floor`` (below it the points agree to round-off: converged), and
    separately over its two halves. Contracting when the slope is negative, the fitted fall of log d over
    the stretch is at least ``CONTRACTION_SIGNIFICANCE`` times the residual scatter about the line, and the
    two halves fall at the same rate within ``CONTRACTION_STEADINESS`` (a sequence settling onto an orbit of
    period ``2*lag`` has d_k -> a non-zero constant: its fall slows down). ``rate`` = exp(slope) per mesh
    period = |mu|^(1/lag). None when fewer than ``CONTRACTION_MIN_POINTS`` differences lie above the floor, or
    when the record is shorter than ``CONTRACTION_MIN_CYCLES`` iterations of the lag-fold map beyond the lag
    (a fall over one or two iterations is no geometric rate)."""
    P = np.asarray(points, dtype=float)
    if P.ndim == 1:
        P = P[:, None]
    lag = int(lag)
    n = P.shape[0]
    if lag < 1 or n - lag < max(CONTRACTION_MIN_POINTS, CONTRACTION_MIN_CYCLES * lag) or not np.all(np.isfinite(P)):
        return None
    scale = np.maximum(1.0, P.max(axis=0) - P.min(axis=0))
    d = np.sqrt(np.sum(((P[lag:] - P[:-lag]) / scale) ** 2, axis=1))
    below = np.flatnonzero(d <= floor)
    m = int(below[0]) if below.size else d.size
    if m < CONTRACTION_MIN_POINTS:
        return None
    y = np.log(d[:m])
    s, sigma = _line(y)
    h = m // 2
    s1, _ = _line(y[:h])
    s2, _ = _line(y[h:])
    decay = -s * (m - 1)
    ok = (s < 0 and s1 < 0 and s2 < 0 and decay >= CONTRACTION_SIGNIFICANCE * sigma
          and abs(s1 - s2) <= CONTRACTION_STEADINESS * abs(s))
    return Contraction(lag, math.exp(s), decay, sigma, m, bool(ok))


def chaos_bound(lle_threshold=LLE_CHAOS_THRESHOLD, lle_error=math.nan) -> float:
    """chaos_bound(lle_threshold=0.01, lle_error=nan) -> the exponent above which a motion is chaotic.

    With a measured standard error of the exponent (``lle_error``: the spread of block estimates over
    sqrt(blocks)), ``LLE_CHAOS_FLOOR + LLE_CHAOS_Z * lle_error``: positive beyond its own uncertainty and
    above the floor that no periodic or quasi-periodic point reaches. Without it, ``lle_threshold``
    (default LLE_CHAOS_THRESHOLD = LLE_CHAOS_FLOOR + LLE_CHAOS_Z * LLE_DEFAULT_ERROR: the same rule with the
    typical error of one estimate over a few hundred periods)."""
    e = float(lle_error) if lle_error is not None else math.nan
    return LLE_CHAOS_FLOOR + LLE_CHAOS_Z * e if math.isfinite(e) else float(lle_threshold)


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


def _falling(pts, lags):
    """The lags whose differences can pass ``contraction``: a necessary condition, vectorised over the lags.
    With windows of W = (n - L)/3 differences at the start and at the end of the stretch every lag has
    (L the largest lag), a contracting lag's mean log d falls from the first to the last window by about
    the fitted fall times their distance (>= 3 sigma over the record, so > half the scatter within the
    windows); chaos and tori do not fall (their window means agree to ~0.2 sigma)."""
    lags = np.asarray(list(lags), dtype=int)
    n = len(pts)
    L = int(lags.max()) if lags.size else 0
    W = (n - L) // 3
    if W < 4:
        return [int(q) for q in lags]
    scale = np.maximum(1.0, pts.max(axis=0) - pts.min(axis=0))
    Z = pts / scale
    k0, k1 = np.arange(W), np.arange(n - L - W, n - L)
    out = []
    with np.errstate(divide="ignore"):
        first = np.log(np.sqrt(np.sum((Z[k0[None, :] + lags[:, None]] - Z[k0][None]) ** 2, axis=2)))
        last = np.log(np.sqrt(np.sum((Z[k1[None, :] + lags[:, None]] - Z[k1][None]) ** 2, axis=2)))
    first = np.maximum(first, math.log(CONTRACTION_FLOOR))
    last = np.maximum(last, math.log(CONTRACTION_FLOOR))
    spread = np.sqrt(0.5 * (first.var(axis=1) + last.var(axis=1)))
    fall = first.mean(axis=1) - last.mean(axis=1)
    for q, f, sd in zip(lags, fall, spread):
        if f > 0.5 * sd or (f > 0 and sd == 0):
            out.append(int(q))
    return out


def _contracting_lag(pts, lags):
    for q in _falling(pts, lags):
        c = contraction(pts, q)
        if c is not None and c.contracting:
            return c
    return None


def decision(points, lle, lle_threshold=LLE_CHAOS_THRESHOLD, period_rtol=PERIOD_RTOL, max_period=MAX_PERIOD,
             k01=True, *, lle_error=math.nan, multipliers=None) -> Decision:
    """decision(points, lle, lle_threshold=0.01, period_rtol=1e-6, max_period=64, k01=True, *,
    lle_error=nan, multipliers=None) -> Decision

    The labelling rule, from the Poincare points (n, 2) of a record, the largest Lyapunov exponent ``lle``
    (nan = unknown) and, when measured, its standard error ``lle_error``:

    1. chaotic if lle > ``chaos_bound(lle_threshold, lle_error)`` (a period found is kept, for the record);
    2. p = ``detect_period`` (every point repeats after p within the tolerance);
    3. still contracting: the smallest lag q (a proper divisor of p if p was found; any q <= max_period
       otherwise) whose lag differences contract geometrically (``contraction``) makes the label Pq, the
       orbit the record converges to, unless the exponent says the tangent expands (lle > LLE_CHAOS_FLOOR:
       a converging orbit has lle = log|mu| / (q T) < 0). Next to a flip (multiplier near -1) a period-q orbit converges as
       |mu|^n with |mu| -> 1 and its alternating points pass the period-2q test long before they agree
       (heavy load, Omega = 2.05: mu = -0.99813, consecutive points 1e-2 apart after 500 periods,
       1e-12 after 20000), so a still-contracting record is never called P2q;
    4. otherwise p; if none and the exponent is clearly negative, a second try with PERIOD_RTOL_LOOSE on
       the last half of the points; then quasi-periodic (|lle| within the bound: no period, no
       contraction), or, without an exponent, the 0-1 test (K01 > K01_CHAOS_THRESHOLD: chaotic).

    ``multipliers``: the Floquet multipliers of the period-``period`` orbit the record contracts onto (an
    ``orbits.find_orbit`` result, or the eigenvalues of ``engine.monodromy`` over that period at the last
    point; NaN: none found, the label stands unconfirmed): a stable orbit (all |mu| < 1) confirms the label;
    an unstable one contradicts it, and the label falls back to p (if found), else quasi-periodic. ``decide`` returns (kind, period, K01) of this."""
    pts = np.asarray(points, dtype=float)
    pts = pts[np.all(np.isfinite(pts.reshape(pts.shape[0], -1)), axis=1)] if pts.size else pts
    lle = float(lle) if lle is not None else math.nan
    bound = chaos_bound(lle_threshold, lle_error)
    period = detect_period(pts, max_period=max_period, rtol=period_rtol) if len(pts) >= 2 else None
    K = math.nan
    if math.isfinite(lle) and lle > bound:
        if period is None and k01 and len(pts) >= 20:
            K = zero_one_test(pts)
        return Decision("chaotic", period, K)
    lags = ([q for q in range(1, period) if period % q == 0] if period is not None
            else range(1, min(int(max_period), len(pts) // 2) + 1))
    # a record whose tangent expands (exponent above the floor no converging orbit reaches) is not contracting
    expanding = math.isfinite(lle) and lle > LLE_CHAOS_FLOOR
    c = _contracting_lag(pts, lags) if len(pts) >= 2 and not expanding else None
    if c is not None:
        if multipliers is None:
            return Decision("periodic", c.lag, K, c.rate, None)
        mu = np.abs(np.asarray(multipliers, dtype=complex))
        if not (mu.size and np.all(np.isfinite(mu))):      # no orbit found: the label stands, unconfirmed
            return Decision("periodic", c.lag, K, c.rate, None)
        if float(mu.max()) < 1.0:
            return Decision("periodic", c.lag, K, c.rate, True)
        if period is not None:
            return Decision("periodic", period, K, math.nan, False)
        return Decision("quasi-periodic", None, K, math.nan, False)
    if period is None and math.isfinite(lle) and lle < -bound and len(pts) >= 4:
        period = detect_period(pts[len(pts) // 2:], max_period=max_period, rtol=max(period_rtol,
                                                                                      PERIOD_RTOL_LOOSE))
    if period is None and len(pts) >= 20 and (k01 or not math.isfinite(lle)):
        K = zero_one_test(pts)
    if period is not None:
        return Decision("periodic", period, K)
    if math.isfinite(lle):
        return Decision("quasi-periodic", None, K)
    if math.isfinite(K) and K > K01_CHAOS_THRESHOLD:
        return Decision("chaotic", None, K)
    return Decision("quasi-periodic", None, K)


def decide(points, lle, lle_threshold=LLE_CHAOS_THRESHOLD, period_rtol=PERIOD_RTOL, max_period=MAX_PERIOD,
           k01=True, *, lle_error=math.nan, multipliers=None):
    """decide(points, lle, lle_threshold=0.01, period_rtol=1e-6, max_period=64, k01=True, *, lle_error=nan,
    multipliers=None) -> (kind, period, K01)

    ``decision`` without the contraction rate. With ``k01=False`` the 0-1 test runs only where the rule needs
    it (no finite LLE); K01 is then nan for a finite LLE, the kind and period are the same."""
    d = decision(points, lle, lle_threshold, period_rtol, max_period, k01, lle_error=lle_error,
                 multipliers=multipliers)
    return d.kind, d.period, d.K01


def unresolved(kind) -> bool:
    """unresolved(kind) -> bool: True for "quasi-periodic": no period, no contraction onto an orbit and an
    exponent within the chaos bound (an invariant torus, or a record that leaves the motion open)."""
    return kind == "quasi-periodic"


def classify(response, lle=None, lle_threshold=LLE_CHAOS_THRESHOLD, period_rtol=PERIOD_RTOL,
             max_period=MAX_PERIOD, *, lle_error=None, multipliers=None):
    """Classify a ``Response`` into a ``Motion`` by the labelling rule (``decision``).

    * ``response.status != 0`` -> "diverged" (no period, no impact state).
    * lle: the argument, else ``response.lle`` (a ``Response`` computes it with ``engine.largest_lyapunov``
      from its final state on first access), per unit tau; lle_error: the argument, else
      ``response.lle_error`` if the result has one, else unknown (then the bound is ``lle_threshold``).
      Pass lle=float('nan') to skip the exponent: the period decides, then the 0-1 test.
    * ``decision(response.poincare, lle, ...)``: chaotic above the chaos bound; the period of the points, or
      the period of the orbit a still-contracting record converges to (``Motion.rate``); quasi-periodic
      otherwise. ``multipliers`` (of that orbit) confirm a still-contracting record's label.
    * impact from ``impact_state(response)`` (integrator extremes x_min, x_max and params.b).
    """
    Fk_min = float(getattr(response, "Fk_min", math.nan))
    Fk_max = float(getattr(response, "Fk_max", math.nan))
    if int(response.status) != 0:
        return Motion("diverged", None, None, math.nan if lle is None else float(lle), Fk_min, Fk_max)
    if lle is None:
        lle = getattr(response, "lle", None)
        if lle is None:
            raise TypeError("classify: pass lle= (the largest Lyapunov exponent) for a result without .lle")
        lle = float(lle)
    if lle_error is None:
        lle_error = getattr(response, "lle_error", math.nan)
    d = decision(response.poincare, lle, lle_threshold, period_rtol, max_period, lle_error=lle_error,
                 multipliers=multipliers)
    impact = impact_state(response)
    return Motion(d.kind, d.period, impact, float(lle), Fk_min, Fk_max, d.K01, d.rate)


def sweep_labels(ds, lle_threshold=LLE_CHAOS_THRESHOLD, period_rtol=PERIOD_RTOL, max_period=MAX_PERIOD,
                 param=None):
    """Period, label, kind and impact state for every parameter value of a sweep ``xarray.Dataset``.

    ``ds`` has variables ``poincare_X``, ``poincare_V`` (dims (param, sample)), ``x_min``, ``x_max``,
    ``status`` (dim param), and the half backlash as a variable/coordinate ``b`` (when b is swept) or
    ``ds.attrs['b']``. ``param`` names the parameter dimension (default: the first dim of ``poincare_X``).
    A row's impact state is the Dataset's ``impact`` (a sweep's, from the same rule) where that names one of
    ``IMPACT_STATES``, else ``impact_state`` of its extremes.
    Variables ``lle`` and ``lle_error`` (dim param), if present, are used as in ``classify``; without an
    ``lle`` the period (or the orbit a still-contracting record converges to) decides and the 0-1 test
    (K01 > K01_CHAOS_THRESHOLD) splits the other rows into chaos/quasi-periodic. The rule is ``decision``.

    Returns an ``xarray.Dataset`` on the same parameter coordinate with ``period`` (int, 0 = none found),
    ``label`` ("P2", "chaos", ...), ``kind``, ``impact`` ("n/a" for diverged rows), ``K01`` and ``rate``
    (the contraction factor per period of a still-contracting row, nan otherwise).
    """
    import xarray as xr

    PX = ds["poincare_X"]
    dim = param or PX.dims[0]
    X = PX.transpose(dim, ...).values
    V = ds["poincare_V"].transpose(dim, ...).values
    n = X.shape[0]

    def per_param(name):
        da = ds[name]
        return np.broadcast_to(da.transpose(dim, ...).values if dim in da.dims else da.values, (n,))

    status = per_param("status")
    x_min, x_max = per_param("x_min"), per_param("x_max")
    if "b" in ds.variables:
        b = per_param("b")
    elif "b" in ds.attrs:
        b = np.full(n, float(ds.attrs["b"]))
    else:
        raise KeyError("sweep_labels: the dataset has neither a variable 'b' nor attrs['b']")
    lle = per_param("lle") if "lle" in ds.variables else np.full(n, math.nan)
    lle_err = per_param("lle_error") if "lle_error" in ds.variables else np.full(n, math.nan)
    # the impact states a sweep's Dataset carries (``impact_codes`` at these extremes and b), where it has them
    carried = per_param("impact") if "impact" in ds.variables else None

    period = np.zeros(n, dtype=int)
    label = np.empty(n, dtype=object)
    kind = np.empty(n, dtype=object)
    impact = np.empty(n, dtype=object)
    K01 = np.full(n, math.nan)
    rate = np.full(n, math.nan)
    for i in range(n):
        if int(status[i]) != 0:
            kind[i], label[i], impact[i] = "diverged", "diverged", "n/a"
            continue
        pts = np.column_stack([X[i], V[i]])
        d = decision(pts, lle[i], lle_threshold, period_rtol, max_period, lle_error=lle_err[i])
        kind[i], label[i], K01[i], rate[i] = d.kind, d.label, d.K01, d.rate
        period[i] = d.period if d.kind == "periodic" else 0
        if carried is not None and carried[i] in IMPACT_STATES:
            impact[i] = str(carried[i])
        else:
            impact[i] = (impact_state(x_min[i], x_max[i], b[i])
                         if np.isfinite([x_min[i], x_max[i], b[i]]).all() else "n/a")
    coords = {dim: ds[dim].values} if dim in ds.coords else {}
    return xr.Dataset(
        {"period": (dim, period), "label": (dim, label.astype(str)), "kind": (dim, kind.astype(str)),
         "impact": (dim, impact.astype(str)), "K01": (dim, K01), "rate": (dim, rate)},
        coords=coords,
        attrs={"lle_threshold": lle_threshold, "period_rtol": period_rtol, "max_period": max_period,
               "K01_threshold": K01_CHAOS_THRESHOLD},
    )


def sweep_summary(sweeps, symbol="") -> tuple:
    """sweep_summary(sweeps, symbol="") -> (shares DataFrame, {key: text})

    For sweep Datasets ``sweeps`` (key -> Dataset, e.g. per load): the share of the swept values by motion
    (periodic: ``sweep_labels`` finds a Poincare period up to MAX_PERIOD; non-periodic: none, i.e. chaos or
    a long transient; no exponent is used) and by impact state (the Dataset's ``impact``), one row per key,
    rounded to 3 digits; and per key one line with the periods found and where (in the swept parameter,
    printed as ``symbol``) the non-periodic values lie. Used by notebooks 02-04."""
    import pandas as pd

    labels = {k: sweep_labels(ds).to_dataframe() for k, ds in sweeps.items()}
    shares = pd.concat({
        "motion": pd.DataFrame({k: (lab["period"] > 0).map({True: "periodic", False: "non-periodic"})
                                .value_counts(normalize=True) for k, lab in labels.items()}).T,
        "impact": pd.DataFrame({k: ds["impact"].to_series().value_counts(normalize=True)
                                for k, ds in sweeps.items()}).T,
    }, axis=1).fillna(0.0).round(3)
    text = {}
    for k, lab in labels.items():
        nonperiodic = lab.index[lab["period"] == 0]
        where = f" ({symbol} from {nonperiodic.min():.4g} to {nonperiodic.max():.4g})" if len(nonperiodic) else ""
        text[k] = (f"{k}: periods found {sorted(set(lab['period'][lab['period'] > 0].tolist()))}; non-periodic "
                   f"at {len(nonperiodic)} of {len(lab)} values{where}")
    return shares, text
