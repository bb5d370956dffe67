"""Options shared by the subcommands: the load case, the model parameters and the model readings.

Every parameter option defaults to ``paper_params(--load)`` (the value is filled in after parsing, so
``--load heavy`` changes the defaults of Fm and Fa); ``--help`` shows those defaults and the allowed ranges
(``model.FLOAT_FIELDS``, the one table of ranges).
"""
from __future__ import annotations

from ..model import DAMPING_MODELS, FLOAT_FIELDS, PAPER_LOADS, paper_params
from ..friction import FRICTION_MODELS
from ..stiffness import STIFFNESS_MODELS
from ..validate import interval

__all__ = ["PARAM_HELP", "MODEL_OPTIONS", "add_load_option", "add_param_options", "params_from_args",
           "changed_fields"]

#: Parameter options and their meaning (the fields of ``Params`` a user sets from the command line).
PARAM_HELP = {
    "Omega": "mesh frequency ratio omega/omega_n",
    "zeta": "damping ratio",
    "b": "half backlash (dimensionless, b_c/b_n)",
    "mu": "friction coefficient",
    "Fm": "mean load (dimensionless)",
    "Fa": "transmission error amplitude (dimensionless)",
    "phi": "excitation phase [rad]",
}
#: Model-reading options and their choices.
MODEL_OPTIONS = {"stiffness": STIFFNESS_MODELS, "friction": FRICTION_MODELS, "damping": DAMPING_MODELS}


def _default_text(name):
    vals = {load: getattr(paper_params(load), name) for load in PAPER_LOADS}
    if len(set(vals.values())) == 1:
        return f"{next(iter(vals.values()))!r}"
    return ", ".join(f"{v!r} {load}" for load, v in vals.items())


def add_load_option(p):
    p.add_argument("--load", choices=tuple(PAPER_LOADS), default="light",
                   help="paper load case: its parameters are the defaults of the options below (default light)")


def add_param_options(p, skip=()):
    """Add --load, one option per ``PARAM_HELP`` field (except ``skip``) and the model readings."""
    add_load_option(p)
    for name, text in PARAM_HELP.items():
        if name in skip:
            continue
        lo, hi, lo_open = FLOAT_FIELDS[name]
        p.add_argument(f"--{name}", type=float, metavar="X",
                       help=f"{text}; range {interval(lo, hi, lo_open)} (default: paper_params(load): "
                            f"{_default_text(name)})")
    for name, allowed in MODEL_OPTIONS.items():
        p.add_argument(f"--{name}", choices=allowed, metavar="NAME",
                       help=f"{name} model, one of {', '.join(allowed)} (default: {_default_text(name)})")


def changed_fields(args) -> dict:
    """The Params fields given on the command line (None = not given)."""
    names = tuple(PARAM_HELP) + tuple(MODEL_OPTIONS)
    return {k: getattr(args, k) for k in names if getattr(args, k, None) is not None}


def params_from_args(args):
    """paper_params(args.load) with every given option applied (validated: ValueError names the field)."""
    return paper_params(args.load, **changed_fields(args))
