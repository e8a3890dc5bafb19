"""Relevance margins of the audit, declared as data (``data/margins.yaml``; docs/verdict_rules.md, "One rule").

A margin is the smallest difference between our number and the paper's that matters: one per quantity
type (:data:`TYPES`), relative to a scale (the paper's value, or the mean of the two values an order
compares). :func:`parse_margins` checks the file's shape, :func:`margin_of` turns a type and a scale into
the margin a claim is decided against, :func:`scaled` gives the margins of the margin curve. Pure
functions over mappings; :func:`load_margins` is the one file reader.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from pdnstudy.config import load_yaml

__all__ = ["TYPES", "KINDS", "parse_margins", "load_margins", "scaled", "margin_of", "quantity_type"]

#: The quantity types, each with its margin (:func:`quantity_type` maps a column to one).
TYPES = ("time", "final_error", "integral_error", "amplitude")
#: How a margin is taken of its scale: ``rel``, a fraction of it.
KINDS = ("rel",)
_KEYS = {"kind", "size", "columns", "reason"}


def quantity_type(column: str) -> str:
    """The quantity type of a table column or Monte Carlo metric: ``*_s`` a time, ``e1_final``/``e2_final``
    a final error, ``ISE``/``L2`` an integral error, anything else (torques, speeds, gains, percentages)
    an amplitude."""
    if column.endswith("_s"):
        return "time"
    if column.startswith(("e1_final", "e2_final")):
        return "final_error"
    if column.startswith(("ISE", "L2")):
        return "integral_error"
    return "amplitude"


def parse_margins(doc, source: str = "margins") -> dict:
    """``{"margins": {type: {kind, size, columns, reason}}, "curve_factors": [...]}`` checked: every type
    of :data:`TYPES` and no other, kind in :data:`KINDS`, ``0 < size < 1``, a non-empty reason, curve
    factors positive and including 1. Raises ``ValueError`` naming ``source`` and the entry."""
    def need(ok, what):
        if not ok:
            raise ValueError(f"{source}: {what}")

    need(isinstance(doc, Mapping) and set(doc) == {"margins", "curve_factors"},
         "expected the keys 'margins' and 'curve_factors'")
    m = doc["margins"]
    got = sorted(m) if isinstance(m, Mapping) else m
    need(isinstance(m, Mapping) and set(m) == set(TYPES),
         f"margins: expected one entry per quantity type {list(TYPES)}, got {got}")
    for t in TYPES:
        e = m[t]
        need(isinstance(e, Mapping) and set(e) == _KEYS, f"margins.{t}: expected the keys {sorted(_KEYS)}")
        need(e["kind"] in KINDS, f"margins.{t}.kind: {e['kind']!r} is not one of {list(KINDS)}")
        need(isinstance(e["size"], (int, float)) and not isinstance(e["size"], bool) and 0 < e["size"] < 1,
             f"margins.{t}.size: {e['size']!r} is not a fraction in (0, 1)")
        need(isinstance(e["reason"], str) and e["reason"].strip(), f"margins.{t}.reason: empty")
    f = doc["curve_factors"]
    need(isinstance(f, list) and f and all(isinstance(x, (int, float)) and x > 0 for x in f) and 1.0 in f,
         "curve_factors: expected a list of positive factors including 1")
    return {"margins": {t: dict(m[t]) for t in TYPES}, "curve_factors": [float(x) for x in f]}


def load_margins(path) -> dict:
    """Read and check a margins file (:func:`parse_margins`)."""
    with open(path, encoding="utf-8") as fh:
        return parse_margins(load_yaml(fh), str(path))


def scaled(margins: Mapping, factor: float) -> dict:
    """The margins with every size multiplied by ``factor`` (the margin curve)."""
    return {**margins, "margins": {t: {**e, "size": e["size"] * factor} for t, e in margins["margins"].items()}}


def margin_of(qtype: str, scale: float, margins: Mapping, sample_period_s: float = 0.0) -> tuple[float, str]:
    """(margin, source) of a quantity of type ``qtype`` whose scale is ``scale``: ``size × |scale|``. A
    time's margin is moved to the middle of its cell of the half-sample grid (``(⌊2m / h⌋ + ½) h / 2``):
    what is held against it, a difference of settling times, a median of an even number of them, an end of
    its bootstrap CI or a Walsh average of differences (Hodges-Lehmann), is a multiple of ``h / 2``, so no
    decision boundary lies on a value the data take."""
    e = margins["margins"][qtype]
    m = e["size"] * abs(scale) if math.isfinite(scale) else 0.0
    source = f"{qtype} {e['size']:.3g} × |{_fmt(scale)}|"
    if qtype == "time" and sample_period_s > 0:
        half = 0.5 * sample_period_s
        m = (math.floor(m / half) + 0.5) * half
        source += f", to the middle of its {half:g} s half-sample cell"
    return m, source


def _fmt(x: float) -> str:
    return f"{x:.4g}"
