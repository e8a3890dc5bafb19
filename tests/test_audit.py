"""Tests for pdnstudy.audit: verdict logic on small synthetic tables, the safe evaluator, and the
real data/claims.yaml (well-formed, references only known tables/columns, consistency verdicts)."""

import re
from pathlib import Path

import pandas as pd
import pytest

from pdnstudy import audit as A

ROOT = Path(__file__).resolve().parents[1]
CLAIMS = ROOT / "data" / "claims.yaml"
PAPER = Path("/work/shared/seed/000_ca67698455475a72.txt")


def claim(kind, value, quantity=None, rule=None, **extra):
    c = {"id": "c1", "section": "4.2", "quote": "q", "kind": kind, "unit": "-", "value": value}
    if quantity is not None:
        c["quantity"] = quantity
    if rule is not None:
        c["rule"] = rule
    c.update(extra)
    return c


def one(c, tables):
    df = A.run_audit([c], tables)
    assert list(df.columns) == A.COLUMNS and len(df) == 1
    return df.iloc[0]


@pytest.fixture
def tables():
    reg = pd.DataFrame({"controller": ["PD", "Tanh", "PDN"], "L2_pct_of_PDN": [99.6, 96.0, 100.0],
                        "L2_deg": [30.0, 29.0, 30.1], "tau1_peak_Nm": [-107.0, -60.0, -102.0],
                        "qdot1_max_dps": [120.0, 90.0, 125.0], "Ts1_s": [0.8, 1.7, 0.77]})
    mc = pd.DataFrame({"scenario": ["single"] * 3, "metric": ["Ts1_s"] * 3,
                       "controller": ["PD", "Tanh", "PDN"], "median": [0.80, 1.76, 0.773]})
    kw = pd.DataFrame({"scenario": ["single", "single"], "metric": ["Ts1_s", "e1_final_deg"],
                       "p": [1e-20, 0.21]})
    dist = pd.DataFrame({"controller": ["PD", "PDN", "Tanh"], "q2_min_deg": [-20.5, -21.0, -26.0],
                         "recovery_s": [0.30, 0.35, 0.60]})
    lil = pd.DataFrame({"scenario": ["single"] * 4, "metric": ["Ts1_s", "Ts1_s", "ISE_deg2s", "ISE_deg2s"],
                        "controller": ["PD", "PDN", "PD", "PDN"], "p": [0.001, 0.001, 0.01, 0.30]})
    stab = pd.DataFrame({"controller": ["PD", "PDN"], "passes": [True, True]})
    return {"regulation": reg, "montecarlo_summary": mc, "kruskal_wallis": kw, "disturbance": dist,
            "lilliefors": lil, "stability": stab}


# ------------------------------------------------------------------ value
@pytest.mark.parametrize("paper, verdict", [(99.62, "reproduced"), (97.0, "partly"), (90.0, "not reproduced")])
def test_value_abs_tol(tables, paper, verdict):
    q = {"table": "regulation", "where": {"controller": "PD"}, "column": "L2_pct_of_PDN"}
    row = one(claim("value", paper, q, {"abs_tol": 1.0}), tables)
    assert row.verdict == verdict
    assert row.reproduced_value == "99.6"


@pytest.mark.parametrize("paper, verdict", [(-107.46, "reproduced"), (-120.0, "partly"), (-2.9, "not reproduced")])
def test_value_rel_tol(tables, paper, verdict):
    q = {"table": "regulation", "where": {"controller": "PD"}, "column": "tau1_peak_Nm"}
    row = one(claim("value", paper, q, {"rel_tol": 0.05}), tables)
    assert row.verdict == verdict
    assert "relative difference" in row.note and "tolerance 5 %" in row.note


def test_value_partly_factor_and_implied_value(tables):
    q = {"table": "montecarlo_summary", "where": {"scenario": "single", "metric": "Ts1_s",
                                                  "controller": "Tanh"}, "column": "median"}
    implied = {"expr": "best / (1 - pct / 100)", "inputs": {"best": 0.773, "pct": 56.1}}  # 1.761
    row = one(claim("value", implied, q, {"rel_tol": 0.05}), tables)
    assert row.verdict == "reproduced" and row.paper_value == "1.761"
    assert "implied by" in row.note
    # 1.76 vs 1.9: 7.4 % > 5 %; partly with factor 3, not with factor 1
    assert one(claim("value", 1.9, q, {"rel_tol": 0.05}), tables).verdict == "partly"
    assert one(claim("value", 1.9, q, {"rel_tol": 0.05, "partly_factor": 1}), tables).verdict == "not reproduced"


def test_caveat_is_appended(tables):
    q = {"table": "regulation", "where": {"controller": "PD"}, "column": "L2_pct_of_PDN"}
    row = one(claim("value", 99.6, q, {"abs_tol": 1}, caveat="owl points are not published"), tables)
    assert row.note.endswith("caveat: owl points are not published")


# ------------------------------------------------------------------ bound
def test_bound_reduce_max_key_abs(tables):
    q = {"table": "regulation", "column": "tau1_peak_Nm", "key": "abs", "reduce": "max"}
    assert one(claim("bound", "< 150", q, {"op": "<", "limit": 150}), tables).verdict == "reproduced"
    row = one(claim("bound", "< 100", q, {"op": "<", "limit": 100}), tables)
    assert row.verdict == "not reproduced" and row.reproduced_value == "107"
    q = {"table": "regulation", "column": "Ts1_s", "reduce": "max"}
    assert one(claim("bound", "about 2.5", q, {"op": "<=", "limit": 2.5}), tables).verdict == "reproduced"


def test_bound_all_and_fraction_below(tables):
    q = {"table": "stability", "column": "passes", "reduce": "all"}
    assert one(claim("bound", "V-dot <= 0", q, {"op": ">=", "limit": 1}), tables).verdict == "reproduced"
    tables["stability"].loc[1, "passes"] = False
    row = one(claim("bound", "V-dot <= 0", q, {"op": ">=", "limit": 1}), tables)
    assert row.verdict == "not reproduced" and row.reproduced_value == "1 of 2 true"
    q = {"table": "lilliefors", "column": "p", "reduce": "fraction_below", "threshold": 0.05,
         "where": {"scenario": "single", "metric": ["Ts1_s", "ISE_deg2s"]}}
    row = one(claim("bound", "normality rejected", q, {"op": ">=", "limit": 1}), tables)
    assert row.verdict == "not reproduced" and row.reproduced_value == "3 of 4 below 0.05"
    q["where"]["metric"] = "Ts1_s"
    assert one(claim("bound", "normality rejected", q, {"op": ">=", "limit": 1}), tables).verdict == "reproduced"


# ------------------------------------------------------------------ ranking
def test_ranking_list(tables):
    q = {"table": "regulation", "by": "controller", "column": "L2_deg"}
    rule = {"lower_is_better": True}
    row = one(claim("ranking", ["Tanh", "PD", "PDN"], q, rule), tables)
    assert row.verdict == "reproduced" and row.reproduced_value == "Tanh < PD < PDN"
    assert row.paper_value == "Tanh < PD < PDN"
    assert one(claim("ranking", ["Tanh", "PDN", "PD"], q, rule), tables).verdict == "partly"
    assert one(claim("ranking", ["PD", "Tanh", "PDN"], q, rule), tables).verdict == "not reproduced"
    # higher is better reverses the order
    row = one(claim("ranking", ["PDN", "PD", "Tanh"], q, {"lower_is_better": False}), tables)
    assert row.verdict == "reproduced" and row.reproduced_value == "PDN > PD > Tanh"


def test_ranking_mapping(tables):
    q = {"table": "montecarlo_summary", "where": {"scenario": "single", "metric": "Ts1_s"},
         "by": "controller", "column": "median"}
    rule = {"lower_is_better": True}
    assert one(claim("ranking", {"best": "PDN", "worst": "Tanh"}, q, rule), tables).verdict == "reproduced"
    assert one(claim("ranking", {"best": "PDN", "worst": "PD"}, q, rule), tables).verdict == "partly"
    assert one(claim("ranking", {"best": "PD", "worst": "PDN"}, q, rule), tables).verdict == "not reproduced"
    assert one(claim("ranking", {"best": "PD"}, q, rule), tables).verdict == "not reproduced"
    assert one(claim("ranking", {"worst": "Tanh"}, q, rule), tables).verdict == "reproduced"


def test_ranking_by_magnitude(tables):
    # the most negative dip is the worst: rank |q2_min|, lower is better
    q = {"table": "disturbance", "by": "controller", "column": "q2_min_deg", "key": "abs"}
    row = one(claim("ranking", ["PD", "PDN", "Tanh"], q, {"lower_is_better": True}), tables)
    assert row.verdict == "reproduced"
    q.pop("key")  # without abs the signed order is reversed
    assert one(claim("ranking", ["PD", "PDN", "Tanh"], q, {"lower_is_better": True}), tables).verdict \
        == "not reproduced"


# ------------------------------------------------------------------ significance
def test_significance(tables):
    q = {"table": "kruskal_wallis", "where": {"scenario": "single", "metric": "Ts1_s"}, "column": "p"}
    assert one(claim("significance", "p < 0.05", q, {"alpha": 0.05}), tables).verdict == "reproduced"
    assert one(claim("significance", "p >= 0.05", q, {"alpha": 0.05}), tables).verdict == "not reproduced"
    q = {"table": "kruskal_wallis", "where": {"scenario": "single", "metric": "e1_final_deg"}, "column": "p"}
    row = one(claim("significance", 0.068, q, {"alpha": 0.05}), tables)
    assert row.verdict == "reproduced" and row.paper_value == "p = 0.068" and row.reproduced_value == "p = 0.21"
    assert "0.068" in row.note and "0.21" in row.note
    assert one(claim("significance", "p < 0.05", q, {"alpha": 0.05}), tables).verdict == "not reproduced"


# ------------------------------------------------------------------ consistency / not_checkable
def test_consistency_and_not_checkable(tables):
    c = claim("consistency", -2.9, rule={"expr": "g * (a * sin(radians(q1)) + b * sin(radians(q1 + q2)))",
                                          "expect": -2.9, "tol": 0.1},
              inputs={"g": 9.81, "a": 3.92, "b": 0.186, "q1": -40, "q2": 120})
    row = one(c, {})
    assert row.verdict == "inconsistent in paper" and row.reproduced_value == "-22.92"
    c["rule"]["expect"] = -22.9
    assert one(c, {}).verdict == "reproduced"
    nc = claim("not_checkable", "Fig. 1b", reason="points not published")
    row = one(nc, tables)
    assert row.verdict == "not checkable" and row.note == "points not published"


# ------------------------------------------------------------------ missing inputs never crash
@pytest.mark.parametrize("q, expect", [
    ({"table": "tracking", "where": {"controller": "PDN"}, "column": "L2_pct_of_PD"}, "table 'tracking' not available"),
    ({"table": "regulation", "where": {"controller": "PDN"}, "column": "tau2_peak_Nm"}, "tau2_peak_Nm missing"),
    ({"table": "regulation", "where": {"controller": "LQR"}, "column": "L2_deg"}, "no row of table 'regulation'"),
    ({"table": "regulation", "column": "L2_deg"}, "3 rows of table 'regulation'"),
])
def test_missing_table_column_row_is_not_checkable(tables, q, expect):
    row = one(claim("value", 1.0, q, {"rel_tol": 0.05}), tables)
    assert row.verdict == "not checkable" and expect in row.note
    assert row.reproduced_value == ""


def test_missing_ranking_member_and_nan(tables):
    q = {"table": "regulation", "by": "controller", "column": "L2_deg"}
    row = one(claim("ranking", ["LQR", "PD"], q, {"lower_is_better": True}), tables)
    assert row.verdict == "not checkable" and "LQR" in row.note
    tables["regulation"].loc[0, "L2_deg"] = float("nan")
    assert one(claim("ranking", ["PD", "PDN"], q, {"lower_is_better": True}), tables).verdict == "not checkable"


# ------------------------------------------------------------------ safe evaluator
@pytest.mark.parametrize("expr, value", [("(150 - 40.28) / 0.698", 157.192), ("2 ** 3 - -1", 9.0),
                                          ("max(1, abs(-3), min(7, 8))", 7.0), ("x / y", 2.0)])
def test_safe_eval_arithmetic(expr, value):
    assert A.safe_eval(expr, {"x": 4, "y": 2}) == pytest.approx(value, abs=1e-3)


@pytest.mark.parametrize("expr", ["__import__('os')", "__import__('os').system('true')", "().__class__",
                                  "x.real", "open('f')", "eval('1')", "lambda: 1", "[1, 2]", "x if x else y",
                                  "import os", "y", "1 < 2", "'a'", "max(*[1])", "10 ** 1000", "(-8) ** 0.5",
                                  "1 / 0", "True + 1"])
def test_safe_eval_rejects(expr):
    with pytest.raises(ValueError):
        A.safe_eval(expr, {"x": 1.0})


# ------------------------------------------------------------------ validation
@pytest.mark.parametrize("mutate, msg", [
    (lambda c: c.pop("quote"), "missing field"),
    (lambda c: c.update(kind="guess"), "unknown kind"),
    (lambda c: c["quantity"].update(table="nope"), "unknown table"),
    (lambda c: c["quantity"].update(column="L2"), "no column"),
    (lambda c: c.update(rule={"rel_tol": 0.05, "abs_tol": 1}), "exactly one"),
    (lambda c: c.update(rule={}), "exactly one"),
    (lambda c: c.update(colour="red"), "unknown field"),
])
def test_validate_rejects_malformed(mutate, msg):
    c = claim("value", 1.0, {"table": "regulation", "where": {"controller": "PD"}, "column": "L2_deg"},
              {"rel_tol": 0.05}, id="bad_claim")
    mutate(c)
    with pytest.raises(ValueError, match=rf"'bad_claim'.*{msg}"):
        A.validate_claim(c)


def test_validate_kind_specific():
    for c in [claim("bound", "x", {"table": "regulation", "column": "L2_deg"}, {"op": "~", "limit": 1}),
              claim("ranking", ["PD"], {"table": "regulation", "by": "controller", "column": "L2_deg"},
                    {"lower_is_better": True}),
              claim("significance", "p is small", {"table": "kruskal_wallis", "column": "p"}, {"alpha": 0.05}),
              claim("consistency", 1, rule={"expr": "__import__('os')", "expect": 1, "tol": 0}, inputs={}),
              claim("consistency", 1, rule={"expr": "a + b", "expect": 1, "tol": 0}, inputs={"a": 1}),
              claim("not_checkable", "x")]:
        with pytest.raises(ValueError, match="'c1'"):
            A.validate_claim(c)


def test_load_claims_rejects_duplicate_ids(tmp_path):
    p = tmp_path / "claims.yaml"
    p.write_text("- {id: a, section: '1', quote: q, kind: not_checkable, unit: '-', value: x, reason: r}\n"
                 "- {id: a, section: '1', quote: q, kind: not_checkable, unit: '-', value: x, reason: r}\n")
    with pytest.raises(ValueError, match="'a'.*duplicate"):
        A.load_claims(p)


# ------------------------------------------------------------------ the real claims file
@pytest.fixture(scope="module")
def real():
    return A.load_claims(CLAIMS)


def test_real_claims_well_formed(real):
    ids = [c["id"] for c in real]
    assert len(ids) == len(set(ids)) and len(ids) >= 60
    assert {c["kind"] for c in real} == set(A.KINDS)
    for c in real:
        if c["kind"] in ("value", "bound", "ranking", "significance"):
            q = c["quantity"]
            cols = A.TABLE_COLUMNS[q["table"]]
            assert q["column"] in cols and all(k in cols for k in q.get("where", {})), c["id"]
            assert "by" not in q or q["by"] in cols, c["id"]
        if c["kind"] == "value":
            assert ("rel_tol" in c["rule"]) != ("abs_tol" in c["rule"]), c["id"]
        if c["kind"] == "not_checkable":
            assert c["reason"].strip(), c["id"]


def test_real_claims_cover_the_brief(real):
    ids = {c["id"] for c in real}
    for needed in ["reg_L2_PD_pct", "reg_tau1_final_vs_gravity", "mc1_ISE_L2_ratio", "mcp_ISE_L2_ratio",
                   "tune_kp1_consistency", "tune_kp2_consistency", "mcp_each_pct_consistency",
                   "mc1_normality", "dist_excursion_ranking", "trk_L2_ranking", "stab_lyapunov",
                   "mc1_L2_Tanh_median_rms", "mc1_all_settled", "mcp_all_settled"]:
        assert needed in ids
    owl = [c for c in real if c["id"].startswith("trk_") and c["kind"] == "value" and c["value"] != 100]
    assert owl and all("owl points are not published" in c.get("caveat", "") for c in owl)


@pytest.mark.skipif(not PAPER.exists(), reason="paper text not available")
def test_real_quotes_are_exact():
    text = re.sub(r"\s+", " ", PAPER.read_text(encoding="utf-8"))
    for c in A.load_claims(CLAIMS):
        assert re.sub(r"\s+", " ", c["quote"]) in text, c["id"]


def test_real_consistency_verdicts(real):
    df = A.run_audit([c for c in real if c["kind"] == "consistency"], {}).set_index("claim_id")
    assert df.loc["reg_tau1_final_vs_gravity", "verdict"] == "inconsistent in paper"
    assert df.loc["reg_tau1_final_vs_gravity", "reproduced_value"] == "-22.92"
    for cid in ["reg_tau1_final_Tanh_vs_gravity", "reg_tau2_final_vs_gravity", "tune_kp1_consistency",
                "tune_kp2_consistency", "mc1_ISE_L2_ratio", "mcp_ISE_L2_ratio", "mcp_each_pct_consistency",
                "trk_samples"]:
        assert df.loc[cid, "verdict"] == "reproduced", cid
    by_id = {c["id"]: c for c in real}
    for cid in ["mc1_ISE_L2_ratio", "mcp_ISE_L2_ratio"]:  # implied horizon T = 3 s
        c = by_id[cid]
        assert A.safe_eval(c["rule"]["expr"], c["inputs"]) == pytest.approx(3.0, abs=0.01)
    # rule (6) gives 157.2 and 6.30 (the value claims compare these against tuning_rule.kp_rule)
    assert A.safe_eval(by_id["tune_kp1_consistency"]["rule"]["expr"], by_id["tune_kp1_consistency"]["inputs"]) \
        == pytest.approx(157.2, abs=0.05)
    assert A.safe_eval(by_id["tune_kp2_consistency"]["rule"]["expr"], by_id["tune_kp2_consistency"]["inputs"]) \
        == pytest.approx(6.30, abs=0.005)


def test_real_audit_without_tables_is_all_not_checkable_except_consistency(real):
    df = A.run_audit(real, {})
    assert list(df.columns) == A.COLUMNS and len(df) == len(real)
    assert list(df["claim_id"]) == [c["id"] for c in real]
    assert set(df["verdict"]) <= set(A.VERDICTS)
    kinds = {c["id"]: c["kind"] for c in real}
    for _, r in df.iterrows():
        if kinds[r.claim_id] != "consistency":
            assert r.verdict == "not checkable" and r.note, r.claim_id
    counts = A.verdict_counts(df)
    assert sum(counts.values()) == len(df) and set(counts) == set(A.VERDICTS)
    md = A.audit_markdown(df)
    assert md.startswith(f"**{len(df)} claims**") and md.count("\n") >= len(df) + 3


def test_real_audit_on_synthetic_tables_has_allowed_verdicts(real):
    """A full set of (fake) tables with every listed column: only allowed verdicts, no crash."""
    ctrl = ["PD", "Tanh", "PDN"]
    tabs = {}
    for name, cols in A.TABLE_COLUMNS.items():
        rows = []
        for scen in ["single", "pooled"]:
            for metric in ["Ts1_s", "Ts2_s", "e1_final_deg", "e2_final_deg", "ISE_deg2s", "ISE_over_T_deg2", "L2_deg"]:
                for i, ctl in enumerate(ctrl):
                    rows.append({c: float(i + 1) for c in cols} | {"scenario": scen, "metric": metric,
                                                                   "controller": ctl, "joint": i + 1})
        df = pd.DataFrame(rows)[list(cols)].drop_duplicates(
            subset=[c for c in ("scenario", "metric", "controller", "joint") if c in cols])
        tabs[name] = df.reset_index(drop=True)
    df = A.run_audit(real, tabs)
    assert set(df["verdict"]) <= set(A.VERDICTS)
    assert (df["verdict"] != "not checkable").sum() > len(df) // 2
    assert df["paper_value"].map(lambda s: isinstance(s, str) and s != "").all()
