"""Statistical tests for comparing controllers over Monte Carlo trials (Section 4.2).

The paper's tests (Lilliefors, Kruskal–Wallis, Dunn with Holm's adjustment) and the paired ones beside
them (censoring, signed-rank and sign tests, Friedman, stratified tests). Small pure functions over numpy
arrays / pandas objects, no file I/O, no random numbers (the bootstrap is ``pdnstudy.stats.bootstrap``);
each has its oracle in ``tests/science/stats/test_tests.py``, and ``analysis`` is their one caller.
"""

from __future__ import annotations

import itertools
import warnings
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
from scipy import stats as _st
from statsmodels.stats.diagnostic import lilliefors as _lilliefors

from pdnstudy.stats.bootstrap import drop_nan

__all__ = [
    "lilliefors_normality", "kruskal_wallis", "dunn_holm",
    "cliffs_delta", "friedman_paired", "wilcoxon_holm", "improvement_over_worst",
    "significance_text", "holm", "censor", "paired_differences", "paired_test",
    "TIES_DOMINATE", "stratified_signed_rank", "stratified_kruskal_wallis", "normalised_by_stratum",
    "hodges_lehmann", "HL_MAX_PAIRS",
]

#: A paired comparison uses the sign test instead of Wilcoxon's signed-rank test when at least this
#: fraction of the paired differences is exactly zero (settling times live on the sample grid);
#: docs/verdict_rules.md.
TIES_DOMINATE = 0.5














def holm(p) -> np.ndarray:
    """Holm's step-down adjustment of ``p`` (NaNs stay NaN and do not count)."""
    return _holm(p)


def _holm(p) -> np.ndarray:
    """Holm-adjust the finite entries of ``p``; NaNs stay NaN."""
    p = np.asarray(p, dtype=float)
    out = np.full_like(p, np.nan)
    ok = np.isfinite(p)
    if ok.any():
        q = p[ok]
        order = np.argsort(q, kind="stable")
        m = q.size
        stepped = np.maximum.accumulate((m - np.arange(m)) * q[order])  # Holm's step-down
        adj = np.empty(m)
        adj[order] = np.minimum(stepped, 1.0)
        out[ok] = adj
    return out


def lilliefors_normality(x) -> dict:
    """Lilliefors (KS with estimated mean/variance) test for normality.

    Parameters
    ----------
    x : array_like
        Sample; NaNs are dropped.

    Returns
    -------
    dict
        ``stat`` (KS distance), ``p`` (table p-value, clipped by statsmodels to
        [0.001, 0.99]) and ``p_text`` (``"<= 0.001"``, ``">= 0.99"`` or the p with
        4 significant digits; ``"n/a (n<4)"`` / ``"n/a (constant)"`` if untestable).
    """
    a = drop_nan(x)
    if a.size < 4:
        return {"stat": np.nan, "p": np.nan, "p_text": "n/a (n<4)"}
    if np.all(a == a[0]):
        return {"stat": np.nan, "p": np.nan, "p_text": "n/a (constant)"}
    stat, p = _lilliefors(a, dist="norm", pvalmethod="table")
    stat, p = float(stat), float(p)
    if p <= 0.001 or np.isclose(p, 0.001, rtol=1e-9, atol=0):
        text = "<= 0.001"
    elif p >= 0.99 or np.isclose(p, 0.99, rtol=1e-9, atol=0):
        text = ">= 0.99"
    else:
        text = f"{p:.4g}"
    return {"stat": stat, "p": p, "p_text": text}


def kruskal_wallis(groups: Sequence) -> dict:
    """Kruskal-Wallis H test (tie-corrected) with epsilon-squared effect size.

    Parameters
    ----------
    groups : sequence of array_like
        One sample per group; NaNs are dropped per group.

    Returns
    -------
    dict
        ``H``, ``df`` (k - 1), ``p``, ``epsilon2`` = H / (n - 1) and ``n`` (total
        number of observations). If all values are identical, H and p are NaN.
    """
    samples = [drop_nan(g) for g in groups]
    n = int(sum(s.size for s in samples))
    pooled = np.concatenate(samples) if samples else np.empty(0)
    if pooled.size == 0 or np.all(pooled == pooled[0]):
        h, p = np.nan, np.nan
    else:
        h, p = _st.kruskal(*samples)
        h, p = float(h), float(p)
    eps = h / (n - 1) if n > 1 else np.nan
    return {"H": h, "df": len(samples) - 1, "p": p, "epsilon2": eps, "n": n}


def stratified_kruskal_wallis(groups: Sequence, strata: Sequence) -> dict:
    """Kruskal-Wallis within each stratum, combined (one reading of Section 4.2's "we pooled the Monte
    Carlo data across the three set-points ... and applied a Kruskal-Wallis test"): ``H = Σ_s H_s`` on
    ``Σ_s (k_s − 1)`` degrees of freedom, each ``H_s`` :func:`kruskal_wallis` of the groups' values in
    stratum ``s`` (independent strata: under the null a sum of independent χ², so ``p`` is its upper
    tail). ``strata`` gives each group's stratum labels, aligned with its values. A stratum where every
    value is equal (``H_s`` NaN) or with fewer than two non-empty groups adds nothing; with none left,
    ``H`` and ``p`` are NaN. Returns ``H``, ``df``, ``p``, ``n`` and ``n_strata`` (strata that count)."""
    values = [np.asarray(g, float).ravel() for g in groups]
    labels = [np.asarray(s).ravel() for s in strata]
    if any(v.shape != lab.shape for v, lab in zip(values, labels, strict=True)):
        raise ValueError("each group's strata must align with its values")
    h, df, n, used = 0.0, 0, 0, 0
    for s in np.unique(np.concatenate(labels)) if labels else ():
        parts = [v[lab == s] for v, lab in zip(values, labels, strict=True)]
        parts = [x for x in parts if drop_nan(x).size]
        if len(parts) < 2:
            continue
        kw = kruskal_wallis(parts)
        if np.isnan(kw["H"]):
            continue
        h, df, n, used = h + kw["H"], df + kw["df"], n + kw["n"], used + 1
    if not used:
        return {"H": np.nan, "df": 0, "p": np.nan, "n": n, "n_strata": 0}
    return {"H": h, "df": df, "p": float(_st.chi2.sf(h, df)), "n": n, "n_strata": used}


def normalised_by_stratum(groups: Sequence, strata: Sequence) -> list[np.ndarray]:
    """The groups' values, each divided by its stratum's median of ``|x|`` over the finite values of
    every group (another reading of Section 4.2's pooling: each set-point's values on a common scale
    before one Kruskal-Wallis test over them all). A stratum whose median ``|x|`` is 0 or undefined is
    left as it is; ``±inf`` (a censored settling time) stays infinite and NaN stays NaN."""
    values = [np.asarray(g, float).ravel() for g in groups]
    labels = [np.asarray(s).ravel() for s in strata]
    out = [v.copy() for v in values]
    every, every_lab = np.concatenate(values), np.concatenate(labels)
    for s in np.unique(every_lab):
        x = np.abs(every[(every_lab == s) & np.isfinite(every)])
        scale = float(np.median(x)) if x.size else np.nan
        if not np.isfinite(scale) or scale == 0:
            continue
        for o, v, lab in zip(out, values, labels, strict=True):
            o[lab == s] = v[lab == s] / scale
    return out






def dunn_holm(groups: Mapping[str, object]) -> pd.DataFrame:
    """Dunn's post-hoc test (tie-corrected) with Holm adjustment.

    Parameters
    ----------
    groups : mapping of str to array_like
        Named samples; NaNs are dropped per group.

    Returns
    -------
    pandas.DataFrame
        Columns ``a, b, z, p_unadj, p_holm``; one row per unordered pair in the
        mapping's order. ``z = (meanrank_a - meanrank_b) / sigma`` (the sign
        convention of R's ``FSA::dunnTest``), ``p_unadj`` two-sided.
    """
    names = list(groups)
    samples = [drop_nan(groups[k]) for k in names]
    pooled = np.concatenate(samples)
    N = pooled.size
    ranks = _st.rankdata(pooled)
    _, t = np.unique(pooled, return_counts=True)
    tie = float(np.sum(t.astype(float) ** 3 - t)) / (12.0 * (N - 1))
    bounds = np.cumsum([0] + [s.size for s in samples])
    mean_rank = [ranks[bounds[i]:bounds[i + 1]].mean() for i in range(len(samples))]
    rows = []
    for i, j in itertools.combinations(range(len(names)), 2):
        if samples[i].size == 0 or samples[j].size == 0:  # a group with no finite values: no test
            rows.append({"a": names[i], "b": names[j], "z": np.nan, "p_unadj": np.nan})
            continue
        var = (N * (N + 1) / 12.0 - tie) * (1.0 / samples[i].size + 1.0 / samples[j].size)
        z = (mean_rank[i] - mean_rank[j]) / np.sqrt(var) if var > 0 else np.nan
        p = 2.0 * _st.norm.sf(abs(z)) if np.isfinite(z) else np.nan
        rows.append({"a": names[i], "b": names[j], "z": float(z), "p_unadj": float(p)})
    df = pd.DataFrame(rows, columns=["a", "b", "z", "p_unadj"])
    df["p_holm"] = _holm(df["p_unadj"].to_numpy())
    return df


def cliffs_delta(x, y) -> float:
    """Cliff's delta ``(#(x > y) - #(x < y)) / (n_x * n_y)`` in O(n log n).

    NaNs are dropped; returns NaN if either sample is empty.
    """
    a, b = drop_nan(x), np.sort(drop_nan(y))
    if a.size == 0 or b.size == 0:
        return float("nan")
    less = np.searchsorted(b, a, side="left")  # number of y < each x
    greater = b.size - np.searchsorted(b, a, side="right")  # number of y > each x
    return float((less.sum(dtype=np.int64) - greater.sum(dtype=np.int64))
                 / (a.size * b.size))


def friedman_paired(matrix) -> dict:
    """Friedman test for a (n_trials, k) table of paired measurements.

    Rows containing any NaN are dropped. Returns ``stat``, ``df`` (k - 1),
    ``p`` and ``n`` (number of complete rows); stat/p are NaN if undefined
    (e.g. every row entirely tied).
    """
    m = np.asarray(matrix, dtype=float)
    if m.ndim != 2 or m.shape[1] < 3:
        raise ValueError("matrix must be 2-D with at least 3 columns")
    m = m[~np.isnan(m).any(axis=1)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        stat, p = _st.friedmanchisquare(*m.T) if m.shape[0] > 0 else (np.nan, np.nan)
    return {"stat": float(stat), "df": m.shape[1] - 1, "p": float(p), "n": int(m.shape[0])}


def wilcoxon_holm(columns: Mapping[str, object]) -> pd.DataFrame:
    """Pairwise two-sided Wilcoxon signed-rank tests with Holm adjustment.

    Parameters
    ----------
    columns : mapping of str to array_like
        Paired samples of equal length (same trial index). For each pair,
        trials where either value is NaN are dropped.

    Returns
    -------
    pandas.DataFrame
        Columns ``a, b, W, p_unadj, p_holm, median_diff`` (median of a - b); one
        row per unordered pair in mapping order. All-zero differences give
        W NaN and p 1.0; no complete pairs give W, p NaN.
    """
    names = list(columns)
    data = {k: np.asarray(columns[k], dtype=float).ravel() for k in names}
    if len({v.size for v in data.values()}) > 1:
        raise ValueError("all columns must have the same length")
    rows = []
    for a, b in itertools.combinations(names, 2):
        d = data[a] - data[b]
        d = d[~np.isnan(d)]
        if d.size == 0:
            w, p, md = np.nan, np.nan, np.nan
        elif np.all(d == 0):
            w, p, md = np.nan, 1.0, 0.0
        else:
            w, p = _st.wilcoxon(d, alternative="two-sided")
            md = np.median(d)
        rows.append({"a": a, "b": b, "W": float(w), "p_unadj": float(p),
                     "median_diff": float(md)})
    df = pd.DataFrame(rows, columns=["a", "b", "W", "p_unadj", "median_diff"])
    df.insert(4, "p_holm", _holm(df["p_unadj"].to_numpy()))
    return df


def improvement_over_worst(medians: Mapping[str, float]) -> dict:
    """Percentage improvement of the best over the worst median (lower is better).

    Returns ``best``, ``worst`` (names; first in mapping order on ties) and
    ``pct = 100 * (worst - best) / worst`` (NaN if the worst median is 0).
    """
    names = list(medians)
    vals = np.array([float(medians[k]) for k in names])
    best, worst = names[int(np.argmin(vals))], names[int(np.argmax(vals))]
    w, b = float(medians[worst]), float(medians[best])
    pct = 100.0 * (w - b) / w if w != 0 else float("nan")
    return {"best": best, "worst": worst, "pct": pct}


def significance_text(p: float, alpha: float = 0.05) -> str:
    """Short report text: ``"p < alpha"`` if significant, else ``"p = 0.068"``."""
    if p is None or not np.isfinite(p):
        return "p = n/a"
    return f"p < {alpha:g}" if p < alpha else f"p = {p:.3f}"


# ----------------------------------------------------------------- censoring and paired comparisons
def censor(x, settled) -> np.ndarray:
    """Right-censor at the horizon: values of trials that did not settle become ``+inf``.

    A settling time that never happened is longer than any observed one; ``+inf`` ranks it last in
    rank tests and keeps it in the median (which stays finite while fewer than half are censored).
    Trials are never dropped (docs/verdict_rules.md, "Censoring").
    """
    a = np.asarray(x, dtype=float).copy()
    ok = np.asarray(settled, dtype=bool)
    a[~ok] = np.inf
    return a


def _paired_raw(a, b) -> np.ndarray:
    """``a - b`` per plant, two censored values a tie (0), NaN pairs kept as NaN."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    both = np.isinf(a) & np.isinf(b) & (np.sign(a) == np.sign(b))
    with np.errstate(invalid="ignore"):
        return np.where(both, 0.0, a - b)


def paired_differences(a, b) -> np.ndarray:
    """``a - b`` per plant; two censored values (``inf - inf``) are a tie (0); NaN pairs dropped."""
    d = _paired_raw(a, b)
    return d[~np.isnan(d)]


#: Above this many paired differences the Walsh averages (n (n + 1) / 2 of them) are not formed: the
#: Hodges-Lehmann interval is left NaN and the bootstrap CI decides (a 10 000-trial run would need 50 M).
HL_MAX_PAIRS = 3000


def hodges_lehmann(d, level: float = 0.95) -> dict:
    """The Hodges-Lehmann estimate of paired differences ``d`` (the median of the Walsh averages
    ``(d_i + d_j) / 2``, ``i <= j``) and its distribution-free confidence interval from the signed-rank
    statistic: ``[W_(C+1), W_(M-C)]`` of the ``M = n (n + 1) / 2`` sorted Walsh averages, ``C`` the lower
    ``(1 - level) / 2`` critical value of Wilcoxon's T (normal approximation, ``floor(M / 2 - z sqrt(n (n + 1)
    (2 n + 1) / 24))``; exact tables agree for n >= 10: n = 10 gives C = 8 at 95 %). Unlike the median of a
    grid-valued difference, its interval does not collapse onto one grid value when many plants differ by
    the same step. Censored pairs: ``inf`` differences are kept (they sort last), NaN dropped; the Walsh
    average of ``+inf`` and ``-inf`` is a tie (0). Returns ``hl``, ``hl_ci_low``, ``hl_ci_high`` (NaN below
    2 pairs or above :data:`HL_MAX_PAIRS`)."""
    d = np.asarray(d, dtype=float)
    d = np.sort(d[~np.isnan(d)])
    n = d.size
    nan = {"hl": np.nan, "hl_ci_low": np.nan, "hl_ci_high": np.nan}
    if n < 2 or n > HL_MAX_PAIRS:
        return nan
    i, j = np.triu_indices(n)
    with np.errstate(invalid="ignore"):
        w = 0.5 * (d[i] + d[j])
    # a plant where only a is censored (+inf) with one where only b is (-inf): a tie, as inf - inf is one
    w[np.isnan(w)] = 0.0
    m = w.size
    z = float(_st.norm.ppf(0.5 + level / 2))
    c = int(np.floor(n * (n + 1) / 4 - z * np.sqrt(n * (n + 1) * (2 * n + 1) / 24)))
    c = min(max(c, 0), (m - 1) // 2)
    ranks = sorted({c, m - 1 - c, (m - 1) // 2, m // 2})  # the order statistics needed, not a full sort
    w = np.partition(w, ranks)
    return {"hl": float(0.5 * (w[(m - 1) // 2] + w[m // 2])), "hl_ci_low": float(w[c]),
            "hl_ci_high": float(w[m - 1 - c])}


def stratified_signed_rank(d, strata) -> dict:
    """Stratified Wilcoxon signed-rank test of paired differences ``d`` (van Elteren's weighting).

    Per stratum ``s`` (zeros dropped, scipy's default): ``T_s`` the sum of the ranks of ``|d|`` of the
    positive differences, ``E_s = n_s (n_s + 1) / 4``, ``V_s = n_s (n_s + 1)(2 n_s + 1) / 24 -
    Σ (t³ − t) / 48`` (ties of ``|d|``); ``Z = Σ w_s (T_s − E_s) / sqrt(Σ w_s² V_s)`` with
    ``w_s = 1 / (n_s + 1)`` (van Elteren 1960: strata of different sizes weigh alike per plant),
    two-sided normal p. With one stratum this is ``scipy.stats.wilcoxon(d, method="approx",
    correction=False)``. Returns ``stat`` (Z), ``p``, ``direction`` (sign of Z).
    """
    d, strata = np.asarray(d, dtype=float), np.asarray(strata)
    num = var = 0.0
    for s in np.unique(strata):
        x = d[(strata == s) & ~np.isnan(d)]
        x = x[x != 0]
        n = x.size
        if n == 0:
            continue
        r = _st.rankdata(np.abs(x))
        _, t = np.unique(np.abs(x), return_counts=True)
        w = 1.0 / (n + 1)
        num += w * (float(r[x > 0].sum()) - n * (n + 1) / 4.0)
        var += w * w * (n * (n + 1) * (2 * n + 1) / 24.0 - float(np.sum(t.astype(float) ** 3 - t)) / 48.0)
    if var <= 0:
        return {"stat": np.nan, "p": 1.0, "direction": 0}
    z = num / np.sqrt(var)
    return {"stat": float(z), "p": float(2.0 * _st.norm.sf(abs(z))), "direction": int(np.sign(z))}




def paired_test(a, b, *, ties_dominate: float = TIES_DOMINATE, strata=None) -> dict:
    """Two-sided paired comparison of ``a`` and ``b`` (same plants, same order).

    Wilcoxon signed-rank (zeros dropped, scipy's default) unless at least ``ties_dominate`` of
    the differences are zero, then the exact sign test on the non-zero differences.

    Returns
    -------
    dict
        ``test`` ("wilcoxon" | "sign" | "none"), ``stat`` (W, or the number of positive
        differences), ``p``, ``n`` (pairs), ``zero_fraction``, ``median_diff`` (median of a - b)
        and ``direction``: -1 if a tends to be lower than b (negative rank sum / more negative
        signs), +1 if higher, 0 if balanced.
    """
    d = paired_differences(a, b)
    n = int(d.size)
    out = {"test": "none", "stat": np.nan, "p": np.nan, "n": n, "zero_fraction": np.nan,
           "median_diff": np.nan, "direction": 0}
    if n == 0:
        return out
    nz = d[d != 0]
    out.update(zero_fraction=float(1 - nz.size / n), median_diff=float(np.median(d)))
    if nz.size == 0:
        out.update(test="sign", stat=0.0, p=1.0)
        return out
    if out["zero_fraction"] >= ties_dominate:
        k = int((nz > 0).sum())
        out.update(test="sign", stat=float(k), p=float(_st.binomtest(k, nz.size, 0.5).pvalue),
                   direction=int(np.sign(2 * k - nz.size)))
        return out
    if strata is not None and np.unique(strata).size > 1:
        sa = np.asarray(strata)[~np.isnan(_paired_raw(a, b))]
        res = stratified_signed_rank(d, sa)
        out.update(test="wilcoxon_stratified", stat=res["stat"], p=res["p"], direction=res["direction"])
        return out
    r = _st.rankdata(np.abs(nz))
    r_plus, r_minus = float(r[nz > 0].sum()), float(r[nz < 0].sum())
    res = _st.wilcoxon(nz, alternative="two-sided")
    out.update(test="wilcoxon", stat=float(res.statistic), p=float(res.pvalue),
               direction=int(np.sign(r_plus - r_minus)))
    return out




