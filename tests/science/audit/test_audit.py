"""Tests for pdnstudy.audit: verdict logic on small synthetic tables, the safe evaluator, and the
real data/claims.yaml (well-formed, references only known tables/columns, consistency verdicts)."""

import re
from pathlib import Path

import pandas as pd
import pytest

from helpers_probes import MARGINS
from pdnstudy import audit as A
from pdnstudy.audit.claims import claim_columns

ROOT = Path(__file__).resolve().parents[3]
CLAIMS = ROOT / "data" / "claims.yaml"
PAPER = Path("/work/shared/seed/000_ca67698455475a72.txt")


CHECK_KIND = {"formula": "consistency"}


def claim(check, value, quantity=None, rule=None, **extra):
    c = {"id": "c1", "section": "4.2", "quote": "q", "kind": CHECK_KIND.get(check, "result"), "check": check,
         "unit": "-", "value": value}
    if quantity is not None:
        c["quantity"] = quantity
    if rule is not None:
        c["rule"] = rule
    c.update(extra)
    return c


def one(c, tables):
    df = A.run_audit([c], tables, MARGINS)
    assert list(df.columns) == A.COLUMNS and len(df) == 1
    assert list(df.columns[:8]) == A.CONTRACT_COLUMNS
    return df.iloc[0]


@pytest.fixture
def tables():
    reg = pd.DataFrame({"controller": ["PD", "Tanh", "PDN"], "L2_pct_of_PDN": [99.6, 96.0, 100.0],
                        "L2_deg": [30.0, 29.0, 30.1], "tau1_peak_Nm": [-107.0, -60.0, -102.0],
                        "qdot1_max_dps": [120.0, 90.0, 125.0], "Ts1_s": [0.8, 1.7, 0.77],
                        "kp1": [157.0, 100.0, 80.0], "kv1": [47.1, 65.0, 24.0],
                        "sample_period_s": [0.0025] * 3})
    mc = pd.DataFrame({"scenario": ["single"] * 3, "metric": ["Ts1_s"] * 3,
                       "controller": ["PD", "Tanh", "PDN"], "median": [0.80, 1.76, 0.773],
                       "ci_low": [0.79, 1.70, 0.770], "ci_high": [0.81, 1.80, 0.776], "n": [200] * 3,
                       "n_censored": [0, 120, 0]})
    kw = pd.DataFrame({"scenario": ["single", "single"], "metric": ["Ts1_s", "e1_final_deg"],
                       "p": [1e-20, 0.21], "p_holm": [2e-20, 0.42]})
    paired = pd.DataFrame({"scenario": ["single"], "metric": ["e1_final_deg"], "test": ["friedman"], "a": [""],
                           "b": [""], "stat": [30.0], "df": [2], "p": [1e-6], "p_holm": [2e-6]})
    dist = pd.DataFrame({"controller": ["PD", "PDN", "Tanh"], "q2_min_deg": [-20.5, -21.0, -26.0],
                         "recovery_s": [0.30, 0.35, 0.60]})
    lil = pd.DataFrame({"scenario": ["single"] * 4, "metric": ["Ts1_s", "Ts1_s", "ISE_deg2s", "ISE_deg2s"],
                        "controller": ["PD", "PDN", "PD", "PDN"], "p": [0.001, 0.001, 0.01, 0.30]})
    stab = pd.DataFrame({"controller": ["PD", "PDN"], "passes": [True, True]})
    return {"regulation": reg, "montecarlo_summary": mc, "kruskal_wallis": kw, "disturbance": dist,
            "lilliefors": lil, "stability": stab, "paired": paired}


# ------------------------------------------------------------------ value
MC_Q = {"table": "montecarlo_summary", "where": {"scenario": "single", "metric": "Ts1_s", "controller": "PDN"},
        "column": "median", "ci": ["ci_low", "ci_high"]}


@pytest.mark.parametrize("paper, verdict, cells", [(0.773, "reproduced", 30.5), (0.7342, "partly", 29.5),
                                                   (0.650, "not reproduced", 26.5)])
def test_value_mc_against_ci(tables, paper, verdict, cells):
    # ours 0.773 with the CI [0.770, 0.776]: u = hypot(0.003, 0.003) + half a printed unit. 0.7342: margin
    # 5 % of it, 36.7 ms, moved to the middle of its half-sample cell (29.5 half samples, 36.875 ms); |d| =
    # 38.8 ms lies within u = 4.29 ms of it. 0.65: |d| = 123 ms, beyond 33.125 + 9.2 ms
    row = one(claim("value", paper, MC_Q, {"family": "mc"}), tables)
    assert row.verdict == verdict, row.note
    assert row.reproduced_value == "0.773"
    assert row.margin == pytest.approx(cells * 0.00125)
    assert row.rel_diff == pytest.approx((0.773 - paper) / paper)
    assert row.margin_source.startswith("time 0.05")


def test_value_mc_the_papers_own_ci_is_its_uncertainty(tables):
    row = one(claim("value", 0.760, MC_Q, {"family": "mc"}), tables)   # 13 ms + 4.7 ms within 38.75 ms
    assert row.verdict == "reproduced", row.note
    row = one(claim("value", 0.760, MC_Q, {"family": "mc", "paper_ci": [0.70, 0.82]}), tables)
    assert row.verdict == "partly" and "the paper's CI half-width 0.06" in row.note, row.note


def test_value_mc_censored_median_is_not_reproduced(tables):
    tables["montecarlo_summary"].loc[1, "median"] = float("inf")
    tables["montecarlo_summary"].loc[1, "ci_high"] = float("inf")
    q = {**MC_Q, "where": {**MC_Q["where"], "controller": "Tanh"}}
    row = one(claim("value", 1.76, q, {"family": "mc"}), tables)
    assert row.verdict == "not reproduced" and "censored" in row.note and "120 of 200" in row.note


@pytest.mark.parametrize("paper, verdict", [(-107.0, "reproduced"), (-110.0, "reproduced"), (-113.0, "partly"),
                                            (-2.9, "not reproduced")])
def test_value_deterministic(tables, paper, verdict):
    # ours -107: -110 is 3 + 0.5 (printed) within 5 % of 110 (5.5); -113 is 6 ± 0.5 against 5.65
    q = {"table": "regulation", "where": {"controller": "PD"}, "column": "tau1_peak_Nm"}
    row = one(claim("value", paper, q, {}), tables)
    assert row.verdict == verdict, row.note
    assert row.margin == pytest.approx(0.05 * abs(paper))


def test_value_implied_and_per_and_each(tables):
    q = {"table": "regulation", "where": {"controller": "PD"}, "column": "kv1"}
    implied = {"expr": "rho * kp", "inputs": {"rho": 0.3, "kp": 157}}
    row = one(claim("value", implied, q, {}), tables)
    assert row.verdict == "reproduced" and row.paper_value == "47.1" and "implied by" in row.note
    q = {"table": "regulation", "where": {"controller": "PDN"}, "column": "kv1", "per": "kp1"}
    row = one(claim("value", 0.3, q, {}, kind="setup"), tables)
    assert row.verdict == "as configured" and row.reproduced_value == "0.3" and row.kind == "setup"
    row = one(claim("value", 0.45, q, {}, kind="setup"), tables)
    assert row.verdict == "differs"
    q = {"table": "regulation", "where": {"controller": ["PD", "PDN"]}, "by": "controller",
         "column": "tau1_peak_Nm", "reduce": "each"}
    row = one(claim("value", -107.0, q, {}), tables)     # PD matches, PDN is 4.7 % off
    assert row.verdict == "partly" and row.reproduced_value == "PD -107; PDN -102"


def test_caveat_is_appended(tables):
    q = {"table": "regulation", "where": {"controller": "PD"}, "column": "L2_pct_of_PDN"}
    row = one(claim("value", 99.6, q, {}, caveat="owl points are not published"), tables)
    assert row.note.endswith("caveat: owl points are not published")


# ------------------------------------------------------------------ bound
def test_bound_reduce_max_key_abs(tables):
    q = {"table": "regulation", "column": "tau1_peak_Nm", "key": "abs", "reduce": "max"}
    assert one(claim("bound", "< 150", q, {"op": "<", "limit": 150}), tables).verdict == "reproduced"
    row = one(claim("bound", "< 100", q, {"op": "<", "limit": 100}), tables)
    assert row.verdict == "not reproduced" and row.reproduced_value == "107"
    q = {"table": "regulation", "column": "Ts1_s", "reduce": "max"}
    assert one(claim("bound", "about 2.5", q, {"op": "<=", "limit": 2.5}), tables).verdict == "reproduced"
    # a settling time one sample from its limit is within the numerical error: partly
    assert one(claim("bound", "about 1.7", q, {"op": "<=", "limit": 1.701}), tables).verdict == "partly"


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


def test_bound_fraction_above_over_several_columns():
    cal = pd.DataFrame({"point_id": range(4), "margin_tau1_Nm": [1.0, 2.0, 3.0, 4.0],
                        "margin_tau2_Nm": [1.0, -0.5, 3.0, 4.0]})
    q = {"table": "calibration", "column": ["margin_tau1_Nm", "margin_tau2_Nm"], "reduce": "fraction_above",
         "threshold": 0}
    row = one(claim("bound", "all", q, {"op": ">=", "limit": 1}), {"calibration": cal})
    assert row.verdict == "not reproduced" and row.reproduced_value == "3 of 4 above 0"


# ------------------------------------------------------------------ ranking
def test_ranking_numerical_list(tables):
    q = {"table": "regulation", "by": "controller", "column": "L2_deg"}
    rule = {"evidence": "numerical", "lower_is_better": True}
    # PD 30.0 and PDN 30.1 differ by 0.33 %, inside the 5 % margin of an integral error: a tie
    tables["regulation"].loc[1, "L2_deg"] = 25.0   # Tanh 18 % below PD: beyond the margin
    row = one(claim("ranking", ["Tanh", "PD", "PDN"], q, rule), tables)
    assert row.verdict == "partly" and row.reproduced_value == "Tanh < PD = PDN", row.note
    assert "PD-PDN -0.1, margin 1.503: tie" in row.note
    assert row.paper_value == "Tanh < PD < PDN"
    # a tie within the margin is not a reversal either way
    assert one(claim("ranking", ["Tanh", "PDN", "PD"], q, rule), tables).verdict == "partly"
    tables["regulation"].loc[2, "L2_deg"] = 32.0   # PDN 6.7 % worse: the order holds beyond the margin
    row = one(claim("ranking", ["Tanh", "PD", "PDN"], q, rule), tables)
    assert row.verdict == "reproduced" and row.reproduced_value == "Tanh < PD < PDN"
    assert one(claim("ranking", ["Tanh", "PDN", "PD"], q, rule), tables).verdict == "not reproduced"
    row = one(claim("ranking", ["PDN", "PD", "Tanh"], q, {**rule, "lower_is_better": False}), tables)
    assert row.verdict == "reproduced" and row.reproduced_value == "PDN > PD > Tanh"


def test_ranking_by_magnitude(tables):
    q = {"table": "disturbance", "by": "controller", "column": "q2_min_deg", "key": "abs"}
    rule = {"evidence": "numerical", "lower_is_better": True}
    # |-20.5| vs |-21.0|: 2.4 %, inside the 5 % model margin of an amplitude: a tie, so partly
    assert one(claim("ranking", ["PD", "PDN", "Tanh"], q, rule), tables).verdict == "partly"
    tables["disturbance"]["q2_min_deg"] = [-18.0, -21.0, -26.0]
    assert one(claim("ranking", ["PD", "PDN", "Tanh"], q, rule), tables).verdict == "reproduced"
    q.pop("key")  # without abs the signed order is reversed
    assert one(claim("ranking", ["PD", "PDN", "Tanh"], q, rule), tables).verdict == "not reproduced"


def test_ranking_dispersion_ties_within_sampling_error():
    rob = pd.DataFrame({"scenario": ["single"] * 3, "controller": ["PD", "Tanh", "PDN"], "n_trials": [200] * 3,
                        "q1_band_sd_mean_deg": [0.339, 0.417, 0.362]})
    q = {"table": "robustness", "where": {"scenario": "single"}, "by": "controller", "column": "q1_band_sd_mean_deg"}
    rule = {"evidence": "dispersion", "lower_is_better": True, "alpha": 0.05}
    row = one(claim("ranking", {"best": "PD"}, q, rule), {"robustness": rob})
    # 2 sd estimates from 200 trials: 1.96 * sqrt(2) / sqrt(398) = 13.9 %; PD vs PDN 6.6 % -> tie
    assert row.verdict == "partly" and row.reproduced_value == "PD <? PDN < Tanh" and "13.9%" in row.note
    assert one(claim("ranking", {"worst": "Tanh"}, q, rule), {"robustness": rob}).verdict == "reproduced"


# ------------------------------------------------------------------ significance
def test_significance_is_decided_by_the_paired_test_never_by_kruskal_wallis(tables):
    q = {"table": "kruskal_wallis", "where": {"scenario": "single", "metric": "e1_final_deg"}, "column": "p"}
    # Kruskal-Wallis p = 0.21 (not significant), the paired Friedman p = 1e-6 (significant): Friedman decides
    row = one(claim("significance", 0.068, q, {"alpha": 0.05}), tables)
    assert row.verdict == "not reproduced" and row.paper_value == "p = 0.068" and row.reproduced_value == "p = 1e-06"
    assert "decided by the paired Friedman test" in row.note
    assert "the paper's Kruskal-Wallis (independent samples, not deciding): p = 0.21 (on the other side" in row.note
    assert one(claim("significance", "p < 0.05", q, {"alpha": 0.05}), tables).verdict == "reproduced"
    tables["paired"].loc[0, "p"] = 0.3
    assert one(claim("significance", 0.068, q, {"alpha": 0.05}), tables).verdict == "reproduced"
    # no paired test: not checkable, however small the Kruskal-Wallis p
    q = {"table": "kruskal_wallis", "where": {"scenario": "single", "metric": "Ts1_s"}, "column": "p"}
    row = one(claim("significance", "p < 0.05", q, {"alpha": 0.05}), tables)
    assert row.verdict == "not checkable" and "no paired Friedman p" in row.note


# ------------------------------------------------------------------ consistency / not_checkable
def test_consistency_and_not_checkable(tables):
    c = claim("formula", -2.9, rule={"expr": "g * (a * sin(radians(q1)) + b * sin(radians(q1 + q2)))",
                                      "expect": -2.9, "tol": 0.1},
              inputs={"g": 9.81, "a": 3.92, "b": 0.186, "q1": -40, "q2": 120})
    row = one(c, {})
    assert row.verdict == "inconsistent in paper" and row.reproduced_value == "-22.92"
    assert row.kind == "consistency"
    c["rule"]["expect"] = -22.9
    assert one(c, {}).verdict == "consistent"
    nc = claim("not_checkable", "Fig. 1b", reason="points not published", kind="setup")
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
    row = one(claim("value", 1.0, q, {}), tables)
    assert row.verdict == "not checkable" and expect in row.note
    assert row.reproduced_value == ""


def test_missing_ranking_member_and_nan(tables):
    q = {"table": "regulation", "by": "controller", "column": "L2_deg"}
    rule = {"evidence": "numerical", "lower_is_better": True}
    tables["regulation"].loc[0, "L2_deg"] = float("nan")
    assert one(claim("ranking", ["PD", "PDN"], q, rule), tables).verdict == "not checkable"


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
    (lambda c: c.update(check="guess"), "unknown check"),
    (lambda c: c["quantity"].update(table="nope"), "unknown table"),
    (lambda c: c["quantity"].update(column="L2"), "no column"),
    (lambda c: c.update(rule={"rel_tol": 0.05}), "unknown value rule field"),
    (lambda c: c.update(rule={"family": "mc"}), "needs quantity.ci"),
    (lambda c: c.update(rule={"family": "guess"}), "unknown family"),
    (lambda c: c.update(colour="red"), "unknown field"),
    (lambda c: c.update(check="formula", inputs={}), "consistency claims"),
])
def test_validate_rejects_malformed(mutate, msg):
    c = claim("value", 1.0, {"table": "regulation", "where": {"controller": "PD"}, "column": "L2_deg"},
              {}, id="bad_claim")
    mutate(c)
    with pytest.raises(ValueError, match=rf"'bad_claim'.*{msg}"):
        A.validate_claim(c)


def test_validate_check_specific():
    for c in [claim("bound", "x", {"table": "regulation", "column": "L2_deg"}, {"op": "~", "limit": 1}),
              claim("ranking", ["PD"], {"table": "regulation", "by": "controller", "column": "L2_deg"},
                    {"lower_is_better": True, "evidence": "numerical"}),
              claim("ranking", ["PD", "PDN"], {"table": "regulation", "by": "controller", "column": "L2_deg"},
                    {"lower_is_better": True}),
              claim("ranking", ["PD", "PDN"], {"table": "regulation", "by": "controller", "column": "L2_deg"},
                    {"lower_is_better": True, "evidence": "paired", "alpha": 0.05}),
              claim("significance", "p is small", {"table": "kruskal_wallis", "column": "p"}, {"alpha": 0.05}),
              claim("formula", 1, rule={"expr": "__import__('os')", "expect": 1, "tol": 0}, inputs={}),
              claim("formula", 1, rule={"expr": "a + b", "expect": 1, "tol": 0}, inputs={"a": 1}),
              claim("formula", 1, rule={"expr": "a", "expect": 1, "tol": 0}, inputs={"a": 1}, kind="result"),
              claim("not_checkable", "x")]:
        with pytest.raises(ValueError, match="'c1'"):
            A.validate_claim(c)


def test_load_claims_rejects_duplicate_ids(tmp_path):
    p = tmp_path / "claims.yaml"
    line = "- {id: a, section: '1', quote: q, kind: setup, check: not_checkable, unit: '-', value: x, reason: r}\n"
    p.write_text(line + line)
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
    assert {c["check"] for c in real} == set(A.CHECKS)
    for c in real:
        if c["check"] in ("value", "bound", "ranking", "significance"):
            q = c["quantity"]
            cols = A.TABLE_COLUMNS[q["table"]]
            assert all(col in cols for col in claim_columns(q)), c["id"]
            assert all(k in cols for k in q.get("where", {})), c["id"]
            assert "by" not in q or q["by"] in cols, c["id"]
        if c["check"] == "value":   # no per-claim tolerance: only the family and the paper's own CI
            assert set(c["rule"]) <= {"family", "paper_ci", "half_width", "reference"}, c["id"]
        if c["check"] == "not_checkable":
            assert c["reason"].strip(), c["id"]


def test_real_claims_cover_the_brief(real):
    ids = {c["id"] for c in real}
    for needed in ["reg_L2_PD_pct", "reg_tau1_final_vs_gravity", "mc1_ISE_L2_ratio", "mcp_ISE_L2_ratio",
                   "tune_kp1_consistency", "tune_kp2_consistency", "mcp_each_pct_consistency",
                   "mc1_normality", "mcp_normality", "dist_excursion_ranking", "trk_L2_ranking", "stab_lyapunov",
                   "mc1_L2_Tanh_median_rms", "mc1_all_settled", "mcp_all_settled", "calib_overshoot",
                   "calib_response", "calib_torque", "calib_speed", "pdn_rho1", "pdn_rho2", "reg_Tanh_damped_q1",
                   "reg_tau1_Tanh_slower", "dist_q1_minor", "trk_Tanh_higher_speed_q1", "mc1_ISE_pct"]:
        assert needed in ids, needed
    owl = [c for c in real if c["id"].startswith("trk_") and c["kind"] == "result" and c["check"] == "value"]
    assert owl and all("owl points are not published" in c.get("caveat", "") for c in owl)
    setup = {c["id"] for c in real if c["kind"] == "setup"}
    assert {"cfg_PD_kp1", "rbf_sigma1", "rbf_n_train", "mc1_n_trials", "trk_L2_PD_pct"} <= setup


@pytest.mark.skipif(not PAPER.exists(), reason="paper text not available")
def test_real_quotes_are_exact():
    text = re.sub(r"\s+", " ", PAPER.read_text(encoding="utf-8"))
    for c in A.load_claims(CLAIMS):
        assert re.sub(r"\s+", " ", c["quote"]) in text, c["id"]


def test_real_consistency_verdicts(real):
    df = A.run_audit([c for c in real if c["kind"] == "consistency"], {}, MARGINS).set_index("claim_id")
    assert set(df["verdict"]) <= {"consistent", "inconsistent in paper"}
    assert df.loc["reg_tau1_final_vs_gravity", "verdict"] == "inconsistent in paper"
    assert df.loc["reg_tau1_final_vs_gravity", "reproduced_value"] == "-22.92"
    for cid in ["reg_tau1_final_Tanh_vs_gravity", "reg_tau2_final_vs_gravity", "tune_kp1_consistency",
                "tune_kp2_consistency", "mc1_ISE_L2_ratio", "mcp_ISE_L2_ratio", "mcp_each_pct_consistency",
                "trk_samples"]:
        assert df.loc[cid, "verdict"] == "consistent", cid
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
    df = A.run_audit(real, {}, MARGINS)
    assert list(df.columns) == A.COLUMNS and len(df) == len(real)
    assert list(df["claim_id"]) == [c["id"] for c in real]
    assert set(df["verdict"]) <= set(A.VERDICTS)
    kinds = {c["id"]: c["kind"] for c in real}
    for _, r in df.iterrows():
        assert r.kind == kinds[r.claim_id]
        if kinds[r.claim_id] != "consistency":
            assert r.verdict == "not checkable" and r.note, r.claim_id
    counts = A.verdict_counts(df)
    assert sum(counts.values()) == len(df) and set(counts) == set(A.VERDICTS)
    by_kind = {k: A.verdict_counts(df, k) for k in A.KINDS}
    assert sum(sum(v.values()) for v in by_kind.values()) == len(df)
    assert set(by_kind["setup"]) == {"as configured", "differs", "not checkable"}
    md = A.audit_markdown(df)
    n_res = sum(by_kind["result"].values())
    n_fam = df.loc[df["kind"] == "result", "family"].nunique()
    assert md.startswith(f"**{n_fam} result families (independent findings)**")
    assert f"Members: **{n_res} result claims**" in md and md.count("\n") >= len(df) + 3


def test_censored_ci_bound(tables):
    """A CI bound at the horizon (+inf, censored trials) is not reproduced; an open CI uses our side."""
    mc = tables["montecarlo_summary"]
    mc.loc[2, "ci_high"] = float("inf")
    q = {**MC_Q, "column": "ci_high"}
    row = one(claim("value", 0.779, q, {"family": "mc_bound"}), tables)
    assert row.verdict == "not reproduced" and "censored at the horizon" in row.note
    q = {**MC_Q, "column": "ci_low"}   # our bound 0.770 +- |0.770 - 0.773|
    assert one(claim("value", 0.768, q, {"family": "mc_bound"}), tables).verdict == "reproduced"
    assert one(claim("value", 0.705, q, {"family": "mc_bound"}), tables).verdict == "not reproduced"


def test_the_bootstrap_error_widens_the_uncertainty(tables):
    """mc1_Ts2_Tanh_median's CI [1.117, 1.164] from 2000 resamples: its endpoints' Monte Carlo error (at
    least one sample period on the grid) joins our uncertainty. The paper's 1.124 is then undecided
    (|d| 21 ms + u 35.6 ms > margin 55.625 ms); without the resample count (no error known) it is
    reproduced (21 + 33.7 ms)."""
    mc = pd.DataFrame({"scenario": ["single"], "metric": ["Ts2_s"], "controller": ["Tanh"], "median": [1.145],
                       "ci_low": [1.117], "ci_high": [1.164], "n": [200], "n_censored": [0],
                       "n_resamples": [2000]})
    t = {**tables, "montecarlo_summary": mc}
    q = {"table": "montecarlo_summary", "where": {"scenario": "single", "metric": "Ts2_s", "controller": "Tanh"},
         "column": "median", "ci": ["ci_low", "ci_high"]}
    c = claim("value", 1.124, q, {"family": "mc"})
    row = one(c, t)
    assert row.verdict == "partly" and "bootstrap error 0.0025" in row.note, row.note
    t["montecarlo_summary"] = mc.drop(columns=["n_resamples"])
    row = one(c, t)
    assert row.verdict == "reproduced" and "bootstrap error 0;" in row.note, row.note


def _summary(pooled_from_sp1: bool):
    rows = []
    for sc, base in (("sp1", 3500.0), ("sp2", 2000.0), ("pooled", 3500.0 if pooled_from_sp1 else 3300.0)):
        for k, c in enumerate(("PD", "Tanh", "PDN")):
            m = base + 100 * k if sc != "pooled" or pooled_from_sp1 else base + 100 * k
            if sc == "pooled" and not pooled_from_sp1 and c == "Tanh":
                m = 3600.0   # one value that happens to equal sp1's
            rows.append({"scenario": sc, "metric": "ISE_deg2s", "controller": c, "median": m, "ci_low": m - 50,
                         "ci_high": m + 50, "n": 200, "n_censored": 0})
    return pd.DataFrame(rows)


def test_pooled_value_equal_to_a_set_points_is_a_duplicate_counted_once():
    q = {"table": "montecarlo_summary", "where": {"scenario": "pooled", "metric": "ISE_deg2s", "controller": "Tanh"},
         "column": "median", "ci": ["ci_low", "ci_high"]}
    c = {**claim("value", 3600, q, {"family": "mc"}), "id": "mcp_x", "family": "mcp_x"}
    c1 = {**claim("value", 3600, {**q, "where": {**q["where"], "scenario": "sp1"}}, {"family": "mc"}),
          "id": "mc1_x", "family": "mc1_x"}
    df = A.run_audit([c1, c], {"montecarlo_summary": _summary(True)}, MARGINS).set_index("claim_id")
    assert df.loc["mcp_x", "role"] == "duplicate" and "equals sp1's arithmetically" in df.loc["mcp_x", "note"]
    assert df.loc["mcp_x", "family_verdict"] == "duplicate" and df.loc["mc1_x", "family_verdict"] == "reproduced"
    line = A.counts_line(df.reset_index(), "result")
    assert line.startswith("1 result families (independent findings): 1 reproduced") and "1 pooled family" in line
    # one controller's pooled median coinciding with sp1's (a settling time on the grid) is no duplicate
    df = A.run_audit([c1, c], {"montecarlo_summary": _summary(False)}, MARGINS).set_index("claim_id")
    assert df.loc["mcp_x", "role"] == "primary" and df.loc["mcp_x", "family_verdict"] == "reproduced"


def test_family_columns_stand_in_and_cause(tables):
    q = {"table": "regulation", "where": {"controller": "PD"}, "column": "L2_deg"}
    a = {**claim("value", 30.0, q, {}), "id": "a", "family": "f"}
    b = {**claim("value", 99.0, q, {}), "id": "b", "family": "f", "cause": "model difference: why"}
    d = {**claim("value", 99.0, q, {}), "id": "d", "family": "g", "role": "bound"}
    e = {**claim("value", 30.0, q, {}), "id": "e", "family": "h"}
    s = {**claim("value", 30.0, q, {}), "id": "s", "stand_in": "owl"}
    df = A.run_audit([a, b, d, e, s], tables, MARGINS).set_index("claim_id")
    assert list(df.columns[-11:]) == ["family", "quote", "cause", "family_verdict", "role", "rel_diff", "margin",
                                      "margin_source", "cause_evidence", "u_ours", "u_paper"]
    assert "owl points" in df.loc["s", "cause_evidence"] and df.loc["a", "cause_evidence"] == ""
    assert df.loc["a", "family_verdict"] == df.loc["b", "family_verdict"] == "partly"   # mixed primaries
    assert df.loc["a", "cause"] == "model difference: why"
    assert df.loc["d", "family_verdict"] == "not checkable"   # a bound alone does not decide
    assert df.loc["s", "verdict"] == "reproduced" and df.loc["s", "family_verdict"] == "not checkable: stand-in input"
    assert df.loc["s", "cause"] == "stand-in input" and "this verdict is the stand-in's" in df.loc["s", "note"]
    fams = A.family_table(df.reset_index(), [a, b, d, e, s]).set_index("family")
    assert fams.loc["f", "n_members"] == 2 and fams.loc["h", "verdict"] == "reproduced"
    with pytest.raises(ValueError, match="cause must start"):
        A.validate_claim({**b, "cause": "bad luck"})
    with pytest.raises(ValueError, match="unknown role"):
        A.validate_claim({**b, "role": "sidekick"})
