"""The environment of gearlib's programs (gearlib._environment): numpy's AVX-512 dispatch off and numba's wide
vectors on an AVX-512 host, set by the command line where the caller did not set them, never by an import;
the Makefile's setting is the module's."""
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from gearlib import _environment as env

ROOT = Path(__file__).resolve().parents[2]
AVX2 = "+64bit,+avx,+avx2,+fma,-avx512f,-avx512bw"
AVX512 = "+64bit,+avx,+avx2,+fma,+avx512f,+avx512bw"


def test_wide_features_only_on_avx512():
    assert env.wide_features(AVX2) is None
    assert env.wide_features(AVX512) == AVX512 + ",-prefer-256-bit"


@pytest.mark.parametrize("environ, modules, host, expected", [
    ({}, {}, AVX512, AVX512 + ",-prefer-256-bit"),
    ({}, {}, AVX2, None),                                          # nothing to widen
    ({"NUMBA_CPU_FEATURES": "+avx2"}, {}, AVX512, "+avx2"),        # the caller's choice stays
    ({"GEARLIB_WIDE_VECTORS": "0"}, {}, AVX512, None),             # make WIDE_VECTORS=0
    ({}, {"numba": object()}, AVX512, None),                       # too late: numba has read its settings
])
def test_apply_numba(environ, modules, host, expected):
    changed = env.apply_numba(environ, host, modules=modules)
    assert environ.get("NUMBA_CPU_FEATURES") == expected
    assert changed == (expected is not None and expected.endswith("-prefer-256-bit"))


@pytest.mark.parametrize("environ, modules, expected", [
    ({}, {}, env.NPY_FEATURES_OFF), ({"NPY_DISABLE_CPU_FEATURES": ""}, {}, ""),
    ({}, {"numpy": object()}, None)])
def test_apply_numpy(environ, modules, expected):
    env.apply_numpy(environ, modules=modules)
    assert environ.get("NPY_DISABLE_CPU_FEATURES") == expected


def test_the_makefile_sets_what_the_module_sets():
    text = (ROOT / "Makefile").read_text()
    m = re.search(r"^export NPY_DISABLE_CPU_FEATURES := (.+)$", text, re.M)
    assert m and m.group(1).strip() == env.NPY_FEATURES_OFF
    assert "-m gearlib._environment" in text


@pytest.mark.subprocess
def test_the_command_line_sets_them_and_an_import_does_not(tmp_path):
    """A bare ``python -m gearlib`` gets make's environment before numpy and numba load; ``import gearlib``
    leaves the environment alone."""
    clean = {k: v for k, v in os.environ.items()
             if k not in ("NPY_DISABLE_CPU_FEATURES", "NUMBA_CPU_FEATURES", "GEARLIB_WIDE_VECTORS", "PYTHONPATH")}
    probe = ("import os, sys; from gearlib.cli import main; code = main(sys.argv[1:]); "
             "import numpy, numba; print(os.environ.get('NPY_DISABLE_CPU_FEATURES'), "
             "os.environ.get('NUMBA_CPU_FEATURES'), sep='|', file=sys.stderr); sys.exit(code)")
    r = subprocess.run([sys.executable, "-c", probe, "geometry", "--json"], env=clean, cwd=tmp_path,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    npy, numba_features = r.stderr.strip().splitlines()[-1].split("|")
    assert npy == env.NPY_FEATURES_OFF and numba_features == str(env.wide_features())
    r = subprocess.run([sys.executable, "-c", "import os, gearlib; gearlib.paper_params('light'); "
                        "print(os.environ.get('NPY_DISABLE_CPU_FEATURES'), os.environ.get('NUMBA_CPU_FEATURES'))"],
                       env=clean, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and r.stdout.split() == ["None", "None"], r.stderr
