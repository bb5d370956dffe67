"""Reproduction scorecard: every motion and impact state the paper's text states, checked against gearlib.

One job per module:

``statements``      the table ``gearlib/data/paper_statements.csv``: parsing, validation, the values each
                    row checks, ``stated_states`` (what the table states for a figure);
``settings``        ``Resolution`` (``PUBLICATION``, ``QUICK``), its ``Numerics`` (the integrator of a batch:
                    gearlib's engine or ``LIKELY_NUMERICS``), the judging and diagnosis constants, ``CAUSES``;
``batch``           the points every statement needs, de-duplicated, integrated in one call per table group;
                    labels by ``analysis.decision`` (the one rule), exponents with their spread, labels of
                    still-contracting records confirmed by their orbit's multipliers; continuation sweeps;
``judging``         statement -> computed text, match (dense ranges at >= 90 %, ordered clean windows, jumps);
``diagnosis``       the cause of each mismatch (one of ``CAUSES``) and its evidence, re-run as ``state`` would;
``evaluation``      ``evaluate`` / ``evaluate_many``: request, run, judge, diagnose;
``cache``           the on-disk cache of the default set-up's rows (atomic writes);
``report``          summary, markdown, ``write_report``, ``check_section`` (the checks that hold whatever
                    the score);
``response_states`` the response figures' computed states against the stated ones (notebooks 02-04);
``identification``  readings of the unprinted set-up (``reading_setup``, ``setup_of``), ``identify``,
                    ``best_reading``.

Command line: ``python -m gearlib scorecard [--quick] [--json] [reading options]`` (``gearlib.cli.scorecard``).
"""
from .evaluation import ROW_FIELDS, evaluate, evaluate_many
from .identification import (BORE_RATIOS, FORCE_RATIO, HEAVY_LOADS, IDENTIFICATION_GRID, best_reading, identify,
                             reading_setup, setup_of)
from .report import (SECTION_PARAM, cause_counts, cause_text, check_section, mismatches, report_text, score,
                     section_rows, summary, to_frame, to_markdown, write_report)
from .response_states import SECTION_SYMBOLS, response_states, write_response_states
from .diagnosis import READINGS, reproduce
from .settings import (CAUSES, FIG5_OMEGAS, GEARLIB, INITIAL_STATES, KS_REL_TOL, LIKELY_NUMERICS, MIN_SCAN,
                       PUBLICATION, QUICK, RANGE_FRACTION, Numerics, Resolution, resolution)
from .statements import CHECKS, DATA_PATH, FIELDS, SECTION_TITLES, load_statements, stated_states

__all__ = ["DATA_PATH", "FIELDS", "CHECKS", "Resolution", "PUBLICATION", "QUICK", "INITIAL_STATES",
           "load_statements", "evaluate", "evaluate_many", "summary", "score", "to_frame", "to_markdown",
           "section_rows", "mismatches", "write_report", "reading_setup", "identify", "best_reading",
           "IDENTIFICATION_GRID", "BORE_RATIOS", "KS_REL_TOL", "resolution", "SECTION_PARAM", "SECTION_TITLES",
           "FIG5_OMEGAS", "stated_states", "report_text", "setup_of", "FORCE_RATIO", "ROW_FIELDS", "CAUSES",
           "Numerics", "GEARLIB", "HEAVY_LOADS", "LIKELY_NUMERICS", "MIN_SCAN", "RANGE_FRACTION", "READINGS", "reproduce", "cause_counts", "cause_text",
           "check_section", "SECTION_SYMBOLS", "response_states", "write_response_states"]
