"""Reproduction scorecard: the statement table, evaluation, determinism, formatting, failing checks."""
import copy
import re

import pytest

from gearlib import scorecard as sc
from gearlib.model import paper_params

#: A small resolution: enough for robust states (P1 at Omega = 0.3) and fast.
TINY = sc.Resolution(transient=200, record=128, steps_per_period=128, range_points=2, sweep_factor=1.0,
                     lle_periods=50, scan_points=5, range_scan=5, ks_periods=4)


@pytest.fixture(scope="module")
def table():
    return sc.load_statements()


def by_id(table, *ids):
    rows = {r["id"]: r for r in table}
    return [rows[i] for i in ids]


def test_table_parses_with_required_fields(table):
    assert len(table) >= 40
    for r in table:
        assert set(sc.FIELDS) <= set(r)
        assert r["check"] in sc.CHECKS and r["kind"] in sc.KINDS and r["load"] in sc.LOADS
        assert r["statement"] and r["quote"] and r["stated"]
        if r["check"] == "point":
            assert r["value"] and all(isinstance(v, float) for v in r["value"])
        if r["check"] in ("range", "all", "contains", "windows", "compare"):
            assert r["lo"] < r["hi"]
    ids = [r["id"] for r in table]
    assert len(ids) == len(set(ids))
    assert {r["section"] for r in table} == set(sc.SECTIONS)
    assert {"light", "heavy"} <= {r["load"] for r in table}
    assert {"motion", "impact", "model"} == {r["kind"] for r in table}


def test_table_holds_the_issue_examples(table):
    rows = {r["id"]: r for r in table}
    o14, z04, b22, o18, z12 = (rows[i] for i in ("O14", "Z04", "B22", "O18", "Z12"))
    assert (o14["param"], o14["value"], o14["stated"]) == ("Omega", (1.2,), "P5")
    assert (z04["lo"], z04["hi"], z04["stated"]) == (0.07, 0.17, "P2")
    assert (b22["load"], b22["check"], b22["stated"]) == ("heavy", "all", "P1")
    assert (o18["check"], o18["stated"]) == ("all", "never double-sided")
    assert (z12["value"], z12["stated"]) == ((0.01, 0.03), "double-sided")


def test_invalid_rows_raise(table, tmp_path):
    bad = copy.deepcopy(by_id(table, "O02")[0])
    bad["check"] = "sometimes"
    with pytest.raises(ValueError, match="O02.*check"):
        sc._validate(bad)
    bad = copy.deepcopy(by_id(table, "O02")[0])
    bad["stated"] = "P2.5"
    with pytest.raises(ValueError, match="stated"):
        sc._validate(bad)
    p = tmp_path / "t.csv"
    p.write_text("id,section\nX1,3.2\n")
    with pytest.raises(ValueError, match="missing columns"):
        sc.load_statements(p)


def test_evaluation_is_deterministic_and_matches_robust_states(table):
    stmts = by_id(table, "O02", "O03", "B02")
    a = sc.evaluate(resolution=TINY, statements=stmts)
    b = sc.evaluate(resolution=TINY, statements=stmts)
    assert a == b
    assert [r["id"] for r in a] == ["O02", "O03", "B02"]
    assert all(r["match"] for r in a), a
    assert a[0]["computed"] == "P1" and a[1]["computed"] == "none"
    assert all(r["cause"] == "" for r in a)
    assert set(a[0]) >= {"id", "statement", "computed", "match", "cause"}


def test_wrong_statement_is_a_mismatch_with_a_cause(table):
    wrong = dict(by_id(table, "O02")[0], id="T1", stated="P3", statement="Omega=0.3: P3 (synthetic, wrong)")
    wrong_impact = dict(by_id(table, "O03")[0], id="T2", stated="double-sided")
    rows = sc.evaluate(resolution=TINY, statements=[wrong, wrong_impact])
    assert [r["match"] for r in rows] == [False, False]
    assert rows[0]["computed"] == "P1"
    assert rows[0]["cause"] and "P3" in rows[0]["cause"]
    assert rows[1]["cause"]
    assert sc.summary(rows) == "scorecard: 0/2 statements matched (0.0%)"


def test_range_and_sweep_checks(table):
    rng = dict(by_id(table, "O01")[0], id="T3")                       # Omega < 0.78: P1
    never = dict(by_id(table, "O18")[0], id="T4", lo=0.2, hi=0.6, n=5)  # never double-sided
    has = dict(by_id(table, "O09")[0], id="T5", lo=0.2, hi=0.6, n=5, stated="P1")
    missing = dict(has, id="T6", stated="P7")
    rows = sc.evaluate(resolution=TINY, statements=[rng, never, has, missing])
    assert [r["match"] for r in rows] == [True, True, True, False]
    assert "all 2 interior points" in rows[0]["computed"]
    assert "P7" in rows[3]["cause"]


def test_fig5_ks_check_can_fail(table):
    v1 = by_id(table, "V1")
    ok = sc.evaluate(sc.reading_setup(damping="mean"), resolution=TINY, statements=v1)[0]
    bad = sc.evaluate(sc.reading_setup(damping="paper"), resolution=TINY, statements=v1)[0]
    assert ok["match"] and not bad["match"]
    assert "4 zeta" in bad["cause"]


def test_summary_markdown_sections_and_report(table, tmp_path):
    rows = [{"id": "A", "section": "3.2", "param": "Omega", "figure": "8", "load": "light", "statement": "a|b",
             "stated": "P1", "computed": "P1", "match": True, "cause": "", "note": "", "quote": "q"},
            {"id": "B", "section": "4", "param": "Omega", "figure": "6", "load": "heavy", "statement": "c",
             "stated": "P1", "computed": "P2", "match": False, "cause": "why", "note": "", "quote": "q"},
            {"id": "C", "section": "3.3", "param": "zeta", "figure": "20", "load": "light", "statement": "d",
             "stated": "P1", "computed": "P1", "match": True, "cause": "", "note": "", "quote": "q"}]
    assert sc.summary(rows) == "scorecard: 2/3 statements matched (66.7%)"
    assert re.fullmatch(r"scorecard: \d+/\d+ statements matched \(\d+\.\d%\)", sc.summary(rows))
    md = sc.to_markdown(rows)
    assert md.splitlines()[0].startswith("| id |") and "a\\|b" in md and "**no**" in md
    assert [r["id"] for r in sc.section_rows(rows, "3.2")] == ["A", "B"]
    assert [r["id"] for r in sc.section_rows(rows, "3.2", conclusion=False)] == ["A"]
    assert [r["id"] for r in sc.section_rows(rows, "Conclusion")] == ["B"]
    p1 = sc.write_report(rows, tmp_path / "r1.md", identification=[{"damping": "mean", "score": 80.0}])
    p2 = sc.write_report(rows, tmp_path / "r2.md", identification=[{"damping": "mean", "score": 80.0}])
    t1, t2 = open(p1).read(), open(p2).read()
    assert t1 == t2 and "scorecard: 2/3" in t1 and "why" in t1 and "Parameter identification" in t1


def test_reading_setup_keeps_the_force_ratio():
    s = sc.reading_setup(damping="constant", stiffness="rectangular", Fm=0.12, phi=1.0)
    light, heavy = s("light"), s("heavy", Omega=1.5)
    assert light.Fm == 0.12 and light.Fa == pytest.approx(0.24) and heavy.Fa == pytest.approx(0.06)
    assert heavy.Omega == 1.5 and light.damping == "constant" and light.stiffness == "rectangular"
    assert light.phi == 1.0
    assert sc.reading_setup()("light") == paper_params("light")
    with pytest.raises(ValueError, match="damping"):
        sc.reading_setup(damping="viscous")


def test_reading_setup_bore_ratio_and_the_bore_stage_filter():
    s = sc.reading_setup(bore_ratio=0.3)
    assert s("light").gear.bore_ratio == 0.3 and s.reading["bore_ratio"] == 0.3
    assert "bore_ratio" not in sc.reading_setup().reading
    assert sc.reading_setup(bore_ratio=0.5)("heavy") == paper_params("heavy")
    # only the potential-energy shape depends on the bore ratio; the stage skips the others
    assert sc._bore_matters("potential-energy", 0.3)
    assert not sc._bore_matters("rectangular", 0.3) and not sc._bore_matters("constant", 0.3)


def test_marginal_point_is_continued_not_called_a_torus(monkeypatch):
    """Heavy load, Omega = 2.05 sits next to the P2 -> P1 period doubling: after 500 transient periods the
    period-2 orbit has not converged to the period test's tolerance and its exponent is ~0, which reads
    as a torus. The engine continues such points (MARGINAL_EXTENSION x transient) and finds the period; with
    the continuation switched off the same point is called quasi-periodic."""
    spec = (paper_params("heavy"), "Omega", 2.05)
    eng = sc._Engine(sc.PUBLICATION)
    key = eng.want(spec)
    eng.run()
    assert eng.get(key).label == "P2"
    monkeypatch.setattr(sc._Engine, "_extend_marginal", lambda self, keys, fields, final: None)
    eng = sc._Engine(sc.PUBLICATION)
    key = eng.want(spec)
    eng.run()
    assert eng.get(key).label == "quasi-periodic"
