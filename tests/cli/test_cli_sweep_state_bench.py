"""CLI subcommands state, sweep and bench; the benchmark's keys (at a tiny size: speed itself is measured
by `make bench`, never asserted in a test); a sweep spread over a dask client equals the local sweep."""
import json
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

import gearlib as gl
from gearlib import bench
from gearlib.analysis import classify
from gearlib.bench import settings as bench_settings

pytestmark = pytest.mark.filterwarnings("ignore::gearlib.runs.sweeps.ShortRecordWarning")


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "gearlib", *args], capture_output=True, text=True, timeout=300)


@pytest.mark.subprocess
def test_state_json_matches_classify():
    r = _cli("state", "--load", "light", "--Omega", "1.2", "--transient", "300", "--periods", "100", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert set(out) >= {"motion", "period", "impact", "lle", "Fk_min", "Fk_max"}
    m = classify(gl.simulate(gl.paper_params("light", Omega=1.2), 300, 100, method="fast"))
    assert out["motion"] == m.label and out["impact"] == m.impact and out["period"] == m.period
    assert out["lle"] == pytest.approx(m.lle, rel=1e-12)


@pytest.mark.subprocess
@pytest.mark.parametrize("args, field", [
    (["state", "--Omega", "-1"], "Omega"),
    (["state", "--Omega", "1", "--zeta", "-0.1"], "zeta"),
    (["state", "--Omega", "1", "--damping", "xyz"], "damping"),
    (["sweep", "--param", "nope", "--start", "0", "--stop", "1", "--num", "3"], "name"),
    (["sweep", "--param", "b", "--start", "-1", "--stop", "1", "--num", "3"], "b"),
])
def test_bad_arguments_one_line_error(args, field):
    r = _cli(*args)
    assert r.returncode != 0
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error:") and field in lines[0]
    assert "Traceback" not in r.stderr


@pytest.mark.slow
@pytest.mark.subprocess
def test_sweep_writes_netcdf(tmp_path):
    out = tmp_path / "f.nc"
    r = _cli("sweep", "--load", "light", "--param", "Omega", "--start", "0.5", "--stop", "1.5", "--num", "12",
             "--transient", "50", "--periods", "10", "--out", str(out), "--quiet", "--json")
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)      # one JSON object (with or without --json)
    assert summary["num"] == 12 and summary["diverged"] == 0
    ds = xr.load_dataset(out)
    ref = gl.sweep(gl.paper_params("light"), "Omega", np.linspace(0.5, 1.5, 12), transient=50, periods=10,
                   progress=False)
    assert np.array_equal(ds.poincare_X.values, ref.poincare_X.values)


def test_bench_keys(monkeypatch):
    monkeypatch.setattr(bench_settings, "BENCH_TRANSIENT", 5)
    monkeypatch.setattr(bench_settings, "BENCH_PERIODS", 4)
    monkeypatch.setattr(bench_settings, "SWEEP_POINTS", 16)
    r = bench.run(quick=True, explore=False, maps=False, runs=False, frontier=False, fractions=False)
    for k in ("ratio_vs_solve_ivp", "sweep_1000_s", "steps_per_s_per_core", "fast_error", "solve_ivp_error"):
        assert np.isfinite(r[k]) and r[k] > 0, k
    assert r["fast_error"] < r["solve_ivp_error"]  # fast RK4 at 256 steps beats RK45 at rtol 1e-6
    assert "ratio vs solve_ivp" in bench.format_report(r)


@pytest.mark.slow
def test_bench_fractions_keys():
    """The mapper's benchmark (issue 23): its keys, the same grid with and without early stopping, and the
    periods integrated (the time ratio is the benchmark's to measure, not a test's)."""
    from gearlib.bench import fractions as bench_fractions

    r = bench_fractions.run(quick=True)
    for k in ("fractions_speedup", "fractions_time_ratio", "fractions_periods_ratio", "fractions_21x50_s"):
        assert np.isfinite(r[k]) and r[k] > 0, k
    assert r["fractions_speedup"] == min(r["fractions_time_ratio"], r["fractions_periods_ratio"])
    assert r["fractions_grid_equal"] == r["fractions_grid_cells"] == 1600 and r["fractions_max_z"] == 0.0
    assert r["fractions_periods_fixed"] == 1600 * 1200 + 2 * 800 and r["fractions_periods_ratio"] > 5
    assert "fractions_speedup" in bench_fractions.format_report(r)


@pytest.mark.subprocess
def test_sweep_on_dask_client_equals_local():
    distributed = pytest.importorskip("distributed")
    values = np.linspace(0.4, 1.6, 10)
    p = gl.paper_params("light")
    local = gl.sweep(p, "Omega", values, transient=40, periods=8, progress=False)
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=1, dashboard_address=None) as c:
        remote = gl.sweep(p, "Omega", values, transient=40, periods=8, scheduler=c, chunk=3)  # 4 chunks
        with pytest.raises(ValueError, match="client= was renamed, use scheduler="):
            gl.sweep(p, "Omega", values, client=c)
    for v in ("poincare_X", "poincare_V", "x_min", "x_max", "status", "impact", "final_X"):
        assert np.array_equal(local[v].values, remote[v].values), v


@pytest.mark.parametrize("args", [["state", "--tol", "1e-6", "--steps", "64"],
                                  ["sweep", "--param", "Omega", "--start", "1", "--stop", "2", "--tol", "1e-6",
                                   "--steps", "128"],
                                  # the default's value: argparse let it through beside --tol when it was the default
                                  ["state", "--steps", "256", "--tol", "1e-6"],
                                  ["sweep", "--param", "Omega", "--start", "1", "--stop", "2", "--steps", "256",
                                   "--tol", "1e-6"]])
def test_tol_and_steps_together_are_one_error_line(args, capsys):
    from gearlib.cli import main

    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error:") and "--tol" in err[0] and "--steps" in err[0]


def test_state_with_tol_reports_the_chosen_steps(capsys):
    from gearlib.cli import main

    assert main(["state", "--Omega", "1.2", "--transient", "40", "--periods", "10", "--tol", "1e-7", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["steps_per_period"] in (64, 128, 256, 512) and out["error_estimate"] <= 1e-7
    assert main(["state", "--tol", "0.5"]) == 2
    assert "tol=0.5 is out of range" in capsys.readouterr().err


def test_time_at_error_interpolates_and_extrapolates_in_log_log():
    from gearlib.bench.work_precision import time_at_error

    pts = [(1.0, 1e-2), (4.0, 1e-4), (16.0, 1e-6)]          # time ~ error^(-1/2): second order
    t, ex = time_at_error(pts, 1e-5)
    assert t == pytest.approx(8.0) and not ex
    t, ex = time_at_error(pts, 1e-8)                        # beyond the most accurate: its slope
    assert t == pytest.approx(64.0) and ex
    assert np.isnan(time_at_error([(1.0, 1e-3)], 1e-4)[0])


@pytest.mark.slow
def test_work_precision_keys(monkeypatch):
    """The frontier's keys and their consistency at a tiny size (speed itself is measured by make bench)."""
    from gearlib.bench import work_precision as wp

    for name, value in (("SWEEP_TRANSIENT", 4), ("SWEEP_PERIODS", 2)):
        monkeypatch.setattr(bench_settings, name, value)
    monkeypatch.setattr(wp, "WP_TRANSIENT", 5)
    monkeypatch.setattr(wp, "WP_PERIODS", 4)
    r = wp.run(quick=True, points=20, lsoda_points=2)
    rows = {(w["method"], w["setting"]): w for w in r["work_precision"]}
    assert {m for m, _ in rows} == {"gearlib", "simd_rk4", "plain_rk4", "lsoda"}
    assert {s for m, s in rows if m == "gearlib"} == {"steps=64", "steps=128", "steps=256", "steps=512", "tol=0.0001",
                                                     "tol=1e-06", "tol=1e-08"}
    for w in r["work_precision"]:
        assert set(w) >= {"method", "setting", "time_s", "median_error", "max_error"} and w["time_s"] > 0
        assert 0 <= w["median_error"] <= w["max_error"]
    assert set(r["speedup_at_equal_error"]) == {"simd_rk4", "lsoda"} == set(r["extrapolated"])
    g = rows[("gearlib", "steps=256")]
    assert r["per_step_vs_simd_rk4"] == pytest.approx(g["time_s"] / rows[("simd_rk4", "steps=256")]["time_s"])
    assert g["median_error"] < rows[("simd_rk4", "steps=256")]["median_error"] / 100   # first order at the kinks
    assert "work-precision frontier" in wp.format_report(r)
