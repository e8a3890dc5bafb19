"""Every result claim can fail: the mutation test over data/claims.yaml, and the verdict rules of
pdnstudy.verdicts (docs/verdict_rules.md) on hand-computed cases."""

import itertools
import operator
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from pdnstudy import audit as A
from pdnstudy import verdicts as V
from pdnstudy.analysis import METRICS
from pdnstudy.experiments import CONTROLLERS

ROOT = Path(__file__).resolve().parents[1]
CLAIMS = ROOT / "data" / "claims.yaml"
SCENARIOS = ("sp1", "sp2", "sp3", "single", "pooled")


def synthetic_tables() -> dict[str, pd.DataFrame]:
    """One table per audit.TABLE_COLUMNS entry, every key combination present, every number 1
    (a neutral starting point; probe_tables sets the cells a claim reads)."""
    keys = {"scenario": SCENARIOS, "metric": METRICS, "controller": CONTROLLERS, "joint": (1, 2)}
    out = {}
    for name, cols in A.TABLE_COLUMNS.items():
        axes = [k for k in ("scenario", "metric", "controller", "joint") if k in cols]
        if name in ("paired", "pairwise", "dunn"):
            axes = [k for k in axes if k != "controller"]
        combos = list(itertools.product(*[keys[k] for k in axes])) or [()]
        rows = []
        for combo in combos:
            base = {c: 1.0 for c in cols} | dict(zip(axes, combo))
            if name in ("pairwise", "paired", "dunn"):
                pairs = itertools.permutations(CONTROLLERS, 2) if name == "pairwise" else \
                    itertools.combinations(CONTROLLERS, 2)
                rows += [base | {"a": a, "b": b, "direction": 0, "test": "wilcoxon"} for a, b in pairs]
            else:
                rows.append(base)
        if name == "calibration":
            rows = [{c: 1.0 for c in cols} | {"point_id": i} for i in range(100)]
        df = pd.DataFrame(rows)[list(cols)]
        if "sample_period_s" in df:
            df["sample_period_s"] = 0.0025
        for col in ("n_censored", "n_censored_a", "n_censored_b"):
            if col in df:
                df[col] = 0
        if "n_trials" in df:
            df["n_trials"] = 200
        out[name] = df
    return out


@pytest.fixture(scope="module")
def claims():
    return A.load_claims(CLAIMS)


@pytest.fixture(scope="module")
def tables():
    return synthetic_tables()


def test_every_claim_has_a_kind_and_results_dominate(claims):
    kinds = {c["kind"] for c in claims}
    assert kinds == set(A.KINDS)
    df = A.run_audit(claims, {})
    assert list(df.columns[:8]) == A.CONTRACT_COLUMNS and df.columns[8] == "kind"
    assert df["kind"].isin(A.KINDS).all()


def test_every_result_claim_can_fail(claims, tables):
    """For EVERY result claim: the cells it reads, moved to just either side of each decision
    boundary, give the verdicts of the rule (so the verdict changes across each boundary)."""
    results = [c for c in claims if c["kind"] == "result"]
    assert len(results) > 80
    for c in results:
        cases = A.probe_tables(c, tables)
        got = [A.audit_claim(c, t)["verdict"] for t, _ in cases]
        want = [v for _, v in cases]
        assert got == want, (c["id"], got, want, [A.audit_claim(c, t)["note"] for t, _ in cases])
        assert "reproduced" in got and len(set(got)) >= 2, c["id"]  # it can pass and it can fail


def test_no_result_claim_is_exempt(claims):
    """Result claims read a table (a formula or not_checkable claim cannot fail on results)."""
    for c in claims:
        if c["kind"] == "result":
            assert c["check"] in ("value", "bound", "ranking", "significance"), c["id"]
        if c["kind"] == "consistency":
            assert c["check"] in ("formula", "not_checkable"), c["id"]


def test_tau1_minus_2_9_counted_once_as_result_once_as_consistency(claims):
    hits = [c for c in claims if c["check"] in ("value", "formula") and c["value"] == -2.9]
    assert sorted(c["kind"] for c in hits) == ["consistency", "result"]


def test_comparators_are_the_papers(claims):
    by_id = {c["id"]: c for c in claims}
    for cid, (a, b) in {"mc1_Ts1_pct": ("PDN", "Tanh"), "mc1_e2_pct": ("PD", "Tanh"),
                        "mcp_Ts2_pct": ("Tanh", "PDN"), "mcp_e2_pct": ("PDN", "Tanh")}.items():
        w = by_id[cid]["quantity"]["where"]
        assert (w["a"], w["b"]) == (a, b), cid


# ----------------------------------------------------------------- the rules, hand-computed
def test_half_unit_and_printed_interval():
    assert V.half_unit("0.773") == pytest.approx(0.0005)
    assert V.half_unit("1.100") == pytest.approx(0.0005)
    assert V.half_unit(157) == 0.5 and V.half_unit(157.0) == 0.5
    assert V.half_unit("10,000") == 0.5 and V.half_unit(0.0025) == pytest.approx(0.00005)
    lo, hi = V.printed_interval(None, expr="a / b", inputs={"a": 10, "b": "2.0"},
                                evaluate=lambda e, n: n["a"] / n["b"])
    assert (lo, hi) == pytest.approx((9.5 / 2.05, 10.5 / 1.95))


def test_mc_verdict_hand_computed():
    assert V.mc_verdict((0.7725, 0.7735), (0.770, 0.780), 0.0025)[0] == "reproduced"
    assert V.mc_verdict((0.7725, 0.7735), (0.775, 0.780), 0.0025)[0] == "partly"     # 1.5 ms apart
    assert V.mc_verdict((0.7725, 0.7735), (0.777, 0.780), 0.0025)[0] == "not reproduced"  # 3.5 ms
    assert V.mc_verdict((1.0, 1.1), (0.9, np.inf), 0.1, censored_median=True)[0] == "not reproduced"
    # the paper's CI half-width replaces a smaller declared margin
    m, why = V.mc_margin("Ts1_s", (0.7725, 0.7735), 0.0025, paper_ci=(0.768, 0.779))
    assert m == pytest.approx(0.0055) and "paper" in why
    assert V.mc_margin("Ts1_s", (1, 1), 0.0025)[0] == pytest.approx(0.0025)
    assert V.mc_margin("ISE_deg2s", (3572.5, 3573.5), 0.0025)[0] == pytest.approx(35.73)


def test_deterministic_and_limit_hand_computed():
    assert V.deterministic_verdict((-102.485, -102.475), -102.48)[0] == "reproduced"
    assert V.deterministic_verdict((-102.485, -102.475), -102.6)[0] == "partly"   # 0.1 % < 5 %
    assert V.deterministic_verdict((-102.485, -102.475), -110.0)[0] == "not reproduced"
    # "% of" claims: the margin is 5 % of the distance to the reference, not of the number
    assert V.deterministic_verdict((99.615, 99.625), 99.63, reference=100)[0] == "partly"
    assert V.deterministic_verdict((99.615, 99.625), 100.4, reference=100)[0] == "not reproduced"
    assert V.limit_verdict(269.9, operator.lt, "<", 270, 270e-6)[0] == "reproduced"
    assert V.limit_verdict(269.9999, operator.lt, "<", 270, 270e-6)[0] == "partly"
    assert V.limit_verdict(270.0001, operator.lt, "<", 270, 270e-6)[0] == "partly"
    assert V.limit_verdict(15.21, operator.lt, "<", 15, 15e-6)[0] == "not reproduced"
    assert V.limit_verdict(1.0, operator.ge, ">=", 1, 0.0)[0] == "reproduced"      # a count: exact
    assert V.limit_verdict(2.5, operator.le, "<=", 2.5, 0.0025)[0] == "partly"     # on the grid


def test_ranking_verdict():
    stated = [("PDN", "PD"), ("PDN", "Tanh")]
    assert V.ranking_verdict(stated, {("PDN", "PD"): -1, ("PDN", "Tanh"): -1}) == "reproduced"
    assert V.ranking_verdict(stated, {("PDN", "PD"): 0, ("PDN", "Tanh"): -1}) == "partly"
    assert V.ranking_verdict(stated, {("PDN", "PD"): 1, ("PDN", "Tanh"): -1}) == "not reproduced"


def test_paired_ranking_reads_ties_from_the_tests(claims, tables):
    """Non-significant pairs are ties and the reproduced value says so (PDN < PD = Tanh)."""
    c = next(c for c in claims if c["id"] == "mc1_Ts1_ranking")
    t = {k: v.copy() for k, v in tables.items()}
    pw = t["pairwise"]
    m = (pw["scenario"] == "single") & (pw["metric"] == "Ts1_s")
    med = {"PDN": 0.84, "PD": 0.845, "Tanh": 1.86}
    for i in pw.index[m]:
        a, b = pw.loc[i, "a"], pw.loc[i, "b"]
        pw.loc[i, "median_a"] = med[a]
        pw.loc[i, "direction"] = int(np.sign(med[a] - med[b]))
        pw.loc[i, "p_holm"] = 0.5 if {a, b} == {"PD", "Tanh"} else 1e-9
    row = A.audit_claim(c, t)   # "worst Tanh" states PD < Tanh, which is a tie here
    assert row["verdict"] == "partly" and row["reproduced_value"] == "PDN < PD = Tanh"
    assert "PD<Tanh tie" in row["note"]
    pw.loc[m, "p_holm"] = 1e-9
    row = A.audit_claim(c, t)
    assert row["verdict"] == "reproduced" and row["reproduced_value"] == "PDN < PD < Tanh"
    pw.loc[m & (pw["a"] == "PDN") & (pw["b"] == "PD"), "direction"] = 1   # significantly reversed
    assert A.audit_claim(c, t)["verdict"] == "not reproduced"
