"""The engineer's operating map: motion, exponent, impact state and dynamic factor of a gear pair over pinion
speed [rpm] x total backlash [um] (or x pinion torque [N m]), and its summary: the speed windows of every row
where the pair runs smoothly, and the worst cell.

Every cell is a ``maps.motion_map`` cell (the same integration, labelling rule and exponent as ``state``) at the
dimensionless parameters of its physical values (``model.physical_fields``: Omega = rpm / the speed of Omega =
1, b = backlash / 2 b_n, Fm = (T / r_b1) / (b_n k_m)), so a cell equals ``state`` at the same physical options.
A cell is *safe* (``safe_cells``) when its motion is periodic with period 1 ("P1"), it has no double-sided
impact (no back-flank contact) and its dynamic factor (``analysis.dynamic_factor``) is below ``max_kv``.
"""
from __future__ import annotations

import math

import numpy as np
import xarray as xr

from .._validate import number
from ..analysis import peak_load
from ..model.params import Params, physical_fields, physical_scales
from .maps import motion_map
from .settings import MAX_KV

#: The second axis of an operating map: name -> the Params field it sets.
OPERATING_AXES = {"backlash_um": "b", "torque_Nm": "Fm"}
#: The motion label a safe cell has.
SAFE_MOTION = "P1"


def _values(name, v):
    a = np.asarray(v, dtype=float).ravel()
    if a.size == 0:
        raise ValueError(f"{name}=[] is empty, allowed: a value or at least two values")
    return a


def operating_map(rpm, backlash_um=None, torque_Nm=None, *, params=None, gear=None, error_um=None, zeta=None,
                  mu=None, b_n_um=None, **kwargs) -> xr.Dataset:
    """Motion, exponent, impact state and dynamic factor over pinion speed x total backlash or x pinion torque.

    Every cell is a ``maps.motion_map`` cell at the dimensionless parameters of its physical values
    (``model.physical_fields``: Omega = rpm / the speed of Omega = 1, b = backlash / 2 b_n, Fm = (T / r_b1) /
    (b_n k_m)), so a cell equals ``state`` at the same physical options (module docstring).

    Parameters
    ----------
    rpm : array_like
        Pinion speeds [rpm], at least two.
    backlash_um, torque_Nm : float or array_like, optional
        Total backlash [um] and pinion torque [N m]: one of them several values (the second axis), the other
        one value (or, with ``params``, left out: the value of ``params``).
    params : Params, optional
        The base point (e.g. the ``Params`` of ``model.load_gear``: its gear, transmission error Fa, zeta, mu,
        model readings and b_n). Without it, ``Params.from_physical`` of ``gear``, ``error_um``, ``zeta``,
        ``mu`` and ``b_n_um``; ``params`` and those keywords are exclusive.
    gear : GearPair, optional
        Without ``params``: the gear pair (default the paper's Table 1 gear).
    error_um : float, optional
        Without ``params``: the transmission error amplitude [um] (default 2).
    zeta, mu : float, optional
        Without ``params``: the damping ratio and the friction coefficient (default 0.07 each).
    b_n_um : float, optional
        Without ``params``: the length unit b_n [um] (default 10).
    **kwargs
        To ``maps.motion_map`` (transient, periods, lle_transient, lle_periods, store, scheduler, chunk,
        progress, ...).

    Returns
    -------
    xarray.Dataset
        Dims ("rpm", "backlash_um" or "torque_Nm"), the dimensionless Omega and b (or Fm) as coordinates; the
        variables of ``motion_map`` (motion, kind, period, lle, impact, dynamic_factor, x_min, x_max, Fk_min,
        Fk_max, status) plus the flags ``chaos`` and ``double_sided``. Attributes: x = "rpm", y (the second
        axis), the fixed torque_Nm or backlash_um, error_um, b_n_um, resonance_rpm (the speed of Omega = 1),
        force_unit_N (k_m b_n: Fk times it is the mesh force in N) and gear.

    Raises
    ------
    ValueError
        Both or neither second axes given as several values, fewer than two speeds, a value out of range
        (named in physical units), ``params`` with one of the keywords it replaces.

    References
    ----------
    .. [1] docs/model.md, section 9.4; docs/beyond.md, "Operating map".
    """
    given = {"gear": gear, "error_um": error_um, "zeta": zeta, "mu": mu, "b_n_um": b_n_um}
    if params is not None:
        if not isinstance(params, Params):
            raise ValueError(f"params={params!r} must be a gearlib.Params")
        extra = [k for k, v in given.items() if v is not None]
        if extra:
            raise ValueError(f"operating_map: params= gives the gear, error, zeta, mu and b_n; {', '.join(extra)}= "
                             "must be left out with it")
        base = params
    else:
        base = Params.from_physical(1000.0, 0.0, 0.0, 2.0 if error_um is None else error_um,
                                    zeta=0.07 if zeta is None else zeta, mu=0.07 if mu is None else mu, gear=gear,
                                    b_n_um=10.0 if b_n_um is None else b_n_um)
    rpm = _values("rpm", rpm)
    if rpm.size < 2:
        raise ValueError(f"rpm has {rpm.size} value, allowed: at least 2 (the speed axis of the map)")
    axes = {name: (None if v is None else _values(name, v)) for name, v in
            (("backlash_um", backlash_um), ("torque_Nm", torque_Nm))}
    several = [n for n, v in axes.items() if v is not None and v.size > 1]
    if len(several) != 1:
        got = ", ".join(f"{n}: {'none' if v is None else v.size}" for n, v in axes.items())
        raise ValueError("operating_map: give one of backlash_um, torque_Nm as the second axis (several values) and "
                         f"the other as one value; got {got}")
    yname = several[0]
    fixed_name = next(n for n in OPERATING_AXES if n != yname)
    fixed = axes[fixed_name]
    if fixed is None and params is None:
        raise ValueError(f"operating_map: {fixed_name} is needed (one value), or params= to take it from")
    if fixed is not None:
        base = base.replace_physical(**{fixed_name: float(fixed[0])})
    yfield = OPERATING_AXES[yname]
    om = physical_fields(base.gear, base.b_n, rpm=rpm)["Omega"]
    yv = physical_fields(base.gear, base.b_n, **{yname: axes[yname]})[yfield]
    ds = motion_map(base, ("Omega", om), (yfield, yv), **kwargs)
    ds = ds.rename({"Omega": "rpm", yfield: yname}).assign_coords(
        {"rpm": rpm, yname: axes[yname], "Omega": ("rpm", om), yfield: (yname, yv)})
    ds["chaos"] = ds["kind"] == "chaotic"
    ds["double_sided"] = ds["impact"] == "double-sided"
    ph = base.physical()
    scales = physical_scales(base.gear, base.b_n)
    fixed_value = ph["pinion_torque_Nm"] if fixed_name == "torque_Nm" else ph["backlash_um"]
    ds.attrs.update({"x": "rpm", "y": yname, fixed_name: float(fixed_value), "error_um": float(ph["error_um"]),
                     "b_n_um": float(base.b_n * 1e6), "resonance_rpm": float(scales["rpm"]),
                     "rpm_per_Omega": float(scales["rpm"]), "force_unit_N": float(ph["k_m_N_per_m"] * base.b_n),
                     "gear": str(base.gear)})
    return ds


def safe_cells(ds, max_kv: float = MAX_KV) -> xr.DataArray:
    """The safe cells of an operating map (or any ``motion_map``).

    Parameters
    ----------
    ds : xarray.Dataset
        A map with motion, impact and dynamic_factor.
    max_kv : float, default 1.5
        The threshold of the dynamic factor (``beyond.settings.MAX_KV``).

    Returns
    -------
    xarray.DataArray
        Bool: motion "P1" (periodic with period 1), impact not "double-sided", dynamic factor below ``max_kv``.

    Raises
    ------
    ValueError
        For ``max_kv`` not a finite number > 0 (NaN would make no cell safe).

    References
    ----------
    .. [1] docs/model.md, section 9.4.
    """
    max_kv = number("max_kv", max_kv, 0.0, None, lo_open=True)
    return (ds["motion"] == SAFE_MOTION) & (ds["impact"] != "double-sided") & (ds["dynamic_factor"] < max_kv)


def _intervals(x, mask):
    """[[lo, hi], ...]: the x values of the first and last cell of every run of True in ``mask``."""
    out, start = [], None
    for i, m in enumerate(mask):
        if m and start is None:
            start = i
        if start is not None and (not m or i == len(mask) - 1):
            end = i if m else i - 1
            out.append([float(x[start]), float(x[end])])
            start = None
    return out


def safe_windows(ds, max_kv: float = MAX_KV) -> list:
    """The speed windows of every row of an operating map where the pair runs safely.

    Parameters
    ----------
    ds : xarray.Dataset
        An ``operating_map``.
    max_kv : float, default 1.5
        The threshold of the dynamic factor (``safe_cells``).

    Returns
    -------
    list of dict
        [{<y name>: value, "rpm": [[lo, hi], ...]}, ...], one per backlash (torque) value: the speeds of the
        first and the last cell of every run of consecutive safe cells.

    References
    ----------
    .. [1] docs/model.md, section 9.4.
    """
    y = ds.attrs["y"]
    safe = safe_cells(ds, max_kv).transpose("rpm", y).values
    x = ds["rpm"].values
    return [{y: float(v), "rpm": _intervals(x, safe[:, j])} for j, v in enumerate(ds[y].values)]


def worst_cell(ds):
    """The cell of an operating map with the largest dynamic factor.

    Parameters
    ----------
    ds : xarray.Dataset
        An ``operating_map``.

    Returns
    -------
    dict or None
        rpm, the second axis' value, motion, impact, lle, dynamic_factor and max_dynamic_force_N (the largest
        mesh force in the direction of the load, in N); None when no cell has a finite dynamic factor.
    """
    kv = ds["dynamic_factor"].transpose("rpm", ds.attrs["y"])
    vals = kv.values
    if not np.any(np.isfinite(vals)):
        return None
    i, j = np.unravel_index(int(np.nanargmax(vals)), vals.shape)
    c = ds.isel(rpm=int(i), **{ds.attrs["y"]: int(j)})
    lle = float(c["lle"])
    fk = peak_load(float(c["Fk_min"]), float(c["Fk_max"]), float(c["Fm"] if "Fm" in c.coords else ds.attrs["Fm"]))
    return {"rpm": float(c["rpm"]), ds.attrs["y"]: float(c[ds.attrs["y"]]), "motion": str(c["motion"].values),
            "impact": str(c["impact"].values), "lle": lle if math.isfinite(lle) else None,
            "dynamic_factor": float(c["dynamic_factor"]), "max_dynamic_force_N": fk * ds.attrs["force_unit_N"]}


def operating_report(ds, max_kv: float = MAX_KV) -> dict:
    """The engineer's summary of an operating map (what ``operating-map --json`` prints).

    Parameters
    ----------
    ds : xarray.Dataset
        An ``operating_map``.
    max_kv : float, default 1.5
        The threshold of the dynamic factor.

    Returns
    -------
    dict
        "safe" (``safe_windows``), "worst" (``worst_cell``), "max_kv", "x", "y", the fixed torque_Nm or
        backlash_um, "resonance_rpm", "cells", "safe_cells", "counts" (cells per motion label),
        "impact_counts" and "diverged".
    """
    y = ds.attrs["y"]
    fixed = next(n for n in OPERATING_AXES if n != y)
    labels, counts = np.unique(ds["motion"].values, return_counts=True)
    imp, icounts = np.unique(ds["impact"].values, return_counts=True)
    return {"safe": safe_windows(ds, max_kv), "worst": worst_cell(ds), "max_kv": float(max_kv), "x": "rpm", "y": y,
            fixed: ds.attrs[fixed], "resonance_rpm": ds.attrs["resonance_rpm"], "cells": int(ds["motion"].size),
            "safe_cells": int(safe_cells(ds, max_kv).sum()),
            "counts": {str(k): int(c) for k, c in zip(labels, counts)},
            "impact_counts": {str(k): int(c) for k, c in zip(imp, icounts)},
            "diverged": int((ds["status"] != 0).sum())}
