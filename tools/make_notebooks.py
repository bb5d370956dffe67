"""Generate the Section 3 figure notebooks: notebooks/02_speed.ipynb, 03_damping.ipynb, 04_backlash.ipynb.

    python tools/make_notebooks.py            # (re)write the three notebooks, without outputs
    python tools/make_notebooks.py --record   # also run each one in quick mode (GEARLIB_QUICK=1) and store
                                              # the output of its last cell (#NBVAL_CHECK_OUTPUT)

The notebooks are committed without outputs, except the last cell (`#NBVAL_CHECK_OUTPUT`, the scorecard
summary): nbval compares that cell's output with the stored one (a cell with no stored output or no
execution count fails or is skipped), so it must hold the expected quick-mode summary. Regenerating keeps the stored output of that cell when its source is unchanged; `--record`
refreshes it (do that after a change that is meant to change the score).

Each notebook: imports, one cell tagged `parameters` (resolution; `quick` switches to the CI resolution),
then per paper figure a markdown cell quoting the paper and a code cell that computes and saves the figure
through gearlib (`plots.save` -> `<fig_dir>/figNN[a|b].png/.pdf`), a table of the computed states of the
response figures against the paper's, and the scorecard rows of the section.
"""
from __future__ import annotations

import argparse
import copy
import os
import subprocess
import sys
import tempfile
import textwrap

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NB_DIR = os.path.join(ROOT, "notebooks")
CHECK_TAG = "#NBVAL_CHECK_OUTPUT"
#: "when rotational speed Ω changes, the meshing state of gear pairs only has no impact and single-sided impact"
NOT_DOUBLE = ("none", "single-sided")

# ------------------------------------------------------------------------------------------------ helpers


class Builder:
    """Collects cells with deterministic ids (stable diffs when regenerating)."""

    def __init__(self, prefix):
        self.prefix = prefix
        self.cells = []

    def _id(self):
        return f"{self.prefix}-{len(self.cells):02d}"

    def md(self, text):
        c = new_markdown_cell(textwrap.dedent(text).strip("\n"))
        c.id = self._id()
        self.cells.append(c)

    def code(self, src, tags=None):
        c = new_code_cell(textwrap.dedent(src).strip("\n"))
        c.id = self._id()
        if tags:
            c.metadata["tags"] = list(tags)
        self.cells.append(c)

    def notebook(self):
        nb = new_notebook(cells=self.cells)
        nb.metadata = {
            "kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"},
            "language_info": {"name": "python", "pygments_lexer": "ipython3"},
        }
        return nb


IMPORTS = """
import os

import numpy as np
import pandas as pd
from IPython.display import Image, Markdown, display

from gearlib import analysis, classify, paper_params, plots, simulate, sweep

# gearlib.plots builds pyplot-free Figures on an Agg canvas, so no display or backend is needed;
# figures are saved by plots.save and shown here from the saved PNG.
IMPACT_TEXT = {"none": "no impact", "single-sided": "single-sided impact", "double-sided": "double-sided impact"}
"""


def parameters_cell(extra=""):
    return f"""
quick = os.environ.get("GEARLIB_QUICK") == "1"   # reduced resolution (CI: make test); publication otherwise
n_points = 120 if quick else 1000                # parameter values per bifurcation diagram
transient = 300 if quick else 500                # mesh periods discarded at every point (from X = X' = 0)
record = 60 if quick else 200                    # Poincare points recorded at every point
n_spectrum = 40 if quick else 300                # parameter values per 3-D spectrum
spectrum_periods = 64                            # periods of X kept per point for the 3-D spectra
samples_per_period = 32                          # samples per mesh period in the 3-D spectra (fmax = 3)
response_transient = 1000                        # periods discarded before a response figure
response_periods = 200                           # periods recorded for a response figure
steps_per_period = 256                           # RK4 steps per mesh period
loads = ["light", "heavy"]                       # Fm/Fa = 0.5 and 2
fig_dir = "../figures"                           # figures: <fig_dir>/figNN[a|b].png (+ .pdf)
formats = ["png"] if quick else ["png", "pdf"]   # the CI run skips the PDFs
reports_dir = "../reports"
{extra}"""


def bifurcation_cells(b, fig, name, values_expr, symbol, base, quote, note=""):
    """Markdown + code for a pair of bifurcation diagrams (a light, b heavy) and their impact versions."""
    b.md(f"""
## Fig. {int(fig)}: bifurcation diagrams versus {symbol}

{quote}

{note}Computed: Poincaré displacement X (strobed once per mesh period) at `n_points` values of {symbol}
(`{values_expr}`), from X(0) = X'(0) = 0 at every value (the paper's initial condition), `transient` periods discarded, `record`
points drawn. Files `fig{fig}a` (light) and `fig{fig}b` (heavy); `fig{fig}a_impact` / `fig{fig}b_impact`
colour the same points by impact state.
""")
    b.code(f"""
values = {values_expr}
bif = {{}}
for letter, load in zip("ab", loads):
    bif[load] = sweep(paper_params(load{base}), "{name}", values, transient=transient, record=record,
                      steps_per_period=steps_per_period)
    fig = plots.bifurcation(bif[load], param="{name}")
    with plots.style():
        fig.axes[0].set_title(f"({{letter}}) {{load}} load", loc="left")
    display(Image(plots.save(fig, f"{{fig_dir}}/fig{fig}{{letter}}", formats=formats)[0], width=640))
""")
    b.code(f"""
for letter, load in zip("ab", loads):
    fig = plots.bifurcation(bif[load], param="{name}", color_by="impact")
    with plots.style():
        fig.axes[0].set_title(f"({{letter}}) {{load}} load, coloured by impact state", loc="left")
    display(Image(plots.save(fig, f"{{fig_dir}}/fig{fig}{{letter}}_impact", formats=formats)[0], width=640))
""")
    b.md(f"""
Share of the swept values by motion (periodic: a Poincaré period up to 64 found; non-periodic: none found,
i.e. chaos or a long transient; the sweep has no Lyapunov exponents, and the 0-1 test on the Poincaré points
alone does not separate banded chaos from quasi-periodic motion reliably, so the chaos verdicts are left
to `classify` and the scorecard, which use the exponent) and by impact state, per load:
""")
    b.code(f"""
labels = {{load: analysis.sweep_labels(bif[load]).to_dataframe() for load in loads}}
shares = pd.concat({{
    "motion": pd.DataFrame({{load: (labels[load]["period"] > 0).map({{True: "periodic", False: "non-periodic"}})
                           .value_counts(normalize=True) for load in loads}}).T,
    "impact": pd.DataFrame({{load: bif[load]["impact"].to_series().value_counts(normalize=True) for load in loads}}).T,
}}, axis=1).fillna(0.0).round(3)
display(shares)
for load in loads:
    lab = labels[load]
    nonperiodic = lab.index[lab["period"] == 0]
    print(f"{{load}}: periods found {{sorted(set(lab['period'][lab['period'] > 0].tolist()))}}; non-periodic at "
          f"{{len(nonperiodic)}} of {{len(lab)}} values"
          + (f" ({symbol} from {{nonperiodic.min():.4g}} to {{nonperiodic.max():.4g}})" if len(nonperiodic) else ""))
""")


def spectrum_cells(b, fig, name, values_expr, symbol, base, quote):
    b.md(f"""
## Fig. {int(fig)}: 3-D frequency spectra versus {symbol}

{quote}

Computed: amplitude spectrum of X over the last `spectrum_periods` mesh periods at `n_spectrum` values of
{symbol} (`{values_expr}`; `sweep(..., keep="series")` then `analysis.spectrum_3d`), frequency in multiples of Ω.
Files `fig{fig}a` (light), `fig{fig}b` (heavy).
""")
    b.code(f"""
values = {values_expr}
for letter, load in zip("ab", loads):
    ds = sweep(paper_params(load{base}), "{name}", values, transient=transient, record=spectrum_periods,
               steps_per_period=steps_per_period, keep="series", series_periods=spectrum_periods,
               samples_per_period=samples_per_period)
    fig = plots.spectrum_3d(*analysis.spectrum_3d(ds, fmax=3.0), param="{name}")
    with plots.style():
        fig.text(0.02, 0.95, f"({{letter}}) {{load}} load")
    display(Image(plots.save(fig, f"{{fig_dir}}/fig{fig}{{letter}}", formats=formats)[0], width=560))
""")


def response_cells(b, fig, name, value, symbol, base, quote, paper_motion, paper_impact, inferred="",
                   start=None, suffix=""):
    """Markdown + code for one four-panel response figure (light load)."""
    value_text = f"{value:g}"
    start_text = "" if start is None else f", x0={start[0]!r}, v0={start[1]!r}"
    start_md = ("" if start is None else
                f" Started from (X, X') = ({start[0]:g}, {start[1]:g}) instead of rest: a coexisting attractor.")
    title_extra = "" if start is None else f" (from X, Ẋ = {start[0]:g}, {start[1]:g})"
    pm = " or ".join(paper_motion) if paper_motion else "not stated"
    paper_impact = (paper_impact,) if isinstance(paper_impact, str) else tuple(paper_impact or ())
    pi = " or ".join(paper_impact) if paper_impact else "not stated"
    b.md(f"""
### Fig. {fig}{suffix}: {symbol} = {value_text}

{quote}

Paper: **{pm}**, impact **{pi}**{(' (' + inferred + ')') if inferred else ''}.{start_md}
""")
    b.code(f"""
r = simulate(paper_params("light"{base}, {name}={value!r}), transient=response_transient,
             periods=response_periods, method="fast", steps_per_period=steps_per_period{start_text})
m = classify(r)
states.append(("{fig}{suffix}", {value!r}, m, {tuple(paper_motion)!r}, {paper_impact!r}))
fig = plots.response_panels(r, title=f"{symbol} = {value_text}: {{m.label}}, {{IMPACT_TEXT[m.impact]}}, λ = {{m.lle:.3f}}{title_extra}")
display(Image(plots.save(fig, f"{{fig_dir}}/fig{fig}{suffix}", formats=formats)[0], width=720))
""")


def states_table_cells(b, section, symbol):
    b.md(f"""
## Computed states of the response figures against the paper

Motion from `classify` (Poincaré period; largest Lyapunov exponent λ per unit τ, chaos if λ > 0.01) and
impact state from the extremes of X (Section 2.1: none x_min > b; double-sided x_min < -b and x_max > b;
single-sided otherwise). "agree" compares with the state the text gives for that figure (both motion and
impact where stated). The table is also written to `reports/response_states_{section.replace('.', '_')}.md`.
""")
    b.code(f"""
lines = ["| Fig. | {symbol} | paper: motion | paper: impact | gearlib: motion | gearlib: impact | λ | F_k min | agree |",
        "|---|---|---|---|---|---|---|---|---|"]
n_agree = 0
for fig_no, value, m, paper_motion, paper_impact in states:
    ok = (not paper_motion or m.label in paper_motion) and (not paper_impact or m.impact in paper_impact)
    n_agree += ok
    lines.append(f"| {{fig_no}} | {{value:g}} | {{' or '.join(paper_motion) or '—'}} | {{' or '.join(paper_impact) or '—'}} | "
                f"{{m.label}} | {{m.impact}} | {{m.lle:.3f}} | {{m.Fk_min:.3g}} | {{'✓' if ok else '✗'}} |")
table = "\\n".join(lines) + f"\\n\\n{{n_agree}} of {{len(states)}} response figures agree with the paper's stated state.\\n"
os.makedirs(reports_dir, exist_ok=True)
with open(f"{{reports_dir}}/response_states_{section.replace('.', '_')}.md", "w", encoding="utf-8") as fh:
    fh.write(f"# Section {section}: computed states of the response figures\\n\\n" + table)
display(Markdown(table))
""")


def scorecard_cells(b, section):
    b.md(f"""
## Reproduction scorecard, Section {section}

Every motion / impact state that the text of Section {section} states, at a value or over a range (ranges
checked at several points), with the state gearlib computes (`gearlib.scorecard`). The summary in the last
cell is checked by CI (nbval against the stored quick-mode output): a change of the score fails
`make test` until the expected output is re-recorded (`python tools/make_notebooks.py --record`).
""")
    b.code(f"""
from gearlib import scorecard

rows = scorecard.evaluate(quick=quick)
section_rows = scorecard.section_rows(rows, "{section}")
display(Markdown(scorecard.to_markdown(section_rows)))
""")
    b.code(f"""
{CHECK_TAG}
print(scorecard.summary(section_rows))
""")


# ------------------------------------------------------------------------------------------------ 02 speed


def nb_speed():
    b = Builder("s32")
    b.md("""
# Section 3.2: effect of the rotational speed Ω (Figs. 6-17)

Reproduces Figs. 6-17 of *Bifurcation and chaos analysis for a spur gear pair system with friction*:
bifurcation diagrams and 3-D spectra versus the mesh frequency ratio Ω under light and heavy load, and the
four-panel responses (a: time-domain waveform, b: frequency plot, c: phase diagram and Poincaré map,
d: dynamic load) at ten speeds under light load.

> "the other system parameters are listed as follows: friction coefficient μ = 0.07, damping ratio ζ = 0.07,
> gear backlash b = 1, force ratio F_m/F_a = 0.5 or 2; namely, the gear system is under lightly or heavily
> loaded condition."

`paper_params("light")` / `paper_params("heavy")` give that set-up (Fm = 0.1 with Fa = 0.2 / 0.05: only
the ratio is printed; see `docs/model.md`). Run headless with `make figures` (publication resolution) or
with `GEARLIB_QUICK=1` (reduced resolution, as CI does); figures go to `fig_dir` as PNG and PDF.
""")
    b.code(IMPORTS)
    b.code(parameters_cell(), tags=["parameters"])
    bifurcation_cells(
        b, "06", "Omega", "np.linspace(0.05, 2.2, n_points)", "Ω", "",
        """> "Figures 6 and 7 show the bifurcation diagrams and three-dimensional (3-D) spectrum programs with the
> varying rotational speed Ω under different loaded conditions. From these figures, when Ω increases, the
> system presents complex motion forms, including period motion, i.e., period-one and multi-period motions,
> chaotic motion and so on. Specifically, comparing Fig. 6a with Fig. 6b, it can be clearly found that the
> system undergoes the wider region of chaotic motion under the condition of light load than that under the
> condition of heavy load, where the chaos is nearly replaced by period motion under the condition of heavy
> load."
>
> "In the range of Ω < 0.78, the gear pair keeps in the period-one state. [...] Although jump discontinuity
> phenomena appears when Ω = 0.61, the motion form of the gear system does not change in Fig. 6a."
>
> "when rotational speed Ω changes, the meshing state of gear pairs only has no impact and single-sided
> impact, except the double-sided impact."
""")
    spectrum_cells(
        b, "07", "Omega", "np.linspace(0.05, 2.2, n_spectrum)", "Ω", "",
        """> "The phenomenon can be inspected from the corresponding 3-D spectrum programs in Fig. 7." (Fig. 7: "3-D
> frequency spectrum with the varying of Ω under lightly and heavily loaded conditions, respectively")""")
    b.md("""
## Figs. 8-17: dynamic responses under light load

Each figure: one run from X(0) = X'(0) = 0 (`response_transient` periods discarded, `response_periods`
recorded), classified by `classify`; the title carries the computed state.
""")
    b.code("states = []  # (figure, value, Motion, paper motion(s), paper impact) for the table below")
    resp = [
        ("08", 0.3, ("P1",), "none", "", """> "Under Ω = 0.3, the time-domain waveform is a single periodic sinusoid, frequency plot possesses an
> obvious amplitude peak, the phase diagram is an approximate ellipse, and there is only a point in the
> Poincaré map [...] These reveal that the system is in period-one state. The dynamic load in Fig. 8d is
> always greater than zero, which demonstrates the meshing gear pairs are in no impact state (state I)." """),
        ("09", 0.83, ("P2",), "single-sided", "", """> "As Ω increases, the system response changes from period-one to period-two motion. Meantime, the
> meshing state of gear pair transforms from no impact to single-sided impact state. Choosing Ω = 0.83,
> frequency plot in Fig. 9 comes out demultiplication frequency component, namely 0.5Ω and 1.5Ω." """),
        ("10", 0.941, ("P4",), "single-sided", "inferred: the text names no state per figure",
         """> "the gear pair keeps under the single-sided impact state and the dynamic load F_k increases gradually
> at 0.83 < Ω < 1.04. Furthermore, the system response switches between period-two and period-four motions
> twice, which can be observed in Figs. 9, 10, 11 and 12." """),
        ("11", 0.958, ("P2",), "single-sided", "inferred from the P2/P4 alternation over Figs. 9-12",
         """> "the system response switches between period-two and period-four motions twice, which can be observed
> in Figs. 9, 10, 11 and 12." """),
        ("12", 1.0, ("P2", "P4"), "single-sided", "inferred: P2 or P4 from the alternation over Figs. 9-12",
         """> "the system response switches between period-two and period-four motions twice, which can be observed
> in Figs. 9, 10, 11 and 12. Then, Ω keeps increasing even further, the system starts into chaotic
> motion." """),
        ("13", 1.05, ("chaos",), NOT_DOUBLE, "", """> "at Ω = 1.05, there appear continuous frequency components in frequency spectrum diagram, the phase
> diagram is disorder, and a great deal of discrete points evolved into two fractal structures exist in the
> Poincaré map in Fig. 13, which shows the characteristics of chaos." """),
        ("14", 1.2, ("P5",), NOT_DOUBLE, "", """> "Before entering the next chaotic window, gear pair experiences a narrow region of period-five motion.
> As shown in Fig. 14, under Ω = 1.2, the time-domain waveform is a periodic motion and the Poincaré map
> has five discrete points, revealing that the system is under period-five motion state." """),
        ("15", 1.5, ("chaos",), NOT_DOUBLE, "", """> "Then, the system goes into the chaos once more. Likewise, when Ω = 1.5, Fig. 15 displays the chaotic
> behavior of system. Even though system is in chaotic motion under the above two values, the fractal part
> from Fig. 15c is different with that in Fig. 13c." """),
        ("16", 1.82, ("P2",), NOT_DOUBLE, "", """> "Increasing the rotational speed Ω sequentially, the gear system turns into period-two state from the
> chaos motion, and finally converges to the period-one motion, as seen in Figs. 16 and 17." """),
        ("17", 2.1, ("P1",), NOT_DOUBLE, "", """> "[...] and finally converges to the period-one motion, as seen in Figs. 16 and 17." """),
    ]
    for fig, value, pm, pi, inf, quote in resp:
        response_cells(b, fig, "Omega", value, "Ω", "", quote.strip(), pm, pi, inf)
    b.md("""
### Figs. 16 and 17 from another initial state

The reading notes report coexisting attractors near the end of the Ω range (at Ω = 2.1 the rest state
leads to a period-3 orbit while most other initial states reach period 1). The same two speeds started from
(X, X') = (0, 1), to show which orbit the paper's figures most likely show (files `fig16_alt`, `fig17_alt`):
""")
    for fig, value, pm, pi, inf, quote in resp[-2:]:
        response_cells(b, fig, "Omega", value, "Ω", "", "(coexisting attractor)", pm, pi, inf,
                       start=(0.0, 1.0), suffix="_alt")
    states_table_cells(b, "3.2", "Ω")
    scorecard_cells(b, "3.2")
    return b.notebook()


# ------------------------------------------------------------------------------------------------ 03 damping


def nb_damping():
    b = Builder("s33")
    b.md("""
# Section 3.3: effect of the damping ratio ζ (Figs. 18-25)

Reproduces Figs. 18-25: bifurcation diagrams and 3-D spectra versus ζ under light and heavy load, the
four-panel responses at five damping ratios under light load, and the dynamic loads at ζ = 0.01 and 0.03.

> "The other parameters of the system used in the next numerical simulation are as follows: μ = 0.07,
> Ω = 1, b = 1 and F_m/F_a = 0.5 or 2. Thus, Figs. 18 and 19 illustrate the bifurcation diagrams and 3-D
> frequency spectrums of the gear system under lightly and heavily loaded conditions, in which damping
> ratio ζ is under the range of 0 < ζ < 0.2."

Set-up: `paper_params(load, Omega=1.0)` with ζ swept from 0.005 (ζ = 0 itself is an undamped limit that
need not settle) to 0.2. Run headless with `make figures`, or with `GEARLIB_QUICK=1` for reduced resolution.
""")
    b.code(IMPORTS)
    b.code(parameters_cell(), tags=["parameters"])
    bifurcation_cells(
        b, "18", "zeta", "np.linspace(0.005, 0.2, n_points)", "ζ", ", Omega=1.0",
        """> "As seen in Fig. 18a, under lightly loaded condition, the gear system shows diverse motion states
> including period-one, multi-period and chaotic motions. [...] When ζ > 0.17, [...] the gear system is in
> period-one motion. [...] As damping ratio ζ is decreased, the system bifurcates into period two in the
> interval of 0.07 < ζ < 0.17. [...] When ζ is 0.115 around, there appears jump discontinuity phenomena,
> where the vibration displacement changes abruptly whereas the system is also in the state of period two.
> Further decreasing damping ratio ζ, the gear system goes into period-four motion, even turns into
> period-eight motion. [...] Finally, the gear system displays under the chaotic motion in the range of
> ζ < 0.058."
>
> "From Fig. 18b, the period motions are the main motion responses of system in range of 0 < ζ < 0.2 under
> the heavily loaded condition. It should be pointed out that the system is in the chaotic motion only at
> very low values of damping ratio ζ"
""")
    spectrum_cells(
        b, "19", "zeta", "np.linspace(0.005, 0.2, n_spectrum)", "ζ", ", Omega=1.0",
        """> "[under heavy load] the system is in the chaotic motion only at very low values of damping ratio ζ, where
> there appear continuous and complex frequencies observed from the corresponding 3-D frequency spectrum."
> (Fig. 19: "3-D frequency spectrum with the varying of ζ under lightly and heavily loaded conditions,
> respectively")""")
    b.md("""
## Figs. 20-24: dynamic responses under light load (Ω = 1, b = 1)

> "When damping ratio ζ decreases, the dynamic loads have zero value among Figs. 20d, 21d, 22d, 23d and 24d,
> indicating that the system is always in the single-sided impact state (state II), while the amplitude of
> dynamic load increases gradually."
""")
    b.code("states = []  # (figure, value, Motion, paper motion(s), paper impact) for the table below")
    resp = [
        ("20", 0.19, ("P1",), "single-sided", """> "When ζ > 0.17, the time-domain waveform is periodic sinusoid, frequency plot has an amplitude peak, the
> phase diagram is an approximate ellipse, and the Poincaré map occurs a single point. The result indicates
> that the gear system is in period-one motion. The corresponding dynamic load is zero but has no negative
> value, where there exists single-sided impact when meshing." """),
        ("21", 0.15, ("P2",), "single-sided", """> "when ζ = 0.15, the time-domain waveform is period-two harmonic response, frequency plot shows harmonics
> frequencies including 0.5Ω and 1.5Ω, the phase diagram is a noncircular closed curve and the Poincaré
> map has two discrete points" """),
        ("22", 0.068, ("P4",), "single-sided", """> "When ζ is equal to 0.068, the Poincaré map is four discrete points, revealing that system motion is
> period four, as shown in Fig. 22c." """),
        ("23", 0.061, ("P8",), "single-sided", """> "under ζ = 0.061, the Poincaré map in Fig. 23c is eight discrete points and the complex frequencies about
> Ω/4, Ω/2, 3Ω/4, Ω, 5Ω/4, 3Ω/2 appear in frequency diagram. These mean that the system is in period-eight
> motion." """),
        ("24", 0.05, ("chaos",), "single-sided", """> "As ζ = 0.05, the time-domain waveform is non-periodic curve, there are continuous and different
> frequency components in frequency plot, many disordered curves occur in the phase diagram, and the
> Poincaré map has lots of discrete points" """),
    ]
    for fig, value, pm, pi, quote in resp:
        response_cells(b, fig, "zeta", value, "ζ", ", Omega=1.0", quote.strip(), pm, pi)
    b.md("""
## Fig. 25: dynamic loads at ζ = 0.01 and 0.03

> "as damping ratio ζ decreases further, the dynamic load has a negative value, which exhibits that the
> state of meshing gear pairs turns from single-sided impact into double-sided impact in Fig. 25 and could
> aggravate the dynamic characteristic of system."

Paper: **double-sided impact** (F_k < 0) at both values. The last 30 mesh periods are drawn.
""")
    b.code("""
low = {}
for z in (0.01, 0.03):
    low[z] = simulate(paper_params("light", Omega=1.0, zeta=z), transient=response_transient,
                      periods=response_periods, method="fast", steps_per_period=steps_per_period)
    m = classify(low[z])
    states.append(("25", z, m, (), ("double-sided",)))
    print(f"ζ = {z}: {m.label}, {IMPACT_TEXT[m.impact]}, F_k min = {m.Fk_min:.3f}, λ = {m.lle:.3f}")
fig = plots.dynamic_loads([low[z] for z in low], labels=[f"ζ = {z:g}" for z in low], n_periods=30)
display(Image(plots.save(fig, f"{fig_dir}/fig25", formats=formats)[0], width=640))
""")
    states_table_cells(b, "3.3", "ζ")
    scorecard_cells(b, "3.3")
    return b.notebook()


# ------------------------------------------------------------------------------------------------ 04 backlash


def nb_backlash():
    b = Builder("s34")
    b.md("""
# Section 3.4: effect of the gear backlash b (Figs. 26-39)

Reproduces Figs. 26-39: bifurcation diagrams and 3-D spectra versus the (dimensionless half) backlash b under
light and heavy load, the detailed light-load diagram over 0.1 ≤ b ≤ 0.7, and the four-panel responses at
eleven backlash values under light load.

> "the other parameters in the gear system are set as follows: ζ = 0.07, Ω = 1, μ = 0.07 and
> F_m/F_a = 0.5 or 2."

Set-up: `paper_params(load, Omega=1.0)`. The caption of Fig. 26 does not survive in the text; the prose
discusses 0.1 ≤ b ≤ 1, so b is swept over 0.05-1.2 (`b_min`, `b_max` in the parameters cell). Run headless with
`make figures`, or with `GEARLIB_QUICK=1` for reduced resolution.
""")
    b.code(IMPORTS)
    b.code(parameters_cell('b_min, b_max = 0.05, 1.2                      # range of Figs. 26, 27 (caption lost; text: 0.1 <= b <= 1)\n'),
           tags=["parameters"])
    bifurcation_cells(
        b, "26", "b", "np.linspace(b_min, b_max, n_points)", "b", ", Omega=1.0",
        """> "Under lightly loaded condition, as gear backlash b increases, the gear system shows rich bifurcation
> features which contains period-doubling bifurcation, reverse bifurcation and so forth, indicating the
> system goes through complex motion states. However, under heavily loaded condition, with the increasing of
> b, the gear is always at period-one state, as shown in Fig. 26b. It means that gear backlash b does not
> affect the motion property and only changes the displacement amplitude of system."
""")
    spectrum_cells(
        b, "27", "b", "np.linspace(b_min, b_max, n_spectrum)", "b", ", Omega=1.0",
        """> "the bifurcation diagrams and the corresponding 3-D frequency spectrums with the change of b under lightly
> and heavily loaded conditions, respectively, are illustrated in Figs. 26 and 27." """.strip())
    b.md("""
## Fig. 28: light load, 0.1 ≤ b ≤ 0.7

> "Figure 28 exhibits the particular bifurcation diagram with the range of 0.1 < b < 0.7. [...] When
> b < 0.2, [...] the system undergoes period-one motion. [...] Then, the system enters into the periodic
> doubling state, namely period-two and period-four forms. As gear backlash b keeps increasing, the system
> gets into chaotic motion in the scope of 0.22 < b < 0.27. [...] After the width of chaotic motion region,
> the system bifurcates to period-three motion [...] Subsequently, the system enters into chaos motion
> again in the interval of 0.31 < b < 0.35 [...] As b increases further, the system gets into period-four
> motion. [...] And then, the gear system goes into period-two state by the route of reverse bifurcation.
> Keeping gear backlash b increasing further, the system enters into the chaotic motion once more."

File `fig28` (points coloured by motion would need a plot option; `fig28_impact` colours by impact state).
""")
    b.code("""
detail = sweep(paper_params("light", Omega=1.0), "b", np.linspace(0.1, 0.7, n_points), transient=transient,
               record=record, steps_per_period=steps_per_period)
fig = plots.bifurcation(detail, param="b")
with plots.style():
    fig.axes[0].set_title("light load, 0.1 ≤ b ≤ 0.7", loc="left")
display(Image(plots.save(fig, f"{fig_dir}/fig28", formats=formats)[0], width=640))
fig = plots.bifurcation(detail, param="b", color_by="impact")
with plots.style():
    fig.axes[0].set_title("light load, 0.1 ≤ b ≤ 0.7, coloured by impact state", loc="left")
display(Image(plots.save(fig, f"{fig_dir}/fig28_impact", formats=formats)[0], width=640))
""")
    b.md("""
Motion along the detailed diagram: runs of consecutive values with the same Poincaré period (runs of at least
3 values; "non-periodic": no period up to 64 found, chaos in the paper's sense when the Lyapunov exponent
is positive, which the scorecard checks at the stated values):
""")
    b.code("""
lab = analysis.sweep_labels(detail).to_dataframe().reset_index()
lab["motion"] = lab["label"].where(lab["period"] > 0, "non-periodic")
run_id = (lab["motion"] != lab["motion"].shift()).cumsum()
runs = lab.groupby(run_id).agg(b_from=("b", "min"), b_to=("b", "max"), motion=("motion", "first"),
                               n=("motion", "size"), impact=("impact", lambda s: "/".join(sorted(set(s)))))
display(runs[runs["n"] >= 3].reset_index(drop=True))
""")
    b.md("""
## Figs. 29-39: dynamic responses under light load (Ω = 1, ζ = 0.07)

In the text, "the three impact states" / a dynamic load that "alternately has a positive value and a
negative value" means that F_k takes negative values: double-sided impact (state III) by the definition of
Section 2.1.
""")
    b.code("states = []  # (figure, value, Motion, paper motion(s), paper impact) for the table below")
    resp = [
        ("29", 0.1, ("P1",), "double-sided", "", """> "When b < 0.2, the time-domain waveform is a single periodic sinusoid, frequency plot exists an amplitude
> of excitation frequency, the phase diagram is sealed curve, and there is only a point in corresponding
> Poincaré map, as shown in Fig. 29a–c. The results represent the system undergoes period-one motion. The
> dynamic load alternately has a positive value and a negative value in Fig. 29d, indicating the meshing gear
> pair is under alternation states among no impact, single-sided impact and double-sided impact." """),
        ("30", 0.25, ("chaos",), "double-sided", "", """> "When b = 0.25, the time-domain waveform shows the nonperiodic motion, the phase diagram becomes disorder,
> and the Poincaré map is evolved into the fractal structure, as shown in Fig. 30. These results mean the
> system is in the chaotic motion. However, the corresponding dynamic load is equal or lesser than zero in
> most of time of gear meshing process, which shows the meshing contact state of gear pair is under the
> state between single-sided impact and double-sided impact frequently alternately." """),
        ("31", 0.28, ("P3",), None, "", """> "After the width of chaotic motion region, the system bifurcates to period-three motion, as shown in
> Fig. 31. Comparing Fig. 31d with Fig. 30d, the time that dynamic load is greater than zero increases in
> Fig. 31d, which demonstrates no impact state appears frequently." """),
        ("32", 0.32, ("chaos",), None, "", """> "Subsequently, the system enters into chaos motion again in the interval of 0.31 < b < 0.35, where Fig. 32
> illustrates the chaos state at b = 0.32." """),
        ("33", 0.36, ("P4",), "double-sided", "", """> "As b increases further, the system gets into period-four motion. When b = 0.36, the time-domain waveform
> shows the four periodic curve, and there are four discrete points in Poincaré map, as seen in Fig. 33a–c.
> The dynamic load still shows that the gear pair often switches meshing contact forms among the three
> impact states." """),
        ("34", 0.53, ("chaos",), None, "", """> "Keeping gear backlash b increasing further, the system enters into the chaotic motion once more. When
> b = 0.53, the time-domain waveform represents the non-periodic curve, the phase diagram is disorder and the
> Poincaré map is evolved into two fractal structures, as shown in Fig. 34a–c. Likewise, Fig. 34d suggests
> the meshing gear pair goes into severe contact states." """),
        ("35", 0.55, ("P8",), None, "", """> "Before getting into the next window of chaotic state, there exists a certain width of period-eight
> motion. When b = 0.55, there are eight discrete points in Poincaré map in Fig. 35c, indicating the system
> is under the period-eight motion." """),
        ("36", 0.586, ("chaos",), None, "", """> "Then, the gear system goes into the chaos motion, as shown in Fig. 36." """),
        ("37", 0.605, ("P4",), None, "", """> "Increasing the gear backlash b even further, the system gets back to the period motion. At b = 0.605, the
> time-domain waveform, phase diagram and Poincaré map all show that the system enters period-four motion in
> Fig. 37." """),
        ("38", 0.618, ("chaos",), None, "", """> "Then, the window of chaos motion appears again, as shown in Fig. 38." """),
        ("39", 1.0, ("P2", "P4"), "single-sided", "motion inferred: P4 or P2 from the sequence; b = 1 is also the point of Fig. 12",
         """> "After the region of chaos, the gear pair bifurcates to period-four motion and then goes through
> period-two form, finally turns into period-four motion. When b = 1, the corresponding dynamic load has
> the negative value no longer, as illustrated in Fig. 39. It means that the meshing contact of gear pair
> only has no impact state and single-sided impact state." """),
    ]
    for fig, value, pm, pi, inf, quote in resp:
        response_cells(b, fig, "b", value, "b", ", Omega=1.0", quote.strip(), pm, pi, inf)
    states_table_cells(b, "3.4", "b")
    scorecard_cells(b, "3.4")
    return b.notebook()


NOTEBOOKS = {"02_speed.ipynb": nb_speed, "03_damping.ipynb": nb_damping, "04_backlash.ipynb": nb_backlash}


# ------------------------------------------------------------------------------------------------ writing


def _check_cell(nb):
    for c in nb.cells:
        if c.cell_type == "code" and c.source.startswith(CHECK_TAG):
            return c
    return None


def _record(path):
    """Run the notebook in quick mode (papermill, cwd notebooks/) and return the outputs of its check cell."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, os.path.basename(path))
        env = dict(os.environ, GEARLIB_QUICK="1", MPLBACKEND="Agg")
        env["PYTHONPATH"] = ROOT + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
        # figures and reports of this quick run go to the temporary folder, not to figures/ and reports/
        subprocess.run([sys.executable, "-m", "papermill", "--no-progress-bar", "-k", "python3", "--cwd",
                        NB_DIR, "-p", "fig_dir", os.path.join(tmp, "figures"), "-p", "reports_dir",
                        os.path.join(tmp, "reports"), path, out], check=True, env=env)
        cell = _check_cell(nbformat.read(out, as_version=4))
    outputs = []
    for o in cell.outputs:
        if o.output_type == "stream" and o.name == "stdout":
            outputs.append(nbformat.v4.new_output("stream", name="stdout", text=o.text))
    return outputs


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--record", action="store_true",
                    help="run each notebook with GEARLIB_QUICK=1 and store its check cell's output")
    ap.add_argument("names", nargs="*", help="notebook file names (default: all three)")
    args = ap.parse_args(argv)
    for name in args.names or NOTEBOOKS:
        path = os.path.join(NB_DIR, name)
        nb = NOTEBOOKS[name]()
        new_check = _check_cell(nb)
        if os.path.exists(path):  # keep the recorded expected output of an unchanged check cell
            old_check = _check_cell(nbformat.read(path, as_version=4))
            if old_check is not None and old_check.source == new_check.source:
                new_check.outputs = copy.deepcopy(old_check.outputs)
                new_check.execution_count = 1 if new_check.outputs else None
        nbformat.validate(nb)
        nbformat.write(nb, path)
        if args.record:
            new_check.outputs = _record(path)
            new_check.execution_count = 1  # nbval checks only the outputs of a cell that was run
            nbformat.write(nb, path)
            print(f"{name}: recorded check output: {''.join(o.text for o in new_check.outputs).strip()!r}")
        print(f"wrote {os.path.relpath(path, ROOT)} ({len(nb.cells)} cells)")


if __name__ == "__main__":
    main()
