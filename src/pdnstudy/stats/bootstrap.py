"""The bootstrap of Section 4.2: percentile CIs of medians ("bootstrap 95% confidence intervals for the
medians"), plain, stratified by set-point and paired by plant.

Randomness enters only through an explicit ``seed`` (int, :class:`numpy.random.SeedSequence` or
:class:`numpy.random.Generator`). The resampling kernels (``_draw_counts``, ``_resampled_medians``) find each
resample's median as an order statistic of the sorted sample from the counts of its draws, bit-identical to
:func:`numpy.median` of the resampled values, without building them; ``tests/science/stats/test_bootstrap.py``
holds their oracles (numpy, scipy.stats.bootstrap).
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from types import SimpleNamespace

import numpy as np
from scipy import stats as _st

__all__ = ["bootstrap_median_ci", "stratified_bootstrap_median_ci", "paired_bootstrap", "drop_nan"]

#: Resamples are drawn in batches of at most this many values (memory stays ~32 MB per batch).
BOOTSTRAP_BATCH_VALUES = 4_000_000


def drop_nan(x) -> np.ndarray:
    """Return ``x`` as a 1-D float array with NaNs removed."""
    a = np.asarray(x, dtype=float).ravel()
    return a[~np.isnan(a)]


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
    (:func:`_resampled_medians`). tests/science/stats/test_tests.py keeps scipy as the oracle.
    """
    n = a.size
    out = []
    for k in range(0, n_resamples, batch):
        i = rng.integers(0, n, size=(min(batch, n_resamples - k), n), dtype=np.int64)
        out += _resampled_medians([a], i)
    return np.concatenate(out) if out else np.empty(0)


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
