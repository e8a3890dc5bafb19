"""Scores of a reading's audit and the documented search for the best-fitting reading (hill climbing)."""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np
import pandas as pd

from pdnstudy.audit import verdict_counts
from pdnstudy.readings.space import ReadingsError, canonical_reading, full_reading, reading_id


# ------------------------------------------------------------------ audits and scores
def result_claims(audit: pd.DataFrame) -> pd.DataFrame:
    """The ``result`` claims of an audit (a missing ``kind`` column or value counts as result)."""
    if "kind" not in audit.columns:
        return audit
    kind = audit["kind"].fillna("result").astype(str)
    return audit[kind == "result"]


def result_counts(audit: pd.DataFrame) -> dict[str, int]:
    """One reading's result verdicts as the columns of the reading tables: ``n_result``, then
    ``n_reproduced``, ``n_partly``, ``n_not_reproduced``, ``n_not_checkable`` (``audit.verdict_counts``
    of its result claims)."""
    res = result_claims(audit).assign(kind="result")
    counts = verdict_counts(res, "result")
    return {"n_result": len(res), **{"n_" + v.replace(" ", "_"): n for v, n in counts.items()}}


def score(audit: pd.DataFrame) -> int:
    """Fit of a reading to the paper: the number of ``result`` claims it reproduces."""
    return result_counts(audit)["n_reproduced"]


SEARCH_METHODS = ("coordinate", "steepest")


class _Pending(Exception):
    """The search needs audits of these readings before it can go on."""

    def __init__(self, readings: list[dict]):
        super().__init__(f"{len(readings)} reading(s) to run")
        self.readings = readings


def neighbours(space: dict, reading: Mapping[str, int], axis: str | None = None, *,
               plausible_only: bool = True) -> list[dict]:
    """The readings that differ from ``reading`` on exactly one axis (only ``axis``, if given),
    in file order of axes and values; with ``plausible_only`` (the default) never to a value the text
    contradicts (``text: contradicts``, a misreport hypothesis, not a reading the search may fit)."""
    current = full_reading(space, reading)
    return [{**current, a["id"]: v} for a in space["axes"] if axis in (None, a["id"])
            for v in range(len(a["values"])) if v != current[a["id"]]
            and not (plausible_only and a["values"][v].get("text") == "contradicts")]


def _ascent(space: dict, start: Mapping[str, int], scores: Callable[[list[dict]], list[float]], method: str,
            max_rounds: int) -> dict:
    """The search itself; ``scores(readings)`` scores a list of readings (or raises ``_Pending``). A round
    moves along each axis in turn (``coordinate``) or to the best neighbour over all axes (``steepest``)."""
    if method not in SEARCH_METHODS:
        raise ReadingsError(f"unknown search method {method!r}; expected one of {SEARCH_METHODS}")
    current = canonical_reading(space, start)
    cur = scores([current])[0]
    start_id, start_score = reading_id(space, current), cur
    path, rounds = [start_id], 0
    moves = [a["id"] for a in space["axes"]] if method == "coordinate" else [None]  # the axis moved, or any
    for rounds in range(1, max_rounds + 1):  # noqa: B007 (the number of rounds run is returned)
        moved = False
        for axis in moves:
            cand = neighbours(space, current, axis)
            got = scores(cand)
            if got and max(got) > cur:                      # strict: ties keep the current reading
                k = int(np.argmax(got))                     # first best in file order
                current, cur, moved = canonical_reading(space, cand[k]), got[k], True
                path.append(reading_id(space, current))
        if not moved:
            break
    return {"best": current, "best_id": reading_id(space, current), "score": cur, "start_id": start_id,
            "start_score": start_score, "rounds": rounds, "path": path, "converged": not moved}


ReadingScore = Callable[[str, Mapping[str, int], pd.DataFrame], float]


def count_score(rid: str, reading: Mapping[str, int], audit: pd.DataFrame) -> float:
    """The plain score of a reading, :func:`score` (the number of result claims it reproduces)."""
    return float(score(audit))


def hill_climb(space: dict, start: Mapping[str, int], evaluate: Callable[[dict], pd.DataFrame], *,
               max_rounds: int, known: Mapping[str, pd.DataFrame] | None = None,
               method: str = "coordinate", score_fn: ReadingScore = count_score) -> dict:
    """Search for the best-fitting reading, the one with the highest ``score_fn(reading_id, reading,
    audit)`` (higher is better; the workflow's is ``pdnstudy.readings.fit.scorer``, minus the distance to
    the paper with refuted readings at ``-inf``; by default :func:`count_score`).

    ``method="coordinate"`` (coordinate ascent): from ``start`` (the design's best reading), each
    round visits the axes in file order; for an axis it evaluates every other value with the
    other axes held, and moves to the best of them if its score is strictly higher than the
    current one (ties keep the current value, and among equal better values the first in file
    order wins, so the search is deterministic and terminates). ``method="steepest"``: each
    round evaluates every one-axis neighbour of the current reading at once and moves to the
    best; fewer sequential steps, so better suited to a workflow that runs each round as one
    batch (see :func:`search_frontier`). Both stop after a round without a move (``converged``:
    a reading no single-axis change improves, not necessarily the global best), or after
    ``max_rounds`` rounds that all moved (``converged`` false: a further round might improve
    it). ``evaluate(reading) -> audit`` runs a reading; ``known`` (``reading_id -> audit``) are
    audits already run, never run again.

    Returns ``{"best": reading, "best_id", "score", "start_id", "start_score", "rounds",
    "path": [reading ids moved through], "converged", "evaluated": {reading_id: score}, "audits": {reading_id:
    audit}}`` (``evaluated`` includes the known readings the search looked at).
    """
    audits = dict(known or {})
    evaluated: dict[str, float] = {}

    def scores(batch: list[dict]) -> list[float]:
        out = []
        for reading in batch:
            rid = reading_id(space, reading)
            if rid not in audits:
                audits[rid] = evaluate(dict(reading))
            evaluated[rid] = score_fn(rid, reading, audits[rid])
            out.append(evaluated[rid])
        return out

    res = _ascent(space, start, scores, method, max_rounds)
    return {**res, "evaluated": evaluated, "audits": {k: audits[k] for k in evaluated}}


def search_frontier(space: dict, start: Mapping[str, int], audits: Mapping[str, pd.DataFrame], *,
                    max_rounds: int, method: str, score_fn: ReadingScore = count_score
                    ) -> tuple[list[dict], dict | None]:
    """The search of :func:`hill_climb` replayed on the audits run so far.

    Returns ``(to_run, result)``: the readings whose audits the search needs next (one batch:
    all neighbours for ``steepest``, one axis's values for ``coordinate``) and ``None``; or
    ``([], result)`` once the search is complete (``result`` as :func:`hill_climb`
    returns it, without ``audits``). A workflow loops: run ``to_run``, add their audits, call
    again; with the same audits it gives the same answer as :func:`hill_climb`.
    """
    evaluated: dict[str, float] = {}

    def scores(batch: list[dict]) -> list[float]:
        missing = [r for r in batch if reading_id(space, r) not in audits]
        if missing:
            raise _Pending(missing)
        for r in batch:
            rid = reading_id(space, r)
            evaluated[rid] = score_fn(rid, r, audits[rid])
        return [evaluated[reading_id(space, r)] for r in batch]

    try:
        res = _ascent(space, start, scores, method, max_rounds)
    except _Pending as p:
        return p.readings, None
    return [], {**res, "evaluated": evaluated}


def ranked_readings(audits: Mapping[str, pd.DataFrame], readings: Mapping[str, Mapping[str, int]] | None = None,
                    score_fn: ReadingScore = count_score) -> list[str]:
    """The ids of the audited readings, the highest ``score_fn`` first (ties in ``audits`` order): the
    search's starts (:func:`best_reading` is the first)."""
    if not audits:
        raise ReadingsError("no audits to choose from")
    readings = readings or {}
    order = list(audits)
    scores = {rid: score_fn(rid, readings.get(rid, {}), audits[rid]) for rid in order}
    return sorted(order, key=lambda rid: (-scores[rid], order.index(rid)))


def best_reading(audits: Mapping[str, pd.DataFrame], readings: Mapping[str, Mapping[str, int]] | None = None,
                 score_fn: ReadingScore = count_score) -> str:
    """The id of the audited reading with the highest ``score_fn`` (the first, in ``audits`` order,
    among ties): the start of the search. ``readings`` (``{reading_id: reading}``) are passed to
    ``score_fn`` (empty readings when not given)."""
    if not audits:
        raise ReadingsError("no audits to choose from")
    readings = readings or {}
    order = list(audits)
    return max(order, key=lambda rid: (score_fn(rid, readings.get(rid, {}), audits[rid]), -order.index(rid)))
