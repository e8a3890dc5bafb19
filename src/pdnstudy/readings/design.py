"""The design of the reading space: the default, every axis one at a time, and a seeded, blocked sample."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np
import pandas as pd

from .space import (
    EXHAUSTED_AFTER,
    READINGS_STREAM,
    ReadingsError,
    axis_ids,
    canonical_reading,
    full_reading,
    reading_id,
    reading_label,
)


def design(space: dict, seed: int, n_sample: int, valid: Callable[[dict], bool] | None = None, *,
           blocked_axes: Sequence[str] = (), n_blocks: int = 0) -> list[dict]:
    """The readings to run, in a stable order, without duplicates.

    1. the default (role ``default``);
    2. every axis one at a time around the default, each non-default value (role
       ``one_at_a_time``);
    3. ``n_sample`` further readings drawn uniformly from the full factorial with
       ``numpy.random.default_rng(SeedSequence(seed, spawn_key=(4,)))`` (role ``sample``),
       skipping those already in the design (fewer only if the space is exhausted:
       :data:`EXHAUSTED_AFTER` draws in a row give nothing new).

    Blocking (a split-plot sample): with ``blocked_axes`` and ``n_blocks > 0``, the sample first
    draws a pool of ``n_blocks`` distinct combinations of the blocked axes (the default's
    combination first), and each sampled reading takes one of them (uniformly) with the other
    axes drawn freely. So the sample holds at most ``n_blocks`` distinct combinations of
    expensive axes (e.g. those of :func:`axes_touching` the calibration's sections), and the
    stages they feed are shared; the one-at-a-time part still visits every value.

    ``valid(reading)`` (optional) rejects readings, e.g. configs that fail a check; rejected
    sampled readings are redrawn. Returns a list of ``{"reading_id", "role", "reading"}``
    with ``reading`` the full ``{axis id: value index}``.
    """
    axes = space["axes"]
    sizes = [len(a["values"]) for a in axes]
    unknown = sorted(set(blocked_axes) - set(axis_ids(space)))
    if unknown:
        raise ReadingsError(f"unknown blocked axis id(s) {unknown}")
    out, seen = [], set()

    def add(idx: tuple, role: str) -> bool:
        reading = canonical_reading(space, dict(zip(axis_ids(space), idx)))
        idx = tuple(reading.values())
        if idx in seen:
            return False
        seen.add(idx)
        if valid is not None and not valid(reading):
            return False
        out.append({"reading_id": reading_id(space, reading), "role": role, "reading": reading})
        return True

    add(tuple([0] * len(axes)), "default")
    for i, n in enumerate(sizes):
        for v in range(1, n):
            idx = [0] * len(axes)
            idx[i] = v
            add(tuple(idx), "one_at_a_time")
    rng = np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(READINGS_STREAM,)))
    blocked = [i for i, a in enumerate(axes) if a["id"] in set(blocked_axes)] if n_blocks > 0 else []
    pool = [tuple([0] * len(blocked))]
    n_combos = math.prod(sizes[i] for i in blocked)
    while blocked and len(pool) < min(n_blocks, n_combos):
        combo = tuple(int(rng.integers(sizes[i])) for i in blocked)
        if combo not in pool:
            pool.append(combo)
    drawn = misses = 0
    while drawn < n_sample and misses < EXHAUSTED_AFTER:
        idx = [int(rng.integers(n)) for n in sizes]
        if blocked:
            for i, v in zip(blocked, pool[int(rng.integers(len(pool)))]):
                idx[i] = v
        new = add(tuple(idx), "sample")
        drawn, misses = drawn + new, 0 if new else misses + 1
    return out


def design_table(space: dict, rows: Sequence[dict]) -> pd.DataFrame:
    """``reading_id``, one column per axis (its value id), ``role`` and ``label``."""
    recs = []
    for r in rows:
        full = full_reading(space, r["reading"])
        recs.append({"reading_id": r["reading_id"],
                     **{a["id"]: a["values"][full[a["id"]]]["id"] for a in space["axes"]},
                     "role": r.get("role", ""), "label": reading_label(space, full)})
    return pd.DataFrame(recs, columns=["reading_id", *axis_ids(space), "role", "label"])
