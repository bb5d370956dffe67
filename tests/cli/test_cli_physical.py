"""The command line in engineering units: --gear FILE and --rpm, --torque-Nm, --backlash-um, --error-um on the
subcommands; a state given physically gives the same numbers as the same state given dimensionlessly; mixing
both forms of a quantity, or a bad gear file, is one line and exit 2 before any computation; `geometry --gear`
has the ISO 6336 values; `sweep --param rpm`; `operating-map` and its summary."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import gearlib as gl
from gearlib.cli import main
from gearlib.model import iso6336, physical_scales

ROOT = Path(__file__).resolve().parents[2]
STAGE = str(ROOT / "examples" / "stage_31_62_m4.toml")
EXAMPLES = [str(ROOT / "examples" / f) for f in ("paper_gear.toml", "stage_18_53_m3.toml", "stage_31_62_m4.toml")]
SHORT = ["--transient", "100", "--periods", "40"]

pytestmark = pytest.mark.filterwarnings("ignore::gearlib.runs.sweeps.ShortRecordWarning")


def _json(capsys, *argv):
    assert main(list(argv)) == 0
    return json.loads(capsys.readouterr().out)


def test_state_physical_equals_dimensionless(capsys):
    """The done-when line: state --gear <industrial> --rpm 3000 --torque-Nm 300 --backlash-um 60 --json prints
    motion, impact and physical.dynamic_factor, and the same state through --Omega, --Fm, --b, --Fa (values of
    Params.from_physical, printed to 17 digits) gives the same JSON, every number."""
    phys = _json(capsys, "state", "--gear", STAGE, "--rpm", "3000", "--torque-Nm", "300", "--backlash-um", "60",
                 "--json", *SHORT)
    gear, p0 = gl.load_gear(STAGE)
    q = gl.Params.from_physical(3000.0, 300.0, 60.0, 5.0, gear=gear, zeta=p0.zeta, mu=p0.mu)
    dimless = _json(capsys, "state", "--gear", STAGE, "--Omega", repr(q.Omega), "--Fm", repr(q.Fm), "--b", repr(q.b),
                    "--Fa", repr(q.Fa), "--json", *SHORT)
    assert phys == dimless
    assert phys["motion"] and phys["impact"] in ("none", "single-sided", "double-sided")
    ph = phys["physical"]
    assert ph["rpm"] == pytest.approx(3000.0, rel=1e-14) and ph["backlash_um"] == pytest.approx(60.0, rel=1e-14)
    assert ph["dynamic_factor"] == pytest.approx(ph["max_dynamic_force_N"] / ph["static_force_N"], rel=1e-14)
    assert ph["nominal_force_N"] == pytest.approx(300.0 / gear.rb1, rel=1e-12)        # T / r_b1
    assert ph["mesh_frequency_Hz"] == pytest.approx(31 * 3000 / 60, rel=1e-12)       # z1 n / 60
    assert ph["resonance_rpm"] == physical_scales(gear)["rpm"]
    assert phys["dimensionless"]["Omega"] == q.Omega and phys["dimensionless"]["b_n"] == 1e-5


def test_state_of_the_paper_gear_file_is_the_default_state(capsys):
    a = _json(capsys, "state", "--gear", EXAMPLES[0], "--json", *SHORT)
    b = _json(capsys, "state", "--json", *SHORT)
    assert a == b and a["physical"]["rpm"] == pytest.approx(39211.67, rel=1e-6)


@pytest.mark.parametrize("argv, needle", [
    (["state", "--rpm", "3000", "--Omega", "1"], "--rpm and --Omega give the same quantity (pinion speed)"),
    (["state", "--torque-Nm", "30", "--Fm", "0.1"], "--torque-Nm and --Fm give the same quantity"),
    (["sweep", "--param", "Omega", "--start", "1", "--stop", "2", "--backlash-um", "30", "--b", "1"],
     "--backlash-um and --b"),
    (["orbit", "--period", "1", "--error-um", "2", "--Fa", "0.2"], "--error-um and --Fa"),
    (["state", "--gear", STAGE, "--load", "heavy"], "--load picks a paper load case"),
    (["map", "--gear", "missing.toml", "--x", "Omega:0.5:1:2", "--y", "b:0.5:1:2"], "missing.toml: no such gear file"),
    (["bifurcations", "--gear", str(ROOT / "pyproject.toml"), "--param", "Omega", "--start", "1", "--stop", "1.1"],
     "pyproject.toml: unknown table"),
    (["basins", "--rpm", "-3"], "rpm=-3.0 is out of range"),
    (["geometry", "--gear", STAGE, "--z1", "12"], "z1=12 undercuts"),
])
def test_mixed_options_and_bad_gear_files_are_one_line_exit_2(capsys, argv, needle):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1 and needle in err, err


@pytest.mark.parametrize("path", EXAMPLES)
def test_geometry_of_a_gear_file_has_the_iso_values(capsys, path):
    d = _json(capsys, "geometry", "--gear", path, "--json")
    gear, p = gl.load_gear(path)
    iso = iso6336.method_b(gear, p.physical()["pinion_torque_Nm"])
    assert (d["z1"], d["z2"], d["I1_kg_mm2"]) == (gear.z1, gear.z2, gear.I1_kg_mm2)
    for key in ("c_prime_N_per_mm_um", "c_gamma_alpha_N_per_mm_um", "n_E1_rpm", "line_load_N_per_mm"):
        assert d[f"iso6336_{key}"] == iso[key], key
    assert d["resonance_rpm"] == physical_scales(gear)["rpm"]
    assert d["resonance_over_iso"] == pytest.approx((d["k_mean_over_iso"]) ** 0.5, rel=1e-12)
    assert d["iso6336_c_prime_valid"] is (iso["line_load_N_per_mm"] >= 100)


def test_geometry_options_change_the_files_pair(capsys):
    d = _json(capsys, "geometry", "--gear", STAGE, "--face-width", "20", "--json")
    full = _json(capsys, "geometry", "--gear", STAGE, "--json")
    assert d["face_width_mm"] == 20.0 and d["z1"] == 31
    assert d["k_mean_N_per_m"] == pytest.approx(full["k_mean_N_per_m"] / 2, rel=1e-9)


def test_sweep_in_rpm(tmp_path, capsys):
    out = tmp_path / "s.nc"
    rep = _json(capsys, "sweep", "--gear", STAGE, "--param", "rpm", "--start", "500", "--stop", "6000", "--num", "4",
                "--out", str(out), "--quiet", *SHORT)
    assert rep["param"] == "rpm" and rep["num"] == 4
    with xr.open_dataset(out) as ds:
        np.testing.assert_array_equal(ds.rpm.values, np.linspace(500, 6000, 4))
        gear, p = gl.load_gear(STAGE)
        np.testing.assert_array_equal(ds.Omega.values, np.linspace(500, 6000, 4) / physical_scales(gear)["rpm"])
        assert ds.attrs["physical_name"] == "rpm" and np.all(np.isfinite(ds.dynamic_factor.values))


def test_operating_map_json(tmp_path, capsys):
    rep = _json(capsys, "operating-map", "--gear", STAGE, "--rpm", "1000:5000:3", "--backlash-um", "20:100:2",
                "--torque-Nm", "300", "--json", "--quiet", "--png", str(tmp_path / "m.png"), *SHORT)
    assert [r["backlash_um"] for r in rep["safe"]] == [20.0, 100.0]
    for row in rep["safe"]:
        assert all(1000 <= lo <= hi <= 5000 for lo, hi in row["rpm"])
    assert set(rep["worst"]) == {"rpm", "backlash_um", "motion", "impact", "lle", "dynamic_factor",
                                 "max_dynamic_force_N"}
    assert rep["max_kv"] == 1.5 and rep["cells"] == 6 and rep["torque_Nm"] == pytest.approx(300.0, rel=1e-14)
    assert (tmp_path / "m.png").stat().st_size > 5000
    rep2 = _json(capsys, "operating-map", "--gear", STAGE, "--rpm", "1000:5000:3", "--torque-Nm", "100:300:2",
                 "--json", "--quiet", "--max-kv", "1.2", *SHORT)
    assert rep2["y"] == "torque_Nm" and [r["torque_Nm"] for r in rep2["safe"]] == [100.0, 300.0]
    assert rep2["backlash_um"] == pytest.approx(60.0, rel=1e-14) and rep2["max_kv"] == 1.2


def test_operating_map_with_tol_records_the_chosen_steps(tmp_path, capsys):
    out = tmp_path / "m.nc"
    rep = _json(capsys, "operating-map", "--gear", STAGE, "--rpm", "1000:5000:3", "--backlash-um", "20:100:2",
                "--torque-Nm", "300", "--tol", "1e-4", "--out", str(out), "--json", "--quiet", *SHORT)
    assert rep["cells"] == 6
    with xr.open_dataset(out) as ds:
        assert ds.attrs["tol"] == 1e-4 and ds.steps_per_period.shape == (3, 2)
        assert np.all(ds.error_estimate.values <= 1e-4) and np.all(ds.steps_per_period.values >= 64)


def test_operating_map_text(capsys):
    assert main(["operating-map", "--rpm", "20000:40000:2", "--backlash-um", "10:30:2", "--torque-Nm", "70",
                 "--quiet", *SHORT]) == 0
    out = capsys.readouterr().out
    assert "safe (P1, no double-sided impact, K_v < 1.5)" in out and "worst cell:" in out


@pytest.mark.parametrize("argv, needle", [
    (["--rpm", "1000", "--backlash-um", "20:200:2"], "--rpm=1000.0 is one value"),
    (["--rpm", "1000:2000:2", "--backlash-um", "20:200:2", "--torque-Nm", "10:20:2"], "got 2 ranges"),
    (["--rpm", "1000:2000:2", "--backlash-um", "20"], "got 0 ranges"),
    (["--rpm", "1000:2000:1", "--backlash-um", "20:40:2"], "start:stop:num with num >= 2"),
    (["--rpm", "1000:2000:2", "--backlash-um", "20:40:2", "--max-kv", "0"], "--max-kv=0.0"),
    (["--rpm", "1000:2000:2", "--backlash-um", "20:40:2", "--max-kv", "nan"], "--max-kv=nan"),
    (["--rpm", "1000:2000:2", "--backlash-um", "20:40:2", "--max-kv", "inf"], "--max-kv=inf"),
    (["--rpm", "1000:2000:2", "--backlash-um", "20:40:2", "--error-um", "2", "--Fa", "0.2"], "--error-um and --Fa"),
])
def test_operating_map_bad_options(capsys, argv, needle):
    assert main(["operating-map", *argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and needle in err, err


@pytest.mark.subprocess
def test_operating_map_done_when_command_runs(tmp_path):
    """The issue's command (at a reduced resolution here; the full one is timed in docs/beyond.md)."""
    r = subprocess.run([sys.executable, "-m", "gearlib", "operating-map", "--gear", STAGE, "--rpm", "500:6000:6",
                        "--backlash-um", "20:200:3", "--torque-Nm", "300", "--json", "--quiet", *SHORT],
                       capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    rep = json.loads(r.stdout)
    assert len(rep["safe"]) == 3 and rep["worst"]["dynamic_factor"] >= 1.0


def test_operating_map_resumes_from_its_store(tmp_path, capsys):
    """operating-map is a long run like map: with --store a second run reads the finished cells (same bits)
    and --out is the netCDF of the map."""
    argv = ["operating-map", "--gear", STAGE, "--rpm", "1000:5000:3", "--backlash-um", "20:100:2", "--json",
            "--quiet", "--store", str(tmp_path / "m.zarr"), *SHORT]
    first = _json(capsys, *argv, "--out", str(tmp_path / "m.nc"))
    again = _json(capsys, *argv)
    assert {k: v for k, v in first.items() if k != "out"} == {k: v for k, v in again.items() if k != "out"}
    with xr.open_dataset(tmp_path / "m.nc") as ds:
        assert ds.dynamic_factor.dims == ("rpm", "backlash_um") and ds.attrs["y"] == "backlash_um"
