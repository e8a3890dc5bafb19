"""Tests for pdnstudy.stats.analysis: the Section 4.2 statistics tables on a synthetic trial table drawn
from known distributions, checked against scipy / statsmodels / scikit-posthocs directly, with
censoring (unsettled trials at +inf), per-set-point scenarios and paired tests."""

import numpy as np
import pandas as pd
import pytest
import scikit_posthocs as sp
from scipy import stats
from statsmodels.stats.multitest import multipletests

from pdnstudy.experiments.runs import CONTROLLERS
from pdnstudy.stats import analysis as A

N_TRIALS = 25
# lower is better: PDN best, Tanh worst, by design of the synthetic table
LOC = {"PD": 1.0, "Tanh": 1.6, "PDN": 0.7}
KW = dict(seed=123, alpha=0.05, ci_level=0.95, n_resamples=200, ci_method="percentile")
FEW = ("L2_deg", "Ts2_s", "e1_final_deg")   # repeated analyses use fewer metrics (keeps the suite fast)
PAIRS = [("PD", "Tanh"), ("PD", "PDN"), ("Tanh", "PDN")]



def paired_matrix(df: pd.DataFrame, metric: str) -> np.ndarray:
    """``(n_plants, 3)`` values of ``metric``, rows paired by (set-point, trial)."""
    return A.paired_frame(df, metric).to_numpy(float)

def synthetic_trials(seed=0, n=N_TRIALS):
    """3 controllers x 2 set-points x n trials; each trial has a plant effect shared by the
    three controllers (paired design), set-point 1 is shifted up so pooled != single."""
    rng = np.random.default_rng(seed)
    rows = []
    for s in (0, 1):
        for t in range(n):
            plant = rng.normal(0, 0.3)
            for c in CONTROLLERS:
                base = LOC[c] + plant + 2.0 * s
                r = {"setpoint_index": s, "trial": t, "controller": c}
                r["Ts1_s"] = base + rng.exponential(0.2)
                r["Ts2_s"] = base + rng.gamma(2.0, 0.1)
                r["e1_final_deg"] = abs(base) * rng.lognormal(0, 0.2)
                r["e2_final_deg"] = abs(base) * rng.lognormal(0, 0.3)
                r["ISE_deg2s"] = 1000 * base + rng.normal(0, 30)
                r["ISE_over_T_deg2"] = r["ISE_deg2s"] / 3.0
                r["L2_deg"] = np.sqrt(abs(r["ISE_over_T_deg2"]))
                r["settled1"] = bool(rng.random() < 0.9)
                r["settled2"] = bool(rng.random() < 0.8)
                rows.append(r)
    df = pd.DataFrame(rows)
    # unsettled joints have no settling time (NaN), as the simulator reports them
    df.loc[~df["settled2"], "Ts2_s"] = np.nan
    df.loc[~df["settled1"], "Ts1_s"] = np.nan
    return df


@pytest.fixture(scope="module")
def trials():
    return synthetic_trials()


@pytest.fixture(scope="module")
def tables(trials):
    return A.analyze(trials, **KW)


def subset(df, scenario):
    return df if scenario == "pooled" else df[df["setpoint_index"] == {"sp1": 0, "single": 0, "sp2": 1}[scenario]]


def censored(df, metric):
    """The oracle's censoring: NaN settling times of unsettled joints become +inf."""
    x = df[metric].to_numpy(float).copy()
    if metric in ("Ts1_s", "Ts2_s"):
        x[~df["settled" + metric[2]].to_numpy(bool)] = np.inf
    return x


def groups(df, metric):
    return {c: censored(df[df["controller"] == c], metric) for c in CONTROLLERS}


def paired_oracle(df, metric):
    """(n, 3) matrix paired by (set-point, trial), built by merging."""
    wide = None
    for c in CONTROLLERS:
        d = df.loc[df["controller"] == c, ["setpoint_index", "trial"]].copy()
        d[c] = censored(df[df["controller"] == c], metric)
        wide = d if wide is None else wide.merge(d, on=["setpoint_index", "trial"])
    return wide.sort_values(["setpoint_index", "trial"])[list(CONTROLLERS)].to_numpy(float)


SCEN = ("sp1", "sp2", "single", "pooled")


def test_tables_and_columns(tables):
    assert set(tables) == {"summary", "lilliefors", "kruskal_wallis", "dunn", "paired", "pairwise", "improvement"}
    s = tables["summary"]
    assert list(s.columns[:10]) == ["scenario", "metric", "controller", "n", "median", "ci_low", "ci_high",
                                    "lilliefors_p", "kw_H", "kw_p"]
    assert s.columns[-1] == "n_censored"
    assert list(dict.fromkeys(s["scenario"])) == list(SCEN)
    assert len(s) == len(SCEN) * len(A.METRICS) * 3
    assert len(tables["kruskal_wallis"]) == len(SCEN) * len(A.METRICS)
    assert len(tables["paired"]) == len(SCEN) * len(A.METRICS) * 4   # Friedman + 3 pairwise
    assert len(tables["pairwise"]) == len(SCEN) * len(A.METRICS) * 6  # ordered pairs


def test_single_is_an_alias_of_sp1(tables):
    for name, df in tables.items():
        one = df[df["scenario"] == "single"].drop(columns="scenario").reset_index(drop=True)
        sp1 = df[df["scenario"] == "sp1"].drop(columns="scenario").reset_index(drop=True)
        pd.testing.assert_frame_equal(one, sp1, check_dtype=False, obj=name)


def test_kruskal_and_censored_medians_match_scipy(trials, tables):
    kw = tables["kruskal_wallis"].set_index(["scenario", "metric"])
    summ = tables["summary"].set_index(["scenario", "metric", "controller"])
    for scenario in SCEN:
        df = subset(trials, scenario)
        for metric in A.METRICS:
            g = groups(df, metric)
            h, p = stats.kruskal(*g.values())
            assert kw.loc[(scenario, metric), "H"] == pytest.approx(h, rel=1e-12)
            assert kw.loc[(scenario, metric), "p"] == pytest.approx(p, rel=1e-9, abs=1e-300)
            for c, x in g.items():
                row = summ.loc[(scenario, metric, c)]
                assert row["median"] == pytest.approx(np.median(x), rel=1e-14)
                assert row["n"] == x.size                         # censored trials are never dropped
                assert row["n_censored"] == np.isinf(x).sum()
                assert row["ci_low"] <= row["median"] <= row["ci_high"]
    # the censoring is visible: Ts2 of the synthetic table has about 20 % unsettled trials
    assert summ.loc[("pooled", "Ts2_s", "PD"), "n_censored"] > 0
    assert summ.loc[("pooled", "L2_deg", "PD"), "n_censored"] == 0


def test_holm_over_the_metric_family_matches_statsmodels(tables):
    kw = tables["kruskal_wallis"]
    for scenario in SCEN:
        k = kw[kw["scenario"] == scenario]
        np.testing.assert_allclose(k["p_holm"], multipletests(k["p"], method="holm")[1], rtol=1e-12)
        pw = tables["paired"]
        pw = pw[(pw["scenario"] == scenario) & (pw["test"] != "friedman")]
        np.testing.assert_allclose(pw["p_holm"], multipletests(pw["p"], method="holm")[1], rtol=1e-12)


def test_dunn_matches_scikit_posthocs(trials, tables):
    d = tables["dunn"].set_index(["scenario", "metric", "a", "b"])
    df = subset(trials, "pooled")
    x = np.concatenate(list(groups(df, "Ts2_s").values()))
    lab = np.repeat(list(CONTROLLERS), [len(v) for v in groups(df, "Ts2_s").values()])
    ref = sp.posthoc_dunn(pd.DataFrame({"v": x, "g": lab}), val_col="v", group_col="g", p_adjust="holm")
    for a, b in PAIRS:
        assert d.loc[("pooled", "Ts2_s", a, b), "p_holm"] == pytest.approx(ref.loc[a, b], rel=1e-9)


def test_friedman_is_blocked_by_plant_and_equals_scipy(trials, tables):
    shuffled = trials.sample(frac=1.0, random_state=np.random.RandomState(4)).reset_index(drop=True)
    t2 = A.analyze(shuffled, metrics=FEW, **KW)
    for t in (tables, t2):
        fr = t["paired"][t["paired"]["test"] == "friedman"].set_index(["scenario", "metric"])
        for scenario in SCEN:
            for metric in FEW:
                m = paired_oracle(subset(trials, scenario), metric)
                stat, p = stats.friedmanchisquare(*m.T)
                assert fr.loc[(scenario, metric), "stat"] == pytest.approx(stat, rel=1e-12)
                assert fr.loc[(scenario, metric), "p"] == pytest.approx(p, rel=1e-9, abs=1e-300)
                assert fr.loc[(scenario, metric), "n"] == m.shape[0]   # no row dropped for censoring
    m = paired_oracle(trials, "L2_deg")
    broken = np.column_stack([m[:, 0], np.roll(m[:, 1], 7), m[:, 2]])
    fr0 = tables["paired"].query("test == 'friedman' and scenario == 'pooled' and metric == 'L2_deg'")
    assert float(fr0["stat"].iloc[0]) != pytest.approx(stats.friedmanchisquare(*broken.T)[0])


def test_pairwise_tests_match_scipy(trials, tables):
    p = tables["paired"][tables["paired"]["test"] != "friedman"].set_index(["scenario", "metric", "a", "b"])
    for metric in ("ISE_deg2s", "Ts2_s"):
        m = paired_oracle(subset(trials, "pooled"), metric)
        strata = np.sort(subset(trials, "pooled").query("controller == 'PD'")["setpoint_index"].to_numpy())
        col = dict(zip(CONTROLLERS, m.T))
        for a, b in PAIRS:
            with np.errstate(invalid="ignore"):
                d = col[a] - col[b]
            d = np.where(np.isinf(col[a]) & np.isinf(col[b]), 0.0, d)   # both censored: a tie
            row = p.loc[("pooled", metric, a, b)]
            nz = d[d != 0]
            if np.mean(d == 0) >= 0.5:
                assert row["test"] == "sign"
                k = int((nz > 0).sum())
                assert row["p"] == pytest.approx(stats.binomtest(k, nz.size).pvalue, rel=1e-12)
            else:   # pooled: stratified by set-point (van Elteren), scipy's signed-rank variance per set-point
                assert row["test"] == "wilcoxon_stratified"
                num = var = 0.0
                for k in np.unique(strata):
                    x = d[strata == k]
                    x = x[x != 0]
                    res = stats.wilcoxon(x, method="approx", correction=False)
                    t_minus_e = stats.rankdata(np.abs(x))[x > 0].sum() - x.size * (x.size + 1) / 4
                    w = 1.0 / (x.size + 1)
                    num += w * t_minus_e
                    var += w * w * (t_minus_e / res.zstatistic) ** 2
                z = num / np.sqrt(var)
                assert row["stat"] == pytest.approx(z, rel=1e-9)
                assert row["p"] == pytest.approx(2 * stats.norm.sf(abs(z)), rel=1e-9)
                assert row["p"] != pytest.approx(stats.wilcoxon(nz).pvalue, rel=1e-3)   # not the unstratified test
            assert row["median_diff"] == pytest.approx(np.median(d))
            assert row["n"] == d.size
            assert row["diff_ci_low"] <= row["median_diff"] <= row["diff_ci_high"]


def test_pairwise_hodges_lehmann_is_the_paired_differences_and_flips_with_the_pair(trials, tables):
    """hl_* of (a, b) is the Hodges-Lehmann interval of a - b over the paired plants (both censored: a tie);
    the (b, a) row is its mirror image."""
    from pdnstudy.stats.tests import hodges_lehmann

    pw = tables["pairwise"].set_index(["scenario", "metric", "a", "b"])
    # pooled over set-points there is none (the stratified bootstrap decides)
    assert tables["pairwise"].loc[tables["pairwise"]["scenario"] == "pooled", "hl_diff"].isna().all()
    for metric in ("Ts1_s", "ISE_deg2s"):
        m = paired_oracle(subset(trials, "sp1"), metric)
        col = dict(zip(CONTROLLERS, m.T))
        for a, b in PAIRS:
            with np.errstate(invalid="ignore"):
                d = np.where(np.isinf(col[a]) & np.isinf(col[b]), 0.0, col[a] - col[b])
            want = hodges_lehmann(d, KW["ci_level"])
            ab, ba = pw.loc[("sp1", metric, a, b)], pw.loc[("sp1", metric, b, a)]
            assert (ab["hl_diff"], ab["hl_ci_low"], ab["hl_ci_high"]) == pytest.approx(
                (want["hl"], want["hl_ci_low"], want["hl_ci_high"]))
            assert (ba["hl_diff"], ba["hl_ci_low"], ba["hl_ci_high"]) == pytest.approx(
                (-ab["hl_diff"], -ab["hl_ci_high"], -ab["hl_ci_low"]))
            assert ab["hl_ci_low"] <= ab["hl_diff"] <= ab["hl_ci_high"]


def test_pairwise_pct_and_direction(trials, tables):
    pw = tables["pairwise"].set_index(["scenario", "metric", "a", "b"])
    summ = tables["summary"].set_index(["scenario", "metric", "controller"])
    for scenario in ("sp1", "pooled"):
        for a, b in [("PDN", "Tanh"), ("Tanh", "PDN"), ("PD", "PDN")]:
            row = pw.loc[(scenario, "L2_deg", a, b)]
            ma, mb = summ.loc[(scenario, "L2_deg", a), "median"], summ.loc[(scenario, "L2_deg", b), "median"]
            assert row["pct"] == pytest.approx(100 * (mb - ma) / mb, rel=1e-12)
            assert row["pct_ci_low"] <= row["pct"] <= row["pct_ci_high"]
            rev = pw.loc[(scenario, "L2_deg", b, a)]
            assert rev["direction"] == -row["direction"] and rev["p"] == row["p"]
    # PDN is designed best, Tanh worst: a < b shows as direction -1
    assert pw.loc[("pooled", "L2_deg", "PDN", "Tanh"), "direction"] == -1
    assert pw.loc[("pooled", "L2_deg", "Tanh", "PD"), "direction"] == 1


def test_scenarios_use_the_right_setpoints(trials, tables):
    summ = tables["summary"].set_index(["scenario", "metric", "controller"])
    for c in CONTROLLERS:
        assert summ.loc[("sp1", "L2_deg", c), "n"] == N_TRIALS
        assert summ.loc[("sp2", "L2_deg", c), "n"] == N_TRIALS
        assert summ.loc[("pooled", "L2_deg", c), "n"] == 2 * N_TRIALS
        d = trials[trials["controller"] == c]
        assert summ.loc[("pooled", "L2_deg", c), "median"] == pytest.approx(np.median(d["L2_deg"]))
        assert summ.loc[("sp2", "L2_deg", c), "median"] == pytest.approx(
            np.median(d.loc[d["setpoint_index"] == 1, "L2_deg"]))


def test_improvement_is_the_papers_kruskal(trials, tables):
    imp = tables["improvement"].set_index(["scenario", "metric"])
    kw = tables["kruskal_wallis"].set_index(["scenario", "metric"])
    for scenario in SCEN:
        df = subset(trials, scenario)
        for metric in A.METRICS:
            med = {c: np.median(x) for c, x in groups(df, metric).items()}
            best, worst = min(med, key=med.get), max(med, key=med.get)
            row = imp.loc[(scenario, metric)]
            assert (row["best"], row["worst"]) == (best, worst)
            if np.isfinite(med[worst]):
                assert row["pct"] == pytest.approx(100 * (med[worst] - med[best]) / med[worst], rel=1e-12)
            assert row["test"] == "kruskal" and row["p"] == kw.loc[(scenario, metric), "p"]
            assert row["significant"] == bool(row["p"] < KW["alpha"])


def test_paired_matrix_pairs_by_setpoint_and_trial(trials):
    shuffled = trials.sample(frac=1.0, random_state=np.random.RandomState(9)).reset_index(drop=True)
    m1 = paired_matrix(shuffled, "Ts2_s")
    np.testing.assert_array_equal(m1, paired_oracle(trials, "Ts2_s"))
    assert np.isinf(m1).any() and not np.isnan(m1).any()
    first = trials[(trials["setpoint_index"] == 0) & (trials["trial"] == 0)].set_index("controller")["L2_deg"]
    np.testing.assert_array_equal(paired_matrix(trials, "L2_deg")[0], [first[c] for c in CONTROLLERS])


def test_paired_frames_one_pivot_for_all_metrics(trials):
    shuffled = trials.sample(frac=1.0, random_state=np.random.RandomState(10)).reset_index(drop=True)
    frames = A.paired_frames(shuffled, FEW)
    assert list(frames) == list(FEW)
    for metric, wide in frames.items():
        assert list(wide.columns) == list(CONTROLLERS)
        np.testing.assert_array_equal(wide.to_numpy(float), paired_oracle(trials, metric))
        assert wide.index.is_monotonic_increasing


def test_summary_cis_are_scipy_bootstrap_cis(trials, tables):
    s = tables["summary"]
    for si, scenario in enumerate(A.scenarios(trials)):
        if scenario in A.ALIAS:
            continue
        df = A.scenario_rows(trials, scenario)
        for mi, metric in enumerate(A.METRICS):
            if metric not in ("Ts2_s", "L2_deg"):
                continue
            for ci, c in enumerate(CONTROLLERS):
                x = censored(df[df["controller"] == c], metric)
                strata = df.loc[df["controller"] == c, "setpoint_index"].to_numpy()[~np.isnan(x)]
                x = x[~np.isnan(x)]
                seed = np.random.SeedSequence(KW["seed"], spawn_key=(A.STATS_STREAM, si, mi, ci))
                row = s[(s["scenario"] == scenario) & (s["metric"] == metric) & (s["controller"] == c)].iloc[0]
                if scenario == "pooled":   # resampled within set-points: np.median of the stratified draws
                    rng = np.random.default_rng(seed)
                    idx = np.concatenate([rng.choice(np.flatnonzero(strata == k), size=(KW["n_resamples"],
                                                                                       int((strata == k).sum())))
                                          for k in np.unique(strata)], axis=1)
                    with np.errstate(invalid="ignore"):
                        lo, hi = np.percentile(np.median(x[idx], axis=1), [2.5, 97.5])
                    assert (row["ci_low"], row["ci_high"]) == pytest.approx((lo, hi), rel=1e-12), (scenario, metric, c)
                    continue
                with np.errstate(invalid="ignore"):
                    ref = stats.bootstrap((x,), np.median, n_resamples=KW["n_resamples"], batch=KW["n_resamples"],
                                          confidence_level=KW["ci_level"], method="percentile",
                                          rng=np.random.default_rng(seed)).confidence_interval
                assert (row["ci_low"], row["ci_high"]) == (ref.low, ref.high), (scenario, metric, c)


def test_same_seed_same_cis_other_seed_other_cis(trials):
    one = A.analyze(trials, metrics=("L2_deg",), **KW)["summary"]
    again = A.analyze(trials, metrics=("L2_deg",), **KW)["summary"]
    pd.testing.assert_frame_equal(one, again)
    other = A.analyze(trials, metrics=("L2_deg",), **{**KW, "seed": 124})["summary"]
    diff = (other["ci_low"] != one["ci_low"]) | (other["ci_high"] != one["ci_high"])
    assert diff.mean() > 0.3
    np.testing.assert_array_equal(other["median"], one["median"])


def test_robustness_table_per_setpoint(trials):
    K = 11
    rng = np.random.default_rng(8)
    bands = {"sp0_sd_deg": rng.uniform(0, 1, (K + 1, 3, 2)), "sp1_sd_deg": rng.uniform(1, 2, (K + 1, 3, 2))}
    r = A.robustness(trials, bands, horizon_s=3.0).set_index(["scenario", "controller"])
    assert len(r) == len(SCEN) * 3
    for scenario, sps in [("sp1", [0]), ("sp2", [1]), ("single", [0]), ("pooled", [0, 1])]:
        df = subset(trials, scenario)
        for ci, c in enumerate(CONTROLLERS):
            d = df[df["controller"] == c]
            row = r.loc[(scenario, c)]
            assert row["n_trials"] == len(d)
            assert row["fraction_settled"] == pytest.approx(np.mean(d["settled1"] & d["settled2"]))
            assert row["n_censored_Ts2"] == (~d["settled2"]).sum()
            sd = np.mean([bands[f"sp{s}_sd_deg"][:, ci, :].mean(axis=0) for s in sps], axis=0)
            assert row["q1_band_sd_mean_deg"] == pytest.approx(sd[0])


def test_a_controller_that_never_settles_is_censored_not_dropped(trials):
    df = trials.copy()
    df.loc[df["controller"] == "Tanh", "settled2"] = False
    df.loc[df["controller"] == "Tanh", "Ts2_s"] = np.nan
    t = A.analyze(df, metrics=("Ts2_s",), **KW)
    s = t["summary"].set_index(["scenario", "controller"])
    assert s.loc[("sp1", "Tanh"), "n"] == N_TRIALS and s.loc[("sp1", "Tanh"), "n_censored"] == N_TRIALS
    assert np.isinf(s.loc[("sp1", "Tanh"), "median"])          # half or more censored: the median is +inf
    pw = t["pairwise"].set_index(["scenario", "a", "b"])
    # Tanh is slowest in every plant where the other settled: significantly worse than PDN
    assert pw.loc[("sp1", "Tanh", "PDN"), "direction"] == 1 and pw.loc[("sp1", "Tanh", "PDN"), "p"] < 1e-3


def test_the_pooled_kruskal_wallis_stratified_and_normalised(trials, tables):
    """Beside the paper's test on the concatenated set-points, the stratified one (scipy per set-point, H
    summed on the summed df) and the one on per-set-point normalised values; a one-set-point scenario's
    three are the same test; ``definitions.pooled`` makes the audit read them, Holm's adjustment after."""
    from pdnstudy.audit.definitions import apply_definitions
    kw = tables["kruskal_wallis"].set_index(["scenario", "metric"])
    for metric in A.METRICS:
        g = {c: (x, trials.loc[trials["controller"] == c, "setpoint_index"].to_numpy())
             for c, x in groups(trials, metric).items()}
        hs = [stats.kruskal(*[x[s == k] for x, s in g.values()]).statistic for k in (0, 1)]
        row = kw.loc[("pooled", metric)]
        assert row["H_stratified"] == pytest.approx(sum(hs), rel=1e-12) and row["df_stratified"] == 4
        assert row["p_stratified"] == pytest.approx(stats.chi2.sf(sum(hs), 4), rel=1e-9, abs=1e-300)
        every = np.concatenate([x for x, _ in g.values()])
        strata = np.concatenate([s for _, s in g.values()])
        scale = {k: np.median(np.abs(every[(strata == k) & np.isfinite(every)])) for k in (0, 1)}
        h = stats.kruskal(*[x / np.vectorize(scale.get)(s) for x, s in g.values()]).statistic
        assert row["H_normalised"] == pytest.approx(h, rel=1e-12)
        for sp_ in ("sp1", "sp2"):
            one = kw.loc[(sp_, metric)]
            assert one["H_stratified"] == pytest.approx(one["H"], rel=1e-12)
            assert one["H_normalised"] == pytest.approx(one["H"], rel=1e-12)
    # the set-points' shift (+2.0) makes the concatenated test differ from the stratified one
    assert not np.allclose(kw.loc["pooled", "H"], kw.loc["pooled", "H_stratified"])
    read = apply_definitions(tables, {"pooled": "stratified"})["kruskal_wallis"]
    pooled = read[read["scenario"] == "pooled"].set_index("metric")
    np.testing.assert_array_equal(pooled["p"], kw.loc["pooled"].loc[pooled.index, "p_stratified"])
    np.testing.assert_allclose(pooled["p_holm"], multipletests(pooled["p"], method="holm")[1], rtol=1e-12)


def test_percent_of_the_better_controllers_median(tables):
    pw = tables["pairwise"]
    np.testing.assert_allclose(pw["pct_of_a"], 100 * (pw["median_b"] - pw["median_a"]) / pw["median_a"], rtol=1e-12)
    finite = pw["pct_of_a"].notna()
    assert (pw.loc[finite, "pct_of_a_ci_low"] <= pw.loc[finite, "pct_of_a_ci_high"]).all()
    # a better by x % of b's median is better by more than x % of its own (smaller) median
    better = finite & (pw["median_a"] < pw["median_b"]) & (pw["median_a"] > 0)
    assert better.any() and (pw.loc[better, "pct_of_a"] > pw.loc[better, "pct"]).all()
    from pdnstudy.audit.definitions import apply_definitions
    read = apply_definitions(tables, {"percent_of": "better"})["pairwise"]
    for col in ("pct", "pct_ci_low", "pct_ci_high"):
        pd.testing.assert_series_equal(read[col], pw[col.replace("pct", "pct_of_a")], check_names=False)
