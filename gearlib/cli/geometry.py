"""``python -m gearlib geometry``: geometry, mesh stiffness and resonance speed of a gear pair beside the ISO
6336-1 method B values (default: the paper's Table 1 gear; ``--gear FILE`` a gear file's pair, the options
below change single fields; ``--json`` for machine-readable output)."""
from __future__ import annotations

import json

#: The gear options: GearPair field -> (option, type, help).
GEAR_OPTIONS = {
    "z1": ("--z1", int, "teeth of gear 1 (driving)"), "z2": ("--z2", int, "teeth of gear 2"),
    "module_mm": ("--module", float, "module [mm]"), "face_width_mm": ("--face-width", float, "face width [mm]"),
    "pressure_angle_deg": ("--pressure-angle", float, "pressure angle [deg]"),
    "addendum_coef": ("--addendum", float, "addendum coefficient"),
    "dedendum_coef": ("--dedendum", float, "dedendum coefficient"),
    "I1_kg_mm2": ("--I1", float, "moment of inertia of gear 1 [kg mm^2]"),
    "I2_kg_mm2": ("--I2", float, "moment of inertia of gear 2 [kg mm^2]"),
    "E_GPa": ("--E", float, "Young's modulus [GPa]"), "nu": ("--nu", float, "Poisson's ratio"),
    "bore_ratio": ("--bore-ratio", float, "bore radius / root radius"),
}


def _gear_from_args(args):
    """The pair of ``--gear FILE`` (else the paper's Table 1 pair) with every given gear option applied, and the
    pinion torque of the file's operating point (None without a file)."""
    from ..model.gearfile import load_gear
    from ..model.geometry import paper_gear

    if args.gear:
        gear, params = load_gear(args.gear)
        torque = params.physical()["pinion_torque_Nm"]
    else:
        gear, torque = paper_gear(), None
    changes = {f: getattr(args, f) for f in GEAR_OPTIONS if getattr(args, f, None) is not None}
    return (gear.replace(**changes) if changes else gear), torque


def _geometry_report(gear, torque_Nm=None) -> dict:
    """Geometry and stiffness numbers of a gear pair beside the ISO 6336-1 method B values: ``geometry --json``.

    Geometry (``GearPair.summary()``, lengths in mm), then gearlib's stiffness numbers beside the ISO 6336-1
    method B values and their ratios (``model.iso6336.compare``).
    """
    from ..model import iso6336

    out = {
        "z1": gear.z1, "z2": gear.z2, "module_mm": gear.module_mm, "face_width_mm": gear.face_width_mm,
        "pressure_angle_deg": gear.pressure_angle_deg, "addendum_coef": gear.addendum_coef,
        "dedendum_coef": gear.dedendum_coef, "I1_kg_mm2": gear.I1_kg_mm2, "I2_kg_mm2": gear.I2_kg_mm2,
        "E_GPa": gear.E_GPa, "nu": gear.nu, "bore_ratio": gear.bore_ratio,
    }
    out.update({k: (float(v) if not isinstance(v, int) else v) for k, v in gear.summary().items()})
    out["line_of_action_mm"] = gear.line_of_action * 1e3
    out["single_pair_duration"] = 2.0 - gear.contact_ratio if gear.n_pairs == 2 else None
    out.update(iso6336.compare(gear, torque_Nm))
    if out["single_pair_duration"] is None:
        del out["single_pair_duration"]
    return out


def _run_geometry(args) -> int:
    gear, torque = _gear_from_args(args)          # ValueError -> one-line error in main()
    rep = _geometry_report(gear, torque)
    if args.json:
        print(json.dumps(rep, indent=2))
        return 0
    rows = [
        ("teeth z1 / z2", f"{gear.z1} / {gear.z2}"),
        ("module [mm]", f"{gear.module_mm:g}"),
        ("face width [mm]", f"{gear.face_width_mm:g}"),
        ("pressure angle [deg]", f"{gear.pressure_angle_deg:g}"),
        ("base radius [mm]", f"{rep['base_radius_mm']:.3f}"),
        ("addendum radius [mm]", f"{rep['addendum_radius_mm']:.3f}"),
        ("root radius [mm]", f"{rep['root_radius_mm']:.3f}"),
        ("base pitch [mm]", f"{rep['base_pitch_mm']:.3f}"),
        ("path of contact [mm]", f"{rep['path_of_contact_mm']:.3f}"),
        ("contact ratio eps", f"{rep['contact_ratio']:.4f}"),
        ("pairs N = ceil(eps)", f"{rep['n_pairs']}"),
        ("pitch point [mm from engagement]", f"{rep['pitch_point_distance_mm']:.3f}"),
        ("pitch point phase [mesh periods]", f"{rep['pitch_point_phase']:.4f}"),
        ("equivalent mass [kg]", f"{rep['equivalent_mass_kg']:.5f}"),
        ("mean mesh stiffness k_m [N/m]", f"{rep['k_mean_N_per_m']:.4e}"),
        ("single pair min / max [N/m]", f"{rep['k_single_min_N_per_m']:.4e} / {rep['k_single_max_N_per_m']:.4e}"),
        ("Hertz stiffness [N/m]", f"{rep['k_hertz_N_per_m']:.4e}"),
        ("k_m per face width [N/(mm um)]", f"{rep['k_mean_N_per_mm_um']:.3f}"),
        ("ISO 6336 c' [N/(mm um)]", f"{rep['iso6336_c_prime_N_per_mm_um']:.3f}"),
        ("ISO 6336 c_gamma_alpha [N/(mm um)]", f"{rep['iso6336_c_gamma_alpha_N_per_mm_um']:.3f}"),
        ("ISO 6336 c_gamma_alpha * b [N/m]", f"{rep['iso6336_c_gamma_alpha_N_per_m']:.4e}"),
        ("k_m / ISO", f"{rep['k_mean_over_iso']:.3f}"),
        ("resonance speed, Omega = 1 [rpm]", f"{rep['resonance_rpm']:.0f}"),
        ("ISO 6336 resonance speed n_E1 [rpm]", f"{rep['iso6336_n_E1_rpm']:.0f}"),
        ("resonance / ISO", f"{rep['resonance_over_iso']:.3f}"),
    ]
    if rep["iso6336_line_load_N_per_mm"] is not None:
        note = "" if rep["iso6336_c_prime_valid"] else " (below the 100 N/mm c' assumes)"
        rows.append(("ISO 6336 line load F_t/b [N/mm]", f"{rep['iso6336_line_load_N_per_mm']:.1f}{note}"))
    width = max(len(r[0]) for r in rows)
    for name, value in rows:
        print(f"{name:<{width}}  {value}")
    return 0


def register(subparsers) -> None:
    """Add the ``geometry`` subcommand's parser, its options and its run function (``func``).

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The subcommands of ``cli.build_parser``.
    """
    from ..model.geometry import GearPair

    p = subparsers.add_parser(
        "geometry", help="gear pair geometry, mesh stiffness and resonance speed beside ISO 6336 (default: the "
                         "paper's Table 1 gear)",
        description="Involute geometry, contact ratio, potential-energy mesh stiffness and resonance speed of a "
                    "standard spur gear pair beside the ISO 6336-1 method B values (c', c_gamma_alpha, n_E1). "
                    "Defaults are the paper's Table 1 gear, or the pair of --gear FILE; the options below change "
                    "single fields.")
    p.add_argument("--gear", metavar="FILE", help="gear file (TOML; examples/*.toml): its [gear] pair, and its "
                   "torque for the ISO line load")
    defaults = GearPair()
    for field, (option, kind, text) in GEAR_OPTIONS.items():
        p.add_argument(option, dest=field, type=kind, default=None,
                       help=f"{text} (default: the gear file's, else {getattr(defaults, field)!r})")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(func=_run_geometry)
