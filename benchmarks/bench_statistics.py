"""Speed of the statistics stage (``pdnstudy.stats.analysis.analyze``) against the implementation it replaced.

Run on demand (not collected by pytest):

    PYTHONPATH=src python benchmarks/bench_statistics.py [--trials results/montecarlo/<key>/trials.csv]

Workload: the Section 4.2 statistics of one Monte Carlo trial table with config/config.yaml's seed
and ``statistics`` settings (2000 bootstrap resamples, 95 % intervals), for the percentile and the
BCa interval (the ``bca`` sensitivity variant). Without ``--trials`` the table is synthetic and the size of the
default run's (3 set-points x 200 plants x 3 controllers = 1800 rows, settling times on the 2.5 ms
sample grid, a few censored); with ``--trials`` it is the given table (the default run's is
``results/montecarlo/<key>/trials.csv``, ``<key>`` in ``logs/variants.tsv``, row ``default``,
column ``montecarlo``).

Baseline: the functions as they were before the bootstrap was rewritten, copied verbatim below
(``baseline_*``): ``scipy.stats.bootstrap`` per median CI and ``np.median`` over ``(B, n)``
resampled arrays in the paired bootstrap, one pivot per metric. The benchmark runs baseline and
new in the same process, alternately, ``REPEATS`` times each (best time kept), checks that every
table is equal (``DataFrame.equals``) and that the CSVs ``pdnstudy.io.write_csv`` writes are
byte-identical, and stops if not.

The last line printed is machine-readable:
``RESULT analyze_speedup=<float> baseline_s=<float> new_s=<float>`` (the percentile interval,
the default config).
"""

from __future__ import annotations

import argparse
import tempfile
import time
import warnings
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd
import yaml
from scipy import stats as _st

from pdnstudy.dynamics.controllers import CONTROLLERS
from pdnstudy.io import write_csv
from pdnstudy.stats import tests as st
from pdnstudy.stats.analysis import (
    ALIAS,
    METRICS,
    PAIRS,
    STATS_STREAM,
    analyze,
    metric_values,
    scenario_rows,
    scenarios,
)
from pdnstudy.stats.bootstrap import BOOTSTRAP_BATCH_VALUES, drop_nan

CONFIG = Path(__file__).resolve().parents[1] / "config" / "config.yaml"
_CFG = yaml.safe_load(CONFIG.read_text())
KW = dict(seed=_CFG["seed"], alpha=_CFG["statistics"]["alpha"], ci_level=_CFG["statistics"]["ci_level"],
          n_resamples=_CFG["statistics"]["bootstrap_resamples"])
REPEATS = 3
N_SETPOINTS, N_PLANTS, SAMPLE_S, HORIZON_S = 3, 200, 0.0025, 3.0


def synthetic_trials(seed: int = 0) -> pd.DataFrame:
    """A trial table shaped like the default Monte Carlo's: paired plants, gridded settling times."""
    rng = np.random.default_rng(seed)
    loc = {"PD": 1.0, "Tanh": 1.3, "PDN": 0.8}
    rows = []
    for s in range(N_SETPOINTS):
        for t in range(N_PLANTS):
            plant = rng.normal(0, 0.1)
            for c in CONTROLLERS:
                base = loc[c] * (1 + plant) * (1 + 0.3 * s)
                r = {"setpoint_index": s, "trial": t, "controller": c}
                for j in (1, 2):
                    ts = np.round(0.6 * base * rng.lognormal(0, 0.1) / SAMPLE_S) * SAMPLE_S
                    r[f"settled{j}"] = bool(ts < HORIZON_S and rng.random() > 0.03)
                    r[f"Ts{j}_s"] = ts if r[f"settled{j}"] else np.nan
                    r[f"e{j}_final_deg"] = 0.5 * base * rng.lognormal(0, 0.5)
                r["ISE_deg2s"] = 3000 * base * rng.lognormal(0, 0.05)
                r["ISE_over_T_deg2"] = r["ISE_deg2s"] / HORIZON_S
                r["L2_deg"] = np.sqrt(r["ISE_over_T_deg2"])
                rows.append(r)
    return pd.DataFrame(rows)


# ============================================================================================ BASELINE
# The implementation before the rewrite, verbatim but for the names (baseline_*). Do not "improve" it.

def baseline_bootstrap_median_ci(x, *, level: float = 0.95, n_resamples: int = 2000, seed,
                        method: str = "percentile",
                        return_distribution: bool = False) -> dict:
    """Bootstrap confidence interval of the median.

    Parameters
    ----------
    x : array_like
        Sample; NaNs are dropped.
    level : float
        Confidence level.
    n_resamples : int
        Number of bootstrap resamples.
    seed : int, numpy.random.SeedSequence or numpy.random.Generator
        Source of randomness (passed to :func:`numpy.random.default_rng`).
    method : {"percentile", "BCa"}
        Interval method. A degenerate BCa interval (NaN bounds or a scipy
        warning) falls back to percentile.
    return_distribution : bool
        If True also return the bootstrap medians under ``distribution``.

    Returns
    -------
    dict
        ``median``, ``ci_low``, ``ci_high``, ``method`` (the method actually used:
        ``"percentile"``, ``"BCa"``, ``"percentile (BCa degenerate)"`` or
        ``"degenerate (constant)"``) and optionally ``distribution``.
    """
    if method not in ("percentile", "BCa"):
        raise ValueError(f"method must be 'percentile' or 'BCa', got {method!r}")
    a = drop_nan(x)
    if a.size == 0:
        raise ValueError("empty sample")
    med = float(np.median(a))
    if np.all(a == a[0]):
        out = {"median": med, "ci_low": med, "ci_high": med,
               "method": "degenerate (constant)"}
        if return_distribution:
            out["distribution"] = np.full(n_resamples, med)
        return out

    # resamples per batch: bounds memory to ~BOOTSTRAP_BATCH_VALUES floats for large samples
    batch = max(1, min(n_resamples, BOOTSTRAP_BATCH_VALUES // a.size))

    def run(m):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            res = _st.bootstrap((a,), np.median, confidence_level=level,
                                n_resamples=n_resamples, method=m, batch=batch,
                                rng=np.random.default_rng(seed))
        return res, caught

    res, caught = run(method)
    used = method
    if method == "BCa":
        ci = res.confidence_interval
        bad = any(issubclass(w.category, (RuntimeWarning, _st.DegenerateDataWarning))
                  for w in caught)
        if bad or not (np.isfinite(ci.low) and np.isfinite(ci.high)):
            res, _ = run("percentile")
            used = "percentile (BCa degenerate)"
    out = {"median": med, "ci_low": float(res.confidence_interval.low),
           "ci_high": float(res.confidence_interval.high), "method": used}
    if return_distribution:
        out["distribution"] = np.asarray(res.bootstrap_distribution)
    return out


def baseline_paired_bootstrap(columns: Mapping[str, object], strata, pairs, *, n_resamples: int, level: float,
                     seed) -> dict:
    """Paired bootstrap over plants (rows), resampled within each stratum (set-point).

    For each ``(a, b)`` in ``pairs``: percentile CIs of the median of the paired differences
    ``a - b`` (:func:`paired_differences` per row) and of ``pct = 100 (median_b - median_a) /
    median_b``, the paper's "a is pct % better than b" (lower is better), from the same resamples.

    Returns
    -------
    dict
        ``(a, b) -> {"diff_ci_low", "diff_ci_high", "pct_ci_low", "pct_ci_high"}``.
    """
    cols = {k: np.asarray(v, dtype=float) for k, v in columns.items()}
    strata = np.asarray(strata)
    rng = np.random.default_rng(seed)
    idx = np.concatenate([rng.choice(np.flatnonzero(strata == s), size=(n_resamples, int((strata == s).sum())))
                          for s in np.unique(strata)], axis=1)
    lo_q, hi_q = 50 * (1 - level), 50 * (1 + level)
    med = {k: np.median(v[idx], axis=1) for k, v in cols.items()}
    out = {}
    for a, b in pairs:
        x, y = cols[a][idx], cols[b][idx]
        both = np.isinf(x) & np.isinf(y) & (np.sign(x) == np.sign(y))
        with np.errstate(invalid="ignore"):
            d = np.median(np.where(both, 0.0, x - y), axis=1)
            pct = 100.0 * (med[b] - med[a]) / med[b]
        pct = np.where(np.isfinite(med[a]) & np.isfinite(med[b]), pct, np.nan)
        q = lambda v, p: float(np.nanpercentile(v, p)) if (~np.isnan(v)).any() else np.nan  # noqa: E731
        out[(a, b)] = {"diff_ci_low": q(d, lo_q), "diff_ci_high": q(d, hi_q),
                       "pct_ci_low": q(pct, lo_q), "pct_ci_high": q(pct, hi_q)}
    return out


def baseline_paired_frame(df: pd.DataFrame, metric: str) -> pd.DataFrame:
    """One row per plant (set-point, trial), one column per controller (censored values)."""
    d = df[["setpoint_index", "trial", "controller"]].copy()
    d["v"] = metric_values(df, metric)
    wide = d.pivot(index=["setpoint_index", "trial"], columns="controller", values="v")
    return wide[list(CONTROLLERS)].sort_index()


def baseline_scenario_tables(df, scenario, si, metrics, *, seed, ci_level, n_resamples, ci_method):
    rows = {k: [] for k in ("summary", "lilliefors", "kruskal_wallis", "dunn", "paired", "pairwise",
                            "improvement")}
    for mi, metric in enumerate(metrics):
        key = {"scenario": scenario, "metric": metric}
        groups = {c: metric_values(df[df["controller"] == c], metric) for c in CONTROLLERS}
        kw = st.kruskal_wallis(list(groups.values()))
        rows["kruskal_wallis"].append({**key, **kw})
        medians, cens = {}, {}
        for ci, (c, x) in enumerate(groups.items()):
            x = x[~np.isnan(x)]
            lil = st.lilliefors_normality(x[np.isfinite(x)])
            boot = baseline_bootstrap_median_ci(
                x, level=ci_level, n_resamples=n_resamples, method=ci_method,
                seed=np.random.SeedSequence(seed, spawn_key=(STATS_STREAM, si, mi, ci))) if x.size else \
                {"median": np.nan, "ci_low": np.nan, "ci_high": np.nan, "method": "n/a (no values)"}
            medians[c], cens[c] = boot["median"], int(np.isinf(x).sum())
            rows["lilliefors"].append({**key, "controller": c, "n": int(np.isfinite(x).sum()), **lil})
            rows["summary"].append({**key, "controller": c, "n": int(x.size), "median": boot["median"],
                                    "ci_low": boot["ci_low"], "ci_high": boot["ci_high"],
                                    "lilliefors_p": lil["p"], "kw_H": kw["H"], "kw_p": kw["p"],
                                    "ci_method": boot["method"], "n_censored": cens[c]})
        dunn = st.dunn_holm(groups)
        dunn["cliffs_delta"] = [st.cliffs_delta(groups[a], groups[b]) for a, b in zip(dunn["a"], dunn["b"])]
        rows["dunn"] += [{**key, **r} for r in dunn.to_dict("records")]
        wide = baseline_paired_frame(df, metric)
        mat = wide.to_numpy(float)
        fr = st.friedman_paired(mat)
        rows["paired"].append({**key, "test": "friedman", "a": "", "b": "", "stat": fr["stat"], "df": fr["df"],
                               "p": fr["p"], "p_holm": np.nan, "n": fr["n"]})
        cols = dict(zip(CONTROLLERS, mat.T))
        boot = baseline_paired_bootstrap(cols, wide.index.get_level_values("setpoint_index").to_numpy(),
                                   PAIRS + tuple((b, a) for a, b in PAIRS), n_resamples=n_resamples,
                                   level=ci_level,
                                   seed=np.random.SeedSequence(seed, spawn_key=(STATS_STREAM, si, mi, 99)))
        dunn_p = {frozenset((r["a"], r["b"])): r["p_holm"] for r in dunn.to_dict("records")}
        for a, b in PAIRS:
            t = st.paired_test(cols[a], cols[b])
            rows["paired"].append({**key, "test": t["test"], "a": a, "b": b, "stat": t["stat"], "df": np.nan,
                                   "p": t["p"], "p_holm": np.nan, "n": t["n"], "median_diff": t["median_diff"],
                                   "diff_ci_low": boot[(a, b)]["diff_ci_low"],
                                   "diff_ci_high": boot[(a, b)]["diff_ci_high"],
                                   "zero_fraction": t["zero_fraction"], "direction": t["direction"]})
            for x, y, sign in ((a, b, 1), (b, a, -1)):
                with np.errstate(invalid="ignore", divide="ignore"):
                    # numpy floats: a zero median (e.g. e2 of a reading that settles exactly) gives NaN, not an error
                    pct = 100.0 * (np.float64(medians[y]) - medians[x]) / np.float64(medians[y])
                rows["pairwise"].append({
                    **key, "a": x, "b": y, "median_a": medians[x], "median_b": medians[y],
                    "pct": pct if np.isfinite(pct) else np.nan,
                    "pct_ci_low": boot[(x, y)]["pct_ci_low"], "pct_ci_high": boot[(x, y)]["pct_ci_high"],
                    "median_diff": sign * t["median_diff"] if t["n"] else np.nan,
                    "diff_ci_low": boot[(x, y)]["diff_ci_low"], "diff_ci_high": boot[(x, y)]["diff_ci_high"],
                    "test": t["test"], "p": t["p"], "p_holm": np.nan, "direction": sign * t["direction"],
                    "dunn_p_holm": dunn_p[frozenset((x, y))], "n": t["n"],
                    "n_censored_a": cens[x], "n_censored_b": cens[y]})
        imp = st.improvement_over_worst(medians)
        rows["improvement"].append({**key, "best": imp["best"], "worst": imp["worst"],
                                    "best_median": medians[imp["best"]], "worst_median": medians[imp["worst"]],
                                    "pct": imp["pct"], "test": "kruskal", "p": kw["p"]})
    out = {k: pd.DataFrame(v) for k, v in rows.items()}
    # Holm over the scenario's family: the metrics (omnibus tests), the metrics x pairs (pairwise)
    out["kruskal_wallis"]["p_holm"] = st.holm(out["kruskal_wallis"]["p"].to_numpy())
    p = out["paired"]
    fam = p["test"] == "friedman"
    p.loc[fam, "p_holm"] = st.holm(p.loc[fam, "p"].to_numpy())
    p.loc[~fam, "p_holm"] = st.holm(p.loc[~fam, "p"].to_numpy())
    pw = out["pairwise"]
    lookup = p[~fam].set_index(["metric", "a", "b"])["p_holm"]
    pw["p_holm"] = [lookup.get((m, a, b), lookup.get((m, b, a), np.nan)) for m, a, b in
                    zip(pw["metric"], pw["a"], pw["b"])]
    return out


def baseline_analyze(trials: pd.DataFrame, *, seed: int, alpha: float, ci_level: float, n_resamples: int,
            ci_method: str, metrics=METRICS) -> dict[str, pd.DataFrame]:
    """All statistics tables from the trial table (one row per controller and trial).

    ``alpha`` decides ``improvement.significant`` (the paper's Kruskal–Wallis, raw p).
    """
    parts = []
    names = scenarios(trials)
    for si, scenario in enumerate(names):
        if scenario in ALIAS:
            continue
        with np.errstate(invalid="ignore"):  # the median of a sample with +inf (censored) values
            parts.append(baseline_scenario_tables(scenario_rows(trials, scenario), scenario, si, metrics, seed=seed,
                                          ci_level=ci_level, n_resamples=n_resamples, ci_method=ci_method))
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

# ======================================================================================== END BASELINE


def _check_equal(new: dict, old: dict, label: str) -> None:
    """Stop unless every table is equal and writes byte-identical CSVs."""
    if new.keys() != old.keys():
        raise SystemExit(f"{label}: table names differ: {sorted(new)} vs {sorted(old)}")
    with tempfile.TemporaryDirectory() as tmp:
        for k in new:
            if not new[k].equals(old[k]) or list(new[k].columns) != list(old[k].columns):
                raise SystemExit(f"{label}: table {k} differs from the baseline's")
            a, b = Path(tmp) / f"new_{k}.csv", Path(tmp) / f"old_{k}.csv"
            write_csv(new[k], a)
            write_csv(old[k], b)
            if a.read_bytes() != b.read_bytes():
                raise SystemExit(f"{label}: {k}.csv is not byte-identical to the baseline's")


def _timed(fn, trials, ci_method):
    t0 = time.perf_counter()
    out = fn(trials, ci_method=ci_method, **KW)
    return time.perf_counter() - t0, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=Path, help="a trial table (CSV); default: a synthetic one")
    ap.add_argument("--repeats", type=int, default=REPEATS)
    args = ap.parse_args()
    trials = pd.read_csv(args.trials) if args.trials else synthetic_trials()
    print(f"trial table: {args.trials or 'synthetic'} ({len(trials)} rows), {KW['n_resamples']} resamples")
    best = {}
    for method in ("percentile", "BCa"):
        times = {"baseline": [], "new": []}
        for _ in range(args.repeats):  # alternate, so a busy machine slows both alike
            t_old, old = _timed(baseline_analyze, trials, method)
            t_new, new = _timed(analyze, trials, method)
            _check_equal(new, old, method)
            times["baseline"].append(t_old)
            times["new"].append(t_new)
        b, n = min(times["baseline"]), min(times["new"])
        best[method] = (b, n)
        print(f"{method:>10}: baseline {b:.3f} s, new {n:.3f} s, speedup {b / n:.2f}x "
              f"(best of {args.repeats}; all tables equal, CSVs byte-identical)")
    b, n = best["percentile"]
    print(f"RESULT analyze_speedup={b / n:.3f} baseline_s={b:.3f} new_s={n:.3f}")


if __name__ == "__main__":
    main()
