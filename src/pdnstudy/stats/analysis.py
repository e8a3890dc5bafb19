"""The Monte Carlo statistics of Section 4.2, as tables (docs/verdict_rules.md explains their use).

Scenarios: ``sp1`` … ``spN``, one per Monte Carlo set-point; ``single``, an alias of ``sp1`` (the
paper's set-point, (−40°, 120°) by default: the same rows under the name the output contract uses);
``pooled``, all set-points together, as the paper pools them.

The three controllers of a trial share one perturbed plant (common random numbers), so the primary
statistics are paired by plant: Friedman across the controllers blocked by plant, pairwise
Wilcoxon signed-rank (sign test where ties dominate) with Holm over the scenario's family of
metrics and pairs, and paired bootstrap CIs (resampling plants within set-point) of the median
difference and of the paper's "x % better than" percentage. For ``pooled`` every block is one plant
at one set-point, so these are stratified by set-point: the pooled signed-rank test is stratified
(``tests.stratified_signed_rank``, van Elteren's weights) and the pooled medians' CIs resample within
set-points (``bootstrap.stratified_bootstrap_median_ci``, percentile whatever ``ci_method``); the paper's
naive pooled Kruskal–Wallis / Dunn (independent samples) is kept beside them as the paper's test.

Settling times of trials that never settle are right-censored at the horizon (``+inf``, ranked
last), never dropped; ``n_censored`` counts them.
"""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd

from pdnstudy.dynamics.controllers import CONTROLLERS
from pdnstudy.dynamics.metric_bank import BANK_METRICS
from pdnstudy.stats import bootstrap as bs
from pdnstudy.stats import tests as st

METRICS = ("Ts1_s", "Ts2_s", "e1_final_deg", "e2_final_deg", "ISE_deg2s", "ISE_over_T_deg2", "L2_deg")
#: Metrics censored at the horizon when the joint never settles, and the column saying whether it did.
CENSORED = {"Ts1_s": "settled1", "Ts2_s": "settled2"}
ALIAS = {"single": "sp1"}  # the contract's name for the paper's set-point
STATS_STREAM = 2  # spawn-key entry reserved for the bootstrap
PAIRS = tuple(itertools.combinations(CONTROLLERS, 2))


def scenarios(trials: pd.DataFrame) -> tuple[str, ...]:
    """``sp1`` … ``spN`` for the set-points present, then ``single`` and ``pooled``."""
    n_sp = int(trials["setpoint_index"].max()) + 1
    return (*[f"sp{i + 1}" for i in range(n_sp)], "single", "pooled")


SCENARIOS = ("sp1", "single", "pooled")  # always present (a run with one set-point has only these)


def scenario_rows(trials: pd.DataFrame, scenario: str) -> pd.DataFrame:
    scenario = ALIAS.get(scenario, scenario)
    if scenario == "pooled":
        return trials
    return trials[trials["setpoint_index"] == int(scenario[2:]) - 1]


def metric_values(df: pd.DataFrame, metric: str) -> np.ndarray:
    """The metric's values, censored at the horizon (``+inf``) where the joint did not settle."""
    x = df[metric].to_numpy(float)
    if metric in CENSORED and CENSORED[metric] in df.columns:
        return st.censor(x, df[CENSORED[metric]].astype(bool).to_numpy())
    return x


def paired_frame(df: pd.DataFrame, metric: str) -> pd.DataFrame:
    """One row per plant (set-point, trial), one column per controller (censored values)."""
    return paired_frames(df, (metric,))[metric]


def paired_frames(df: pd.DataFrame, metrics) -> dict[str, pd.DataFrame]:
    """:func:`paired_frame` of each metric in ``metrics``, from one pivot of them all."""
    d = df[["setpoint_index", "trial", "controller"]].copy()
    for metric in metrics:
        d[metric] = metric_values(df, metric)
    wide = d.pivot(index=["setpoint_index", "trial"], columns="controller", values=list(metrics))
    return {metric: wide[metric][list(CONTROLLERS)].sort_index() for metric in metrics}


def _scenario_tables(df, scenario, si, metrics, *, seed, ci_level, n_resamples, ci_method, family=None):
    rows = {k: [] for k in ("summary", "lilliefors", "kruskal_wallis", "dunn", "paired", "pairwise",
                            "improvement")}
    by_controller = {c: df[df["controller"] == c] for c in CONTROLLERS}
    wides = paired_frames(df, metrics)
    for mi, metric in enumerate(metrics):
        key = {"scenario": scenario, "metric": metric}
        groups = {c: metric_values(by_controller[c], metric) for c in CONTROLLERS}
        kw = st.kruskal_wallis(list(groups.values()))
        strata_g = [by_controller[c]["setpoint_index"].to_numpy() for c in CONTROLLERS]
        skw = st.stratified_kruskal_wallis(list(groups.values()), strata_g)
        nkw = st.kruskal_wallis(st.normalised_by_stratum(list(groups.values()), strata_g))
        rows["kruskal_wallis"].append({**key, **kw, **{f"{k}_stratified": skw[k] for k in ("H", "df", "p")},
                                       **{f"{k}_normalised": nkw[k] for k in ("H", "df", "p")}})
        medians, cens = {}, {}
        for ci, (c, x) in enumerate(groups.items()):
            strata = by_controller[c]["setpoint_index"].to_numpy()[~np.isnan(x)]
            x = x[~np.isnan(x)]
            lil = st.lilliefors_normality(x[np.isfinite(x)])
            ss = np.random.SeedSequence(seed, spawn_key=(STATS_STREAM, si, mi, ci))
            if not x.size:
                boot = {"median": np.nan, "ci_low": np.nan, "ci_high": np.nan, "method": "n/a (no values)"}
            elif np.unique(strata).size > 1:  # pooled: resample within set-points (stratified bootstrap)
                boot = bs.stratified_bootstrap_median_ci(x, strata, level=ci_level, n_resamples=n_resamples, seed=ss)
            else:
                boot = bs.bootstrap_median_ci(x, level=ci_level, n_resamples=n_resamples, method=ci_method, seed=ss)
            medians[c], cens[c] = boot["median"], int(np.isinf(x).sum())
            rows["lilliefors"].append({**key, "controller": c, "n": int(np.isfinite(x).sum()), **lil})
            rows["summary"].append({**key, "controller": c, "n": int(x.size), "median": boot["median"],
                                    "ci_low": boot["ci_low"], "ci_high": boot["ci_high"],
                                    "lilliefors_p": lil["p"], "kw_H": kw["H"], "kw_p": kw["p"],
                                    "ci_method": boot["method"], "n_resamples": n_resamples,
                                    "n_censored": cens[c]})
        dunn = st.dunn_holm(groups)
        dunn["cliffs_delta"] = [st.cliffs_delta(groups[a], groups[b]) for a, b in zip(dunn["a"], dunn["b"])]
        dunn_rows = dunn.to_dict("records")
        rows["dunn"] += [{**key, **r} for r in dunn_rows]
        wide = wides[metric]
        mat = wide.to_numpy(float)
        fr = st.friedman_paired(mat)
        rows["paired"].append({**key, "test": "friedman", "a": "", "b": "", "stat": fr["stat"], "df": fr["df"],
                               "p": fr["p"], "p_holm": np.nan, "n": fr["n"]})
        cols = dict(zip(CONTROLLERS, mat.T))
        strata_p = wide.index.get_level_values("setpoint_index").to_numpy()
        boot = bs.paired_bootstrap(cols, strata_p,
                                   PAIRS + tuple((b, a) for a, b in PAIRS), n_resamples=n_resamples,
                                   level=ci_level,
                                   seed=np.random.SeedSequence(seed, spawn_key=(STATS_STREAM, si, mi, 99)))
        dunn_p = {frozenset((r["a"], r["b"])): r["p_holm"] for r in dunn_rows}
        for a, b in PAIRS:
            t = st.paired_test(cols[a], cols[b], strata=strata_p)
            # one set-point only: pooled over set-points, the Walsh averages mix set-points whose differences
            # differ by orders of magnitude, and their median estimates no set-point's difference (the
            # stratified bootstrap of the median decides there)
            hl = st.hodges_lehmann(st.paired_differences(cols[a], cols[b]), ci_level) \
                if np.unique(strata_p).size == 1 else {"hl": np.nan, "hl_ci_low": np.nan, "hl_ci_high": np.nan}
            rows["paired"].append({**key, "test": t["test"], "a": a, "b": b, "stat": t["stat"], "df": np.nan,
                                   "p": t["p"], "p_holm": np.nan, "n": t["n"], "median_diff": t["median_diff"],
                                   "diff_ci_low": boot[(a, b)]["diff_ci_low"],
                                   "diff_ci_high": boot[(a, b)]["diff_ci_high"],
                                   "zero_fraction": t["zero_fraction"], "direction": t["direction"]})
            for x, y, sign in ((a, b, 1), (b, a, -1)):
                with np.errstate(invalid="ignore", divide="ignore"):
                    # numpy floats: a zero median (e.g. e2 of a reading that settles exactly) gives NaN, not an error
                    pct = 100.0 * (np.float64(medians[y]) - medians[x]) / np.float64(medians[y])
                    pct_a = 100.0 * (np.float64(medians[y]) - medians[x]) / np.float64(medians[x])
                rows["pairwise"].append({
                    **key, "a": x, "b": y, "median_a": medians[x], "median_b": medians[y],
                    "pct": pct if np.isfinite(pct) else np.nan,
                    "pct_ci_low": boot[(x, y)]["pct_ci_low"], "pct_ci_high": boot[(x, y)]["pct_ci_high"],
                    "pct_of_a": pct_a if np.isfinite(pct_a) else np.nan,
                    "pct_of_a_ci_low": boot[(x, y)]["pct_of_a_ci_low"],
                    "pct_of_a_ci_high": boot[(x, y)]["pct_of_a_ci_high"],
                    "median_diff": sign * t["median_diff"] if t["n"] else np.nan,
                    "diff_ci_low": boot[(x, y)]["diff_ci_low"], "diff_ci_high": boot[(x, y)]["diff_ci_high"],
                    # Hodges-Lehmann of x - y and its signed-rank CI: what decides a grid-valued metric's order
                    "hl_diff": sign * hl["hl"],
                    "hl_ci_low": hl["hl_ci_low"] if sign > 0 else -hl["hl_ci_high"],
                    "hl_ci_high": hl["hl_ci_high"] if sign > 0 else -hl["hl_ci_low"],
                    "test": t["test"], "p": t["p"], "p_holm": np.nan, "direction": sign * t["direction"],
                    "dunn_p_holm": dunn_p[frozenset((x, y))], "n": t["n"],
                    "n_censored_a": cens[x], "n_censored_b": cens[y]})
        imp = st.improvement_over_worst(medians)
        rows["improvement"].append({**key, "best": imp["best"], "worst": imp["worst"],
                                    "best_median": medians[imp["best"]], "worst_median": medians[imp["worst"]],
                                    "pct": imp["pct"], "test": "kruskal", "p": kw["p"]})
    out = {k: pd.DataFrame(v) for k, v in rows.items()}
    holm_over_family(out, family if family is not None else metrics)
    return out


def holm_over_family(tables: dict[str, pd.DataFrame], family) -> None:
    """Holm's adjustment over one scenario's family of metrics ``family``, in place: the omnibus tests
    (``kruskal_wallis``, the Friedman rows of ``paired``) over the metrics, the paired tests over the
    metrics x pairs, and ``pairwise.p_holm`` looked up from them. Rows of metrics outside the family
    (the metric bank's other definitions, ``pdnstudy.dynamics.metric_bank``) get NaN: they are adjusted when a
    definition reading puts them in the family."""
    family = set(family)
    kw = tables["kruskal_wallis"]
    inside = kw["metric"].isin(family)
    kw["p_holm"] = np.nan
    kw.loc[inside, "p_holm"] = st.holm(kw.loc[inside, "p"].to_numpy())
    p = tables["paired"]
    fam = p["test"] == "friedman"
    inside = p["metric"].isin(family)
    p["p_holm"] = np.nan
    p.loc[fam & inside, "p_holm"] = st.holm(p.loc[fam & inside, "p"].to_numpy())
    p.loc[~fam & inside, "p_holm"] = st.holm(p.loc[~fam & inside, "p"].to_numpy())
    pw = tables["pairwise"]
    lookup = p[~fam].set_index(["metric", "a", "b"])["p_holm"]
    pw["p_holm"] = [lookup.get((m, a, b), lookup.get((m, b, a), np.nan)) for m, a, b in
                    zip(pw["metric"], pw["a"], pw["b"])]


def analyze(trials: pd.DataFrame, *, seed: int, alpha: float, ci_level: float, n_resamples: int,
            ci_method: str, metrics=None, family=METRICS) -> dict[str, pd.DataFrame]:
    """All statistics tables from the trial table (one row per controller and trial).

    ``metrics``: the metrics analysed (default :data:`METRICS` and, where the trials have them, the metric
    bank's other definitions, ``pdnstudy.dynamics.metric_bank.BANK_METRICS``, after them so each metric keeps its
    random stream); ``family``: the metrics Holm's adjustment runs over (:func:`holm_over_family`).
    ``alpha`` decides ``improvement.significant`` (the paper's Kruskal–Wallis, raw p).
    """
    if metrics is None:
        metrics = METRICS + tuple(m for m in BANK_METRICS if m in trials.columns)
    parts = []
    names = scenarios(trials)
    for si, scenario in enumerate(names):
        if scenario in ALIAS:
            continue
        with np.errstate(invalid="ignore"):  # the median of a sample with +inf (censored) values
            parts.append(_scenario_tables(scenario_rows(trials, scenario), scenario, si, metrics, seed=seed,
                                          ci_level=ci_level, n_resamples=n_resamples, ci_method=ci_method,
                                          family=family))
    tables = {k: pd.concat([p[k] for p in parts], ignore_index=True) for k in parts[0]}
    for alias, target in ALIAS.items():  # the alias rows are copies of their target's
        for k, df in tables.items():
            copy = df[df["scenario"] == target].assign(scenario=alias)
            tables[k] = pd.concat([df, copy], ignore_index=True)
    order = {s: i for i, s in enumerate(names)}
    for k, df in tables.items():
        tables[k] = df.sort_values("scenario", key=lambda s: s.map(order), kind="stable").reset_index(drop=True)
    imp = tables["improvement"]
    imp["significant"] = [bool(np.isfinite(p) and p < alpha) for p in imp["p"]]
    return tables


def robustness(trials: pd.DataFrame, bands: dict, horizon_s: float) -> pd.DataFrame:
    """Per scenario and controller: convergence and the Fig. 5 band width.

    ``bands`` maps ``"sp{i}_sd_deg"`` (0-based ``i``) to ``(K+1, 3, 2)`` across-trial sd of q̃.
    ``fraction_settled``: trials whose both joints settled within the horizon (per set-point in
    the ``sp*`` rows, so a set-point that fails to settle shows).
    """
    rows = []
    for scenario in scenarios(trials):
        df = scenario_rows(trials, scenario)
        sps = sorted(int(s) for s in df["setpoint_index"].unique())
        for ci, c in enumerate(CONTROLLERS):
            d = df[df["controller"] == c]
            sd = np.mean([bands[f"sp{s}_sd_deg"][:, ci, :].mean(axis=0) for s in sps], axis=0)
            rows.append({"scenario": scenario, "controller": c, "n_trials": len(d),
                         "fraction_settled": float((d["settled1"].astype(bool) & d["settled2"].astype(bool)).mean()),
                         "max_e_final_deg": float(d[["e1_final_deg", "e2_final_deg"]].max().max()),
                         "q1_band_sd_mean_deg": float(sd[0]), "q2_band_sd_mean_deg": float(sd[1]),
                         "horizon_s": horizon_s,
                         "n_censored_Ts1": int((~d["settled1"].astype(bool)).sum()),
                         "n_censored_Ts2": int((~d["settled2"].astype(bool)).sum())})
    return pd.DataFrame(rows)
