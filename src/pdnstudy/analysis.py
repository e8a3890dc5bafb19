"""The Monte Carlo statistics of Section 4.2, as tables.

For each scenario (``single``: the first Monte Carlo set-point, (−40°, 120°)
by default; ``pooled``: all set-points together, as the paper pools them) and
each metric: Lilliefors per controller, Kruskal–Wallis across controllers,
bootstrap CIs of the medians, Dunn–Holm with Cliff's δ, and — because the
trials are paired by plant — Friedman and Wilcoxon–Holm. ``improvement``
holds the paper's "improvement over the worst" and the verdict of the primary
test (``statistics.test``).
"""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd

from . import stats as st
from .experiments import CONTROLLERS

METRICS = ("Ts1_s", "Ts2_s", "e1_final_deg", "e2_final_deg", "ISE_deg2s", "ISE_over_T_deg2", "L2_deg")
SCENARIOS = ("single", "pooled")
STATS_STREAM = 2  # spawn-key entry reserved for the bootstrap


def scenario_rows(trials: pd.DataFrame, scenario: str) -> pd.DataFrame:
    return trials[trials["setpoint_index"] == 0] if scenario == "single" else trials


def paired_matrix(df: pd.DataFrame, metric: str) -> np.ndarray:
    """``(n_plants, 3)`` values of ``metric``, rows paired by (set-point, trial)."""
    wide = df.pivot(index=["setpoint_index", "trial"], columns="controller", values=metric)
    return wide[list(CONTROLLERS)].to_numpy(float)


def analyze(trials: pd.DataFrame, *, seed: int, alpha: float, ci_level: float, n_resamples: int,
            ci_method: str, test: str, metrics=METRICS) -> dict[str, pd.DataFrame]:
    """All statistics tables from the trial table (one row per controller and trial)."""
    rows = {k: [] for k in ("summary", "lilliefors", "kruskal_wallis", "dunn", "paired", "improvement")}
    for (si, scenario), (mi, metric) in itertools.product(enumerate(SCENARIOS), enumerate(metrics)):
        df = scenario_rows(trials, scenario)
        groups = {c: df.loc[df["controller"] == c, metric].to_numpy(float) for c in CONTROLLERS}
        key = {"scenario": scenario, "metric": metric}
        kw = st.kruskal_wallis(list(groups.values()))
        rows["kruskal_wallis"].append({**key, **kw})
        medians = {}
        for ci, (c, x) in enumerate(groups.items()):
            lil = st.lilliefors_normality(x)
            finite = x[np.isfinite(x)]
            boot = st.bootstrap_median_ci(
                finite, level=ci_level, n_resamples=n_resamples, method=ci_method,
                seed=np.random.SeedSequence(seed, spawn_key=(STATS_STREAM, si, mi, ci))) if finite.size else \
                {"median": np.nan, "ci_low": np.nan, "ci_high": np.nan, "method": "n/a (no finite values)"}
            medians[c] = boot["median"]
            n = int(np.isfinite(x).sum())
            rows["lilliefors"].append({**key, "controller": c, "n": n, **lil})
            rows["summary"].append({**key, "controller": c, "n": n, "median": boot["median"],
                                    "ci_low": boot["ci_low"], "ci_high": boot["ci_high"],
                                    "ci_method": boot["method"], "lilliefors_p": lil["p"],
                                    "kw_H": kw["H"], "kw_p": kw["p"]})
        dunn = st.dunn_holm(groups)
        dunn["cliffs_delta"] = [st.cliffs_delta(groups[a], groups[b]) for a, b in zip(dunn["a"], dunn["b"])]
        rows["dunn"] += [{**key, **r} for r in dunn.to_dict("records")]
        mat = paired_matrix(df, metric)
        fr = st.friedman_paired(mat)
        rows["paired"].append({**key, "test": "friedman", "a": "", "b": "", "stat": fr["stat"], "df": fr["df"],
                               "n": fr["n"], "p": fr["p"], "p_holm": np.nan})
        wil = st.wilcoxon_holm({c: mat[:, i] for i, c in enumerate(CONTROLLERS)})
        complete = {c: np.isfinite(mat[:, i]) for i, c in enumerate(CONTROLLERS)}
        rows["paired"] += [{**key, "test": "wilcoxon", "a": r["a"], "b": r["b"], "stat": r["W"], "df": np.nan,
                            "n": int((complete[r["a"]] & complete[r["b"]]).sum()), "p": r["p_unadj"],
                            "p_holm": r["p_holm"]} for r in wil.to_dict("records")]
        imp = st.improvement_over_worst(medians)
        p = kw["p"] if test == "kruskal" else fr["p"]
        rows["improvement"].append({**key, "best": imp["best"], "worst": imp["worst"],
                                    "best_median": medians[imp["best"]], "worst_median": medians[imp["worst"]],
                                    "pct": imp["pct"], "test": test, "p": p,
                                    "significant": bool(np.isfinite(p) and p < alpha)})
    return {k: pd.DataFrame(v) for k, v in rows.items()}


def robustness(trials: pd.DataFrame, bands: dict, horizon_s: float) -> pd.DataFrame:
    """Per scenario and controller: convergence and the Fig. 5 band width.

    ``bands`` maps ``"sp{i}_sd_deg"`` to ``(K+1, 3, 2)`` across-trial sd of q̃.
    ``fraction_settled``: trials whose both joints settled within the horizon.
    """
    n_sp = int(trials["setpoint_index"].max()) + 1
    rows = []
    for scenario in SCENARIOS:
        df = scenario_rows(trials, scenario)
        sps = [0] if scenario == "single" else list(range(n_sp))
        for ci, c in enumerate(CONTROLLERS):
            d = df[df["controller"] == c]
            sd = np.mean([bands[f"sp{s}_sd_deg"][:, ci, :].mean(axis=0) for s in sps], axis=0)
            rows.append({"scenario": scenario, "controller": c, "n_trials": len(d),
                         "fraction_settled": float((d["settled1"].astype(bool) & d["settled2"].astype(bool)).mean()),
                         "max_e_final_deg": float(d[["e1_final_deg", "e2_final_deg"]].max().max()),
                         "q1_band_sd_mean_deg": float(sd[0]), "q2_band_sd_mean_deg": float(sd[1]),
                         "horizon_s": horizon_s})
    return pd.DataFrame(rows)
