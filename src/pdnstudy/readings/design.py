"""The design of the reading space: the default, every axis one at a time, and a seeded, balanced, blocked sample."""

from __future__ import annotations

import itertools
from collections.abc import Callable, Collection, Mapping, Sequence

import numpy as np
import pandas as pd

from pdnstudy.readings.space import (
    READINGS_STREAM,
    ReadingsError,
    axis_ids,
    canonical_reading,
    full_reading,
    reading_id,
    reading_label,
)

#: Attempts at a sample without confounded axes before the design gives up (each attempt is a fresh draw).
MAX_DRAWS = 1000


def plausible_values(axis: dict, exclude: Collection[int] = ()) -> list[int]:
    """The indices of the axis's values the text does not contradict (``text`` is not ``contradicts``)."""
    return [i for i, v in enumerate(axis["values"]) if v.get("text") != "contradicts" and i not in exclude]


def balanced_column(values: Sequence[int], n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` entries in which every one of ``values`` occurs ``n // len(values)`` or one more times (the
    first ``n % len(values)`` values once more), in a random order. With fewer entries than values only
    the first ``n`` occur (the default first: e.g. one block is the default's combination), so a sample
    whose fractions should cover every value needs ``n`` at least the number of values."""
    reps = np.resize(np.asarray(values, int), n)
    return rng.permutation(reps)


def confounded_pairs(columns: Mapping[str, Sequence[int]]) -> list[tuple[str, str]]:
    """The pairs of columns (axis ids) that are confounded: both take at least two values and the value of
    either determines the value of the other (their contingency table has one non-zero cell in every row
    and every column), so their effects cannot be told apart."""
    out = []
    for a, b in itertools.combinations(columns, 2):
        x, y = np.asarray(columns[a]), np.asarray(columns[b])
        if len(np.unique(x)) < 2 or len(np.unique(y)) < 2:
            continue
        pairs = set(zip(x.tolist(), y.tolist()))
        if len(pairs) == len(np.unique(x)) == len(np.unique(y)):
            out.append((a, b))
    return out


def balanced_sample(space: dict, n_sample: int, rng: np.random.Generator, *, blocked_axes: Sequence[str] = (),
                    n_blocks: int = 0, exclude: Mapping[str, Collection[int]] | None = None) -> list[tuple[int, ...]]:
    """``n_sample`` readings (value indices in axis order) over the plausible values of every axis: each
    axis's column is balanced (:func:`balanced_column`), so every plausible value of every axis occurs
    (given ``n_sample`` at least the largest number of values), and no two axes are confounded
    (:func:`confounded_pairs`; redrawn, at most :data:`MAX_DRAWS` times).

    Blocking (a split-plot sample): with ``blocked_axes`` and ``n_blocks > 0`` the blocked axes are drawn
    as ``n_blocks`` balanced combinations (the blocks, themselves unconfounded) and reading ``i`` takes
    block ``i mod n_blocks``; so the sample holds at most ``n_blocks`` combinations of the expensive axes
    (one calibration each), each as often as the others, and their columns stay balanced.

    ``exclude`` (``{axis id: value indices}``) leaves values out of the sample (the values the paper's own
    numbers refute one at a time, ``pdnstudy_workflow.readings.sample_plan``); an axis keeps at least its default.
    """
    axes = space["axes"]
    exclude = exclude or {}
    ids = [a["id"] for a in axes]
    blocked = [a for a in ids if a in set(blocked_axes)] if n_blocks > 0 else []
    free = [a for a in ids if a not in blocked]
    by_id = {a["id"]: a for a in axes}
    for _ in range(MAX_DRAWS):
        cols = {a: balanced_column(plausible_values(by_id[a], exclude.get(a, ())), n_sample, rng) for a in free}
        if blocked:
            pool = {a: balanced_column(plausible_values(by_id[a], exclude.get(a, ())), n_blocks, rng) for a in blocked}
            if confounded_pairs(pool):
                continue
            which = np.arange(n_sample) % n_blocks
            cols.update({a: pool[a][which] for a in blocked})
        if not confounded_pairs(cols):
            return [tuple(int(cols[a][i]) for a in ids) for i in range(n_sample)]
    raise ReadingsError(f"no sample of {n_sample} readings without confounded axes in {MAX_DRAWS} draws "
                        "(more readings or blocks: readings.n_sample, readings.n_blocks)")


def design(space: dict, seed: int, n_sample: int, valid: Callable[[dict], bool] | None = None, *,
           blocked_axes: Sequence[str] = (), n_blocks: int = 0,
           exclude: Mapping[str, Collection[int]] | None = None) -> list[dict]:
    """The readings to run, in a stable order, without duplicates.

    1. the default (role ``default``);
    2. every axis one at a time around the default, each non-default value: role ``one_at_a_time``,
       or ``misreport`` for a value the text contradicts (a misreport hypothesis, reported on its own);
    3. a balanced sample of ``n_sample`` readings over the plausible values (:func:`balanced_sample`,
       drawn with ``numpy.random.default_rng(SeedSequence(seed, spawn_key=(4,)))``; role ``sample``),
       kept apart from the one-at-a-time set: the fractions of the reading space come from it. A drawn
       reading already in the design, or one ``valid`` rejects, is left out (not redrawn, which would
       unbalance the sample), so the sample can hold fewer than ``n_sample``; ``exclude`` leaves values out
       of it (:func:`balanced_sample`).

    ``valid(reading)`` (optional) rejects readings, e.g. configs that fail a check. Returns a list of
    ``{"reading_id", "role", "reading"}`` with ``reading`` the full ``{axis id: value index}``.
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
            add(tuple(idx), "misreport" if axes[i]["values"][v].get("text") == "contradicts" else "one_at_a_time")
    if n_sample:
        rng = np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(READINGS_STREAM,)))
        for idx in balanced_sample(space, n_sample, rng, blocked_axes=blocked_axes, n_blocks=n_blocks,
                                   exclude=exclude):
            add(idx, "sample")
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
