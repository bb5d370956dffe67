"""gearlib: nonlinear dynamics of a spur gear pair with time-varying mesh stiffness, backlash, static
transmission error and tooth friction (reproducing "Bifurcation and chaos analysis for a spur gear pair
system with friction").

Main entry points: ``Params``, ``paper_params``, ``simulate``, ``sweep``, ``classify``, ``paper_gear``,
``largest_lyapunov``. Importing gearlib changes nothing outside it (no environment variables are set; see
``docs/design.md``, "Wide vectors", for the numba CPU-feature choice made by the Makefile and the CLI).
"""
from .geometry import GearPair, paper_gear
from .model import Params, paper_params
from .engine import largest_lyapunov
from .integrate import Response, simulate
from .sweeps import sweep
from .analysis import Motion, classify

__all__ = ["GearPair", "paper_gear", "Params", "paper_params", "Response", "simulate", "largest_lyapunov",
           "sweep", "classify", "Motion", "__version__"]

__version__ = "0.3.0"
