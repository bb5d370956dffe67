"""gearlib: nonlinear dynamics of a spur gear pair with time-varying mesh stiffness, backlash, static
transmission error and tooth friction (reproducing "Bifurcation and chaos analysis for a spur gear pair
system with friction").

Main entry points: ``Params``, ``paper_params``, ``simulate``, ``sweep``, ``classify``, ``paper_gear``.
"""
import os as _os


def _prefer_wide_vectors():
    """Let numba's LLVM use 512-bit vectors on AVX-512 machines (it prefers 256-bit by default); the sweep
    kernel's inner loop over points is about 1.5x faster. Elementwise IEEE arithmetic without fast-math
    gives the same bits at any vector width. Skipped if numba is already imported or the user set
    NUMBA_CPU_FEATURES / GEARLIB_NO_WIDE_VECTORS."""
    import sys
    if "numba" in sys.modules or "NUMBA_CPU_FEATURES" in _os.environ or _os.environ.get("GEARLIB_NO_WIDE_VECTORS"):
        return
    try:
        import llvmlite.binding as ll
        feats = ll.get_host_cpu_features().flatten()
    except Exception:  # pragma: no cover
        return
    if "+avx512f" in feats.split(","):
        _os.environ["NUMBA_CPU_FEATURES"] = feats + ",-prefer-256-bit"


_prefer_wide_vectors()

from .geometry import GearPair, paper_gear
from .model import Params, paper_params
from .integrate import Response, simulate, largest_lyapunov

__all__ = ["GearPair", "paper_gear", "Params", "paper_params", "Response", "simulate", "largest_lyapunov"]

try:  # modules that arrive with later issues
    from .sweeps import sweep  # noqa: F401
    __all__.append("sweep")
except ImportError:  # pragma: no cover
    pass
try:
    from .analysis import classify, Motion  # noqa: F401
    __all__ += ["classify", "Motion"]
except ImportError:  # pragma: no cover
    pass

__version__ = "0.1.0"
