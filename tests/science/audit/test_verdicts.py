"""Every result claim can fail: the mutation test over data/claims.yaml, and the verdict rules of
pdnstudy.audit.verdicts (docs/verdict_rules.md) on hand-computed cases."""

import itertools
import operator
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from helpers_probes import MARGINS, probe_tables
from pdnstudy import audit as A
from pdnstudy.audit import verdicts as V
from pdnstudy.experiments.runs import CONTROLLERS
from pdnstudy.stats.analysis import METRICS

ROOT = Path(__file__).resolve().parents[3]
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
                if name == "paired":  # the omnibus row that decides significance claims
                    rows.append(base | {"a": "", "b": "", "test": "friedman"})
            else:
                rows.append(base)
        if name == "calibration":
            rows = [{c: 1.0 for c in cols} | {"point_id": i} for i in range(100)]
        df = pd.DataFrame(rows)[list(cols)]
        if "sample_period_s" in df:
            df["sample_period_s"] = 0.0025
        for col in ("hl_diff", "hl_ci_low", "hl_ci_high"):  # no Hodges-Lehmann interval: the bootstrap CI decides
            if col in df:
                df[col] = np.nan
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
    df = A.run_audit(claims, {}, MARGINS)
    assert list(df.columns[:8]) == A.CONTRACT_COLUMNS and df.columns[8] == "kind"
    assert df["kind"].isin(A.KINDS).all()


def test_every_result_claim_can_fail(claims, tables):
    """For EVERY result claim: the cells it reads, moved to just either side of each decision
    boundary, give the verdicts of the rule (so the verdict changes across each boundary)."""
    results = [c for c in claims if c["kind"] == "result" and c["check"] != "not_checkable"]
    assert len(results) > 80
    for c in results:
        cases = probe_tables(c, tables)
        got = [A.audit_claim(c, t, MARGINS)["verdict"] for t, _ in cases]
        want = [v for _, v in cases]
        assert got == want, (c["id"], got, want, [A.audit_claim(c, t, MARGINS)["note"] for t, _ in cases])
        assert len(set(got)) >= 2, c["id"]  # its verdict moves across each boundary
        # it can pass, unless the paper's own stated CI is wider than the margin (then never decided for it)
        assert "reproduced" in got or "paper_ci" in c["rule"], c["id"]


def test_no_result_claim_is_exempt(claims):
    """Result claims read a table (a formula or not_checkable claim cannot fail on results)."""
    for c in claims:
        if c["kind"] == "result":  # only a claim on an unpublished input may be not checkable
            assert c["check"] in ("value", "bound", "ranking", "significance") or c.get("stand_in"), c["id"]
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


def test_value_verdict_hand_computed():
    """The one rule: |d| + u <= margin reproduced, |d| - u > margin not reproduced, else partly."""
    R, P, N = "reproduced", "partly", "not reproduced"
    # Monte Carlo: ours 0.80 with u = hypot(0.01, 0.01) = 0.01414 (+ half a printed unit 0.0005)
    assert V.value_verdict((0.7725, 0.7735), 0.80, 0.05, u_ours=0.01, u_paper=0.01)[0] == R   # 0.027 + 0.0146
    assert V.value_verdict((0.7425, 0.7435), 0.80, 0.05, u_ours=0.01, u_paper=0.01)[0] == P   # 0.057 -+ 0.0146
    assert V.value_verdict((0.7225, 0.7235), 0.80, 0.05, u_ours=0.01, u_paper=0.01)[0] == N   # 0.077 - 0.0146
    # the paper's own (wider) uncertainty makes the same difference undecided
    assert V.value_verdict((0.7725, 0.7735), 0.80, 0.05, u_ours=0.01, u_paper=0.04)[0] == P
    # deterministic: the printed interval matched is reproduced even where it is wider than the margin
    assert V.value_verdict((39.0, 55.0), 50.0, 2.0)[0] == R
    assert V.value_verdict((-102.485, -102.475), -102.6, 5.12)[0] == R
    assert V.value_verdict((-102.485, -102.475), -110.0, 5.12)[0] == N
    assert V.value_verdict((-102.485, -102.475), -107.6, 5.12)[0] == P   # 5.12 inside 5.12 +- 0.005
    with pytest.raises(ValueError):
        V.value_verdict((1.0, 1.1), float("inf"), 0.1)
    assert V.rel_diff((99.0, 101.0), 110.0) == pytest.approx(0.1) and np.isnan(V.rel_diff((0, 0), 1.0))


def test_limit_hand_computed():
    assert V.limit_verdict(269.9, operator.lt, "<", 270, 270e-6)[0] == "reproduced"
    assert V.limit_verdict(269.9999, operator.lt, "<", 270, 270e-6)[0] == "partly"
    assert V.limit_verdict(270.0001, operator.lt, "<", 270, 270e-6)[0] == "partly"
    assert V.limit_verdict(15.21, operator.lt, "<", 15, 15e-6)[0] == "not reproduced"
    assert V.limit_verdict(1.0, operator.ge, ">=", 1, 0.0)[0] == "reproduced"      # a count: exact
    assert V.limit_verdict(2.5, operator.le, "<=", 2.5, 0.0025)[0] == "partly"     # on the grid


def test_pair_relation_holds_tie_undecided_reversed_on_synthetic_paired_data():
    """Synthetic paired plants, the paired bootstrap CI of the median difference, the equivalence rule."""
    from pdnstudy.stats import bootstrap as st
    rng = np.random.default_rng(7)
    base = rng.normal(1.0, 0.2, 400)
    margin = 0.01
    cases = {"holds": base - 0.05 + rng.normal(0, 0.01, 400),      # clearly better, far beyond the margin
             "tie": base + rng.normal(0, 0.01, 400),               # the same within noise: CI inside +-margin
             "undecided": base + 0.01 + rng.normal(0, 0.05, 400),  # CI straddles the margin
             "reversed": base + 0.05 + rng.normal(0, 0.01, 400)}   # clearly worse
    for want, a in cases.items():
        ci = st.paired_bootstrap({"a": a, "b": base}, np.zeros(400), [("a", "b")], n_resamples=2000, level=0.95,
                                 seed=1)[("a", "b")]
        got = V.pair_relation(ci["diff_ci_low"], ci["diff_ci_high"], margin)
        assert got == want, (want, ci)
    assert V.equivalence_ranking_verdict(["holds", "holds"]) == "reproduced"
    assert V.equivalence_ranking_verdict(["holds", "tie"]) == "partly"
    assert V.equivalence_ranking_verdict(["holds", "undecided"]) == "partly"
    assert V.equivalence_ranking_verdict(["holds", "reversed"]) == "not reproduced"
    # the boundaries: a CI touching the margin is not beyond it
    assert V.pair_relation(-0.02, -0.01, 0.01) == "undecided"
    assert V.pair_relation(-0.02, -0.0100001, 0.01) == "holds"
    assert V.pair_relation(-0.01, 0.01, 0.01) == "tie"


def test_same_quantity_type_same_margin():
    """One margin per quantity type (data/margins.yaml), whatever the family (Monte Carlo or deterministic);
    relative to the mean of the two values; a time's margin in the middle of a grid cell."""
    from pdnstudy.audit.evaluators import _pair_margin

    h = 0.0025
    assert _pair_margin("Ts2_s", 1.0, 1.2, h, MARGINS)[0] == _pair_margin("recovery_s", 0.9, 1.3, h, MARGINS)[0]
    assert _pair_margin("Ts2_s", 1.0, 1.2, h, MARGINS)[0] == pytest.approx(44.5 * h / 2)   # 55 -> 55.625 ms
    assert _pair_margin("ISE_deg2s", 100.0, 100.0, 0.0, MARGINS)[0] == pytest.approx(5.0)
    assert _pair_margin("L2_deg", 100.0, 100.0, 0.0, MARGINS)[0] == pytest.approx(5.0)
    assert _pair_margin("e2_final_deg", 0.1, 5.0, 0.0, MARGINS)[0] == pytest.approx(0.1275)
    assert _pair_margin("tau1_peak_Nm", 100.0, 100.0, 0.0, MARGINS)[0] == pytest.approx(5.0)


def test_family_rule():
    P, R, N = "partly", "reproduced", "not reproduced"
    assert V.family_verdict([("primary", R), ("bound", N), ("implied", N)]) == R   # only primaries decide
    assert V.family_verdict([("primary", R), ("primary", N)]) == P
    assert V.family_verdict([("primary", N), ("primary", N), ("twin", R)]) == N
    assert V.family_verdict([("primary", P)]) == P
    assert V.family_verdict([("primary", "not checkable"), ("primary", R)]) == R
    assert V.family_verdict([("duplicate", R), ("twin", R), ("implied", N)]) == "duplicate"
    assert V.family_verdict([("primary", R)], stand_in=True) == "not checkable: stand-in input"
    assert V.family_verdict([("bound", R)]) == "not checkable"


def test_ranking_verdict():
    stated = [("PDN", "PD"), ("PDN", "Tanh")]
    assert V.ranking_verdict(stated, {("PDN", "PD"): -1, ("PDN", "Tanh"): -1}) == "reproduced"
    assert V.ranking_verdict(stated, {("PDN", "PD"): 0, ("PDN", "Tanh"): -1}) == "partly"
    assert V.ranking_verdict(stated, {("PDN", "PD"): 1, ("PDN", "Tanh"): -1}) == "not reproduced"


def test_paired_ranking_decided_by_the_paired_differences_and_the_margin(claims, tables):
    """The order is decided by the median of the paired differences and its CI against the margin of
    the quantity type (one sample period for Ts); the marginal medians are shown but do not decide."""
    c = next(c for c in claims if c["id"] == "mc1_Ts1_ranking")   # best PDN, worst Tanh
    t = {k: v.copy() for k, v in tables.items()}
    pw = t["pairwise"]
    m = (pw["scenario"] == "single") & (pw["metric"] == "Ts1_s")
    med = {"PDN": 0.84, "PD": 0.845, "Tanh": 1.86}
    ci = {("PDN", "PD"): (-0.12, -0.06), ("PDN", "Tanh"): (-1.1, -0.9), ("PD", "Tanh"): (-0.08, 0.02)}

    def fill():
        for i in pw.index[m]:
            a, b = pw.loc[i, "a"], pw.loc[i, "b"]
            lo, hi = ci[(a, b)] if (a, b) in ci else (-ci[(b, a)][1], -ci[(b, a)][0])
            pw.loc[i, ["median_a", "median_b", "median_diff", "diff_ci_low", "diff_ci_high"]] = \
                [med[a], med[b], 0.5 * (lo + hi), lo, hi]
    fill()
    row = A.audit_claim(c, t, MARGINS)   # PD-Tanh's CI [-0.08, 0.02] straddles 0 and the margin: undecided
    assert row["verdict"] == "partly" and row["reproduced_value"] == "PDN < PD <? Tanh", row["note"]
    # the margin: 5 % of the mean of 0.845 and 1.86 (67.6 ms), in the middle of its half-sample cell (54.5)
    assert "PD-Tanh -0.03 [-0.08, 0.02], margin 0.06813: undecided" in row["note"], row["note"]
    ci[("PD", "Tanh")] = (-0.04, 0.04)   # inside +-margin: equivalent, a tie
    fill()
    row = A.audit_claim(c, t, MARGINS)
    assert row["verdict"] == "partly" and row["reproduced_value"] == "PDN < PD = Tanh" and ": tie" in row["note"]
    ci[("PD", "Tanh")] = (-0.9, -0.8)
    fill()
    row = A.audit_claim(c, t, MARGINS)
    assert row["verdict"] == "reproduced" and row["reproduced_value"] == "PDN < PD < Tanh"
    ci[("PDN", "Tanh")] = (0.1, 0.2)   # PDN significantly slower than Tanh beyond the margin: reversed
    fill()
    assert A.audit_claim(c, t, MARGINS)["verdict"] == "not reproduced"
    ci[("PDN", "Tanh")] = (0.01, 0.05)  # slower, CI excludes 0, but inside the margin: a tie, not a reversal
    fill()
    assert A.audit_claim(c, t, MARGINS)["verdict"] == "partly"


def _e2_pairs(tables, med, d, half=0.05):
    """The tables with the single set-point's e2 pairs given marginal medians ``med`` and median paired
    differences ``d`` (``{(a, b): a - b}``, either order), each with a CI of +-``half``."""
    t = {k: v.copy() for k, v in tables.items()}
    pw = t["pairwise"]
    for i in pw.index[(pw["scenario"] == "single") & (pw["metric"] == "e2_final_deg")]:
        a, b = pw.loc[i, "a"], pw.loc[i, "b"]
        x = d[(a, b)] if (a, b) in d else -d[(b, a)]
        pw.loc[i, ["median_a", "median_b", "median_diff", "diff_ci_low", "diff_ci_high"]] = \
            [med[a], med[b], x, x - half, x + half]
    return t


def test_paired_ranking_value_and_note_agree_when_marginal_medians_disagree(claims, tables):
    """mc1_e2_ranking's split: marginal medians PD 0.6406 > Tanh 0.6260, but the paired differences say
    PD < Tanh. The value text follows the deciding quantity (the paired differences), as the note does."""
    c = next(c for c in claims if c["id"] == "mc1_e2_ranking")   # best PD
    t = _e2_pairs(tables, {"PD": 0.6406, "Tanh": 0.6260, "PDN": 0.40},
                  {("PD", "Tanh"): -0.3, ("PDN", "PD"): -0.5, ("PDN", "Tanh"): -0.6})
    row = A.audit_claim(c, t, MARGINS)
    assert row["reproduced_value"] == "PDN < PD < Tanh" and row["verdict"] == "not reproduced"
    assert "PD-Tanh -0.3 [-0.35, -0.25], margin 0.03166: holds" in row["note"]
    assert "PD-PDN 0.5 [0.45, 0.55], margin 0.02601: reversed" in row["note"]
    assert "marginal medians" in row["note"]


def test_bootstrap_error_matches_the_spread_of_ci_endpoints_over_seeds():
    """The analytic Monte Carlo error of a CI endpoint against the measured spread of the endpoint over
    40 bootstrap seeds (median of a normal sample): about two standard deviations, conservative."""
    from pdnstudy.stats import bootstrap as st
    x = np.random.default_rng(11).normal(0.0, 1.0, 400)
    lows = [st.bootstrap_median_ci(x, n_resamples=2000, seed=s)["ci_low"] for s in range(40)]
    ci = st.bootstrap_median_ci(x, n_resamples=2000, seed=0)
    err = V.bootstrap_error((ci["ci_low"], ci["ci_high"]), 2000)
    assert 1.0 < err / np.std(lows) < 4.0
    assert V.bootstrap_error((0.0, 1.0), 8000) == pytest.approx(V.bootstrap_error((0.0, 1.0), 2000) / 2)
    assert V.bootstrap_error((1.0, 1.001), 2000, grid=0.0025) == 0.0025   # a grid step at least


def test_ranking_by_medians_decides_on_the_marginal_medians_and_says_so(claims, tables):
    """mc1_e2_ranking (best PD) where the marginal medians put PD first but the paired differences put it
    behind PDN: not reproduced by the study's paired rule, reproduced under definitions.ranking: medians."""
    from pdnstudy.audit.definitions import apply_definitions

    c = next(c for c in claims if c["id"] == "mc1_e2_ranking")
    t = _e2_pairs(tables, {"PD": 0.40, "Tanh": 0.6260, "PDN": 0.6406},
                  {("PD", "Tanh"): -0.3, ("PD", "PDN"): 0.5, ("PDN", "Tanh"): -0.1})
    paired = A.audit_claim(c, t, MARGINS)
    assert paired["verdict"] == "not reproduced" and "paired bootstrap CI" in paired["note"]
    by_medians = A.audit_claim(c, apply_definitions(t, {"ranking": "medians"}), MARGINS)
    assert by_medians["verdict"] == "reproduced" and by_medians["reproduced_value"].startswith("PD <")
    assert "decided by the difference of the marginal medians" in by_medians["note"]


def test_a_grid_valued_order_is_decided_by_the_hodges_lehmann_interval(claims, tables):
    """mc1_Ts1_ranking (a time): where the pairwise table has the Hodges-Lehmann estimate and its signed-rank
    CI, they decide (the bootstrap CI of the median of the differences, collapsed on one grid step, does not);
    a metric that is not a time, or the medians definition, ignores them."""
    from pdnstudy.audit.definitions import apply_definitions

    c = next(c for c in claims if c["id"] == "mc1_Ts1_ranking")   # best PDN, worst Tanh
    t = {k: v.copy() for k, v in tables.items()}
    pw = t["pairwise"]
    m = (pw["scenario"] == "single") & (pw["metric"] == "Ts1_s")
    rank = {"PDN": 0, "PD": 1, "Tanh": 2}
    for i in pw.index[m]:
        a, b = pw.loc[i, "a"], pw.loc[i, "b"]
        d = 0.5 * (rank[a] - rank[b])
        # the median's CI says a tie at zero; the Hodges-Lehmann interval says the order, far beyond the margin
        pw.loc[i, ["median_a", "median_b", "median_diff", "diff_ci_low", "diff_ci_high"]] = [1.0, 1.0, 0.0, 0.0, 0.0]
        pw.loc[i, ["hl_diff", "hl_ci_low", "hl_ci_high"]] = [d, d - 0.01, d + 0.01]
    row = A.audit_claim(c, t, MARGINS)
    assert row["verdict"] == "reproduced" and "Hodges-Lehmann" in row["note"], row["note"]
    by_medians = A.audit_claim(c, apply_definitions(t, {"ranking": "medians"}), MARGINS)
    assert "Hodges-Lehmann" not in by_medians["note"] and by_medians["verdict"] == "partly"
    t["pairwise"].loc[m, "hl_diff"] = np.nan     # no interval (e.g. above HL_MAX_PAIRS): the bootstrap CI decides
    assert A.audit_claim(c, t, MARGINS)["verdict"] == "partly"
