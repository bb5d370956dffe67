"""The environment gearlib's programs run in: numpy's dispatch and numba's vector width, one rule for all.

Two choices of the process environment, not of the library (importing gearlib changes nothing), made the same
way by the Makefile (``make test``, ``figures``, ``bench``, ``lab``), by ``tests/conftest.py`` for a bare
``pytest`` and by the command line (``python -m gearlib``, the ``gearlib`` script) when they are not set:

* ``NPY_DISABLE_CPU_FEATURES`` = ``NPY_FEATURES_OFF``: numpy's AVX-512 code paths (SVML) give float64 cos,
  sin, exp, ... that differ from libm's in the last bits, and the coefficient tables come from numpy; with
  them off an AVX-512 host gives the bits of an AVX2 one (docs/design.md, "Reproducibility"). numpy reads
  the variable when it is first imported.
* ``NUMBA_CPU_FEATURES`` = the host's features plus ``-prefer-256-bit`` on an AVX-512 host (``wide_features``;
  nothing elsewhere): numba's LLVM then uses 512-bit vectors, the kernels ~1.5x faster, the same bits
  (docs/design.md, "Wide vectors"). numba reads it when it is first imported, and keys its on-disk cache by
  the features, so a process that differs from ``make``'s compiles the kernels again (20 - 30 s).
  ``GEARLIB_WIDE_VECTORS=0`` (the Makefile's ``WIDE_VECTORS=0``) keeps numba's default.

This module imports neither numpy nor numba.
"""
from __future__ import annotations

import os
import sys

#: numpy's dispatch targets turned off (the AVX-512 ones: their float64 math differs from libm's).
NPY_FEATURES_OFF = "X86_V4 AVX512_ICL AVX512_SPR"
#: The variable that turns the wide vectors off ("0").
WIDE_SWITCH = "GEARLIB_WIDE_VECTORS"


def wide_features(host_features=None) -> str | None:
    """``NUMBA_CPU_FEATURES`` for 512-bit vectors on an AVX-512 host, None on any other.

    Parameters
    ----------
    host_features : str, optional
        The host's LLVM feature string ("+avx2,+avx512f,-amx-tile,..."; default: llvmlite's
        ``get_host_cpu_features()``).

    Returns
    -------
    str or None
        The features plus ``-prefer-256-bit`` when ``+avx512f`` is among them, else None.
    """
    if host_features is None:
        import llvmlite.binding as ll

        host_features = ll.get_host_cpu_features().flatten()
    return host_features + ",-prefer-256-bit" if "+avx512f" in host_features.split(",") else None


def _set_unless_chosen(variable, value, reader, environ, modules) -> bool:
    """Set ``variable`` to ``value`` unless it is set or ``reader``, the module that reads it, is imported."""
    environ = os.environ if environ is None else environ
    if value is None or reader in (sys.modules if modules is None else modules) or variable in environ:
        return False
    environ[variable] = value
    return True


def apply_numpy(environ=None, modules=None) -> bool:
    """Turn numpy's AVX-512 dispatch off for this process, unless numpy is imported or the variable is set.

    Parameters
    ----------
    environ : mapping, optional
        The environment (default ``os.environ``).
    modules : mapping, optional
        The imported modules (default ``sys.modules``).

    Returns
    -------
    bool
        Whether ``NPY_DISABLE_CPU_FEATURES`` was set.
    """
    return _set_unless_chosen("NPY_DISABLE_CPU_FEATURES", NPY_FEATURES_OFF, "numpy", environ, modules)


def apply_numba(environ=None, host_features=None, modules=None) -> bool:
    """Give numba the wide vectors of an AVX-512 host, unless numba is imported or the variable is set.

    ``GEARLIB_WIDE_VECTORS=0`` keeps numba's default too.

    Parameters
    ----------
    host_features : str, optional
        As in ``wide_features``.
    environ, modules : mapping, optional
        As in ``apply_numpy``.

    Returns
    -------
    bool
        Whether ``NUMBA_CPU_FEATURES`` was set.
    """
    if (os.environ if environ is None else environ).get(WIDE_SWITCH, "1").strip() == "0":
        return False
    if "numba" in (sys.modules if modules is None else modules):   # before the host query (llvmlite, 0.1 s)
        return False
    return _set_unless_chosen("NUMBA_CPU_FEATURES", wide_features(host_features), "numba", environ, modules)


if __name__ == "__main__":   # the Makefile: the assignment of the wide vectors for a recipe, or nothing
    f = wide_features()
    print(f"NUMBA_CPU_FEATURES={f}" if f else "")
