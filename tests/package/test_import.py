"""`import gearlib` from any directory, without PYTHONPATH (the editable install of `make env`): it changes
nothing outside the package (no environment variable, e.g. no NUMBA_CPU_FEATURES) and stays light (the
reference integrator's scipy.integrate and xarray are imported where they are first used)."""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import gearlib

SCRIPT = """
import json, os, sys
before = dict(os.environ)
import gearlib
print(json.dumps({"env_changed": sorted(k for k in set(before) | set(os.environ) if before.get(k) != os.environ.get(k)),
                  "heavy": [m for m in ("xarray", "pandas", "scipy.integrate", "matplotlib") if m in sys.modules],
                  "file": gearlib.__file__}))
"""


@pytest.mark.slow
@pytest.mark.subprocess
def test_import_from_elsewhere_changes_nothing_and_stays_light(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "NUMBA_CPU_FEATURES")}
    out = subprocess.run([sys.executable, "-c", SCRIPT], cwd=tmp_path, env=env, capture_output=True, text=True,
                         check=True, timeout=120)
    r = json.loads(out.stdout)
    assert r["env_changed"] == []
    assert r["heavy"] == []
    assert r["file"].endswith(os.path.join("gearlib", "__init__.py"))
    # the lazily imported parts still work (with the CPU features the kernels were cached with: without them an
    # AVX-512 host compiles them again, 20 s)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    out = subprocess.run([sys.executable, "-c", "import gearlib as gl; r = gl.simulate(gl.paper_params('light', "
                          "Omega=0.5), 5, 2, method='reference'); ds = gl.sweep(gl.paper_params('light'), 'Omega', "
                          "[0.5, 0.6], transient=5, periods=2, progress=False); print(r.status, ds.sizes['Omega'])"],
                         cwd=tmp_path, env=env, capture_output=True, text=True, check=True, timeout=300)
    assert out.stdout.split()[-2:] == ["0", "2"]


ROOT = Path(gearlib.__file__).resolve().parents[1]  # the checkout (gearlib is installed editable)


def _snapshot(root, skip=(".venv", "build", ".git")):
    """{relative path: (mtime_ns, size)} of every file under ``root`` and the set of its directories, without
    the top-level folders ``skip`` and without Python's bytecode caches (``*.pyc``)."""
    files, dirs = {}, set()
    for d, subdirs, names in os.walk(root):
        rel = os.path.relpath(d, root)
        if rel == ".":
            subdirs[:] = [s for s in subdirs if s not in skip]
        dirs.add(rel)
        for n in names:
            if n.endswith(".pyc"):
                continue
            st = os.lstat(os.path.join(d, n))
            files[os.path.join(rel, n)] = (st.st_mtime_ns, st.st_size)
    return files, dirs


def _changes(before, after):
    (f0, d0), (f1, d1) = before, after
    return {"files changed": sorted(k for k in set(f0) | set(f1) if f0.get(k) != f1.get(k)),
            "directories changed": sorted(d0 ^ d1)}


@pytest.mark.slow
@pytest.mark.subprocess
def test_import_and_help_leave_the_checkout_unchanged(tmp_path):
    """A fresh ``import gearlib`` (also of its kernels, which load numba), ``python -m gearlib --help`` and a
    subcommand's ``--help`` change no file, mtime or directory of the checkout (without .venv, build/ and
    .git). Python's own bytecode caches (``*.pyc``) are left out of the comparison: they are the
    interpreter's, written by any Python process that imports a module first (pytest's assertion rewriting
    writes those of tests/), not by gearlib; the commands run with PYTHONDONTWRITEBYTECODE=1, so they write
    none either. Numba's cache files (``*.nbi``, ``*.nbc``) are compared: importing must not touch them."""
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    commands = [["-c", "import gearlib"], ["-c", "import gearlib.kernels, gearlib.engine, gearlib.runs"],
                ["-m", "gearlib", "--help"], ["-m", "gearlib", "sweep", "--help"]]
    for cmd in commands:
        before = _snapshot(ROOT)
        out = subprocess.run([sys.executable, *cmd], cwd=tmp_path, env=env, capture_output=True, text=True,
                             timeout=120)
        assert out.returncode == 0, (cmd, out.stderr)
        assert _changes(before, _snapshot(ROOT)) == {"files changed": [], "directories changed": []}, cmd


@pytest.mark.slow
@pytest.mark.subprocess
def test_import_of_a_fresh_copy_creates_nothing(tmp_path):
    """The sources as a fresh clone has them (no __pycache__ anywhere): importing gearlib, its kernels and
    engine and building the command line creates no directory and no file (numba's own cache locators
    would create kernels/__pycache__ when the kernels are decorated; gearlib's checks only that it could)."""
    src = tmp_path / "src"
    shutil.copytree(ROOT / "gearlib", src / "gearlib", ignore=shutil.ignore_patterns("__pycache__"))
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "NUMBA_CACHE_DIR")}
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    before = _snapshot(src)
    code = ("import sys; sys.path.insert(0, sys.argv[1]); import gearlib, gearlib.kernels, gearlib.engine; "
            "assert gearlib.__file__.startswith(sys.argv[1]), gearlib.__file__; "
            "from gearlib.cli import build_parser; build_parser()")
    out = subprocess.run([sys.executable, "-c", code, str(src)], cwd=tmp_path, env=env, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert _changes(before, _snapshot(src)) == {"files changed": [], "directories changed": []}


NO_FCNTL = """
import sys
sys.modules["fcntl"] = None  # `import fcntl` raises ImportError, as on Windows
import gearlib, gearlib.runs, gearlib.kernels
from gearlib.cli import build_parser
from gearlib.runs import files
build_parser().parse_args(["state", "--b", "0.5"])
lk = files.lock(sys.argv[1])
try:
    lk.acquire()
except files.OutputError as exc:
    print("refused:", exc)
else:
    lk.release()
    print("locked and released")
print("fcntl" in sys.modules and sys.modules["fcntl"] is not None)
"""


@pytest.mark.subprocess
def test_import_and_lock_without_fcntl(tmp_path):
    """With ``fcntl`` unimportable (Windows has none) gearlib imports, builds its command line and either
    takes and releases a lock (where the OS has another primitive: Windows) or refuses it with one clear
    line naming the path (a POSIX Python without fcntl has no lock primitive)."""
    target = tmp_path / "f.nc"
    out = subprocess.run([sys.executable, "-c", NO_FCNTL, str(target)], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    if sys.platform == "win32":
        assert lines[0] == "locked and released"
    else:
        assert lines[0].startswith(f"refused: --out {target}: cannot lock its lock file"), lines
        assert "fcntl is unavailable" in lines[0]
    assert lines[1] == "False"
    assert not (tmp_path / ".f.nc.gearlib-lock").exists() or sys.platform != "win32"


def test_no_module_imports_a_posix_only_module_at_its_top():
    """``fcntl``, ``termios``, ``pwd``, ``grp``, ``resource`` exist on POSIX only: a gearlib module may import
    them inside a function with a fallback, never at its top (``import gearlib`` must work on every OS)."""
    import ast

    posix_only = {"fcntl", "termios", "pwd", "grp", "resource", "posix"}
    bad = []
    for f in sorted((ROOT / "gearlib").rglob("*.py")):
        for node in ast.parse(f.read_text()).body:
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) and not node.level else []
            bad += [f"{f.relative_to(ROOT)}:{node.lineno} {n}" for n in names if n.split(".")[0] in posix_only]
    assert bad == []
