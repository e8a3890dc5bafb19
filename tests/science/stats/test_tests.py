"""Tests for pdnstudy.stats.tests against independent reference values."""

import warnings

import numpy as np
import pytest
import scikit_posthocs as sp
from scipy import stats as st

from pdnstudy.stats import tests as S

# R datasets::PlantGrowth, weight by group.
CTRL = [4.17, 5.58, 5.18, 6.11, 4.50, 4.61, 5.17, 4.53, 5.33, 5.14]
TRT1 = [4.81, 4.17, 4.41, 3.59, 5.87, 3.83, 6.03, 4.89, 4.32, 4.69]
TRT2 = [6.31, 5.12, 5.54, 5.50, 5.37, 5.29, 4.92, 6.15, 5.80, 5.26]
PLANT = {"ctrl": CTRL, "trt1": TRT1, "trt2": TRT2}


# --------------------------------------------------------------- Lilliefors
def test_lilliefors_matches_statsmodels_r_checked_case():
    # statsmodels/stats/tests/test_lilliefors.py::test_normal_table
    # (np.random.seed(3975); stats.norm.rvs(size=500)); R nortest::lillie.test
    # D = 0.025957, p = 0.64175. A local RandomState reproduces the stream.
    x = st.norm.rvs(size=500, random_state=np.random.RandomState(3975))
    res = S.lilliefors_normality(x)
    assert res["stat"] == pytest.approx(0.025957, abs=5e-6)
    assert res["p"] == pytest.approx(0.64175, abs=1e-3)
    assert res["p_text"] == f"{res['p']:.4g}"
    assert res["p_text"].startswith("0.64")


def test_lilliefors_clipping_text():
    x = np.random.default_rng(1).exponential(size=500)
    res = S.lilliefors_normality(x)
    assert res["p"] <= 0.001 + 1e-12
    assert res["p_text"] == "<= 0.001"
    # Perfect normal quantiles: p clipped at the upper table bound.
    q = st.norm.ppf((np.arange(10.0) + 0.5) / 10)
    res = S.lilliefors_normality(q)
    assert res["p"] == pytest.approx(0.99)
    assert res["p_text"] == ">= 0.99"


def test_lilliefors_degenerate_inputs_and_nan_dropping():
    for x, text in [(np.ones(10), "n/a (constant)"), ([1.0, 2.0, 3.0], "n/a (n<4)"),
                    ([1.0, np.nan, 2.0, np.nan, 3.0], "n/a (n<4)")]:
        res = S.lilliefors_normality(x)
        assert np.isnan(res["stat"]) and np.isnan(res["p"])
        assert res["p_text"] == text
    x = st.norm.rvs(size=500, random_state=np.random.RandomState(3975))
    with_nan = np.concatenate([x[:100], [np.nan, np.nan], x[100:]])
    assert S.lilliefors_normality(with_nan) == S.lilliefors_normality(x)


# ------------------------------------------------------------ Kruskal-Wallis
def test_kruskal_wallis_plantgrowth_matches_r():
    res = S.kruskal_wallis([CTRL, TRT1, TRT2])
    assert res["H"] == pytest.approx(7.988228749443715, rel=1e-10)
    assert res["p"] == pytest.approx(0.018423755731471966, rel=1e-10)
    assert res["df"] == 2 and res["n"] == 30
    assert res["epsilon2"] == pytest.approx(0.2754562, abs=1e-7)
    assert res["epsilon2"] == pytest.approx(res["H"] / 29)


def test_kruskal_wallis_nan_and_constant():
    res = S.kruskal_wallis([CTRL + [np.nan], TRT1, [np.nan] + TRT2])
    assert res["H"] == pytest.approx(7.988228749443715, rel=1e-10)
    assert res["n"] == 30
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = S.kruskal_wallis([[2.0, 2.0, 2.0], [2.0, 2.0], [2.0, np.nan]])
    assert np.isnan(res["H"]) and np.isnan(res["p"])


# -------------------------------------------------------------------- Dunn
def test_dunn_plantgrowth_matches_fsa_and_scikit_posthocs():
    df = S.dunn_holm(PLANT)
    assert list(df.columns) == ["a", "b", "z", "p_unadj", "p_holm"]
    assert list(zip(df["a"], df["b"])) == [("ctrl", "trt1"), ("ctrl", "trt2"),
                                           ("trt1", "trt2")]
    # R: FSA::dunnTest(weight ~ group, data = PlantGrowth, method = "holm")
    np.testing.assert_allclose(df["z"], [1.117725, -1.689290, -2.807015], atol=1e-6)
    np.testing.assert_allclose(df["p_holm"], [0.26368, 0.18233, 0.01500], atol=1e-5)
    np.testing.assert_allclose(df["p_unadj"], 2 * st.norm.sf(np.abs(df["z"])))
    oracle = sp.posthoc_dunn([CTRL, TRT1, TRT2], p_adjust="holm")
    expected = [oracle.iloc[0, 1], oracle.iloc[0, 2], oracle.iloc[1, 2]]
    np.testing.assert_allclose(df["p_holm"], expected, rtol=1e-10)


def test_dunn_ties_match_scikit_posthocs():
    rng = np.random.default_rng(7)
    g = {k: rng.integers(0, 6, size=n).astype(float)
         for k, n in [("PD", 15), ("Tanh", 12), ("PDN", 18)]}
    df = S.dunn_holm(g)
    oracle = sp.posthoc_dunn(list(g.values()), p_adjust="holm")
    expected = [oracle.iloc[0, 1], oracle.iloc[0, 2], oracle.iloc[1, 2]]
    np.testing.assert_allclose(df["p_holm"], expected, rtol=1e-10)
    raw = sp.posthoc_dunn(list(g.values()))
    np.testing.assert_allclose(df["p_unadj"], [raw.iloc[0, 1], raw.iloc[0, 2],
                                               raw.iloc[1, 2]], rtol=1e-10)








# ------------------------------------------------------------ Cliff's delta
def _cliff_brute(x, y):
    gt = lt = 0
    for xi in x:
        for yj in y:
            gt += xi > yj
            lt += xi < yj
    return (gt - lt) / (len(x) * len(y))


def test_cliffs_delta_against_brute_force_with_ties():
    rng = np.random.default_rng(11)
    for _ in range(20):
        x = rng.integers(0, 8, size=rng.integers(1, 30)).astype(float)
        y = rng.integers(0, 8, size=rng.integers(1, 30)).astype(float)
        assert S.cliffs_delta(x, y) == pytest.approx(_cliff_brute(x, y), abs=1e-15)
    x, y = rng.normal(size=40), rng.normal(0.5, size=25)
    assert S.cliffs_delta(x, y) == pytest.approx(_cliff_brute(x, y), abs=1e-15)
    assert S.cliffs_delta(y, x) == pytest.approx(-S.cliffs_delta(x, y))


def test_cliffs_delta_extremes_and_large_n():
    assert S.cliffs_delta([5, 6, 7], [1, 2]) == 1.0
    assert S.cliffs_delta([1, 2], [5, 6, 7]) == -1.0
    assert S.cliffs_delta([3, 3, 3], [3, 3]) == 0.0
    assert S.cliffs_delta([1, 2, 3], [1, 2, 3]) == 0.0
    assert S.cliffs_delta([1, 2, np.nan], [0, np.nan]) == 1.0
    rng = np.random.default_rng(0)
    x, y = rng.normal(size=20000), rng.normal(size=20000)
    d = S.cliffs_delta(x, y)
    # Cliff's delta = 2 * AUC - 1, AUC from Mann-Whitney U.
    u = st.mannwhitneyu(x, y).statistic
    assert d == pytest.approx(2 * u / (20000 * 20000) - 1, abs=1e-12)


# ----------------------------------------------------------------- Friedman
def test_friedman_hand_computed():
    # All rows rank the columns identically: R = (4, 8, 12),
    # chi2 = 12/(n k (k+1)) * sum R^2 - 3 n (k+1) = 12/48*224 - 48 = 8 = n(k-1).
    m = np.array([[1.0, 2, 3], [10, 20, 30], [0.1, 0.5, 0.9], [-3, -2, -1]])
    res = S.friedman_paired(m)
    assert res["stat"] == pytest.approx(8.0)
    assert res["df"] == 2 and res["n"] == 4
    assert res["p"] == pytest.approx(np.exp(-8.0 / 2))  # chi2(2) sf = exp(-x/2)
    # Mixed rankings (1,2,3), (1,3,2), (2,1,3), (1,2,3): R = (5, 8, 11),
    # chi2 = 12/48 * 210 - 48 = 4.5; plus a NaN row that must be dropped.
    m = np.array([[1.0, 2, 3], [1, 3, 2], [2, 1, 3], [1, 2, 3], [np.nan, 1, 2]])
    res = S.friedman_paired(m)
    assert res["n"] == 4
    assert res["stat"] == pytest.approx(4.5)
    assert res["p"] == pytest.approx(np.exp(-2.25))


# ----------------------------------------------------------------- Wilcoxon
def test_wilcoxon_holm_hand_computed():
    # Differences (exact null: 2^5 = 32 equally likely sign patterns):
    #   A-B = [1,2,3,4,5]     W = 0  -> p = 2*1/32 = 0.0625
    #   A-C = [3,-1,7,11,15]  W = 1  -> p = 2*2/32 = 0.125
    #   B-C = [2,-3,4,7,10]   W = 2  -> p = 2*3/32 = 0.1875
    # Holm: 3*0.0625 = 0.1875; 2*0.125 = 0.25; max(0.25, 1*0.1875) = 0.25.
    a = [10.0, 20, 30, 40, 50]
    b = [9.0, 18, 27, 36, 45]
    c = [7.0, 21, 23, 29, 35]
    # A trial with NaNs in every pair must be dropped pairwise.
    cols = {"A": a + [np.nan], "B": b + [np.nan], "C": c + [np.nan]}
    df = S.wilcoxon_holm(cols)
    assert list(df.columns) == ["a", "b", "W", "p_unadj", "p_holm", "median_diff"]
    assert list(zip(df["a"], df["b"])) == [("A", "B"), ("A", "C"), ("B", "C")]
    np.testing.assert_allclose(df["W"], [0, 1, 2])
    np.testing.assert_allclose(df["p_unadj"], [0.0625, 0.125, 0.1875])
    np.testing.assert_allclose(df["p_holm"], [0.1875, 0.25, 0.25])
    np.testing.assert_allclose(df["median_diff"], [3, 7, 4])


def test_wilcoxon_zero_differences_and_length_check():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        df = S.wilcoxon_holm({"X": [1.0, 2, 3], "Y": [1.0, 2, 3]})
    assert np.isnan(df.loc[0, "W"])
    assert df.loc[0, "p_unadj"] == 1.0 and df.loc[0, "p_holm"] == 1.0
    with pytest.raises(ValueError):
        S.wilcoxon_holm({"X": [1.0, 2], "Y": [1.0, 2, 3]})


# --------------------------------------------------------------- reporting
def test_improvement_over_worst():
    res = S.improvement_over_worst({"PD": 1.0, "Tanh": 2.0, "PDN": 0.5})
    assert res == {"best": "PDN", "worst": "Tanh", "pct": pytest.approx(75.0)}
    res = S.improvement_over_worst({"PD": 0.0, "Tanh": 0.0, "PDN": 0.0})
    assert np.isnan(res["pct"])


def test_significance_text():
    assert S.significance_text(0.01, 0.05) == "p < 0.05"
    assert S.significance_text(0.0681, 0.05) == "p = 0.068"
    assert S.significance_text(0.05, 0.05) == "p = 0.050"
    assert S.significance_text(0.004, 0.01) == "p < 0.01"
    assert S.significance_text(float("nan"), 0.05) == "p = n/a"


def test_holm_matches_statsmodels_multipletests():
    """Our Holm step-down equals statsmodels' (the oracle), NaNs kept out of the family."""
    from statsmodels.stats.multitest import multipletests

    from pdnstudy.stats.tests import _holm

    rng = np.random.default_rng(7)
    for m in (1, 2, 3, 7, 20):
        p = rng.uniform(0, 0.2, m)
        p[rng.integers(0, m)] = p[0]  # a tie
        np.testing.assert_allclose(_holm(p), multipletests(p, method="holm")[1], rtol=0, atol=1e-15)
    with_nan = np.array([0.01, np.nan, 0.04, 0.03])
    out = _holm(with_nan)
    assert np.isnan(out[1])
    np.testing.assert_allclose(out[[0, 2, 3]], multipletests(with_nan[[0, 2, 3]], method="holm")[1])


# ------------------------------------------------------- censoring and paired comparisons
def test_censor_puts_unsettled_trials_last():
    x = S.censor([0.8, np.nan, 1.2, 0.9], [True, False, True, True])
    assert np.isinf(x[1]) and x[1] > 0 and list(x[[0, 2, 3]]) == [0.8, 1.2, 0.9]
    assert list(st.rankdata(x)) == [1, 4, 3, 2]          # ranked last
    assert np.median(x) == pytest.approx(1.05)            # fewer than half censored: finite median
    assert np.isinf(np.median(S.censor([1.0, 2.0, 3.0, 4.0], [True, False, False, True])))


def test_paired_differences_ties_two_censored_values():
    d = S.paired_differences([1.0, np.inf, np.inf, 2.0, np.nan], [2.0, 1.0, np.inf, np.inf, 1.0])
    assert list(d) == [-1.0, np.inf, 0.0, -np.inf]


def test_paired_test_hand_computed_sign_test():
    # d = [-1, 0, 2, 0]: half are ties -> sign test on the two non-zero differences
    r = S.paired_test([1.0, 2.0, 3.0, np.inf], [2.0, 2.0, 1.0, np.inf])
    assert r["test"] == "sign" and r["zero_fraction"] == 0.5 and r["stat"] == 1.0
    assert r["p"] == pytest.approx(1.0) and r["direction"] == 0 and r["median_diff"] == 0.0
    # 9 of 10 non-zero differences positive among 20 with 10 ties: binomial p = 22/1024
    a = np.r_[np.ones(10), np.full(9, 2.0), 0.0]
    b = np.r_[np.ones(10), np.ones(9), 1.0]
    r = S.paired_test(a, b)
    assert r["test"] == "sign" and r["p"] == pytest.approx(22 / 1024) and r["direction"] == 1


def test_paired_test_wilcoxon_matches_scipy_with_censored_values():
    rng = np.random.default_rng(5)
    a = rng.normal(1.0, 0.3, 60)
    b = a + rng.normal(0.1, 0.2, 60)
    b[:5] = np.inf                                   # b never settles in 5 plants: b is worse there
    r = S.paired_test(a, b)
    res = st.wilcoxon(a - b)
    assert r["test"] == "wilcoxon" and r["stat"] == pytest.approx(res.statistic)
    assert r["p"] == pytest.approx(res.pvalue, rel=1e-12) and r["direction"] == -1
    assert r["n"] == 60 and r["median_diff"] == pytest.approx(np.median(a - b))




















def test_stratified_kruskal_wallis_sums_scipys_per_stratum():
    rng = np.random.default_rng(21)
    strata = [np.repeat([0, 1, 2], [10, 12, 8]), np.repeat([0, 1, 2], [9, 12, 8]), np.repeat([0, 1, 2], [10, 11, 8])]
    groups = [rng.normal(loc, 1.0, s.size) + 3.0 * s for loc, s in zip((0.0, 0.4, 1.0), strata)]
    groups[1][3] = np.inf                                    # a censored value ranks last
    got = S.stratified_kruskal_wallis(groups, strata)
    hs = [st.kruskal(*[g[s == k] for g, s in zip(groups, strata)]).statistic for k in (0, 1, 2)]
    assert got["H"] == pytest.approx(sum(hs), rel=1e-12)
    assert got["df"] == 6 and got["n_strata"] == 3 and got["n"] == sum(s.size for s in strata)
    assert got["p"] == pytest.approx(st.chi2.sf(sum(hs), 6), rel=1e-12)
    # one stratum: the ordinary test; a constant stratum adds nothing
    one = S.stratified_kruskal_wallis(groups, [np.zeros(g.size) for g in groups])
    assert one["H"] == pytest.approx(st.kruskal(*groups).statistic, rel=1e-12) and one["df"] == 2
    flat = [np.where(s == 2, 1.0, g) for g, s in zip(groups, strata)]
    assert S.stratified_kruskal_wallis(flat, strata)["df"] == 4
    # the strata's shift dominates the concatenated test, not the stratified one
    concat = S.kruskal_wallis(groups)["p"]
    assert got["p"] < concat


def test_normalised_by_stratum_divides_by_each_strata_median_abs():
    strata = [np.array([0, 0, 1, 1]), np.array([0, 1, 1])]
    groups = [np.array([1.0, -3.0, 10.0, np.inf]), np.array([2.0, 30.0, np.nan])]
    got = S.normalised_by_stratum(groups, strata)
    # stratum 0: |1|, |-3|, |2| -> median 2; stratum 1: finite 10, 30 -> median 20
    np.testing.assert_array_equal(got[0], [0.5, -1.5, 0.5, np.inf])
    np.testing.assert_array_equal(got[1], [1.0, 1.5, np.nan])
    # one stratum, positive scale: ranks unchanged, so the same Kruskal-Wallis H
    g = [np.array([1.0, 2.0, 5.0]), np.array([3.0, 4.0, 0.5])]
    z = [np.zeros(3), np.zeros(3)]
    assert S.kruskal_wallis(S.normalised_by_stratum(g, z))["H"] == S.kruskal_wallis(g)["H"]








def test_stratified_signed_rank_one_stratum_is_scipys_and_weights_strata():
    rng = np.random.default_rng(5)
    d = np.round(rng.normal(0.1, 1.0, 150), 1)   # ties and zeros
    res = S.stratified_signed_rank(d, np.zeros(d.size))
    ref = st.wilcoxon(d, method="approx", correction=False)
    assert res["p"] == pytest.approx(ref.pvalue, rel=1e-12)
    # a stratum of 20 strongly positive differences beside 400 balanced ones: van Elteren weighs each
    # stratum alike per plant, so the small stratum moves the stratified test more than the pooled one
    big = rng.normal(0.0, 1.0, 400)
    small = rng.normal(2.0, 1.0, 20)
    dd, ss = np.r_[big, small], np.r_[np.zeros(400), np.ones(20)]
    strat = S.stratified_signed_rank(dd, ss)
    assert strat["direction"] == 1 and strat["p"] != pytest.approx(st.wilcoxon(dd).pvalue, rel=1e-2)
    assert S.paired_test(dd, np.zeros(dd.size), strata=ss)["test"] == "wilcoxon_stratified"
    assert S.paired_test(dd, np.zeros(dd.size))["test"] == "wilcoxon"


def test_hodges_lehmann_against_its_definition_and_scipys_signed_rank_test():
    """The estimate is the median of the Walsh averages; the interval's ends are where scipy's signed-rank
    test of d - theta (normal approximation) crosses alpha: just outside rejects, just inside does not."""
    import itertools

    from scipy.stats import wilcoxon

    from pdnstudy.stats.tests import hodges_lehmann

    rng = np.random.default_rng(3)
    d = rng.normal(0.2, 1.0, 40)
    r = hodges_lehmann(d, 0.95)
    walsh = sorted((x + y) / 2 for x, y in itertools.combinations_with_replacement(d, 2))
    assert r["hl"] == pytest.approx(np.median(walsh))
    lo, hi = r["hl_ci_low"], r["hl_ci_high"]
    p = lambda theta: wilcoxon(d - theta, method="approx", correction=False).pvalue  # noqa: E731
    eps = 1e-9
    assert p(lo - eps) < 0.05 <= p(lo + eps) + 0.01 and p(hi + eps) < 0.05 <= p(hi - eps) + 0.01
    # n = 10: the exact table's critical value 8 at 95 %: the 9th and the 47th of 55 Walsh averages
    ten = np.arange(1.0, 11.0)
    w10 = sorted((x + y) / 2 for x, y in itertools.combinations_with_replacement(ten, 2))
    got = hodges_lehmann(ten)
    assert (got["hl_ci_low"], got["hl_ci_high"]) == (w10[8], w10[46])


def test_hodges_lehmann_covers_and_does_not_collapse_on_a_grid():
    from pdnstudy.stats.tests import HL_MAX_PAIRS, hodges_lehmann

    rng = np.random.default_rng(4)
    hits = [(r := hodges_lehmann(rng.normal(0.3, 1.0, 30)))["hl_ci_low"] <= 0.3 <= r["hl_ci_high"] for _ in range(300)]
    assert 0.92 <= np.mean(hits) <= 0.98
    # 44 % of the plants differ by exactly one 5 ms step: the median's interval is that step alone
    d = np.r_[np.full(88, 0.005), rng.choice([-0.0025, 0.0, 0.0025, 0.0075, 0.01], 112)]
    r = hodges_lehmann(d)
    assert r["hl_ci_low"] < r["hl_ci_high"]
    assert np.isnan(hodges_lehmann(np.ones(HL_MAX_PAIRS + 1))["hl"]) and np.isnan(hodges_lehmann([1.0])["hl"])
    assert hodges_lehmann([1.0, np.inf, 2.0, 3.0, np.nan])["hl"] == pytest.approx(2.75)   # censored sorts last
