"""ISO 6336-1 method B values of a standard spur pair, the cross-check of gearlib's own stiffness and resonance:
the single stiffness c', the mesh stiffness c_gamma_alpha and the main resonance speed n_E1 of the pinion.

For an unshifted spur pair (x1 = x2 = 0, beta = 0) of solid blanks (ISO 6336-1:2006, clause 9 and 6.5):

* q' = C1 + C2/z_n1 + C3/z_n2 [mm um/N] (the flexibility of a tooth pair; the C4..C9 terms multiply the
  profile shifts and vanish), c'_th = 1/q' (clause 9, the theoretical single stiffness);
* c' = c'_th C_M C_R C_B cos(beta) (E/E_st), C_M = 0.8, C_R = 1 (solid blank), the basic-rack factor
  C_B = [1 + 0.5 (1.2 - h_fP/m)] [1 - 0.02 (20 deg - alpha)] with h_fP the dedendum of the basic rack
  (``dedendum_coef`` m), E_st = 206 GPa (the steel of the fit). Valid for a line load F_t K_A / b of at least
  100 N/mm; below it the standard reduces c' (``line_load`` reports the load of a torque, the reduction is
  not applied);
* c_gamma_alpha = c' (0.75 eps_alpha + 0.25), the mean mesh stiffness per unit face width [N/(mm um)];
* n_E1 = 30000/(pi z1) sqrt(c_gamma_alpha / m_red) [rpm] (eq. 6) with the reduced mass per unit face width
  m_red = m1* m2*/(m1* + m2*), m* = J*/r_b^2 (J* the moment of inertia per unit face width) [kg/mm], which
  is m_e / b of ``GearPair`` (eq. 30 gives it for solid discs of the mean diameter (d_a + d_f)/2, the inertias
  of the example gear files).

n_E1 is the pinion speed whose mesh frequency z1 n1/60 equals sqrt(c_gamma_alpha b / m_e)/(2 pi): gearlib's
resonance speed (Omega = 1, ``params.physical_scales``) with k_m replaced by c_gamma_alpha b, so the ratio of
the two speeds is sqrt(k_m / (c_gamma_alpha b)) (docs/model.md, section 9).

References
----------
* ISO 6336-1:2006, Calculation of load capacity of spur and helical gears - Part 1: Basic principles,
  introduction and general influence factors: clause 9 (tooth stiffness parameters c' and c_gamma, method B),
  6.5 (dynamic factor, method B: resonance running speed n_E1, eq. 6; reduced mass, eq. 30).
* The same formulas with these coefficients in G. F. S. Rebouças' ISO 6336 implementation
  (github.com/gfsReboucas/Drivetrain, ``Gear_Set.m`` cprime_th, cprime, c_gamma_alpha; ``ISO_6336.m``
  dynamic_factor), which cites ISO 6336-1:2006 and ISO/TR 6336-30:2017.
"""
from __future__ import annotations

import math

from .geometry import GearPair

#: ISO 6336-1:2006 clause 9 (method B), C1..C9 of q' = C1 + C2/z_n1 + C3/z_n2 + C4 x1 + C5 x1/z_n1 + C6 x2
#: + C7 x2/z_n2 + C8 x1^2 + C9 x2^2 [mm um/N].
ISO6336_C = (0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182)
#: Correction factor C_M between the theoretical and the measured single stiffness (clause 9).
C_M = 0.8
#: Gear blank factor C_R of a solid blank (clause 9).
C_R = 1.0
#: Young's modulus of the steel the fit was made for [GPa] (c' scales with E/E_st).
E_STEEL_GPA = 206.0
#: The line load F_t K_A / b [N/mm] above which c' holds as given (clause 9).
LINE_LOAD_MIN = 100.0


def single_stiffness(gear: GearPair) -> dict:
    """The single stiffness c' of ISO 6336-1 method B for the unshifted spur pair.

    Parameters
    ----------
    gear : GearPair
        The pair (x1 = x2 = 0, beta = 0, solid blanks).

    Returns
    -------
    dict
        ``q_prime`` [mm um/N] (z_n1 the pinion, the smaller tooth count), ``c_th`` = 1/q', ``C_B`` and
        ``c_prime`` = c'_th C_M C_R C_B (E/E_st) [N/(mm um)], for a line load of at least ``LINE_LOAD_MIN``.

    References
    ----------
    .. [1] ISO 6336-1:2006, clause 9 (tooth stiffness, method B).
    """
    C = ISO6336_C
    zn1, zn2 = sorted((gear.z1, gear.z2))
    x1 = x2 = 0.0
    q = (C[0] + C[1] / zn1 + C[2] / zn2 + C[3] * x1 + C[4] * x1 / zn1 + C[5] * x2 + C[6] * x2 / zn2
         + C[7] * x1**2 + C[8] * x2**2)
    c_th = 1.0 / q
    C_B = (1.0 + 0.5 * (1.2 - gear.dedendum_coef)) * (1.0 - 0.02 * (20.0 - gear.pressure_angle_deg))
    return {"q_prime": q, "c_th": c_th, "C_B": C_B, "c_prime": c_th * C_M * C_R * C_B * (gear.E_GPa / E_STEEL_GPA)}


def mesh_stiffness(gear: GearPair) -> dict:
    """``single_stiffness`` and the mesh stiffness c_gamma_alpha = c' (0.75 eps_alpha + 0.25).

    Parameters
    ----------
    gear : GearPair
        The pair.

    Returns
    -------
    dict
        q_prime, c_th, C_B, c_prime, c_gamma_alpha_N_per_mm_um and c_gamma_alpha_N_per_m (c_gamma_alpha times
        the face width; 1 N/(mm um) = 1e9 N/m^2).

    References
    ----------
    .. [1] ISO 6336-1:2006, clause 9.
    """
    out = single_stiffness(gear)
    c_ga = out["c_prime"] * (0.75 * gear.contact_ratio + 0.25)
    out.update(c_gamma_alpha_N_per_mm_um=c_ga, c_gamma_alpha_N_per_m=c_ga * 1e9 * gear.face_width)
    return out


def reduced_mass(gear: GearPair) -> float:
    """The reduced mass per unit face width of the pair.

    Parameters
    ----------
    gear : GearPair
        The pair (its inertias I1, I2 and base radii).

    Returns
    -------
    float
        m_red = m1* m2*/(m1* + m2*) [kg/mm] with m* = J*/r_b^2, J* the moment of inertia per unit face width:
        the equivalent mass m_e of the pair divided by the face width [mm].

    References
    ----------
    .. [1] ISO 6336-1:2006, 6.5.9 (eq. 30 gives it for solid discs of the mean diameter (d_a + d_f)/2).
    """
    return gear.m_e / gear.face_width_mm


def resonance_speed(gear: GearPair) -> float:
    """The main resonance speed n_E1 of the pinion by ISO 6336-1 method B.

    Parameters
    ----------
    gear : GearPair
        The pair.

    Returns
    -------
    float
        n_E1 = 30000/(pi z1) sqrt(c_gamma_alpha / m_red) [rpm], c_gamma_alpha [N/(mm um)] of ``mesh_stiffness``
        and m_red [kg/mm] of ``reduced_mass``.

    References
    ----------
    .. [1] ISO 6336-1:2006, 6.5, eq. (6).
    """
    c_ga = mesh_stiffness(gear)["c_gamma_alpha_N_per_mm_um"]
    return 30000.0 / (math.pi * gear.z1) * math.sqrt(c_ga / reduced_mass(gear))


def line_load(gear: GearPair, torque_Nm: float) -> float:
    """The nominal tangential load per unit face width of a pinion torque.

    Parameters
    ----------
    gear : GearPair
        The pair.
    torque_Nm : float
        The pinion torque T [N m].

    Returns
    -------
    float
        F_t / b [N/mm], F_t = 2000 T / d_1 at the reference circle (d_1 [mm]), K_A = 1.

    References
    ----------
    .. [1] ISO 6336-1:2006, 4.2 (nominal tangential load).
    """
    return abs(2000.0 * torque_Nm / (gear.module_mm * gear.z1)) / gear.face_width_mm


def method_b(gear: GearPair, torque_Nm: float | None = None) -> dict:
    """The ISO 6336-1 method B values of the pair, the cross-check of ``geometry --json``.

    Parameters
    ----------
    gear : GearPair
        The pair.
    torque_Nm : float, optional
        A pinion torque, for the line load.

    Returns
    -------
    dict
        c_prime_N_per_mm_um, c_gamma_alpha_N_per_mm_um, c_gamma_alpha_N_per_m, n_E1_rpm (``resonance_speed``),
        m_red_kg_per_mm; line_load_N_per_mm (``line_load``) and c_prime_valid (the line load reaches the
        ``LINE_LOAD_MIN`` for which c' holds as given), both None without a torque.

    References
    ----------
    .. [1] ISO 6336-1:2006, clause 9 and 6.5.
    .. [2] docs/model.md, section 9.3.
    """
    s = mesh_stiffness(gear)
    out = {"c_prime_N_per_mm_um": s["c_prime"], "c_gamma_alpha_N_per_mm_um": s["c_gamma_alpha_N_per_mm_um"],
           "c_gamma_alpha_N_per_m": s["c_gamma_alpha_N_per_m"], "m_red_kg_per_mm": reduced_mass(gear),
           "n_E1_rpm": resonance_speed(gear), "line_load_N_per_mm": None, "c_prime_valid": None}
    if torque_Nm is not None:
        w = line_load(gear, torque_Nm)
        out.update(line_load_N_per_mm=w, c_prime_valid=bool(w >= LINE_LOAD_MIN))
    return out


def compare(gear: GearPair, torque_Nm: float | None = None) -> dict:
    """gearlib's stiffness and resonance speed of a pair beside the ISO 6336-1 method B values.

    gearlib's potential-energy numbers (``model.stiffness``): the mean mesh stiffness k_m, the single-pair
    extremes over the contact, the Hertz stiffness, the fit error and the resonance speed (the pinion speed of
    Omega = 1, omega_n = sqrt(k_m / m_e)); beside them ``method_b`` and the ratios. What ``geometry --json``
    and notebook 06 show (docs/model.md, section 9, for why they differ).

    Parameters
    ----------
    gear : GearPair
        The pair.
    torque_Nm : float, optional
        The pinion torque (for the line load and whether c' applies).

    Returns
    -------
    dict
        k_mean_N_per_m, k_mean_N_per_mm_um (per unit face width), k_single_min_N_per_m, k_single_max_N_per_m,
        k_hertz_N_per_m, fit_rel_error, resonance_rpm; iso6336_c_prime_N_per_mm_um,
        iso6336_c_gamma_alpha_N_per_mm_um, iso6336_c_gamma_alpha_N_per_m, iso6336_n_E1_rpm,
        iso6336_line_load_N_per_mm, iso6336_c_prime_valid (None without ``torque_Nm``); k_mean_over_iso and
        resonance_over_iso.

    References
    ----------
    ISO 6336-1:2006, clause 9 (method B) and 6.5 (n_E1); docs/model.md, section 9.
    """
    from . import stiffness as st
    from .params import physical_scales

    k_m = st.mean_mesh_stiffness(gear)
    kmin, kmax = st.single_pair_extremes(gear)
    iso = method_b(gear, torque_Nm)
    resonance = physical_scales(gear)["rpm"]
    return {
        "k_mean_N_per_m": k_m,
        "k_mean_N_per_mm_um": k_m * 1e-9 / gear.face_width,
        "k_single_min_N_per_m": kmin,
        "k_single_max_N_per_m": kmax,
        "k_hertz_N_per_m": st.hertz_stiffness(gear),
        "fit_rel_error": st.fit_error(gear),
        "resonance_rpm": resonance,
        "iso6336_c_prime_N_per_mm_um": iso["c_prime_N_per_mm_um"],
        "iso6336_c_gamma_alpha_N_per_mm_um": iso["c_gamma_alpha_N_per_mm_um"],
        "iso6336_c_gamma_alpha_N_per_m": iso["c_gamma_alpha_N_per_m"],
        "iso6336_n_E1_rpm": iso["n_E1_rpm"],
        "iso6336_line_load_N_per_mm": iso["line_load_N_per_mm"],
        "iso6336_c_prime_valid": iso["c_prime_valid"],
        "k_mean_over_iso": k_m / iso["c_gamma_alpha_N_per_m"],
        "resonance_over_iso": resonance / iso["n_E1_rpm"],
    }
