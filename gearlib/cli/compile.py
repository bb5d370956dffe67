"""``python -m gearlib compile``: compile every numba kernel into numba's cache, the kernel groups side by side
(``gearlib.precompile``); ``make test`` and ``make figures`` run it first."""
from __future__ import annotations

ORDER = 95


def _run(args) -> int:
    from gearlib.precompile import precompile

    try:
        precompile()
    except RuntimeError as exc:
        raise ValueError(str(exc)) from None
    return 0


def register(subparsers) -> None:
    """Register ``compile``."""
    p = subparsers.add_parser("compile", help="compile the numba kernels into numba's cache (two processes)",
                              description="Compile every numba kernel of gearlib into numba's on-disk cache, "
                                          "the kernel groups in processes side by side (gearlib.precompile).")
    p.set_defaults(func=_run)
