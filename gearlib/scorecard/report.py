"""The report: score and summary line, section rows, markdown tables and the report file.

No timestamps anywhere: the same rows give the same text and the same file.
"""
from __future__ import annotations

import math
import os

from .cache import write_text_atomic
from .statements import SECTION_TITLES, SECTIONS

__all__ = ["score", "summary", "to_frame", "SECTION_PARAM", "section_rows", "mismatches", "to_markdown",
           "report_text", "write_report"]

#: The swept parameter of each results section (Conclusion rows join the section of their parameter).
SECTION_PARAM = {"3.1": "mu", "3.2": "Omega", "3.3": "zeta", "3.4": "b"}


def score(rows):
    """score(rows) -> (matched, total)."""
    return sum(bool(r["match"]) for r in rows), len(rows)


def summary(rows) -> str:
    """summary(rows) -> 'scorecard: 38/45 statements matched (84.4%)'."""
    m, n = score(rows)
    return f"scorecard: {m}/{n} statements matched ({100.0 * m / n if n else 0.0:.1f}%)"


def to_frame(rows):
    """to_frame(rows) -> pandas.DataFrame with the rows' columns."""
    import pandas as pd
    return pd.DataFrame(list(rows))


def section_rows(rows, section, conclusion=True):
    """section_rows(rows, section, conclusion=True) -> the rows of one section ('3.1' ... '3.4', or '4' /
    'Conclusion'). With ``conclusion`` (default) the Conclusion's statements about the section's swept
    parameter (Omega for 3.2, zeta for 3.3, b for 3.4) are included after the section's own rows."""
    sec = "4" if str(section).lower().startswith("conc") else str(section)
    own = [r for r in rows if r["section"] == sec]
    if conclusion and sec in SECTION_PARAM:
        own += [r for r in rows if r["section"] == "4" and r.get("param") == SECTION_PARAM[sec]]
    return own


def mismatches(rows):
    """mismatches(rows) -> the rows that do not match."""
    return [r for r in rows if not r["match"]]


def _cell(x):
    s = "" if x is None else str(x)
    return s.replace("|", "\\|").replace("\n", " ")


def to_markdown(rows, columns=("id", "figure", "load", "statement", "computed", "match", "cause")) -> str:
    """to_markdown(rows, columns=(...)) -> a markdown table of dicts (a ``match`` column shown as 'yes' /
    '**no**', floats with 4 significant digits, NaN empty)."""
    lines = ["| " + " | ".join(columns) + " |", "|" + "|".join("---" for _ in columns) + "|"]
    for r in rows:
        cells = []
        for c in columns:
            v = r.get(c, "")
            if c == "match":
                v = "yes" if v else "**no**"
            elif isinstance(v, float):
                v = "" if math.isnan(v) else f"{v:.4g}"
            cells.append(_cell(v))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _table_markdown(table):
    if table is None:
        return ""
    recs = table.to_dict("records") if hasattr(table, "to_dict") else list(table)
    return to_markdown(recs, columns=tuple(recs[0].keys())) if recs else ""


def report_text(rows, identification=None, title="Reproduction scorecard", setup_text=None,
                resolution_text=None) -> str:
    """report_text(rows, identification=None, title="Reproduction scorecard", setup_text=None,
    resolution_text=None) -> markdown

    The summary line, one table per section, the list of mismatches with their causes and (optional) the
    parameter-identification table (DataFrame or list of dicts)."""
    out = [f"# {title}", "", summary(rows), ""]
    if setup_text:
        out += [f"Set-up: {setup_text}", ""]
    if resolution_text:
        out += [f"Resolution: {resolution_text}", ""]
    out += ["Statements: `gearlib/data/paper_statements.csv` (quotes of the paper's text); evaluation: "
            "`gearlib.scorecard.evaluate`.", ""]
    for sec in SECTIONS:
        sr = section_rows(rows, sec, conclusion=False)
        if sr:
            m, n = score(sr)
            out += [f"## {SECTION_TITLES[sec]} ({m}/{n})", "", to_markdown(sr), ""]
    mm = mismatches(rows)
    out += [f"## Mismatches ({len(mm)})", ""]
    out += [f"- **{r['id']}** {r['statement']}: computed {r['computed']}. Likely cause: {r['cause']}" for r in mm]
    if not mm:
        out.append("none")
    out.append("")
    if identification is not None:
        out += ["## Parameter identification", "", _table_markdown(identification), ""]
    return "\n".join(out)


def write_report(rows, path="reports/reproduction.md", identification=None, title="Reproduction scorecard",
                 setup_text=None, resolution_text=None) -> str:
    """write_report(rows, path="reports/reproduction.md", identification=None, title=..., setup_text=None,
    resolution_text=None) -> path

    ``report_text`` written to ``path`` (its folder created; a temporary file renamed into place)."""
    text = report_text(rows, identification, title, setup_text, resolution_text)
    folder = os.path.dirname(os.fspath(path))
    if folder:
        os.makedirs(folder, exist_ok=True)
    write_text_atomic(path, text)
    return os.fspath(path)
