"""Basin fractions along a parameter (issue 23): the fractions at light load, Omega = 2.1, against an
independent estimate and against long fixed runs of the same starts; attractor ids continuous along the
sweep with the births and deaths of the P3 window; bit-identical whatever the chunks and threads; resumable
from a store; the continued branch linked; one parameter point for the scorecard; bad input."""
import numpy as np
import pytest

import gearlib as gl
from gearlib.beyond import basins as basins_module
from gearlib.beyond.attractors import group_attractors
from gearlib.beyond.fractions import fraction_report, fractions, point_fractions, sample_states
from gearlib.engine.points import Points

LIGHT = gl.paper_params("light")
BOX = ((-3.0, 3.0), (-3.0, 3.0))


def _fixed_fractions(params, x0, v0, transient=3000, periods=400):
    """The independent estimate: a long fixed run from every start, grouped by Poincare sets; {label: f}."""
    pts = Points.of(params, Omega=np.full(len(x0), params.Omega))
    r = gl.engine.run_batch(pts, x0, v0, transient=transient, periods=periods)
    idx, _, pers = group_attractors(np.stack([r["poincare_X"], r["poincare_V"]], -1), r["status"])
    return idx, {f"P{p}": float(np.mean(idx == k)) for k, p in enumerate(pers)}


@pytest.fixture(scope="module")
def at_2_1():
    return fractions(LIGHT, "Omega", [2.1], samples=200, seed=0, progress=False)


def _present(ds, i=0):
    return {str(ds.label.values[i, a]): (float(ds.fraction.values[i, a]), float(ds.stderr.values[i, a]))
            for a in np.flatnonzero(ds.exists.values[i])}


def test_entry_point_is_basins_fractions():
    assert basins_module.fractions is fractions


@pytest.mark.slow
def test_fractions_at_2_1_agree_with_an_independent_estimate(at_2_1):
    """Other random starts in the same box (seed 1), 3000 + 400 fixed periods each, grouped by Poincare sets:
    every fraction within two combined standard errors (measured: P3 21.0 +- 2.9 % against 26.5 +- 3.1 %)."""
    got = _present(at_2_1)
    assert set(got) == {"P1", "P3"} and sum(f for f, _ in got.values()) == pytest.approx(1.0)
    x0, v0 = sample_states(BOX, 200, seed=1)
    _, ref = _fixed_fractions(LIGHT.replace(Omega=2.1), x0, v0)
    assert set(ref) == {"P1", "P3"}
    for lab, (f, se) in got.items():
        se_ref = np.sqrt(ref[lab] * (1 - ref[lab]) / 200)
        assert abs(f - ref[lab]) <= 2 * np.hypot(se, se_ref), (lab, f, ref[lab])
        assert se == pytest.approx(np.sqrt(f * (1 - f) / 200))


@pytest.mark.slow
def test_every_start_reaches_the_attractor_of_a_long_fixed_run(at_2_1):
    """The same 200 starts run for 3000 + 400 periods: the partition into attractors is the same, start by
    start (early stopping changes the work, not the answer)."""
    idx, _ = _fixed_fractions(LIGHT.replace(Omega=2.1), at_2_1.x0.values, at_2_1.v0.values)
    reached = at_2_1.reached.values[0]
    assert (reached >= 0).all()
    pairs = set(zip(reached.tolist(), idx.tolist()))
    assert len(pairs) == len(set(reached.tolist())) == len(set(idx.tolist())) == 2   # a bijection
    assert at_2_1.stopped.values.max() < 300 and at_2_1.stopped.values.mean() < 120


@pytest.mark.slow
def test_ids_are_continuous_and_the_p3_window_is_born_and_dies():
    """Omega 2.0 .. 2.2 (11 values): one P1 keeps its id at every value; the P3 of the window (P6 at 2.08, its
    doubling) is born at 2.08 and gone at 2.16 (its continued branch folds at 2.098 and 2.153); the rest
    state reaches the P3 where it exists; the continued P1 branch reaches the P1 at every value."""
    br = gl.beyond.continue_branch(LIGHT, "Omega", 2.0, 2.2, 1, n=40)
    ds = fractions(LIGHT, "Omega", np.linspace(2.0, 2.2, 11), samples=60, branches=[br], progress=False)
    labels = ds.label.values
    p1 = {int(np.flatnonzero(row == "P1")[0]) for row in labels}
    assert p1 == {0} and ds.exists.values[:, 0].all() and (ds.branch.values[:, 0] == 0).all()
    events = list(zip(ds.event_kind.values.tolist(), ds.event_id.values.tolist(),
                      np.round(ds.event_value.values, 6).tolist()))
    assert events == [("birth", 1, 2.08), ("death", 1, 2.16)]
    assert labels[4, 1] == "P6" and set(labels[5:8, 1]) == {"P3"}
    assert (ds.from_rest.values[5:8] == 1).all() and (ds.from_rest.values[:4] == 0).all()
    np.testing.assert_allclose(np.nansum(ds.fraction.values, axis=1), 1.0)
    rep = fraction_report(ds)
    assert rep["param"] == "Omega" and rep["samples"] == 60 and len(rep["values"]) == 11
    assert rep["events"] == [{"kind": "birth", "id": 1, "Omega": pytest.approx(2.08)},
                             {"kind": "death", "id": 1, "Omega": pytest.approx(2.16)}]


@pytest.mark.slow
def test_bit_identical_whatever_the_chunks_and_threads(tmp_path):
    """The same values in one chunk, in chunks of one value, on one numba thread, and resumed from a store
    (the second call computes nothing): every variable bit for bit."""
    import numba

    from gearlib.runs import executor

    vals = [2.07, 2.09, 2.11]
    kw = dict(samples=24, seed=3, progress=False)
    whole = fractions(LIGHT, "Omega", vals, **kw)
    chunked = fractions(LIGHT, "Omega", vals, chunk=1, store=tmp_path / "f.zarr", **kw)
    old = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        single = fractions(LIGHT, "Omega", vals, chunk=2, **kw)
    finally:
        numba.set_num_threads(old)
    calls = []
    real = executor._local_call
    try:
        executor._local_call = lambda *a, **k: calls.append(1) or real(*a, **k)
        again = fractions(LIGHT, "Omega", vals, chunk=1, store=tmp_path / "f.zarr", **kw)
    finally:
        executor._local_call = real
    assert calls == []
    for other in (chunked, single, again):
        for v in whole.data_vars:
            np.testing.assert_array_equal(whole[v].values, other[v].values, err_msg=v)
    assert whole.attrs["complete"] == 1


@pytest.mark.slow
def test_point_fractions_match_the_diagram(at_2_1):
    """One parameter point (the scorecard's evidence): the fractions of ``fractions`` at that value, with the
    attractor a given start reaches and the one the rest state reaches."""
    pf = point_fractions(LIGHT.replace(Omega=2.1), -1.5, 1.0, samples=200)
    got = {a["label"]: (a["fraction"], a["stderr"]) for a in pf["attractors"]}
    assert got == _present(at_2_1)
    assert pf["attractors"][pf["start"]]["label"] == "P1" and pf["attractors"][pf["rest"]]["label"] == "P3"
    assert pf["samples"] == 200 and pf["box"] == [[-3.0, 3.0], [-3.0, 3.0]]


def test_sample_states_are_common_random_numbers():
    a = sample_states(BOX, 50, 7)
    b = sample_states(BOX, 50, 7)
    assert all(np.array_equal(u, v) for u, v in zip(a, b))
    assert -3 <= a[0].min() and a[0].max() <= 3 and not np.array_equal(a[0], sample_states(BOX, 50, 8)[0])


def test_tol_runs_each_value_at_the_steps_its_probes_need():
    """``tol=``: each value at the largest step count its probe states need; the same bits as that count given
    as ``steps_per_period``; the count and the estimate recorded; below the tolerance."""
    values = [1.95, 2.1]
    a = fractions(LIGHT, "Omega", values, samples=40, tol=1e-4, progress=False)
    S = a.steps_per_period.values
    assert a.attrs["tol"] == 1e-4 and "steps_per_period" not in a.attrs and np.all(S >= 64)
    assert np.all(a.error_estimate.values <= 1e-4)
    assert a.attrs["tol_steps"] == ", ".join(f"{v}: {c}" for v, c in zip(*np.unique(S, return_counts=True)))
    # both values take one count here (64), so the diagram at that count is the same, id for id
    assert np.all(S == S[0])
    b = fractions(LIGHT, "Omega", values, samples=40, steps_per_period=int(S[0]), progress=False)
    for v in ("fraction", "reached", "stopped", "point_X", "point_V", "integrated", "from_rest"):
        assert np.array_equal(a[v].values, b[v].values, equal_nan=True), v
    tight = fractions(LIGHT, "Omega", values, samples=40, tol=1e-9, progress=False)
    assert np.all(tight.steps_per_period.values > S)   # a tighter tolerance takes more steps


@pytest.mark.parametrize("kw, field", [({"name": "mu"}, "name"), ({"samples": 0}, "samples"),
                                       ({"box": ((1.0, 1.0), (0.0, 1.0))}, "box X"), ({"box": 3}, "box"),
                                       ({"values": [-1.0]}, "Omega"), ({"values": []}, "Omega"),
                                       ({"seed": -1}, "seed"), ({"tol": 0.0}, "tol"),
                                       ({"tol": 1e-6, "steps_per_period": 128}, "both")])
def test_bad_input(kw, field):
    args = dict(name="Omega", values=[2.1]) | kw
    name, values = args.pop("name"), args.pop("values")
    with pytest.raises(ValueError, match=field):
        fractions(LIGHT, name, values, **args)
