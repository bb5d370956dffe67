"""The explorer app (gearlib.explore) driven headless: widget values in, state label and figure out."""
import math
import pathlib

import numpy as np
import pytest

pytest.importorskip("ipywidgets")

import gearlib  # noqa: E402
from gearlib import explore  # noqa: E402
from gearlib.analysis import classify  # noqa: E402
from gearlib import largest_lyapunov, simulate  # noqa: E402
from gearlib.model import PAPER_LOADS, paper_params  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]


@pytest.fixture
def ex():
    return explore.Explorer(load="light")


def _same_motion(a, b):
    assert a.kind == b.kind and a.period == b.period and a.impact == b.impact and a.label == b.label
    assert a.lle == pytest.approx(b.lle, rel=0, abs=0) or (math.isnan(a.lle) and math.isnan(b.lle))


def _live_motion(ex, p, x0=0.0, v0=0.0):
    """What analysis.classify gives for the same params at the explorer's live settings."""
    r = simulate(p, ex.transient, ex.periods, method="fast", x0=x0, v0=v0,
                 samples_per_period=ex.samples_per_period)
    lle = largest_lyapunov(p, x0=r.final_state[0], v0=r.final_state[1], transient=ex.lle_transient,
                           periods=ex.lle_periods)
    return r, classify(r, lle=lle)


def _figure_data(ex):
    return [np.array(line.get_ydata(), dtype=float) for ax in ex.figure.axes for line in ax.lines]


def test_initial_state_is_the_paper_light_case(ex):
    assert ex.params == paper_params("light")
    assert ex.motion is not None and ex.motion.label in ex.state.value
    assert ex.image.value[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(ex.figure.axes) == 4


@pytest.mark.parametrize("omega, expected", [(1.2, "P5"), (0.3, "P1")])
def test_slider_move_changes_state_and_figure_to_what_classify_gives(ex, omega, expected):
    before_state, before_png, before_data = ex.state.value, ex.image.value, _figure_data(ex)
    ex.sliders["Omega"].value = omega           # as a slider release in the browser
    p = paper_params("light").replace(Omega=omega)
    assert ex.params == p
    r, m = _live_motion(ex, p)
    _same_motion(ex.motion, m)
    assert ex.motion.label == expected
    assert ex.state.value != before_state and m.label in ex.state.value and m.impact in ex.state.value
    # the label is the robust one: classify with its own default LLE agrees
    assert classify(r).label == expected
    # the figure shows the new response
    assert ex.image.value != before_png
    after = _figure_data(ex)
    assert any(a.shape != b.shape or not np.allclose(a, b, equal_nan=True) for a, b in zip(after, before_data))
    wave = ex.figure.axes[0].lines[0]
    assert np.array_equal(wave.get_ydata(), r.X[-len(wave.get_ydata()):])
    phase = ex.figure.axes[2].lines[0]
    assert np.array_equal(phase.get_xdata(), r.X) and np.array_equal(phase.get_ydata(), r.V)


def test_two_moves_1_2_then_0_3(ex):
    ex.sliders["Omega"].value = 1.2
    s12, m12 = ex.state.value, ex.motion
    ex.sliders["Omega"].value = 0.3
    assert ex.state.value != s12 and ex.motion.label != m12.label
    _same_motion(ex.motion, _live_motion(ex, paper_params("light", Omega=0.3))[1])


def test_values_are_rounded_to_the_slider_step(ex):
    ex.sliders["Omega"].value = 1.2000000000000002
    assert ex.params.Omega == 1.2
    assert "Omega=1.2)" in ex.reproduce_python()


def test_reproduce_this_recomputes_exactly_the_displayed_state(ex):
    ex.sliders["Omega"].value = 1.2
    ex.sliders["zeta"].value = 0.05
    ex.sliders["x0"].value = 0.5
    code = ex.reproduce_python()
    assert "gearlib.paper_params('light').replace(Omega=1.2, zeta=0.05)" in code
    ns = {}
    exec(code.replace("print(", "(lambda *a: None)("), ns)  # noqa: S102
    _same_motion(ns["m"], ex.motion)
    cli = ex.reproduce_cli()
    assert cli.startswith("python -m gearlib state --load light --Omega 1.2 --zeta 0.05 ")
    for opt in ("--b 1.0", "--mu 0.07", "--Fm 0.1", "--Fa 0.2", "--phi 0.0", "--method fast",
                f"--transient {ex.transient}", f"--periods {ex.periods}", "--json"):
        assert opt in cli
    assert "--x0 0.5" in cli and "--v0" not in cli
    text = ex.reproduce()
    assert code in text and cli in text
    assert "Omega=1.2" in ex.reproduce_html.value


def test_reproduce_cli_runs_and_agrees(ex, capsys):
    import json
    import shlex

    from gearlib.cli import main

    ex.sliders["Omega"].value = 1.2
    argv = shlex.split(ex.reproduce_cli())
    assert argv[:4] == ["python", "-m", "gearlib", "state"]
    assert main(argv[3:]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["motion"] == ex.motion.label == "P5" and rep["impact"] == ex.motion.impact


def test_load_case_dropdown_sets_fm_fa(ex):
    ex.load.value = "heavy"
    assert ex.sliders["Fm"].value == PAPER_LOADS["heavy"]["Fm"]
    assert ex.sliders["Fa"].value == PAPER_LOADS["heavy"]["Fa"]
    assert ex.params == paper_params("heavy")
    assert "paper_params('heavy').replace(Omega=1.0)" in ex.reproduce_python()
    _same_motion(ex.motion, _live_motion(ex, paper_params("heavy"))[1])


def test_model_dropdowns(ex):
    ex.stiffness.value = "rectangular"
    ex.damping.value = "paper"
    p = paper_params("light").replace(stiffness="rectangular", damping="paper")
    assert ex.params == p
    assert "stiffness='rectangular', damping='paper'" in ex.reproduce_python()
    _same_motion(ex.motion, _live_motion(ex, p)[1])
    assert "--stiffness rectangular --damping paper" in ex.reproduce_cli()


def test_bifurcation_panel_and_pick(ex):
    ds = ex.compute_bifurcation("Omega", 0.2, 2.0, 19)
    assert ds is not None and ds.sizes["Omega"] == 19
    np.testing.assert_allclose(ds["Omega"].values, np.linspace(0.2, 2.0, 19))
    assert ex.bif_image.value[:4] == b"\x89PNG"
    assert not ex.bif_pick.disabled and (ex.bif_pick.min, ex.bif_pick.max) == (0.2, 2.0)
    png = ex.bif_image.value
    ex.bif_pick.value = 1.2                      # pick a value on the diagram
    assert ex.sliders["Omega"].value == 1.2 and ex.motion.label == "P5"
    assert list(ex._bif_marker.get_xdata()) == [1.2, 1.2]
    assert ex.bif_image.value != png
    ex.sliders["Omega"].value = 0.5              # the marker follows the slider
    assert list(ex._bif_marker.get_xdata()) == [0.5, 0.5] and ex.bif_pick.value == 0.5
    ex.bif_param.value = "zeta"                  # another parameter: its default range
    assert ex.bif_range.value == explore.BIFURCATION_RANGES["zeta"]


def test_sweep_from_the_button(ex):
    ex.bif_param.value = "b"
    ex.bif_range.value = (0.2, 1.0)
    ex.bif_points.value = 9
    ex.bif_button.click()
    assert ex.bifurcation_data is not None and ex.bifurcation_data.sizes["b"] == 9
    assert "9 values of b" in ex.bif_status.value


def test_timing(ex):
    t = ex.update_timing(2)
    assert set(t) == {"simulate_ms", "lle_ms", "classify_ms", "figure_ms", "total_ms", "cpu_ms"}
    assert all(v > 0 for v in t.values())
    assert t["total_ms"] >= t["simulate_ms"] + t["lle_ms"]
    assert ex.sliders["Omega"].value == 1.0      # restored
    ms = explore.measure_update_ms(2, explorer=ex)
    assert isinstance(ms, float) and 0 < ms < 10_000


def test_template_matches_response_panels_quantities(ex):
    """The refilled figure shows what plots.response_panels draws for the same response."""
    ex.sliders["Omega"].value = 1.5
    ref = gearlib.plots.response_panels(ex.response)
    for k in range(4):
        a = ex.figure.axes[k].lines[-1 if k == 3 else 0]
        b = ref.axes[k].lines[-1 if k == 3 else 0]
        np.testing.assert_array_equal(a.get_xdata(), b.get_xdata())
        np.testing.assert_array_equal(a.get_ydata(), b.get_ydata())
    np.testing.assert_array_equal(ex.figure.axes[2].lines[1].get_xydata(), ref.axes[2].lines[1].get_xydata())


@pytest.mark.parametrize("subpixel, far_max", [(16, 1e-4), (explore._TextCache.SUBPIXEL, 5e-3)])
def test_fast_drawing_matches_a_full_draw(monkeypatch, subpixel, far_max):
    """Blitting over the cached background with cached tick-label text gives the picture a full
    matplotlib draw of the same Figure gives, up to the placement of cached text on a 1/subpixel grid and
    the blending of its edges (a text patch misplaced or upside down: ~1 % of the pixels far off)."""
    import io

    from PIL import Image

    monkeypatch.setattr(explore._TextCache, "SUBPIXEL", subpixel)
    ex = explore.Explorer(Omega=1.5)
    ex.sliders["Omega"].value = 1.2
    fast = np.asarray(Image.open(io.BytesIO(ex.image.value)).convert("RGB"), dtype=int)
    renderer = ex.figure.canvas.get_renderer()
    assert isinstance(renderer.draw_text, explore._TextCache) and renderer.draw_text.cache
    renderer.draw_text = renderer.draw_text.original       # plain matplotlib from here on
    full = np.asarray(Image.open(io.BytesIO(explore._png(ex.figure))).convert("RGB"), dtype=int)
    assert fast.shape == full.shape
    diff = np.abs(fast - full).max(axis=-1)
    assert diff.mean() < 1.5 and (diff > 64).mean() <= far_max, (diff.mean(), (diff > 64).mean())


def test_a_diverged_response_is_drawn_by_response_panels_and_the_template_comes_back(ex):
    import dataclasses

    r = ex.response
    n = len(r.tau) // 2
    bad = dataclasses.replace(r, status=1, message="The trajectory diverged", tau=r.tau[:n], X=r.X[:n],
                              V=r.V[:n], Fk=r.Fk[:n])
    view = explore._ResponseView()
    assert view.render(bad, "title")[:4] == b"\x89PNG" and not view.template
    assert "diverged" in view.fig.get_suptitle()
    assert view.render(r, "title")[:4] == b"\x89PNG" and view.template
