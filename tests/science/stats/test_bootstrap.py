"""pdnstudy.stats.bootstrap: the percentile (and BCa) CIs of medians against scipy.stats.bootstrap, the
resampling kernels against numpy's medians, the paired and stratified bootstraps against their definitions."""

import warnings

import numpy as np
import pytest
from scipy import stats as st

from pdnstudy.stats import bootstrap as S


# --------------------------------------------------------------- bootstrap
def test_bootstrap_percentile_ci_equals_percentiles_of_distribution():
    x = np.random.default_rng(3).lognormal(size=200)
    res = S.bootstrap_median_ci(x, seed=123, return_distribution=True)
    assert res["method"] == "percentile"
    assert res["median"] == np.median(x)
    dist = res["distribution"]
    assert dist.shape == (2000,)
    lo, hi = np.percentile(dist, [2.5, 97.5])
    assert res["ci_low"] == pytest.approx(lo, rel=1e-12)
    assert res["ci_high"] == pytest.approx(hi, rel=1e-12)
    assert res["ci_low"] <= res["median"] <= res["ci_high"]
    res90 = S.bootstrap_median_ci(x, seed=123, level=0.90, return_distribution=True)
    np.testing.assert_allclose([res90["ci_low"], res90["ci_high"]],
                               np.percentile(res90["distribution"], [5, 95]),
                               rtol=1e-12)


def test_bootstrap_seed_reproducibility():
    x = np.random.default_rng(4).normal(size=150)
    a = S.bootstrap_median_ci(x, seed=1)
    b = S.bootstrap_median_ci(x, seed=1)
    c = S.bootstrap_median_ci(x, seed=2)
    assert "distribution" not in a
    assert (a["ci_low"], a["ci_high"]) == (b["ci_low"], b["ci_high"])
    assert (a["ci_low"], a["ci_high"]) != (c["ci_low"], c["ci_high"])
    ss = np.random.SeedSequence(99)
    d = S.bootstrap_median_ci(x, seed=ss)
    e = S.bootstrap_median_ci(x, seed=np.random.SeedSequence(99))
    assert (d["ci_low"], d["ci_high"]) == (e["ci_low"], e["ci_high"])


def test_bootstrap_constant_and_bca():
    res = S.bootstrap_median_ci(np.full(30, 2.5), seed=0)
    assert res == {"median": 2.5, "ci_low": 2.5, "ci_high": 2.5,
                   "method": "degenerate (constant)"}
    x = np.random.default_rng(5).normal(size=100)
    res = S.bootstrap_median_ci(x, seed=0, method="BCa", n_resamples=500)
    assert res["method"] == "BCa"
    assert np.isfinite(res["ci_low"]) and res["ci_low"] < res["ci_high"]
    # Nearly constant sample: BCa acceleration is undefined -> percentile.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = S.bootstrap_median_ci([1.0] * 18 + [2.0] * 3, seed=0, method="BCa",
                                    n_resamples=500)
    assert res["method"] == "percentile (BCa degenerate)"
    assert np.isfinite(res["ci_low"]) and np.isfinite(res["ci_high"])
    with pytest.raises(ValueError):
        S.bootstrap_median_ci(x, seed=0, method="basic")


def test_paired_bootstrap_resamples_plants_within_strata():
    # difference +1 in stratum 0 and -1 in stratum 1: resampling within strata keeps half of each,
    # so every bootstrap median of the differences is 0 (an unstratified bootstrap would vary)
    n = 40
    a = np.r_[np.full(n, 2.0), np.full(n, 1.0)]
    b = np.r_[np.full(n, 1.0), np.full(n, 2.0)]
    strata = np.r_[np.zeros(n), np.ones(n)]
    out = S.paired_bootstrap({"a": a, "b": b}, strata, [("a", "b")], n_resamples=300, level=0.95, seed=1)
    assert out[("a", "b")]["diff_ci_low"] == 0.0 and out[("a", "b")]["diff_ci_high"] == 0.0
    # a constant 10 % improvement: the percentage CI is degenerate at 10
    x = np.random.default_rng(2).uniform(1, 2, 50)
    out = S.paired_bootstrap({"a": 0.9 * x, "b": x}, np.zeros(50), [("a", "b"), ("b", "a")], n_resamples=300,
                             level=0.95, seed=3)
    assert out[("a", "b")]["pct_ci_low"] == pytest.approx(10.0)
    assert out[("a", "b")]["pct_ci_high"] == pytest.approx(10.0)
    assert out[("b", "a")]["pct_ci_high"] == pytest.approx(-100 / 9)
    lo, hi = out[("a", "b")]["diff_ci_low"], out[("a", "b")]["diff_ci_high"]
    assert lo <= -0.1 * np.median(x) <= hi and lo < hi


# ------------------------------------------ the vectorized bootstrap against scipy / numpy as oracles
def _identical(a, b):
    """Same values, same NaNs, same signs of zero (what a CSV of them shows)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and np.array_equal(a, b, equal_nan=True) and \
        np.array_equal(np.signbit(a[~np.isnan(a)]), np.signbit(b[~np.isnan(b)]))


def _samples():
    rng = np.random.default_rng(11)
    ties = np.round(rng.normal(size=41), 1)                          # odd n, many ties, -0.0 and +0.0
    censored = np.r_[rng.lognormal(size=60), np.full(7, np.inf)]     # settling times censored at +inf
    grid = np.round(rng.uniform(0.5, 1.5, 200) / 0.0025) * 0.0025    # on the sample grid: ties
    return {"odd_ties": ties, "even_censored": censored, "grid_200": grid,
            "negative_zeros": -np.abs(np.round(rng.normal(size=30), 0)), "small": np.array([3.0, 1.0, 2.0])}


@pytest.mark.parametrize("name", list(_samples()))
def test_bootstrap_medians_draw_what_scipy_draws(name):
    a = _samples()[name]
    for seed, n_resamples, batch in ((0, 500, 500), (1, 500, 7), (np.random.SeedSequence(5), 333, 100)):
        ours = S._bootstrap_medians(a, n_resamples, batch, np.random.default_rng(seed))
        with np.errstate(invalid="ignore"):
            ref = st.bootstrap((a,), np.median, n_resamples=n_resamples, batch=batch, method="percentile",
                               rng=np.random.default_rng(seed)).bootstrap_distribution
        assert _identical(ours, ref), (name, n_resamples, batch)


@pytest.mark.parametrize("method", ["percentile", "BCa"])
def test_bootstrap_median_ci_equals_scipy_bootstrap(method):
    for name, a in _samples().items():
        if name == "small":
            continue
        for seed in (3, 4):
            res = S.bootstrap_median_ci(a, seed=seed, n_resamples=400, method=method, return_distribution=True)
            with warnings.catch_warnings(), np.errstate(invalid="ignore"):
                warnings.simplefilter("ignore")
                ref = st.bootstrap((a,), np.median, n_resamples=400, batch=400, method=method,
                                   rng=np.random.default_rng(seed))
            assert _identical(res["distribution"], ref.bootstrap_distribution)
            if res["method"] == method:  # else scipy's BCa was degenerate and percentile was used
                assert _identical([res["ci_low"], res["ci_high"]],
                                  [ref.confidence_interval.low, ref.confidence_interval.high]), (name, seed)
            else:
                assert method == "BCa" and res["method"] == "percentile (BCa degenerate)"
                assert res["ci_low"] == np.percentile(ref.bootstrap_distribution, 2.5)


def test_bootstrap_median_ci_bca_degenerate_case_equals_scipy_percentile():
    x = [1.0] * 18 + [2.0] * 3
    res = S.bootstrap_median_ci(x, seed=0, method="BCa", n_resamples=500)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ref = st.bootstrap((np.asarray(x),), np.median, n_resamples=500, batch=500, method="percentile",
                           rng=np.random.default_rng(0)).confidence_interval
    assert res["method"] == "percentile (BCa degenerate)"
    assert (res["ci_low"], res["ci_high"]) == (ref.low, ref.high)


def test_resampled_medians_are_numpys_medians(monkeypatch):
    monkeypatch.setattr(S, "COUNT_CHUNK_VALUES", 1000)  # several chunks of resamples
    rng = np.random.default_rng(12)
    for trial in range(60):
        n = int(rng.integers(1, 90))
        v = rng.normal(size=n)
        kind = trial % 6
        if kind == 1:
            v = np.round(v, 1)                                            # ties, mixed signed zeros
        elif kind == 2:
            v[rng.random(n) < 0.2] = np.inf
        elif kind == 3:
            v[rng.random(n) < 0.1] = np.nan
        elif kind == 4:
            v[rng.random(n) < 0.3], v[rng.random(n) < 0.3] = -np.inf, np.inf
        elif kind == 5:
            v = -np.abs(np.round(v))                                      # -0.0 only
        idx = rng.integers(0, n, (int(rng.integers(1, 120)), n))
        with np.errstate(invalid="ignore"):
            got = S._resampled_medians([v, v[::-1]], idx)
            assert _identical(got[0], np.median(v[idx], axis=1)), trial
            assert _identical(got[1], np.median(v[::-1][idx], axis=1)), trial


def _paired_bootstrap_reference(columns, strata, pairs, *, n_resamples, level, seed):
    """paired_bootstrap by its definition, one resample at a time: each resample draws, stratum by
    stratum, as many plants as the stratum has (rng.choice, all resamples of a stratum in one call);
    the statistics are np.median of the resampled columns and of their differences."""
    strata = np.asarray(strata)
    rng = np.random.default_rng(seed)
    draws = [rng.choice(np.flatnonzero(strata == s), size=(n_resamples, int((strata == s).sum())))
             for s in np.unique(strata)]
    per = {p: {"d": [], "pct": [], "pct_a": []} for p in pairs}
    for r in range(n_resamples):
        rows = np.concatenate([d[r] for d in draws])
        res = {k: np.asarray(v, dtype=float)[rows] for k, v in columns.items()}
        m = {k: np.median(v) for k, v in res.items()}
        for a, b in pairs:
            tie = np.isinf(res[a]) & np.isinf(res[b]) & (np.sign(res[a]) == np.sign(res[b]))
            with np.errstate(invalid="ignore"):
                per[(a, b)]["d"].append(np.median(np.where(tie, 0.0, res[a] - res[b])))
                finite = np.isfinite(m[a]) and np.isfinite(m[b])
                with np.errstate(divide="ignore"):
                    per[(a, b)]["pct"].append(np.float64(100.0) * (m[b] - m[a]) / m[b] if finite else np.nan)
                    pa = np.float64(100.0) * (m[b] - m[a]) / m[a] if finite else np.nan
                    per[(a, b)]["pct_a"].append(pa if np.isfinite(pa) else np.nan)
    lo, hi = 50 * (1 - level), 50 * (1 + level)

    def ci(v):
        v = np.asarray(v, dtype=float)
        return [float(np.nanpercentile(v, q)) if (~np.isnan(v)).any() else np.nan for q in (lo, hi)]
    names = ("diff_ci_low", "diff_ci_high", "pct_ci_low", "pct_ci_high", "pct_of_a_ci_low", "pct_of_a_ci_high")
    return {p: dict(zip(names, ci(v["d"]) + ci(v["pct"]) + ci(v["pct_a"]))) for p, v in per.items()}


def test_paired_bootstrap_equals_its_definition():
    rng = np.random.default_rng(13)
    n = 45
    strata = np.repeat([0, 1, 2], [15, 15, 15])
    base = np.round(rng.uniform(0.5, 1.5, n) / 0.0025) * 0.0025
    cases = {
        "grid": {"A": base, "B": base + np.round(rng.normal(0, 0.1, n), 2), "C": 1.1 * base},
        "censored": {"A": np.where(rng.random(n) < 0.2, np.inf, base), "B": np.where(rng.random(n) < 0.3, np.inf, base),
                     "C": base[::-1].copy()},
        "nan": {"A": np.where(rng.random(n) < 0.1, np.nan, base), "B": base, "C": base + 0.01},
        "signed_zeros": {"A": np.round(rng.normal(size=n), 0), "B": -np.round(rng.normal(size=n), 0),
                         "C": np.zeros(n)},
    }
    pairs = [("A", "B"), ("A", "C"), ("B", "C"), ("B", "A"), ("C", "A"), ("C", "B")]
    for name, cols in cases.items():
        for seed, level in ((1, 0.95), (2, 0.9)):
            kw = dict(n_resamples=301, level=level, seed=seed)
            got = S.paired_bootstrap(cols, strata, pairs, **kw)
            ref = _paired_bootstrap_reference(cols, strata, pairs, **kw)
            assert got.keys() == ref.keys()
            for p in pairs:
                assert _identical(list(got[p].values()), list(ref[p].values())), (name, p)


def test_percentiles_equal_nanpercentile():
    rng = np.random.default_rng(14)
    for v in (rng.normal(size=2000), np.round(rng.normal(size=301), 1), np.r_[rng.normal(size=50), np.nan],
              np.full(4, np.nan), np.r_[np.inf, rng.normal(size=9)]):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            ref = [np.nanpercentile(v, p) if (~np.isnan(v)).any() else np.nan for p in (2.5, 97.5)]
            assert _identical(S._percentiles(v, (2.5, 97.5)), ref)


@pytest.mark.parametrize("m", [2 ** 15 - 1, 2 ** 15])
def test_resampled_medians_counts_fit_their_dtype(m):
    # every draw of a resample on one entry: a count (and its block's sum) of m, at int16's edge
    rng = np.random.default_rng(15)
    v = rng.normal(size=m)
    idx = np.vstack([np.zeros(m, dtype=np.int64), np.full(m, m - 1), rng.integers(0, m, m)])
    assert S._draw_counts(idx, m).max() == m
    assert _identical(S._resampled_medians([v], idx)[0], np.median(v[idx], axis=1))


# ----------------------------------------------------------------- stratified pooling
def test_stratified_ci_differs_from_unstratified_when_strata_do_not_overlap():
    """Two set-points whose values do not overlap (the pooled ISE case): the unstratified bootstrap
    redraws the mixture and moves the median across the gap; the stratified one keeps 100 + 100 and
    its CI stays at the gap's edges. With overlapping strata the two agree closely."""
    rng = np.random.default_rng(3)
    x = np.r_[rng.normal(0.0, 1.0, 100), rng.normal(10.0, 1.0, 100)]
    g = np.r_[np.zeros(100), np.ones(100)]
    strat = S.stratified_bootstrap_median_ci(x, g, n_resamples=2000, seed=1)
    plain = S.bootstrap_median_ci(x, n_resamples=2000, seed=1)
    assert strat["median"] == plain["median"]
    assert strat["method"] == "percentile (stratified)"
    gap = (np.sort(x)[99], np.sort(x)[100])   # the largest of stratum 0, the smallest of stratum 1
    assert gap[0] - 1e-12 <= strat["ci_low"] and strat["ci_high"] <= gap[1] + 1e-12
    assert plain["ci_high"] - plain["ci_low"] > 3 * (strat["ci_high"] - strat["ci_low"])
    y = rng.normal(0.0, 1.0, 200)
    a = S.stratified_bootstrap_median_ci(y, g, n_resamples=4000, seed=2)
    b = S.bootstrap_median_ci(y, n_resamples=4000, seed=2)
    assert abs((a["ci_high"] - a["ci_low"]) - (b["ci_high"] - b["ci_low"])) < 0.35 * (b["ci_high"] - b["ci_low"])
