"""CLI subcommands orbit, bifurcations, basins, fractions and map: --json prints exactly one JSON object with the keys
of the issue, matching the library; bad input is one line "error: ..." with exit status 2."""
import json
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

import gearlib as gl
from gearlib.cli import main
from gearlib.beyond.orbits import find_orbit


def _json(capsys, *argv, code=0):
    assert main(list(argv)) == code
    out = capsys.readouterr().out
    assert out.count("\n") == 1
    return json.loads(out)


def test_orbit_json_matches_find_orbit(capsys):
    out = _json(capsys, "orbit", "--load", "light", "--Omega", "1.2", "--period", "5", "--json")
    assert {"points", "multipliers", "stable", "residual"} <= set(out)
    o = find_orbit(gl.paper_params("light", Omega=1.2), 5)
    assert np.array_equal(np.array(out["points"]), o.points)
    assert out["multipliers"] == [[m.real, m.imag] for m in o.multipliers]
    assert out["stable"] is True and out["residual"] == o.residual and out["converged"] is True


def test_orbit_not_converged_exits_1_with_the_message(capsys):
    out = _json(capsys, "orbit", "--Omega", "1.2", "--period", "3", "--json", code=1)
    assert out["converged"] is False and out["stable"] is False and out["message"]


def test_bifurcations_json_is_ordered_along_the_sweep(capsys):
    out = _json(capsys, "bifurcations", "--load", "light", "--param", "zeta", "--start", "0.2", "--stop", "0.06",
                "--Omega", "1", "--json")
    pts = out["points"]
    assert [p["value"] for p in pts] == sorted((p["value"] for p in pts), reverse=True)
    assert {p["kind"] for p in pts} <= {"period-doubling", "fold", "neimark-sacker"}
    assert (pts[0]["kind"], pts[0]["period_before"], pts[0]["period_after"]) == ("period-doubling", 1, 2)
    assert all(set(p) >= {"value", "kind", "period_before", "period_after"} for p in pts)
    assert any(p["period_after"] == 4 for p in pts)


def test_bifurcations_solver_options_reach_follow(capsys):
    """--steps and --transient are follow's steps_per_period and transient: the located values are those of
    the library call with the same settings (and differ from the default resolution's)."""
    from gearlib.beyond.bifurcations import follow

    argv = ["bifurcations", "--load", "light", "--param", "zeta", "--start", "0.2", "--stop", "0.15", "--Omega", "1",
            "--max-events", "1", "--json"]
    coarse = _json(capsys, *argv, "--steps", "64", "--transient", "600")
    path = follow(gl.paper_params("light", Omega=1.0), "zeta", 0.2, 0.15, max_events=1, steps_per_period=64,
                  transient=600)
    assert [p["value"] for p in coarse["points"]] == [b.value for b in path.bifurcations]
    fine = _json(capsys, *argv)
    assert coarse["points"][0]["kind"] == fine["points"][0]["kind"] == "period-doubling"
    assert coarse["points"][0]["value"] != fine["points"][0]["value"]


def test_basins_json_and_netcdf(capsys, tmp_path):
    f = tmp_path / "b.nc"
    out = _json(capsys, "basins", "--load", "light", "--Omega", "2.1", "--n", "5", "--out", str(f), "--json")
    motions = [a["motion"] for a in out["attractors"]]
    assert sorted(motions) == ["P1", "P3"]
    assert sum(a["fraction"] for a in out["attractors"]) == pytest.approx(1.0)
    assert [len(a["points"]) for a in out["attractors"]] == [int(m[1:]) for m in motions]
    ds = xr.open_dataset(f)
    assert ds.attractor.shape == (5, 5) and list(ds.motion.values) == motions


def test_fractions_json_keys_and_netcdf(capsys, tmp_path):
    """The JSON object of the issue, key for key, equal to the library's result and to the netCDF file."""
    from gearlib.beyond.basins import fractions
    from gearlib.beyond.fractions import fraction_report

    f = tmp_path / "f.nc"
    out = _json(capsys, "fractions", "--param", "Omega", "--start", "2.08", "--stop", "2.12", "--num", "3",
                "--samples", "24", "--out", str(f), "--json", "--quiet")
    assert list(out) == ["param", "samples", "values", "events"] and out["param"] == "Omega"
    assert out["samples"] == 24 and [list(v) for v in out["values"]] == [["Omega", "attractors"]] * 3
    for v in out["values"]:
        assert v["attractors"] and sum(a["fraction"] for a in v["attractors"]) == pytest.approx(1.0)
        for a in v["attractors"]:
            assert list(a) == ["id", "label", "period", "impact", "fraction", "stderr", "point"]
            assert a["stderr"] == pytest.approx(np.sqrt(a["fraction"] * (1 - a["fraction"]) / 24))
    assert all(set(e) == {"kind", "id", "Omega"} for e in out["events"])
    ds = fractions(gl.paper_params("light"), "Omega", np.linspace(2.08, 2.12, 3), samples=24, progress=False)
    assert fraction_report(ds) == out
    assert fraction_report(xr.open_dataset(f)) == out


def test_fractions_tol_writes_the_chosen_steps(capsys, tmp_path):
    f = tmp_path / "f.nc"
    out = _json(capsys, "fractions", "--param", "Omega", "--start", "2.08", "--stop", "2.12", "--num", "2",
                "--samples", "16", "--tol", "1e-4", "--out", str(f), "--json", "--quiet")
    assert len(out["values"]) == 2
    with xr.open_dataset(f) as ds:
        assert ds.attrs["tol"] == 1e-4 and ds.steps_per_period.dims == ("Omega",)
        assert np.all(ds.error_estimate.values <= 1e-4)


@pytest.mark.slow
@pytest.mark.subprocess
def test_fractions_command_of_the_issue():
    """``fractions --param Omega --start 1.6 --stop 2.2 --num 31 --samples 100 --json``: at Omega = 2.1 a P1 and
    a P3 whose fractions add up to 1, and the P1 keeps its id wherever it exists from 1.94 on."""
    r = subprocess.run([sys.executable, "-m", "gearlib", "fractions", "--param", "Omega", "--start", "1.6", "--stop",
                        "2.2", "--num", "31", "--samples", "100", "--json", "--quiet"], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    at = {round(v["Omega"], 6): v["attractors"] for v in out["values"]}
    assert len(at) == 31 and sorted(a["label"] for a in at[2.1]) == ["P1", "P3"]
    assert sum(a["fraction"] for a in at[2.1]) == pytest.approx(1.0, abs=1e-12)
    p1 = {a["id"] for om, atts in at.items() if om >= 1.94 for a in atts if a["label"] == "P1"}
    assert len(p1) == 1


def test_map_json_and_netcdf(capsys, tmp_path):
    f = tmp_path / "m.nc"
    out = _json(capsys, "map", "--load", "light", "--x", "Omega:0.3:1.5:3", "--y", "zeta:0.05:0.1:2",
                "--transient", "200", "--periods", "60", "--lle-periods", "100", "--out", str(f), "--json")
    assert np.array(out["motion"]).shape == (3, 2) and out["x"] == "Omega" and out["y"] == "zeta"
    ds = xr.open_dataset(f)
    assert {"motion", "lle", "impact"} <= set(ds.data_vars) and ds.motion.dims == ("Omega", "zeta")
    assert ds.motion.values.tolist() == out["motion"] and ds.impact.values.tolist() == out["impact"]
    assert ds.dynamic_factor.values.tolist() == out["dynamic_factor"]       # every cell finite here


@pytest.mark.parametrize("argv, field", [
    (["orbit", "--period", "0", "--json"], "period"),
    (["bifurcations", "--param", "zeta", "--start", "0.1", "--stop", "0.1"], "stop"),
    (["bifurcations", "--param", "nope", "--start", "0.1", "--stop", "0.2"], "name"),
    (["basins", "--n", "1"], "n"),
    (["fractions", "--start", "2.0", "--stop", "2.1", "--samples", "0"], "samples"),
    (["fractions", "--start", "2.0", "--stop", "2.1", "--num", "0"], "--num"),
    (["fractions", "--start", "-1", "--stop", "2.1"], "Omega"),
    (["map", "--x", "Omega:1:1:5", "--y", "zeta:0.02:0.2:5"], "start"),
    (["map", "--x", "Omega:0.2:2.2:1", "--y", "zeta:0.02:0.2:5"], "num"),
])
def test_bad_input_is_one_line_error(capsys, argv, field):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and field in err[0]


@pytest.mark.slow
@pytest.mark.subprocess
def test_subprocess_json_only_on_stdout_and_no_traceback():
    r = subprocess.run([sys.executable, "-m", "gearlib", "orbit", "--Omega", "1.2", "--period", "5", "--json"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0 and json.loads(r.stdout)["converged"] is True and r.stdout.count("\n") == 1
    r = subprocess.run([sys.executable, "-m", "gearlib", "basins", "--n", "0"], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 2 and "Traceback" not in r.stderr and r.stderr.startswith("error: ")
