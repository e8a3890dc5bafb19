"""Tests for pdnstudy.analysis: the Section 4.2 statistics tables on a synthetic trial
table drawn from known distributions, checked against scipy / numpy directly."""

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from pdnstudy import analysis as A
from pdnstudy.experiments import CONTROLLERS

N_TRIALS = 25
# lower is better: PDN best, Tanh worst, by design of the synthetic table
LOC = {"PD": 1.0, "Tanh": 1.6, "PDN": 0.7}
KW = dict(seed=123, alpha=0.05, ci_level=0.95, n_resamples=200, ci_method="percentile")
FEW = ("L2_deg", "Ts2_s", "e1_final_deg")   # repeated analyses use fewer metrics (keeps the suite fast)


def synthetic_trials(seed=0, n=N_TRIALS):
    """3 controllers x 2 set-points x n trials; each trial has a plant effect shared by the
    three controllers (paired design), set-point 1 is shifted up so pooled != single."""
    rng = np.random.default_rng(seed)
    rows = []
    for sp in (0, 1):
        for t in range(n):
            plant = rng.normal(0, 0.3)
            for c in CONTROLLERS:
                base = LOC[c] + plant + 2.0 * sp
                r = {"setpoint_index": sp, "trial": t, "controller": c}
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
    return df


@pytest.fixture(scope="module")
def trials():
    return synthetic_trials()


@pytest.fixture(scope="module")
def tables(trials):
    return A.analyze(trials, test="kruskal", **KW)


def subset(df, scenario):
    return df[df["setpoint_index"] == 0] if scenario == "single" else df


def groups(df, metric):
    return {c: df.loc[df["controller"] == c, metric].to_numpy(float) for c in CONTROLLERS}


def fin(x):
    return x[np.isfinite(x)]


def paired_oracle(df, metric):
    """(n, 3) matrix paired by (set-point, trial), built by merging, complete rows only."""
    wide = None
    for c in CONTROLLERS:
        d = df.loc[df["controller"] == c, ["setpoint_index", "trial", metric]].rename(columns={metric: c})
        wide = d if wide is None else wide.merge(d, on=["setpoint_index", "trial"])
    m = wide.sort_values(["setpoint_index", "trial"])[list(CONTROLLERS)].to_numpy(float)
    return m[~np.isnan(m).any(axis=1)]


def test_tables_and_columns(tables):
    assert set(tables) == {"summary", "lilliefors", "kruskal_wallis", "dunn", "paired", "improvement"}
    s = tables["summary"]
    for col in ["scenario", "metric", "controller", "n", "median", "ci_low", "ci_high", "lilliefors_p",
                "kw_H", "kw_p"]:
        assert col in s.columns
    assert len(s) == 2 * len(A.METRICS) * 3
    assert set(s["scenario"]) == {"single", "pooled"} and set(s["metric"]) == set(A.METRICS)
    assert len(tables["kruskal_wallis"]) == 2 * len(A.METRICS)
    assert len(tables["dunn"]) == 2 * len(A.METRICS) * 3
    assert len(tables["paired"]) == 2 * len(A.METRICS) * 4   # Friedman + 3 Wilcoxon
    imp = tables["improvement"]
    for col in ["scenario", "metric", "best", "worst", "best_median", "worst_median", "pct", "test", "p",
                "significant"]:
        assert col in imp.columns


def test_kruskal_and_medians_match_scipy(trials, tables):
    kw = tables["kruskal_wallis"].set_index(["scenario", "metric"])
    summ = tables["summary"].set_index(["scenario", "metric", "controller"])
    for scenario in A.SCENARIOS:
        df = subset(trials, scenario)
        for metric in A.METRICS:
            g = groups(df, metric)
            h, p = stats.kruskal(*[fin(x) for x in g.values()])
            assert kw.loc[(scenario, metric), "H"] == pytest.approx(h, rel=1e-12)
            assert kw.loc[(scenario, metric), "p"] == pytest.approx(p, rel=1e-9, abs=1e-300)
            for c, x in g.items():
                row = summ.loc[(scenario, metric, c)]
                assert row["median"] == pytest.approx(np.median(fin(x)), rel=1e-14)
                assert row["n"] == np.isfinite(x).sum()
                assert row["kw_H"] == pytest.approx(h, rel=1e-12)
                assert row["ci_low"] <= row["median"] <= row["ci_high"]


def test_scenarios_use_the_right_setpoints(trials, tables):
    summ = tables["summary"].set_index(["scenario", "metric", "controller"])
    for c in CONTROLLERS:
        assert summ.loc[("single", "L2_deg", c), "n"] == N_TRIALS
        assert summ.loc[("pooled", "L2_deg", c), "n"] == 2 * N_TRIALS
        only1 = trials[(trials["setpoint_index"] == 1) & (trials["controller"] == c)]["L2_deg"]
        both = trials[trials["controller"] == c]["L2_deg"]
        assert summ.loc[("pooled", "L2_deg", c), "median"] == pytest.approx(np.median(both))
        assert summ.loc[("single", "L2_deg", c), "median"] != pytest.approx(np.median(both))
        assert summ.loc[("single", "L2_deg", c), "median"] != pytest.approx(np.median(only1))


def test_improvement_hand_computed(trials, tables):
    imp = tables["improvement"].set_index(["scenario", "metric"])
    kw = tables["kruskal_wallis"].set_index(["scenario", "metric"])
    for scenario in A.SCENARIOS:
        df = subset(trials, scenario)
        for metric in A.METRICS:
            med = {c: np.median(fin(x)) for c, x in groups(df, metric).items()}
            best, worst = min(med, key=med.get), max(med, key=med.get)
            row = imp.loc[(scenario, metric)]
            assert (row["best"], row["worst"]) == (best, worst)
            assert row["best_median"] == pytest.approx(med[best])
            assert row["worst_median"] == pytest.approx(med[worst])
            assert row["pct"] == pytest.approx(100 * (med[worst] - med[best]) / med[worst], rel=1e-12)
            assert row["test"] == "kruskal"
            assert row["p"] == kw.loc[(scenario, metric), "p"]
            assert row["significant"] == bool(row["p"] < KW["alpha"])
    # the synthetic design: PDN best and Tanh worst on L2, clearly significant
    row = imp.loc[("single", "L2_deg")]
    assert (row["best"], row["worst"], bool(row["significant"])) == ("PDN", "Tanh", True)


def test_paired_matrix_pairs_by_setpoint_and_trial(trials):
    shuffled = trials.sample(frac=1.0, random_state=np.random.RandomState(9)).reset_index(drop=True)
    assert not shuffled["trial"].equals(trials["trial"])
    m0 = A.paired_matrix(trials, "L2_deg")
    m1 = A.paired_matrix(shuffled, "L2_deg")
    assert m0.shape == (2 * N_TRIALS, 3)
    np.testing.assert_array_equal(m0, m1)
    oracle = paired_oracle(trials, "L2_deg")
    np.testing.assert_array_equal(m1, oracle)
    # the controller order of the columns is CONTROLLERS
    first = trials[(trials["setpoint_index"] == 0) & (trials["trial"] == 0)].set_index("controller")["L2_deg"]
    np.testing.assert_array_equal(m1[0], [first[c] for c in CONTROLLERS])


def test_friedman_unchanged_by_shuffling_and_equals_scipy(trials, tables):
    shuffled = trials.sample(frac=1.0, random_state=np.random.RandomState(4)).reset_index(drop=True)
    t2 = A.analyze(shuffled, test="kruskal", metrics=FEW, **KW)
    for t in (tables, t2):
        fr = t["paired"][t["paired"]["test"] == "friedman"].set_index(["scenario", "metric"])
        for scenario in A.SCENARIOS:
            df = subset(trials, scenario)
            for metric in FEW:
                m = paired_oracle(df, metric)
                stat, p = stats.friedmanchisquare(*m.T)
                assert fr.loc[(scenario, metric), "stat"] == pytest.approx(stat, rel=1e-12)
                assert fr.loc[(scenario, metric), "p"] == pytest.approx(p, rel=1e-9, abs=1e-300)
                assert fr.loc[(scenario, metric), "n"] == m.shape[0]
    # Friedman on a wrongly paired matrix differs (the test is sensitive to the pairing)
    m = paired_oracle(trials, "L2_deg")
    broken = np.column_stack([m[:, 0], np.roll(m[:, 1], 7), m[:, 2]])
    fr0 = tables["paired"].query("test == 'friedman' and scenario == 'pooled' and metric == 'L2_deg'")
    assert float(fr0["stat"].iloc[0]) != pytest.approx(stats.friedmanchisquare(*broken.T)[0])


def test_wilcoxon_rows_match_scipy(trials, tables):
    w = tables["paired"][tables["paired"]["test"] == "wilcoxon"].set_index(["scenario", "metric", "a", "b"])
    m = paired_oracle(subset(trials, "single"), "ISE_deg2s")
    col = dict(zip(CONTROLLERS, m.T))
    for a, b in [("PD", "Tanh"), ("PD", "PDN"), ("Tanh", "PDN")]:
        res = stats.wilcoxon(col[a] - col[b])
        row = w.loc[("single", "ISE_deg2s", a, b)]
        assert row["stat"] == pytest.approx(res.statistic)
        assert row["p"] == pytest.approx(res.pvalue, rel=1e-9)


def test_same_seed_same_cis_other_seed_other_cis(trials):
    one = A.analyze(trials, test="kruskal", metrics=("L2_deg",), **KW)["summary"]
    again = A.analyze(trials, test="kruskal", metrics=("L2_deg",), **KW)["summary"]
    pd.testing.assert_frame_equal(one, again)
    other = A.analyze(trials, test="kruskal", metrics=("L2_deg",), **{**KW, "seed": 124})["summary"]
    diff = (other["ci_low"] != one["ci_low"]) | (other["ci_high"] != one["ci_high"])
    assert diff.mean() > 0.3
    np.testing.assert_array_equal(other["median"], one["median"])


def test_friedman_option_sets_improvement_p(trials, tables):
    t = A.analyze(trials, test="friedman", metrics=FEW, **KW)
    imp = t["improvement"].set_index(["scenario", "metric"])
    fr = t["paired"][t["paired"]["test"] == "friedman"].set_index(["scenario", "metric"])
    kw = tables["kruskal_wallis"].set_index(["scenario", "metric"])
    for scenario in A.SCENARIOS:
        for metric in FEW:
            p = imp.loc[(scenario, metric), "p"]
            assert imp.loc[(scenario, metric), "test"] == "friedman"
            assert p == fr.loc[(scenario, metric), "p"]
            m = paired_oracle(subset(trials, scenario), metric)
            assert p == pytest.approx(stats.friedmanchisquare(*m.T)[1], rel=1e-9, abs=1e-300)
            assert imp.loc[(scenario, metric), "significant"] == bool(p < KW["alpha"])
    # on Ts2_s (with NaNs) Kruskal and Friedman p differ, so the option is visible
    assert imp.loc[("single", "Ts2_s"), "p"] != kw.loc[("single", "Ts2_s"), "p"]


def test_robustness_table(trials):
    K = 11
    rng = np.random.default_rng(8)
    bands = {"sp0_sd_deg": rng.uniform(0, 1, (K + 1, 3, 2)), "sp1_sd_deg": rng.uniform(1, 2, (K + 1, 3, 2))}
    r = A.robustness(trials, bands, horizon_s=3.0).set_index(["scenario", "controller"])
    assert len(r) == 6
    for scenario in A.SCENARIOS:
        df = subset(trials, scenario)
        sps = [0] if scenario == "single" else [0, 1]
        for ci, c in enumerate(CONTROLLERS):
            d = df[df["controller"] == c]
            row = r.loc[(scenario, c)]
            assert row["n_trials"] == len(d)
            assert row["fraction_settled"] == pytest.approx(np.mean(d["settled1"] & d["settled2"]))
            assert row["max_e_final_deg"] == pytest.approx(max(d["e1_final_deg"].max(), d["e2_final_deg"].max()))
            sd = np.mean([bands[f"sp{s}_sd_deg"][:, ci, :].mean(axis=0) for s in sps], axis=0)
            assert row["q1_band_sd_mean_deg"] == pytest.approx(sd[0])
            assert row["q2_band_sd_mean_deg"] == pytest.approx(sd[1])
            assert row["horizon_s"] == 3.0


def test_wilcoxon_n_is_number_of_complete_pairs(trials):
    t = A.analyze(trials, test="kruskal", metrics=("Ts2_s",), **KW)
    w = t["paired"][t["paired"]["test"] == "wilcoxon"].set_index(["scenario", "a", "b"])
    m = paired_oracle(subset(trials, "single"), "Ts2_s")          # complete rows only
    raw = A.paired_matrix(subset(trials, "single"), "Ts2_s")
    col = dict(zip(CONTROLLERS, raw.T))
    for a, b in [("PD", "Tanh"), ("PD", "PDN"), ("Tanh", "PDN")]:
        ok = np.isfinite(col[a]) & np.isfinite(col[b])
        assert ok.sum() < raw.shape[0]                              # the NaNs matter here
        assert w.loc[("single", a, b), "p"] == pytest.approx(stats.wilcoxon(col[a][ok] - col[b][ok]).pvalue)
        assert w.loc[("single", a, b), "n"] == ok.sum()
    assert m.shape[0] < raw.shape[0]


@pytest.mark.filterwarnings("ignore:One or more sample arguments is too small")
def test_analyze_survives_a_controller_that_never_settles(trials):
    df = trials.copy()
    df.loc[df["controller"] == "Tanh", "Ts2_s"] = np.nan
    t = A.analyze(df, test="kruskal", metrics=("Ts2_s",), **KW)
    s = t["summary"].set_index(["scenario", "controller"])
    assert s.loc[("single", "Tanh"), "n"] == 0
    assert np.isnan(s.loc[("single", "Tanh"), "median"])
    pd_ts = df[(df["setpoint_index"] == 0) & (df["controller"] == "PD")]["Ts2_s"].to_numpy()
    assert s.loc[("single", "PD"), "median"] == pytest.approx(np.median(fin(pd_ts)))
