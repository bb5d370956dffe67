"""The operating map (``gearlib.beyond.operating``): a cell equals ``state`` at the same physical values, on
either second axis; its dimensionless coordinates are ``model.physical_fields`` of its physical ones; the safe
windows and the worst cell follow their definitions on a map built by hand; bad axes are clear errors."""
import numpy as np
import pytest
import xarray as xr

import gearlib as gl
from gearlib.beyond.operating import operating_map, operating_report, safe_cells, safe_windows, worst_cell
from gearlib.cli.state import state_report
from gearlib.model import physical_fields

KW = dict(transient=60, periods=20, lle_transient=0, lle_periods=20, progress=False)


@pytest.mark.parametrize("axis", ["backlash_um", "torque_Nm"])
def test_cells_equal_state_at_the_same_physical_values(axis):
    gear, p = gl.load_gear("examples/stage_31_62_m4.toml")
    values = {"backlash_um": [20.0, 120.0], "torque_Nm": [50.0, 300.0]}[axis]
    ds = operating_map([1500.0, 5000.0], params=p, **{axis: values}, **KW)
    assert ds.attrs["x"] == "rpm" and ds.attrs["y"] == axis and ds["motion"].dims == ("rpm", axis)
    for rpm in ds.rpm.values:
        for v in ds[axis].values:
            c = ds.sel(rpm=rpm, **{axis: v})
            q = p.replace_physical(rpm=float(rpm), **{axis: float(v)})
            rep = state_report(q, transient=60, periods=20)
            assert rep["motion"] == str(c.motion.values) and rep["impact"] == str(c.impact.values)
            assert rep["Fk_max"] == float(c.Fk_max) and rep["physical"]["dynamic_factor"] == float(c.dynamic_factor)
    f = physical_fields(gear, p.b_n, rpm=ds.rpm.values, **{axis: ds[axis].values})
    assert ds.Omega.values.tolist() == f["Omega"].tolist()
    field = {"backlash_um": "b", "torque_Nm": "Fm"}[axis]
    assert ds[field].values.tolist() == f[field].tolist()


def test_the_call_of_earlier_versions_still_works():
    ds = operating_map([20000.0, 40000.0], [10.0, 20.0, 30.0], 70.0, **KW)
    q = gl.Params.from_physical(40000.0, 70.0, 30.0)
    c = ds.sel(rpm=40000.0, backlash_um=30.0)
    assert float(c.Omega) == q.Omega and float(c.b) == q.b
    assert ds.attrs["Fm"] == q.Fm and ds.chaos.dtype == bool and ds.double_sided.shape == (2, 3)
    assert ds.attrs["torque_Nm"] == pytest.approx(70.0, rel=1e-14)


@pytest.mark.parametrize("kwargs, match", [
    (dict(rpm=[1000.0, 2000.0], backlash_um=[10.0, 20.0], torque_Nm=[50.0, 60.0]), "give one of backlash_um"),
    (dict(rpm=[1000.0, 2000.0], backlash_um=10.0, torque_Nm=50.0), "give one of backlash_um"),
    (dict(rpm=[1000.0], backlash_um=[10.0, 20.0], torque_Nm=50.0), "rpm has 1 value"),
    (dict(rpm=[1000.0, 2000.0], backlash_um=[10.0, 20.0]), "torque_Nm is needed"),
    (dict(rpm=[1000.0, -2000.0], backlash_um=[10.0, 20.0], torque_Nm=50.0), "rpm=-2000.0 is out of range"),
    (dict(rpm=[1000.0, 2000.0], backlash_um=[10.0, 20.0], params=gl.paper_params("light"), zeta=0.1),
     "zeta= must be left out"),
])
def test_bad_axes(kwargs, match):
    with pytest.raises(ValueError, match=match):
        operating_map(**kwargs)


def _hand_map():
    """rpm 1000..5000 x backlash 10, 20: motion, impact and dynamic factor chosen to test each condition."""
    rpm, bl = np.array([1000.0, 2000.0, 3000.0, 4000.0, 5000.0]), np.array([10.0, 20.0])
    motion = np.array([["P1", "P1"], ["P1", "P2"], ["P1", "P1"], ["chaos", "P1"], ["P1", "P1"]])
    impact = np.array([["none", "none"], ["none", "none"], ["double-sided", "none"], ["double-sided", "single-sided"],
                       ["none", "none"]])
    kv = np.array([[1.1, 1.2], [1.4, 1.3], [1.2, 1.6], [3.0, 1.45], [1.49, 1.51]])
    dims = ("rpm", "backlash_um")
    ds = xr.Dataset({"motion": (dims, motion), "impact": (dims, impact), "dynamic_factor": (dims, kv),
                     "lle": (dims, np.full(kv.shape, -0.1)), "Fk_max": (dims, kv * 0.5), "Fk_min": (dims, kv * 0.0),
                     "status": (dims, np.zeros(kv.shape, int))}, coords={"rpm": rpm, "backlash_um": bl})
    ds.attrs.update(x="rpm", y="backlash_um", torque_Nm=100.0, Fm=0.5, resonance_rpm=7000.0, force_unit_N=1e4)
    return ds


def test_safe_windows_and_worst_cell_by_hand():
    ds = _hand_map()
    assert safe_cells(ds).values.tolist() == [[True, True], [True, False], [False, False], [False, True],
                                              [True, False]]
    assert safe_windows(ds) == [{"backlash_um": 10.0, "rpm": [[1000.0, 2000.0], [5000.0, 5000.0]]},
                                {"backlash_um": 20.0, "rpm": [[1000.0, 1000.0], [4000.0, 4000.0]]}]
    assert safe_windows(ds, max_kv=1.25)[0]["rpm"] == [[1000.0, 1000.0]]
    w = worst_cell(ds)
    assert w == {"rpm": 4000.0, "backlash_um": 10.0, "motion": "chaos", "impact": "double-sided", "lle": -0.1,
                 "dynamic_factor": 3.0, "max_dynamic_force_N": 1.5e4}
    rep = operating_report(ds)
    assert rep["safe"] == safe_windows(ds) and rep["worst"] == w and rep["safe_cells"] == 5 and rep["cells"] == 10
    assert rep["counts"] == {"P1": 8, "P2": 1, "chaos": 1} and rep["torque_Nm"] == 100.0


@pytest.mark.parametrize("max_kv", [0.0, -1.0, float("nan"), float("inf")])
def test_a_threshold_that_makes_no_cell_safe_is_refused(max_kv):
    ds = xr.Dataset({"motion": ("c", ["P1"]), "impact": ("c", ["none"]), "dynamic_factor": ("c", [1.1])})
    assert bool(safe_cells(ds, 1.5).all())
    with pytest.raises(ValueError, match="max_kv"):
        safe_cells(ds, max_kv)
