"""Analysis of responses: Poincare sections, spectra, impact states, periods, chaos tests, classification.

Every function here is a function of arrays (or of an object carrying arrays, such as ``engine.Response``
or a sweep ``xarray.Dataset``) and knows nothing about the integrator: it never steps the equation of motion.
``classify(response)`` reads the largest Lyapunov exponent from ``response.lle`` (a ``Response`` computes it
through the engine on first access).

Conventions (``docs/design.md``): dimensionless time tau, excitation (mesh) frequency Omega, one excitation
period 2*pi/Omega in tau, Poincare section strobed at tau_n = (2*pi*n + phase)/Omega.

One method per module, every name re-exported here (``gearlib.analysis.classify``):

================ ==================================================================================
``thresholds``   the named thresholds and the reason for each value (the one place to change one)
``section``      ``poincare_section``
``spectrum``     ``spectrum``, ``spectrum_3d``
``impact``       the one impact rule: ``impact_state``, ``impact_codes``, ``impact_names``
``dynamic_factor`` the dynamic factor K_v: largest dynamic load over the static tooth force
``period``       ``detect_period``, ``converged_period``, ``n_distinct``
``chaos``        ``chaos_bound`` (of the exponent), ``zero_one_test``
``contraction``  ``contraction``: a record still contracting onto an orbit
``motion``       ``MOTION_KINDS``, ``motion_label`` (the one table of labels), ``Motion``, ``Decision``
``decision``     the one labelling rule: ``decision``, ``decide``
``classify``     ``classify`` (a Response), ``sweep_labels`` (a sweep Dataset), ``sweep_summary``
================ ==================================================================================
"""
from __future__ import annotations

from .chaos import chaos_bound, zero_one_test
from .classify import classify, sweep_labels, sweep_summary
from .contraction import Contraction, contraction
from .decision import decide, decision
from .dynamic_factor import dynamic_factor, peak_load
from .impact import IMPACT_STATES, IMPACT_TEXT, impact_codes, impact_names, impact_state
from .motion import MOTION_KINDS, Decision, Motion, motion_label, unresolved
from .period import converged_period, detect_period, n_distinct
from .section import poincare_section
from .spectrum import spectrum, spectrum_3d
from .thresholds import (CONTRACTION_FLOOR, CONVERGED_RTOL, CONVERGED_WINDOW, K01_CHAOS_THRESHOLD, LLE_CHAOS_FLOOR,
                         LLE_CHAOS_THRESHOLD, LLE_CHAOS_Z, LLE_DEFAULT_ERROR, MAX_PERIOD, PERIOD_RTOL, PERIOD_RTOL_LOOSE,
                         ZERO_ONE_SEED)

__all__ = [
    # functions, by module
    "poincare_section", "spectrum", "spectrum_3d", "impact_state", "impact_codes", "impact_names",
    "detect_period", "converged_period", "n_distinct", "chaos_bound", "zero_one_test", "contraction",
    "motion_label", "unresolved", "decision", "decide", "classify", "sweep_labels", "sweep_summary",
    "dynamic_factor",
    "peak_load",
    # classes: the results
    "Motion", "Decision", "Contraction",
    # the tables of names
    "IMPACT_STATES", "IMPACT_TEXT", "MOTION_KINDS",
    # the thresholds that are defaults of these functions or define the chaos bound (the rule's internal ones,
    # CONTRACTION_SIGNIFICANCE, ..., stay in ``thresholds``, with the reason for every value)
    "LLE_CHAOS_THRESHOLD", "LLE_CHAOS_FLOOR", "LLE_CHAOS_Z", "LLE_DEFAULT_ERROR", "PERIOD_RTOL",
    "PERIOD_RTOL_LOOSE", "K01_CHAOS_THRESHOLD", "MAX_PERIOD", "CONTRACTION_FLOOR", "ZERO_ONE_SEED",
    "CONVERGED_RTOL", "CONVERGED_WINDOW",
]
