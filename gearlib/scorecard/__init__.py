"""Reproduction scorecard: every motion and impact state the paper's text states, checked against gearlib.

One job per module:

``statements``      the table ``gearlib/data/paper_statements.csv``: parsing, validation, the values each
                    row checks, ``stated_states`` (what the table states for a figure);
``settings``        ``Resolution`` (``PUBLICATION``, ``QUICK``) and the constants of the diagnosis;
``batch``           the points every statement needs, de-duplicated, run through ``engine.run_batch`` /
                    ``engine.lyapunov_many`` in one call per table group; labels by ``analysis.decide``,
                    marginal points continued (``analysis.unresolved``, ``analysis.MARGINAL_EXTENSION``);
``judging``         statement -> computed text, match;
``diagnosis``       the likely cause of each mismatch (its diagnostic points and the one-line cause);
``evaluation``      ``evaluate`` / ``evaluate_many``: request, run, judge, diagnose;
``cache``           the on-disk cache of the default set-up's rows (atomic writes);
``report``          summary, markdown, ``write_report``;
``identification``  readings of the unprinted set-up (``reading_setup``, ``setup_of``), ``identify``,
                    ``best_reading``.

Command line: ``python -m gearlib scorecard [--quick] [--json] [reading options]`` (``gearlib.cli.scorecard``).
"""
from .evaluation import ROW_FIELDS, evaluate, evaluate_many
from .identification import (BORE_RATIOS, FORCE_RATIO, IDENTIFICATION_GRID, best_reading, identify,
                             reading_setup, setup_of)
from .report import (SECTION_PARAM, mismatches, report_text, score, section_rows, summary, to_frame, to_markdown,
                     write_report)
from .settings import FIG5_OMEGAS, INITIAL_STATES, KS_REL_TOL, PUBLICATION, QUICK, Resolution, resolution
from .statements import CHECKS, DATA_PATH, FIELDS, SECTION_TITLES, load_statements, stated_states

__all__ = ["DATA_PATH", "FIELDS", "CHECKS", "Resolution", "PUBLICATION", "QUICK", "INITIAL_STATES",
           "load_statements", "evaluate", "evaluate_many", "summary", "score", "to_frame", "to_markdown",
           "section_rows", "mismatches", "write_report", "reading_setup", "identify", "best_reading",
           "IDENTIFICATION_GRID", "BORE_RATIOS", "KS_REL_TOL", "resolution", "SECTION_PARAM", "SECTION_TITLES",
           "FIG5_OMEGAS", "stated_states", "report_text", "setup_of", "FORCE_RATIO", "ROW_FIELDS"]
