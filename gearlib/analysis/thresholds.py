"""The named thresholds of the analysis, each with the reason for its value: the one table a classifier
threshold is changed in (``docs/design.md``, "where a change goes").

Why each value
--------------
``LLE_CHAOS_THRESHOLD = 0.01`` (per unit tau), ``LLE_CHAOS_FLOOR = 0.002``, ``LLE_CHAOS_Z = 3``
    A periodic attractor of the damped gear pair has a strictly negative largest Lyapunov exponent (the
    damping term contracts phase volume: the two exponents sum to minus the mean damping coefficient, about
    -0.14 per unit tau for zeta = 0.07), a quasi-periodic attractor (an invariant torus) has 0, a chaotic one
    > 0. A motion is chaotic when its exponent exceeds ``chaos_bound``: LLE_CHAOS_FLOOR + LLE_CHAOS_Z x its
    standard error, when the error was measured (block estimates), i.e. positive beyond three standard errors
    and above a floor that no converging periodic orbit or torus reached in the paper's sweeps (largest block
    exponent of a still-converging orbit among 606 non-repeating points of six sweeps at both resolutions:
    -0.0003, light load Omega = 1.215, a P5 contracting at 0.9984 per period); for a single estimate without a
    measured error, LLE_CHAOS_THRESHOLD = floor + 3 x ``LLE_DEFAULT_ERROR`` (0.00267): the same formula, with
    the error chosen so that the bound is the former fixed threshold 0.01 (measured standard errors of 400 -
    800-period block means are 0.0008 - 0.003 in weakly chaotic windows). Weakly chaotic windows have
    exponents across 0.007 - 0.016 (heavy load, 0.0097 <= zeta <= 0.0102: block means 0.0086 - 0.0156,
    2000-period estimates 0.0085 - 0.0124), so a fixed 0.01 alone labels them by the noise of the estimate.
``PERIOD_RTOL = 1e-6``
    Relative tolerance of ``detect_period``, scaled by the orbit size. Converged Poincare points of a
    fixed-step integrator repeat to round-off (~1e-12 relative); chaotic points differ by a sizeable
    fraction of the spread (even in banded chaos, bands are >~1e-3 of the spread wide). 1e-6 sits between.
``PERIOD_RTOL_LOOSE = 1e-3``
    Second try of ``decision`` only when no period and no contraction were found but the LLE is clearly
    negative (lle < -chaos bound): a negative exponent proves a periodic attractor, so missing
    repetition means a transient that is still converging (multiplier close to 1 in modulus near a
    bifurcation). It is applied to the last half of the points.
``K01_CHAOS_THRESHOLD = 0.5``
    Split of the 0-1 test's K (which tends to 0 for regular, 1 for chaotic dynamics); used only when no
    LLE is available (``sweep_labels`` without an ``lle`` variable, or ``lle`` = nan).
``MAX_PERIOD = 64``
    Largest period searched. Periods above it are reported as non-periodic.
``CONTRACTION_SIGNIFICANCE = 3``, ``CONTRACTION_STEADINESS = 0.5``, ``CONTRACTION_MIN_POINTS = 16``,
``CONTRACTION_MIN_CYCLES = 3``, ``CONTRACTION_FLOOR = 1e-10``
    ``contraction``: a record is still contracting onto a period-q orbit when log |P_{k+q} - P_k| falls on a
    line (geometric convergence at the orbit's multiplier), by at least 3 times its residual scatter over the
    record, at the same rate (within 50 %) in both halves, fitted over >= 16 differences (and >= 3 q: three
    iterations of the q-fold map; a spurious lag-56 "contraction" of 72 differences of a chaotic record,
    light load Omega = 1.115 at the quick resolution, is what this excludes) above 1e-10 of the orbit scale
    (converged Poincare points agree to ~1e-12: heavy load, Omega = 2.05, 20000 periods).
    Chaotic records scatter about a flat line (fall ~0.2 sigma over 256 points), a torus oscillates, a
    record settling onto a period-2q orbit slows down; converging orbits with complex multipliers oscillate
    about the line (sigma 0.3 - 0.8) while falling 2 - 6 over 256 periods (light load, b = 0.286, 0.45).
``CONVERGED_RTOL = 1e-10``, ``CONVERGED_WINDOW = 8``
    ``converged_period`` (the stopping rule of the adaptive transient, ``transient="auto"``): a sequence
    has converged to period n when each of its last max(2n, 8) points repeats the point n earlier to
    1e-10 of the orbit size. That is four orders below ``PERIOD_RTOL``: the points still move by at most
    1e-10/(1 - |rho|) for a contraction rho per n periods, below the labelling tolerance unless
    |rho| > 0.9999, i.e. unless the orbit would not have converged in thousands of periods anyway.
"""

LLE_CHAOS_THRESHOLD = 0.01      # per unit dimensionless time tau (a single estimate, error unknown)
LLE_CHAOS_FLOOR = 0.002         # chaos bound with a measured error: floor + Z * error
LLE_CHAOS_Z = 3.0
LLE_DEFAULT_ERROR = (LLE_CHAOS_THRESHOLD - LLE_CHAOS_FLOOR) / LLE_CHAOS_Z
PERIOD_RTOL = 1e-6              # detect_period: tol = atol + rtol*max(1, spread)
PERIOD_RTOL_LOOSE = 1e-3        # decision: second try when lle < -chaos_bound(...)
K01_CHAOS_THRESHOLD = 0.5       # 0-1 test split when no LLE is available
MAX_PERIOD = 64
CONTRACTION_SIGNIFICANCE = 3.0  # contraction: fall of log d >= 3 x its residual scatter
CONTRACTION_STEADINESS = 0.5    # both halves fall at the same rate within 50 %
CONTRACTION_MIN_POINTS = 16     # differences fitted at least
CONTRACTION_FLOOR = 1e-10       # scaled differences below this: converged (round-off ~1e-12)
CONTRACTION_MIN_CYCLES = 3      # the record spans >= 3 iterations of the lag-fold map beyond the lag
ZERO_ONE_SEED = 20190101        # fixed seed of the random c values of the 0-1 test (reproducible K)
CONVERGED_RTOL = 1e-10          # converged_period: repeat tolerance, relative to max(1, spread)
CONVERGED_WINDOW = 8            # converged_period: at least this many repeats (and at least 2n)
