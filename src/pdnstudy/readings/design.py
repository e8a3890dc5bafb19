"""The design of the reading space: the default, every axis one at a time, and the posterior's factor grid."""

from __future__ import annotations

from collections.abc import Callable, Collection, Mapping, Sequence

import pandas as pd

from pdnstudy.readings.space import (
    axis_ids,
    canonical_reading,
    full_reading,
    reading_id,
    reading_label,
)


def plausible_values(axis: dict, exclude: Collection[int] = ()) -> list[int]:
    """The indices of the axis's values the text does not contradict (``text`` is not ``contradicts``)."""
    return [i for i, v in enumerate(axis["values"]) if v.get("text") != "contradicts" and i not in exclude]


def design(space: dict, valid: Callable[[dict], bool] | None = None, *,
           grid: Sequence[Mapping[str, int]] = ()) -> list[dict]:
    """The readings to run, in a stable order, without duplicates.

    1. the default (role ``default``);
    2. every axis one at a time around the default, each non-default value: role ``one_at_a_time``,
       or ``misreport`` for a value the text contradicts (a misreport hypothesis, reported on its own);
    3. the readings of ``grid`` not already in the design (role ``grid``: each experiment factor's product
       of plausible values, ``pdnstudy.readings.posterior.factor_grid``).

    ``valid(reading)`` (optional) rejects readings, e.g. configs that fail a check. Returns a list of
    ``{"reading_id", "role", "reading"}`` with ``reading`` the full ``{axis id: value index}``.
    """
    axes = space["axes"]
    sizes = [len(a["values"]) for a in axes]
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
    for r in grid:
        add(tuple(full_reading(space, r).values()), "grid")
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
