"""Command line interface: ``python -m gearlib <subcommand> ...``.

Subcommands are registered by small ``add_<name>_command(subparsers)`` functions listed in ``COMMANDS``;
each sets ``func`` (a callable taking the parsed ``argparse.Namespace`` and returning an exit code) with
``parser.set_defaults(func=...)``.  To add a subcommand (``sweep``, ``state``, ``bench``), write such a
function and append it to ``COMMANDS``.

Errors: bad arguments and invalid gear data exit with status 2 and print one line ``error: <message>``
on stderr (no usage dump, no traceback).

Implemented:
  geometry   gear pair geometry and mesh stiffness numbers (``--json`` for machine-readable output).
  state      motion / impact state and largest Lyapunov exponent at one parameter point.
  sweep      one-parameter sweep to netCDF.
  bench      benchmark of the integration engines.
"""
from __future__ import annotations

import argparse
import json
import sys

import numpy as np

__all__ = ["main", "build_parser", "COMMANDS", "CLIError"]


class CLIError(Exception):
    """An error reported to the user as one ``error: ...`` line (exit status 2)."""


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line on stderr (``error: <message>``), exit status 2."""

    def error(self, message):
        raise CLIError(message)


# ---------------------------------------------------------------------------------------- geometry
def _gear_from_args(args):
    from gearlib.geometry import GearPair

    return GearPair(
        z1=args.z1, z2=args.z2, module_mm=args.module, face_width_mm=args.face_width,
        pressure_angle_deg=args.pressure_angle, addendum_coef=args.addendum, dedendum_coef=args.dedendum,
        E_GPa=args.E, nu=args.nu, bore_ratio=args.bore_ratio,
    )


def geometry_report(gear) -> dict:
    """geometry_report(gear) -> dict

    Geometry (``GearPair.summary()``, lengths in mm) and stiffness numbers of a gear pair: k_mean_N_per_m
    (mean PE mesh stiffness k_m), k_single_min/max_N_per_m (single-pair PE stiffness over the contact),
    k_hertz_N_per_m, fit_rel_error, iso6336_c_gamma_alpha_N_per_mm_um / _N_per_m and
    k_mean_over_iso.
    """
    from gearlib import stiffness as st

    out = {
        "z1": gear.z1, "z2": gear.z2, "module_mm": gear.module_mm, "face_width_mm": gear.face_width_mm,
        "pressure_angle_deg": gear.pressure_angle_deg, "addendum_coef": gear.addendum_coef,
        "dedendum_coef": gear.dedendum_coef, "E_GPa": gear.E_GPa, "nu": gear.nu, "bore_ratio": gear.bore_ratio,
    }
    out.update({k: (float(v) if not isinstance(v, int) else v) for k, v in gear.summary().items()})
    out["line_of_action_mm"] = gear.line_of_action * 1e3
    out["single_pair_duration"] = 2.0 - gear.contact_ratio if gear.n_pairs == 2 else None
    k_m = st.mean_mesh_stiffness(gear)
    kmin, kmax = st.single_pair_extremes(gear)
    iso = st.iso6336_mesh_stiffness(gear)
    out.update({
        "k_mean_N_per_m": k_m,
        "k_single_min_N_per_m": kmin,
        "k_single_max_N_per_m": kmax,
        "k_hertz_N_per_m": st.hertz_stiffness(gear),
        "fit_rel_error": st.fit_error(gear),
        "iso6336_c_prime_N_per_mm_um": iso["c_prime"],
        "iso6336_c_gamma_alpha_N_per_mm_um": iso["c_gamma_alpha_N_per_mm_um"],
        "iso6336_c_gamma_alpha_N_per_m": iso["c_gamma_alpha_N_per_m"],
        "k_mean_over_iso": k_m / iso["c_gamma_alpha_N_per_m"],
    })
    if out["single_pair_duration"] is None:
        del out["single_pair_duration"]
    return out


def _run_geometry(args) -> int:
    gear = _gear_from_args(args)          # ValueError -> one-line error in main()
    rep = geometry_report(gear)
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
        ("ISO 6336 c_gamma_alpha [N/(mm um)]", f"{rep['iso6336_c_gamma_alpha_N_per_mm_um']:.3f}"),
        ("ISO 6336 c_gamma_alpha * b [N/m]", f"{rep['iso6336_c_gamma_alpha_N_per_m']:.4e}"),
        ("k_m / ISO", f"{rep['k_mean_over_iso']:.3f}"),
    ]
    width = max(len(r[0]) for r in rows)
    for name, value in rows:
        print(f"{name:<{width}}  {value}")
    return 0


def add_geometry_command(subparsers) -> None:
    """Register ``geometry``: geometry and stiffness numbers of a gear pair (default: the paper's Table 1)."""
    p = subparsers.add_parser(
        "geometry", help="gear pair geometry and mesh stiffness (default: the paper's Table 1 gear)",
        description="Involute geometry, contact ratio and potential-energy / ISO 6336 mesh stiffness of a "
                    "standard spur gear pair. Defaults are the paper's Table 1 gear.")
    p.add_argument("--z1", type=int, default=25, help="teeth of gear 1 (driving), default 25")
    p.add_argument("--z2", type=int, default=25, help="teeth of gear 2, default 25")
    p.add_argument("--module", type=float, default=5.0, help="module [mm], default 5")
    p.add_argument("--face-width", type=float, default=60.0, help="face width [mm], default 60")
    p.add_argument("--pressure-angle", type=float, default=20.0, help="pressure angle [deg], default 20")
    p.add_argument("--addendum", type=float, default=1.0, help="addendum coefficient, default 1")
    p.add_argument("--dedendum", type=float, default=1.25, help="dedendum coefficient, default 1.25")
    p.add_argument("--E", type=float, default=206.0, help="Young's modulus [GPa], default 206")
    p.add_argument("--nu", type=float, default=0.3, help="Poisson's ratio, default 0.3")
    p.add_argument("--bore-ratio", type=float, default=0.5, help="bore radius / root radius, default 0.5")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(func=_run_geometry)


# ---------------------------------------------------------------------------------------- shared options
def _add_param_options(p, omega_default=None):
    """Model options shared by ``state`` and ``sweep``: load case, dimensionless parameters, model names."""
    p.add_argument("--load", choices=("light", "heavy"), default="light", help="paper load case, default light")
    p.add_argument("--Omega", type=float, default=omega_default, help="mesh frequency ratio")
    p.add_argument("--zeta", type=float, help="damping ratio")
    p.add_argument("--b", type=float, help="half backlash (dimensionless)")
    p.add_argument("--mu", type=float, help="friction coefficient")
    p.add_argument("--Fm", type=float, help="mean load")
    p.add_argument("--Fa", type=float, help="transmission error amplitude")
    p.add_argument("--phi", type=float, help="excitation phase [rad]")
    p.add_argument("--stiffness", help="stiffness model (potential-energy, constant, rectangular, fourier)")
    p.add_argument("--friction", help="friction model (paper, ref29, none)")
    p.add_argument("--damping", help="damping reading (mean, paper, constant)")


def _params_from_args(args):
    from gearlib.model import paper_params

    changes = {k: getattr(args, k) for k in ("Omega", "zeta", "b", "mu", "Fm", "Fa", "phi", "stiffness",
                                                "friction", "damping") if getattr(args, k, None) is not None}
    return paper_params(args.load, **changes)


# ---------------------------------------------------------------------------------------- state
def state_report(params, method="fast", transient=500, periods=200, x0=0.0, v0=0.0) -> dict:
    """state_report(params, method="fast", transient=500, periods=200, x0=0.0, v0=0.0) -> dict

    The classified state of one parameter point: motion label ("P5", "chaos", "quasi-periodic",
    "diverged"), period, impact state, largest Lyapunov exponent and the dynamic load extremes."""
    from gearlib.analysis import classify
    from gearlib.integrate import simulate

    r = simulate(params, transient, periods, method=method, x0=x0, v0=v0)
    m = classify(r)
    f = lambda v: None if v is None or not np.isfinite(v) else float(v)  # noqa: E731
    return {"motion": m.label, "period": m.period, "impact": m.impact, "lle": f(m.lle),
            "Fk_min": f(r.Fk_min), "Fk_max": f(r.Fk_max), "x_min": f(r.x_min), "x_max": f(r.x_max),
            "status": r.status, "message": r.message}


def _run_state(args) -> int:
    if args.Omega is None:
        raise CLIError("--Omega is required")
    p = _params_from_args(args)
    rep = state_report(p, args.method, args.transient, args.periods, args.x0, args.v0)
    if args.json:
        print(json.dumps(rep))
    else:
        lle = "nan" if rep["lle"] is None else f"{rep['lle']:.4f}"
        print(f"{rep['motion']}, {rep['impact']} impact, lle = {lle}, Fk in [{rep['Fk_min']}, {rep['Fk_max']}]")
    return 0


def add_state_command(subparsers) -> None:
    """Register ``state``: the motion and impact state at one parameter point."""
    p = subparsers.add_parser("state", help="motion state, impact state and Lyapunov exponent at one point",
                              description="Simulate one point and classify it (period-n / chaos / "
                                          "quasi-periodic / diverged, impact state, largest Lyapunov exponent).")
    _add_param_options(p)
    p.add_argument("--method", choices=("fast", "reference"), default="fast", help="integrator, default fast")
    p.add_argument("--transient", type=int, default=500, help="transient mesh periods, default 500")
    p.add_argument("--periods", type=int, default=200, help="recorded mesh periods, default 200")
    p.add_argument("--x0", type=float, default=0.0, help="initial X, default 0")
    p.add_argument("--v0", type=float, default=0.0, help="initial dX/dtau, default 0")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=_run_state)


# ---------------------------------------------------------------------------------------- sweep
def _run_sweep(args) -> int:
    from gearlib.sweeps import sweep

    if args.num < 1:
        raise CLIError(f"--num={args.num} is out of range, allowed: an integer >= 1")
    p = _params_from_args(args)
    values = np.linspace(args.start, args.stop, args.num)
    ds = sweep(p, args.param, values, transient=args.transient, record=args.record,
               steps_per_period=args.steps, start=args.init, keep=args.keep, lle=args.lle,
               progress=False if args.quiet else None)
    if args.out:
        ds.to_netcdf(args.out)
    counts = {k: int((ds.impact.values == k).sum()) for k in np.unique(ds.impact.values)}
    summary = {"param": args.param, "num": int(args.num), "elapsed_s": ds.attrs["elapsed_s"],
               "diverged": int((ds.status.values != 0).sum()), "impact_counts": counts, "out": args.out}
    print(json.dumps(summary))
    return 0


def add_sweep_command(subparsers) -> None:
    """Register ``sweep``: a one-parameter sweep written to netCDF."""
    p = subparsers.add_parser("sweep", help="one-parameter sweep (bifurcation data) to netCDF",
                              description="Sweep one parameter with the fast kernel and write the xarray "
                                          "Dataset (Poincare points, extremes, impact, status) to netCDF.")
    _add_param_options(p, omega_default=None)
    p.add_argument("--param", required=True, help="parameter to sweep (Omega, zeta, b, mu, Fm, Fa, phi)")
    p.add_argument("--start", type=float, required=True, help="first value")
    p.add_argument("--stop", type=float, required=True, help="last value")
    p.add_argument("--num", type=int, default=1000, help="number of values, default 1000")
    p.add_argument("--transient", type=int, default=500, help="transient mesh periods, default 500")
    p.add_argument("--record", type=int, default=200, help="recorded mesh periods, default 200")
    p.add_argument("--steps", type=int, default=256, help="RK4 steps per mesh period, default 256")
    p.add_argument("--init", choices=("zero", "continue-forward", "continue-backward"), default="zero",
                   help="initial state of each point, default zero")
    p.add_argument("--keep", choices=("poincare", "series"), default="poincare", help="what to keep")
    p.add_argument("--lle", action="store_true", help="also compute the largest Lyapunov exponent per point")
    p.add_argument("--out", help="netCDF output file")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_run_sweep)


# ---------------------------------------------------------------------------------------- bench
def _run_bench(args) -> int:
    from gearlib import bench

    r = bench.run(quick=args.quick)
    if args.json:
        print(json.dumps(r, indent=2))
    else:
        print(bench.format_report(r))
    return 0


def add_bench_command(subparsers) -> None:
    """Register ``bench``: integration engine benchmark (see gearlib.bench)."""
    p = subparsers.add_parser("bench", help="benchmark: solve_ivp vs the fast kernel, sweep time, steps/s",
                              description="Benchmark the integrators (gearlib.bench).")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--quick", action="store_true", help="fewer repetitions (under a minute)")
    p.set_defaults(func=_run_bench)


# ---------------------------------------------------------------------------------------- parser
COMMANDS = [add_geometry_command, add_state_command, add_sweep_command, add_bench_command]
"""Functions ``f(subparsers)`` that register one subcommand each."""


def build_parser() -> argparse.ArgumentParser:
    """build_parser() -> argparse.ArgumentParser with every subcommand in ``COMMANDS`` registered."""
    parser = _Parser(prog="python -m gearlib",
                     description="gearlib: spur gear pair with friction, backlash and time-varying mesh stiffness")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for register in COMMANDS:
        register(sub)
    return parser


def _one_line(message) -> str:
    return " ".join(str(message).split())


def main(argv=None) -> int:
    """main(argv=None) -> int

    Parse ``argv`` (default ``sys.argv[1:]``), run the subcommand and return its exit status.  Argument
    and gear-data errors print ``error: <message>`` (one line) on stderr and return 2.
    """
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if getattr(args, "func", None) is None:
            parser.print_help(sys.stderr)
            return 2
        return int(args.func(args) or 0)
    except (CLIError, ValueError) as exc:
        print(f"error: {_one_line(exc)}", file=sys.stderr)
        return 2
