"""The result of ``simulate``: ``Response`` (uniform samples, Poincare points, extremes over the integrator's
own steps, status and message like scipy's ``OdeResult``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..model.equation import phase_of
from ..model.params import Params
from .tangent import largest_lyapunov

STATUS_MESSAGES = {0: "The integration finished successfully.",
                   1: "The trajectory diverged (|X| or |X'| exceeded the divergence limit); "
                      "the recorded data stop there.",
                   -1: "The reference solver failed."}


@dataclass
class Response:
    """The result of ``simulate``: samples, Poincare points, extremes, status and message of one point's motion.

    Uniform samples over the recorded periods, the Poincare points (X, X' once per mesh period, first row at
    the end of the transient), the extremes over the integrator's own steps (for impact states), a status
    (0 ok, 1 diverged, -1 solver failure) and a message, like scipy's ``OdeResult``.

    Parameters
    ----------
    tau : ndarray
        Dimensionless times of the samples.
    X, V, Fk : ndarray
        X, X' and the dynamic load (eq. (18) [1]_) at the samples.
    poincare : ndarray of shape (n, 2)
        X, X' at the start of every recorded mesh period.
    x_min, x_max : float
        Extremes of X over the recorded periods (at the integrator's steps and located crossings).
    Fk_min, Fk_max : float
        Extremes of the dynamic load over the recorded periods.
    status : int
        0 ok, 1 diverged, -1 the reference solver failed.
    message : str
        What the status means (``STATUS_MESSAGES``).
    params : Params
        The parameters.
    method : str
        "reference" or "fast".
    transient, periods : int
        Mesh periods discarded and recorded.
    samples_per_period : int
        Uniform samples per mesh period.
    final_state : tuple
        (X, X') at the end of the run.
    info : dict, optional
        What the integrator reports (``steps_per_period``, ``steps_raised``, ``tol``, ``error_estimate``,
        ``order``, ``rtol``, ``atol``, ...).
    _steps : dict, optional
        ``steps`` once computed (kept; None before).
    _lle : float, optional
        The exponent ``lle`` once computed (kept; None before).

    References
    ----------
    .. [1] "Bifurcation and chaos analysis for a spur gear pair system with friction" (the paper), eq. (18).
    """

    tau: np.ndarray
    X: np.ndarray
    V: np.ndarray
    Fk: np.ndarray
    poincare: np.ndarray
    x_min: float
    x_max: float
    Fk_min: float
    Fk_max: float
    status: int
    message: str
    params: Params
    method: str
    transient: int
    periods: int
    samples_per_period: int
    final_state: tuple
    info: dict = field(default_factory=dict)
    _steps: dict | None = field(default=None, repr=False, compare=False)
    _lle: float | None = field(default=None, repr=False, compare=False)

    @property
    def success(self) -> bool:
        """Whether the run succeeded (status 0)."""
        return self.status == 0

    @property
    def lle(self) -> float:
        """The largest Lyapunov exponent per unit tau of the recorded motion, computed on first access and kept.

        ``engine.largest_lyapunov`` from the final state (LLE_TRANSIENT + LLE_PERIODS mesh periods, 256 steps per
        period); NaN for a run that did not succeed. ``analysis.classify`` reads it.
        """
        if self._lle is None:
            self._lle = (largest_lyapunov(self.params, *self.final_state) if self.success
                         else math.nan)
        return self._lle

    @property
    def steps(self) -> dict | None:
        """The fast method's step nodes and located crossings of the recorded periods (traced when first asked).

        {"tau", "X", "V", "crossing"} (what ``model.energy`` integrates over), kept once computed; None for the
        reference method or a run that did not succeed. ``kernels.trace_point`` from the recording's first state (the Poincare point after ``transient``
        periods) over the ``periods`` recorded ones at the run's ``steps_per_period``: restarting there gives
        the run's bits, so the nodes are those of the run.
        """
        if self._steps is None and self.method == "fast" and self.success:
            from .simulation import _steps

            self._steps = _steps(self.params, self.transient, self.periods, float(self.poincare[0, 0]),
                                 float(self.poincare[0, 1]), self.info["steps_per_period"])
        return self._steps

    @property
    def u(self) -> np.ndarray:
        """Mesh phase of each sample (mesh periods)."""
        return phase_of(self.tau, self.params.Omega)

    def __repr__(self):
        return (f"Response(method={self.method!r}, status={self.status}, n={self.tau.size}, "
                f"x=[{self.x_min:.4g}, {self.x_max:.4g}], Fk=[{self.Fk_min:.4g}, {self.Fk_max:.4g}])")
