"""Statistical tests for comparing controllers over Monte Carlo trials.

Small pure functions over numpy arrays / pandas objects. No file I/O and no
global RNG state: randomness only enters through an explicit ``seed``
(int, :class:`numpy.random.SeedSequence` or :class:`numpy.random.Generator`).

Why one module of ~610 lines: the paper's tests (Lilliefors, Kruskal–Wallis, the bootstrap CI of a
median, Dunn) and the paired ones beside them (censoring, signed-rank and sign tests, the paired and
stratified bootstraps) share the resampling kernels at the top (``_draw_counts``,
``_resampled_medians``) and Holm's adjustment; each function is a few dozen lines with its oracle in
``tests/test_stats.py``, and ``analysis`` is their one caller.
"""

from __future__ import annotations

import itertools
import warnings
from collections.abc import Mapping, Sequence
from types import SimpleNamespace

import numpy as np
import pandas as pd
from scipy import stats as _st
from statsmodels.stats.diagnostic import lilliefors as _lilliefors

__all__ = [
    "lilliefors_normality", "kruskal_wallis", "bootstrap_median_ci", "dunn_holm",
    "cliffs_delta", "friedman_paired", "wilcoxon_holm", "improvement_over_worst",
    "significance_text", "holm", "censor", "paired_differences", "paired_test",
    "paired_bootstrap", "TIES_DOMINATE", "stratified_bootstrap_median_ci", "stratified_signed_rank",
]

#: A paired comparison uses the sign test instead of Wilcoxon's signed-rank test when at least this
#: fraction of the paired differences is exactly zero (settling times live on the sample grid);
#: docs/verdict_rules.md.
TIES_DOMINATE = 0.5


BOOTSTRAP_BATCH_VALUES = 4_000_000


#: Width of the blocks of sorted entries in which :func:`_resampled_medians` looks for the middle draws.
COUNT_BLOCK = 32
#: :func:`_resampled_medians` counts the draws of this many (resample, entry) cells at a time: the
#: chunk's arrays stay near a core's cache (2**17 to 2**19 measured within 10 % of each other).
COUNT_CHUNK_VALUES = 2 ** 18


def _count_dtype(m: int):
    """The smallest of int16, int32, int64 that holds the integers up to ``m``."""
    for dt in (np.int16, np.int32, np.int64):
        if m <= np.iinfo(dt).max:
            return dt
    raise ValueError(f"{m} draws per resample do not fit int64")


def _draw_counts(idx, n: int) -> np.ndarray:
    """``counts[b, j]``: how often resample ``b`` (row ``b`` of the index array ``idx``) draws entry ``j``.

    ``idx`` is a ``(B, m)`` array of indices into a sample of ``n`` entries. The result has
    ``(B, n_pad)`` entries, ``n_pad`` the multiple of ``COUNT_BLOCK`` at or above ``n``; the
    columns from ``n`` on are zero (the padding of the last block).
    """
    idx = np.asarray(idx)
    n_rows, m = idx.shape
    n_pad = -(-n // COUNT_BLOCK) * COUNT_BLOCK
    flat = (idx + (np.arange(n_rows, dtype=np.int64) * n_pad)[:, None]).ravel()
    counts = np.bincount(flat, minlength=n_rows * n_pad).reshape(n_rows, n_pad)
    return counts.astype(_count_dtype(m))  # a count, and a block's sum of counts, is at most m


def _resampled_medians(vectors, idx) -> list[np.ndarray]:
    """``np.median(v[idx], axis=1)`` for each ``v`` in ``vectors``: the medians of the bootstrap resamples.

    ``idx`` is the ``(B, m)`` array of resample indices, shared by the vectors (each of one length
    ``n``). The median of a resample is an order statistic of ``v``: with ``v`` sorted, the running
    count of a resample's draws (:func:`_draw_counts`, counted once for all vectors) reaches its
    middle draw(s) at the median's entry, so no ``(B, m)`` array of resampled values is built,
    sorted or partitioned. The running count is taken over blocks of ``COUNT_BLOCK`` sorted entries
    first, then inside the one block holding the middle draw. The result is bit-identical to
    :func:`numpy.median`: the same middle values, averaged as its mean does, ``(0.0 + lo + hi) / 2``
    (a sum that starts from +0.0, so a zero median is +0.0 whichever signs the middle zeros have:
    which of two equal middle values is picked never shows); NaN where a resample draws a NaN.
    Resamples are processed ``COUNT_CHUNK_VALUES // n`` at a time, so memory beyond ``idx`` and the
    results stays small.
    """
    idx = np.asarray(idx)
    n_rows, m = idx.shape
    vectors = [np.asarray(v, dtype=float) for v in vectors]
    out = [np.empty(n_rows) for _ in vectors]
    if not vectors or n_rows == 0:
        return out
    n = vectors[0].size
    n_pad = -(-n // COUNT_BLOCK) * COUNT_BLOCK
    sorted_ = []  # per vector: its entries in sorted order (then the counts' zero padding), values, non-NaNs
    for v in vectors:
        order = np.argsort(v, kind="stable")  # NaN last
        vs = v[order]
        sorted_.append((np.concatenate([order, np.arange(n, n_pad)]), vs, int(np.count_nonzero(~np.isnan(vs)))))
    middle = (m // 2,) if m % 2 else (m // 2 - 1, m // 2)  # 0-based ranks of the middle draws
    step = max(1, COUNT_CHUNK_VALUES // n_pad)
    for s in range(0, n_rows, step):
        counts = _draw_counts(idx[s:s + step], n)
        rows = counts.shape[0]
        r = np.arange(rows)
        for i, (order, vs, n_valid) in enumerate(sorted_):
            c = np.take(counts, order, axis=1)  # draws of each sorted entry
            blocks = c.reshape(rows, n_pad // COUNT_BLOCK, COUNT_BLOCK)
            before = np.zeros((rows, blocks.shape[1] + 1), dtype=np.int64)  # draws before each block
            # draws per block; einsum sums in the counts' dtype, which holds m (_draw_counts), so any block
            np.cumsum(np.einsum("ijk->ij", blocks), axis=1, out=before[:, 1:])
            vals, blk = [], None
            for k in middle:
                prev, blk = blk, np.count_nonzero(before[:, 1:] <= k, axis=1)  # the block holding draw k
                if prev is None or not np.array_equal(blk, prev):  # the second middle draw: mostly the same block
                    inner = np.cumsum(blocks[r, blk], axis=1)  # running count inside it
                pos = np.count_nonzero(inner <= (k - before[r, blk])[:, None], axis=1)
                vals.append(vs[blk * COUNT_BLOCK + pos])
            # np.median averages the middle values with np.mean, whose sum starts from +0.0: (0 + lo + hi) / 2
            med = vals[0] + 0.0 if m % 2 else ((vals[0] + 0.0) + vals[1]) / 2
            if n_valid < n:  # a resample that draws a NaN has a NaN median
                med[c[:, n_valid:n].any(axis=1)] = np.nan
            out[i][s:s + rows] = med
    return out


def _clean(x) -> np.ndarray:
    """Return ``x`` as a 1-D float array with NaNs removed."""
    a = np.asarray(x, dtype=float).ravel()
    return a[~np.isnan(a)]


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
    a = _clean(x)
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
    samples = [_clean(g) for g in groups]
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
        parts = [x for x in parts if _clean(x).size]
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


def bootstrap_median_ci(x, *, level: float = 0.95, n_resamples: int = 2000, seed,
                        method: str = "percentile",
                        return_distribution: bool = False) -> dict:
    """Bootstrap confidence interval of the median (Section 4.2: "bootstrap 95 % confidence intervals
    for the medians").

    The resamples are ``scipy.stats.bootstrap``'s (same draws, same medians, same interval:
    :func:`_bootstrap_medians` draws them, scipy computes the interval from them).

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
    a = _clean(x)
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
    # The bootstrap distribution is drawn once, exactly as scipy.stats.bootstrap draws it (the same
    # indices in the same order, _bootstrap_medians); scipy then computes the interval from it
    # (``bootstrap_result``, no further resamples), so the BCa fallback reuses it. Warnings raised
    # while drawing count as scipy's would have.
    with warnings.catch_warnings(record=True) as drawn:
        warnings.simplefilter("always")
        dist = _bootstrap_medians(a, n_resamples, batch, np.random.default_rng(seed))
    previous = SimpleNamespace(bootstrap_distribution=dist)

    def run(m):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            res = _st.bootstrap((a,), np.median, confidence_level=level, n_resamples=0, method=m,
                                batch=batch, bootstrap_result=previous)
        return res, [*drawn, *caught]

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


def _bootstrap_medians(a, n_resamples: int, batch: int, rng) -> np.ndarray:
    """The bootstrap medians ``scipy.stats.bootstrap((a,), np.median, batch=batch, rng=rng)`` computes.

    Per batch of ``b`` resamples scipy draws ``rng.integers(0, n, (b, n))`` (``rng_integers`` in
    ``scipy/stats/_resampling.py``) and takes ``np.median(a[i], axis=-1)``; this draws the same
    indices in the same order and gets the same medians from the draw counts
    (:func:`_resampled_medians`). tests/test_stats.py keeps scipy as the oracle.
    """
    n = a.size
    out = []
    for k in range(0, n_resamples, batch):
        i = rng.integers(0, n, size=(min(batch, n_resamples - k), n), dtype=np.int64)
        out += _resampled_medians([a], i)
    return np.concatenate(out) if out else np.empty(0)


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
    samples = [_clean(groups[k]) for k in names]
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
    a, b = _clean(x), np.sort(_clean(y))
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


def stratified_bootstrap_median_ci(x, strata, *, level: float = 0.95, n_resamples: int = 2000, seed) -> dict:
    """Percentile bootstrap CI of the median of ``x`` with every resample drawn within the strata
    (the pooled Monte Carlo: each set-point keeps its number of trials, so the mixture of set-points is
    the design's, not a random one). NaNs are dropped with their stratum labels. Returns ``median``,
    ``ci_low``, ``ci_high``, ``method`` ("percentile (stratified)" or "degenerate (constant)")."""
    x, strata = np.asarray(x, dtype=float).ravel(), np.asarray(strata).ravel()
    ok = ~np.isnan(x)
    x, strata = x[ok], strata[ok]
    if x.size == 0:
        raise ValueError("empty sample")
    med = float(np.median(x))
    if np.all(x == x[0]):
        return {"median": med, "ci_low": med, "ci_high": med, "method": "degenerate (constant)"}
    rng = np.random.default_rng(seed)
    idx = np.concatenate([rng.choice(np.flatnonzero(strata == s), size=(n_resamples, int((strata == s).sum())))
                          for s in np.unique(strata)], axis=1)
    with np.errstate(invalid="ignore"):
        meds = _resampled_medians([x], idx)[0]
    lo, hi = _percentiles(meds, (50 * (1 - level), 50 * (1 + level)))
    return {"median": med, "ci_low": lo, "ci_high": hi, "method": "percentile (stratified)"}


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


def paired_bootstrap(columns: Mapping[str, object], strata, pairs, *, n_resamples: int, level: float,
                     seed) -> dict:
    """Paired bootstrap over plants (rows), resampled within each stratum (set-point); the CIs of the
    paired effects beside Section 4.2's medians and "x % better than" percentages.

    For each ``(a, b)`` in ``pairs``: percentile CIs of the median of the paired differences
    ``a - b`` (:func:`paired_differences` per row) and of ``pct = 100 (median_b - median_a) /
    median_b``, the paper's "a is pct % better than b" (lower is better), from the same resamples; and
    of the same difference in % of ``a``'s median (``pct_of_a``: the other comparator a percentage may
    have, config ``definitions.percent_of``).

    Returns
    -------
    dict
        ``(a, b) -> {"diff_ci_low", "diff_ci_high", "pct_ci_low", "pct_ci_high", "pct_of_a_ci_low",
        "pct_of_a_ci_high"}``.
    """
    cols = {k: np.asarray(v, dtype=float) for k, v in columns.items()}
    strata = np.asarray(strata)
    rng = np.random.default_rng(seed)
    idx = np.concatenate([rng.choice(np.flatnonzero(strata == s), size=(n_resamples, int((strata == s).sum())))
                          for s in np.unique(strata)], axis=1)
    lo_q, hi_q = 50 * (1 - level), 50 * (1 + level)
    # every median below is np.median(v[idx], axis=1) of a per-plant vector v: the columns' and the
    # paired differences' (the resampled differences are the differences' resamples, (x - y)[idx]);
    # a pair whose reverse comes first takes the negated medians of the reverse's differences
    names = list(cols)
    diffs, mirrored = {}, {}
    for a, b in pairs:
        x, y = cols[a], cols[b]
        both = np.isinf(x) & np.isinf(y) & (np.sign(x) == np.sign(y))
        with np.errstate(invalid="ignore"):
            diff = np.where(both, 0.0, x - y)
        if (b, a) in diffs and (b, a) not in mirrored:
            mirrored[(a, b)] = (b, a)
        diffs.setdefault((a, b), diff)
    direct = [p for p in diffs if p not in mirrored]
    with np.errstate(invalid="ignore"):
        meds = _resampled_medians([cols[k] for k in names] + [diffs[p] for p in direct], idx)
    med = dict(zip(names, meds[:len(names)]))
    diff_med = dict(zip(direct, meds[len(names):]))
    for p, q in mirrored.items():
        # b - a is -(a - b) (IEEE rounding is symmetric) up to the signs of zeros, which np.median never
        # shows (_resampled_medians); so its resampled medians are the negated ones, with +0.0 for a zero
        d = np.where(diff_med[q] == 0, 0.0, -diff_med[q])
        d[np.isnan(d)] = np.nan
        diff_med[p] = d
    out = {}
    for a, b in pairs:
        finite = np.isfinite(med[a]) & np.isfinite(med[b])
        with np.errstate(invalid="ignore", divide="ignore"):
            pct = np.where(finite, 100.0 * (med[b] - med[a]) / med[b], np.nan)
            pct_a = np.where(finite, 100.0 * (med[b] - med[a]) / med[a], np.nan)
        (d_lo, d_hi), (p_lo, p_hi) = _percentiles(diff_med[(a, b)], (lo_q, hi_q)), _percentiles(pct, (lo_q, hi_q))
        # a zero better median (an e2 that settles exactly) has no percentage of it: NaN, never ±inf
        pa_lo, pa_hi = _percentiles(np.where(np.isfinite(pct_a), pct_a, np.nan), (lo_q, hi_q))
        out[(a, b)] = {"diff_ci_low": d_lo, "diff_ci_high": d_hi, "pct_ci_low": p_lo, "pct_ci_high": p_hi,
                       "pct_of_a_ci_low": pa_lo, "pct_of_a_ci_high": pa_hi}
    return out


def _percentiles(v, ps) -> list[float]:
    """``np.nanpercentile(v, p)`` for each ``p`` in ``ps`` (NaN if ``v`` is all NaN).

    Without NaNs one :func:`numpy.percentile` call gives every ``p`` (nanpercentile of a NaN-free
    array is percentile of it, the same linear interpolation between the same order statistics).
    """
    ok = ~np.isnan(v)
    if v.size and ok.all():
        return [float(q) for q in np.percentile(v, ps)]
    return [float(np.nanpercentile(v, p)) if ok.any() else np.nan for p in ps]
