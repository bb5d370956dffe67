"""The findings of the hostile probe of the command line (issue 21, item 7): every bad input is one clear line
(``error: ...``, exit 2; a warning ``warning: ...``) or a correct result, never a traceback, a silent wrong
answer or a stall. In-process (``gearlib.cli.main``) where that suffices; the tests that need a process of
their own (stdout, interpreter exit, Dask's teardown) are marked ``subprocess``."""
import os
import signal
import subprocess
import sys
import time
import warnings

import pytest

from gearlib.cli import main

pytestmark = pytest.mark.filterwarnings("ignore::gearlib.runs.sweeps.ShortRecordWarning")

QUICK = ["--transient", "2", "--periods", "2"]
SWEEP = ["sweep", "--param", "Omega", "--start", "0.5", "--stop", "1.0", "--num", "3", "--quiet", *QUICK]


def run(capsys, *argv):
    """(exit status, stdout, stderr lines) of ``python -m gearlib argv`` run in this process."""
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err.splitlines()


def one_error(capsys, *argv, match):
    code, out, err = run(capsys, *argv)
    assert code == 2, (code, out, err)
    assert len(err) == 1 and err[0].startswith("error: ") and match in err[0], err
    assert out == ""
    return err[0]


def test_geometry_absurd_module(capsys):
    one_error(capsys, "geometry", "--module", "1e300", match="module_mm=1e+300 is out of range, allowed range (0, ")


def test_state_with_one_period_warns_once(capsys):
    code, out, err = run(capsys, "state", "--transient", "20", "--periods", "1")
    assert code == 0 and out
    warn = [line for line in err if line.startswith("warning: ")]
    assert len(warn) == 1 and "--periods=1 is below 2 x analysis.MAX_PERIOD = 128" in warn[0], err
    assert "the motion label of this state is unreliable" in warn[0]
    assert all(line.startswith("warning: ") for line in err), err


def test_sweep_of_an_empty_range_is_refused(capsys):
    one_error(capsys, "sweep", "--param", "Omega", "--start", "1", "--stop", "1", "--num", "20", *QUICK,
              match="--start = --stop = 1.0 with --num 20, allowed: a range with --start != --stop (or --num 1)")


@pytest.mark.parametrize("argv, option", [
    (["sweep", "--param", "Omega", "--Omega", "1.0", "--start", "0.5", "--stop", "1", "--num", "3", *QUICK], "--Omega"),
    (["map", "--x", "Omega:0.5:1:2", "--y", "zeta:0.05:0.1:2", "--Omega", "2", *QUICK], "--Omega"),
    (["map", "--x", "Omega:0.5:1:2", "--y", "zeta:0.05:0.1:2", "--zeta", "0.1", *QUICK], "--zeta"),
    (["bifurcations", "--param", "b", "--b", "0.5", "--start", "0.2", "--stop", "0.4"], "--b"),
])
def test_the_fixed_value_of_a_swept_parameter_is_refused(capsys, argv, option):
    err = one_error(capsys, *argv, match="fixes the value of a parameter this run varies")
    assert err.startswith(f"error: {option} ")


@pytest.mark.parametrize("n", ["0", "-3"])
def test_bifurcations_with_no_steps_is_refused(capsys, n):
    one_error(capsys, "bifurcations", "--param", "Omega", "--start", "1", "--stop", "1.01", "--n", n,
              match=f"n={n} is out of range, allowed: an integer in [1, 1000000]")


@pytest.mark.parametrize("option", ["--out", "--store"])
def test_empty_output_path_is_refused(capsys, option):
    one_error(capsys, *SWEEP, option, "", match=f"{option}='' is empty, allowed: a ")


def test_out_and_store_the_same_path_refused_before_computing(capsys, tmp_path, monkeypatch):
    from gearlib.runs import sweeps

    monkeypatch.setattr(sweeps, "sweep", lambda *a, **k: pytest.fail("computed"))
    x = str(tmp_path / "x")
    one_error(capsys, *SWEEP, "--out", x, "--store", x, match=f"--out {x} and --store {x} are one path")
    link = tmp_path / "link"
    link.symlink_to(x)
    one_error(capsys, *SWEEP, "--out", x, "--store", str(link), match="are one path")
    assert list(tmp_path.iterdir()) == [link]


@pytest.mark.parametrize("option, value, text", [
    ("--Fm", "-1e7", "Fm=-10000000.0 is out of range, allowed range [-1000000.0, 1000000.0]"),
    ("--phi", "-1e4", "phi=-10000.0 is out of range, allowed range [-1000.0, 1000.0]"),
    ("--x0", "-1e300", "x0=-1e+300 is out of range"),
    ("--zeta", "-1E-3", "zeta=-0.001 is out of range, allowed range [0.0, 10.0]"),
])
def test_negative_numbers_in_exponent_form_are_values(capsys, option, value, text):
    """``--Fm -1e7`` was read as an option ("expected one argument"): every float option takes a negative
    number in any float form (its range then decides)."""
    one_error(capsys, "state", option, value, match=text)


def test_negative_exponent_form_is_accepted_where_in_range(capsys):
    code, out, err = run(capsys, "state", "--Fm", "-1e-1", "--transient", "2", "--periods", "130", "--json")
    assert code == 0, err
    from gearlib.cli import build_parser

    assert build_parser().parse_args(["basins", "--x-range", "-3e0", "-1e-1"]).x_range == [-3.0, -0.1]


def test_python_warnings_are_one_line(capsys):
    """A Python warning raised while a subcommand runs is one ``warning: ...`` line (no file, line number or
    source line, no category name)."""
    with warnings.catch_warnings():
        warnings.simplefilter("default")
        code, out, err = run(capsys, "state", "--transient", "2", "--periods", "130")
    assert code == 0
    assert len(err) == 1 and err[0].startswith("warning: the transient of 2 mesh periods covers only"), err
    assert "Warning:" not in err[0] and ".py:" not in err[0]


def test_huge_map_refused_at_once(capsys):
    t0 = time.perf_counter()
    one_error(capsys, "map", "--x", "Omega:0.1:2:100000", "--y", "zeta:0.01:0.1:100000",
              match="map of 10000000000 cells needs about")
    assert time.perf_counter() - t0 < 5


@pytest.mark.parametrize("address, text", [
    ("tcp://127.0.0.1", "has no port"),
    ("http://127.0.0.1:8786", "scheme 'http' is not a Dask protocol, allowed: tcp, tls, ws, wss"),
    ("tcp://127.0.0.1:abc", "port 'abc' is not a port number, allowed: an integer in [1, 65535]"),
    ("tcp://127.0.0.1:0", "port '0' is not a port number"),
    ("tcp://:8786", "has no host"),
    ("inproc://x", "inproc:// addresses name a scheduler in this process: pass its dask.distributed.Client"),
    ("127.0.0.1:8786", "is not a Dask scheduler address"),
])
def test_bad_dask_addresses_refused_at_once(capsys, address, text):
    t0 = time.perf_counter()
    one_error(capsys, *SWEEP, "--scheduler", address, match=text)
    assert time.perf_counter() - t0 < 3


def test_sigint_while_force_replaces_a_file(capsys, tmp_path, monkeypatch):
    """SIGINT while the new file is flushed to disk, before it replaces the old one (it was swallowed: exit 0,
    no message, the file replaced): exit 130, one line, the old file as it was, no temporary file left."""
    from gearlib.runs import files

    out = tmp_path / "f.nc"
    code, _, err = run(capsys, *SWEEP, "--out", str(out))
    assert code == 0, err
    before = out.read_bytes()
    real = os.fsync

    def fsync_interrupted(fd):
        os.kill(os.getpid(), signal.SIGINT)
        return real(fd)

    monkeypatch.setattr(files.os, "fsync", fsync_interrupted)
    code, _, err = run(capsys, *SWEEP[:-4], "--transient", "3", "--periods", "2", "--out", str(out), "--force")
    monkeypatch.setattr(files.os, "fsync", real)
    assert code == 130, err
    assert err[-1] == f"interrupted while writing {out}, which was left as it was"
    assert all(line.startswith("warning: ") for line in err[:-1]), err
    assert out.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.nc"]


@pytest.mark.subprocess
def test_stdout_on_a_full_device_is_one_error_line():
    """``state --json > /dev/full``: one ``error:`` line, exit status 1 (a failed write, not a bad argument),
    no traceback and no "Exception ignored" from the interpreter's exit."""
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full on this system")
    with open("/dev/full", "w") as full:
        r = subprocess.run([sys.executable, "-m", "gearlib", "state", "--json", "--transient", "20", "--periods",
                            "130"], stdout=full,
                           stderr=subprocess.PIPE, text=True, timeout=120)
    assert r.returncode == 1, r.stderr
    assert r.stderr.splitlines() == ["error: cannot write the output to stdout (No space left on device)"]


@pytest.mark.subprocess
@pytest.mark.parametrize("address", ["tcp://127.0.0.1", "inproc://x"])
def test_bad_dask_address_leaves_one_line_and_no_teardown_noise(address, tmp_path):
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "gearlib", *SWEEP, "--scheduler", address], capture_output=True,
                       text=True, timeout=120, cwd=tmp_path)
    assert time.perf_counter() - t0 < 15  # was 20 s of Dask's connection timeout, then Client.__del__
    assert r.returncode == 2
    lines = r.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: scheduler="), r.stderr


@pytest.mark.parametrize("argv", [
    ["sweep", "--param", "Omega", "--start", "1", "--stop", "2", "--num", "3"],
    ["map", "--x", "Omega:1:2:2", "--y", "zeta:0.05:0.1:2"],
    ["basins", "--n", "2"],
    ["fractions", "--start", "1.9", "--stop", "2.1", "--num", "2", "--samples", "4"],
    ["operating-map", "--rpm", "1000:2000:2", "--backlash-um", "20:40:2"],
])
def test_every_long_run_refuses_chunk_0_before_computing(capsys, monkeypatch, argv):
    """One check for every long run (``options.run_long``), before anything is computed."""
    from gearlib.cli import options

    real = options.run_long

    def guarded(args, compute, report):
        return real(args, lambda: pytest.fail("computed"), report)

    monkeypatch.setattr(options, "run_long", guarded)
    for mod in ("sweep", "map", "basins", "fractions", "operating_map"):
        monkeypatch.setattr(f"gearlib.cli.{mod}.run_long", guarded)
    one_error(capsys, *argv, "--chunk", "0", match="--chunk=0 is out of range, allowed: an integer >= 1")
