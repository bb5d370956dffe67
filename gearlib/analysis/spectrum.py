"""Amplitude spectra of responses, one series (``spectrum``) or a stack over a swept parameter
(``spectrum_3d``, the paper's 3-D spectra), in multiples of the excitation frequency Omega."""
from __future__ import annotations

import math

import numpy as np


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
