"""How finely the scorecard computes: the ``Resolution`` of an evaluation and the constants of the diagnosis.

``PUBLICATION`` is the notebooks' default, ``QUICK`` the reduced resolution of CI and of the parameter
identification; ``resolution(quick, **changes)`` is one of them with some fields changed.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

__all__ = ["Resolution", "PUBLICATION", "QUICK", "resolution", "resolve", "INITIAL_STATES", "SCAN_HALF_WIDTH",
           "LONG_TRANSIENT_FACTOR", "KS_REL_TOL", "FIG5_OMEGAS"]


@dataclass(frozen=True)
class Resolution:
    """Resolution(transient=500, record=256, steps_per_period=256, range_points=5, sweep_factor=1.0,
    lle_periods=200, scan_points=33, range_scan=21, ks_periods=30)

    Mesh periods discarded / recorded per point (record >= 128 so periods up to ``analysis.MAX_PERIOD`` = 64
    are detectable), RK4 steps per mesh period, interior points per ``range`` statement, fraction of the
    table's sweep sizes ``n``, Lyapunov averaging periods, points of the diagnostic scans (around a point
    value / across a range) and mesh periods of the Fig. 5a comparison with Kahraman & Singh (1991)."""

    transient: int = 500
    record: int = 256
    steps_per_period: int = 256
    range_points: int = 5
    sweep_factor: float = 1.0
    lle_periods: int = 200
    scan_points: int = 33
    range_scan: int = 21
    ks_periods: int = 30

    def sweep_size(self, n):
        """sweep_size(n) -> the number of values of a sweep the table gives ``n`` values (at least 3)."""
        return max(3, int(round((int(n) - 1) * self.sweep_factor)) + 1)


#: Publication resolution (the notebooks' default) and the quick resolution (CI, identification).
PUBLICATION = Resolution()
QUICK = Resolution(transient=300, record=128, steps_per_period=128, range_points=3, sweep_factor=0.5,
                   lle_periods=100, scan_points=17, range_scan=11, ks_periods=10)


def resolution(quick=False, **changes) -> Resolution:
    """resolution(quick=False, **changes) -> ``QUICK`` or ``PUBLICATION`` with some fields changed."""
    return dataclasses.replace(QUICK if quick else PUBLICATION, **changes)


def resolve(quick=False, resolution=None) -> Resolution:
    """resolve(quick=False, resolution=None) -> ``resolution`` if given (it must be a ``Resolution``), else
    ``QUICK`` or ``PUBLICATION``."""
    if resolution is not None:
        if not isinstance(resolution, Resolution):
            raise ValueError(f"resolution={resolution!r} must be a gearlib.scorecard.Resolution")
        return resolution
    return QUICK if quick else PUBLICATION


#: Diagnosis: other initial states tried at a failing value (coexisting attractors), as (X0, X'0).
INITIAL_STATES = ((-1.5, -1.0), (-1.5, 1.0), (0.5, -1.0), (0.5, 1.0), (1.5, -1.0), (1.5, 1.0), (3.0, -1.0),
                  (3.0, 1.0))
#: Diagnosis: relative half-width of the scan around a failing point value (a shifted window).
SCAN_HALF_WIDTH = 0.08
#: Diagnosis: a failing value is also run with this many times the transient (slow convergence).
LONG_TRANSIENT_FACTOR = 4
#: Fig. 5a: largest |X - X_KS| relative to the peak-to-peak of X_KS accepted as "equal".
KS_REL_TOL = 1e-4
#: Omega values of the Fig. 5b robustness check reported with a mismatch.
FIG5_OMEGAS = (0.3, 0.5, 0.8, 1.0, 1.2, 1.5, 2.0)
