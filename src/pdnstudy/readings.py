"""The reading space: every verdict across every plausible reading of the paper.

The paper leaves much unpublished or ambiguous (the workspace points, the calibration objective,
the owl, the Monte Carlo spread, how some metrics are defined). ``data/readings.yaml`` declares
each ambiguity as an *axis* of plausible *values*, the first being the default reading
(``config/config.yaml`` as it is). A *reading* picks one value per axis; it is a partial config
merged over the default, so it runs through the same pipeline (a multiverse / specification-curve
analysis, Steegen et al. 2016, Simonsohn et al. 2020, applied to what a paper leaves open).

Pure functions, no file paths and no simulation:

* :func:`load_readings` / :func:`validate_readings`: the axis file against its schema, and what a
  schema cannot say (unique ids, no key set by two axes, the first value equal to the default,
  every value giving a valid config);
* :func:`reading_overrides`, :func:`reading_config`, :func:`reading_id`: a reading
  (``{axis id: value index}``, missing axes at their default) as a partial and a full config, and
  a stable id that depends only on the reading's non-default choices;
* :func:`design`: the default, every axis one at a time around it, and a seeded sample of the
  full factorial (deduplicated);
* :func:`hill_climb`: the documented search for the best-fitting reading;
* :func:`readings_table`, :func:`claim_robustness`, :func:`joint_inconsistency`,
  :func:`refutations`: the report tables.

The method, the axes and the tables are described in ``docs/reading_space.md``.

Audits are DataFrames with columns ``claim_id``, ``verdict`` and ``kind`` (``result``,
``consistency``, ``setup``); a missing ``kind`` column or value counts as ``result``. Only
``result`` claims are counted and scored.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from collections.abc import Callable, Mapping, Sequence

import numpy as np
import pandas as pd

from .audit import KIND_VERDICTS, verdict_counts
from .checks import check_config, schema_errors
from .config import ConfigError, deep_merge

__all__ = [
    "DEFAULT_READING_ID",
    "READINGS_STREAM",
    "RESULT_VERDICTS",
    "SEARCH_METHODS",
    "VERDICT_RANK",
    "ReadingsError",
    "axes_touching",
    "axis_ids",
    "best_reading",
    "canonical_reading",
    "changed_keys",
    "claim_robustness",
    "hill_climb",
    "design",
    "design_table",
    "full_reading",
    "joint_inconsistency",
    "leaf_paths",
    "load_readings",
    "neighbours",
    "reading_config",
    "reading_id",
    "reading_label",
    "reading_overrides",
    "readings_table",
    "refutations",
    "refuted_by",
    "report_tables",
    "result_claims",
    "result_counts",
    "score",
    "search_frontier",
    "validate_readings",
    "verdict_matrix",
]

READINGS_STREAM = 4  # spawn-key entry reserved for the sample of the reading space
DEFAULT_READING_ID = "default"
#: The verdicts a result claim can get (``audit.KIND_VERDICTS``), then ``not checkable``.
RESULT_VERDICTS = (*KIND_VERDICTS["result"], "not checkable")
#: Order of result verdicts, best first, for "the best verdict any reading gives".
VERDICT_RANK = {"reproduced": 3, "partly": 2, "not reproduced": 1, "not checkable": 0}
ROBUST, DEPENDS = "robust", "depends on reading"
#: Consecutive sampled draws without a new reading after which the (sampled part of the) space
#: counts as exhausted; with thousands of unseen readings left a miss streak this long is
#: practically impossible, so it only ends the sample of a small space.
EXHAUSTED_AFTER = 10_000


class ReadingsError(ValueError):
    """The reading space or a reading is invalid; the message says which and why."""


# ------------------------------------------------------------------ the axis file
def leaf_paths(d: Mapping, prefix: tuple = ()) -> dict[tuple, object]:
    """``{key path: value}`` of a nested mapping; lists and scalars are leaves."""
    out = {}
    for k, v in d.items():
        if isinstance(v, Mapping) and v:
            out.update(leaf_paths(v, prefix + (k,)))
        else:
            out[prefix + (k,)] = v
    return out


def _get(cfg: Mapping, path: tuple):
    for k in path:
        if not isinstance(cfg, Mapping) or k not in cfg:
            raise KeyError(".".join(map(str, path)))
        cfg = cfg[k]
    return cfg


def validate_readings(space: dict, cfg: dict, schema: dict, config_schema: dict | None = None) -> None:
    """Raise one :class:`ReadingsError` listing every problem of the reading space ``space``.

    Checks the JSON schema (``workflow/schemas/readings.schema.yaml``), then: unique axis,
    value and check ids; every key a value sets exists in ``cfg``; no key set by two axes
    (so readings never conflict); the first value of each axis leaves ``cfg`` unchanged (it is
    the default); and, with ``config_schema``, every value's config passes ``check_config``.
    """
    errs = schema_errors(space, schema)
    if errs:
        raise ReadingsError("invalid reading space:\n  - " + "\n  - ".join(errs))
    ids = [a["id"] for a in space["axes"]]
    errs += [f"axis id {i!r} is used more than once" for i in sorted({i for i in ids if ids.count(i) > 1})]
    cids = [c["id"] for c in space["checks"]]
    errs += [f"check id {i!r} is used more than once" for i in sorted({i for i in cids if cids.count(i) > 1})]
    owner: dict[tuple, str] = {}
    for axis in space["axes"]:
        vids = [v["id"] for v in axis["values"]]
        errs += [f"axis {axis['id']}: value id {i!r} is used more than once"
                 for i in sorted({i for i in vids if vids.count(i) > 1})]
        paths = set()
        for v in axis["values"]:
            for path in leaf_paths(v["set"]):
                paths.add(path)
                try:
                    _get(cfg, path)
                except KeyError:
                    errs.append(f"axis {axis['id']}, value {v['id']}: sets {'.'.join(map(str, path))}, "
                                "which is not a config key")
        for path in sorted(paths, key=str):
            if path in owner and owner[path] != axis["id"]:
                errs.append(f"axes {owner[path]} and {axis['id']} both set {'.'.join(map(str, path))}")
            owner.setdefault(path, axis["id"])
        for v in axis["values"]:
            bad = [m for m in v.get("moot", ()) if m not in ids or m == axis["id"]]
            if bad:
                errs.append(f"axis {axis['id']}, value {v['id']}: moot axes {bad} must be other axes of the file")
        first = axis["values"][0]
        if first.get("moot"):
            errs.append(f"axis {axis['id']}: the default value {first['id']!r} cannot make other axes moot")
        if not errs and deep_merge(cfg, first["set"]) != cfg:
            changed = [".".join(map(str, p)) for p, val in leaf_paths(first["set"]).items() if _get(cfg, p) != val]
            errs.append(f"axis {axis['id']}: the first value {first['id']!r} must be the default config, "
                        f"but it changes {changed}")
    if not errs and config_schema is not None:
        for axis in space["axes"]:
            for v in axis["values"][1:]:
                try:
                    check_config(deep_merge(cfg, v["set"]), config_schema)
                except ConfigError as exc:
                    errs.append(f"axis {axis['id']}, value {v['id']}: {exc}")
    if errs:
        raise ReadingsError("invalid reading space:\n  - " + "\n  - ".join(errs))


def load_readings(path, cfg: dict, schema: dict, config_schema: dict | None = None) -> dict:
    """Read and validate ``data/readings.yaml`` (see :func:`validate_readings`)."""
    from .config import load_yaml

    with open(path) as fh:
        space = load_yaml(fh)
    validate_readings(space, cfg, schema, config_schema)
    return space


# ------------------------------------------------------------------ readings
def axis_ids(space: dict) -> list[str]:
    return [a["id"] for a in space["axes"]]


def full_reading(space: dict, reading: Mapping[str, int]) -> dict[str, int]:
    """The reading with every axis present (missing axes at their default, index 0); checks indices."""
    axes = {a["id"]: a for a in space["axes"]}
    unknown = sorted(set(reading) - set(axes))
    if unknown:
        raise ReadingsError(f"unknown axis id(s) {unknown}; known: {sorted(axes)}")
    out = {}
    for aid, axis in axes.items():
        i = reading.get(aid, 0)
        if not isinstance(i, (int, np.integer)) or not 0 <= i < len(axis["values"]):
            raise ReadingsError(f"axis {aid}: value index {i!r} is not in 0..{len(axis['values']) - 1}")
        out[aid] = int(i)
    return out


def canonical_reading(space: dict, reading: Mapping[str, int]) -> dict[str, int]:
    """The full reading with every axis made moot by a chosen value set back to its default.

    A value may declare ``moot: [axis ids]``, axes that have no effect under it (e.g. a uniform
    perturbation has no sd), so readings differing only there are one reading: they get one id,
    one config, and the design holds them once.
    """
    full = full_reading(space, reading)
    moot = {m for a in space["axes"] for m in a["values"][full[a["id"]]].get("moot", ())}
    return {aid: (0 if aid in moot else i) for aid, i in full.items()}


def reading_overrides(space: dict, reading: Mapping[str, int]) -> dict:
    """The partial config of a (canonical) reading: the deep merge of its values' ``set``.

    Two values that set the same key to different values are refused (``ReadingsError``);
    the same key to the same value is allowed.
    """
    merged: dict = {}
    seen: dict[tuple, tuple[str, object]] = {}
    canon = canonical_reading(space, reading)
    for axis in space["axes"]:
        value = axis["values"][canon[axis["id"]]]
        for path, val in leaf_paths(value["set"]).items():
            if path in seen and seen[path][1] != val:
                raise ReadingsError(f"conflicting overrides of {'.'.join(map(str, path))}: "
                                    f"{seen[path][0]} sets {seen[path][1]!r}, {axis['id']}={value['id']} sets {val!r}")
            seen[path] = (f"{axis['id']}={value['id']}", val)
        merged = deep_merge(merged, value["set"])
    return merged


def reading_config(cfg: dict, space: dict, reading: Mapping[str, int]) -> dict:
    """The full config of a reading: its overrides merged over ``cfg`` (``cfg`` is not modified)."""
    return deep_merge(cfg, reading_overrides(space, reading))


def _choices(space: dict, reading: Mapping[str, int]) -> dict[str, str]:
    """``{axis id: value id}`` of the (canonical) reading's non-default choices."""
    full = canonical_reading(space, reading)
    return {a["id"]: a["values"][full[a["id"]]]["id"] for a in space["axes"] if full[a["id"]]}


def changed_keys(cfg: dict, space: dict, reading: Mapping[str, int]) -> list[str]:
    """The dotted config keys whose value the reading changes from ``cfg`` (sorted): what a
    content-addressed workflow hashes differently, so the stages reading none of them are shared
    with the default."""
    over = leaf_paths(reading_overrides(space, reading))
    return sorted(".".join(map(str, p)) for p, v in over.items() if _get(cfg, p) != v)


def reading_id(space: dict, reading: Mapping[str, int]) -> str:
    """A stable id: ``"default"``, or ``"r"`` + 10 hex digits of the hash of the non-default choices.

    It depends only on the (axis id, value id) pairs that differ from the default, so adding an
    axis or a value, or reordering them, keeps every existing reading's id.
    """
    choices = _choices(space, reading)
    if not choices:
        return DEFAULT_READING_ID
    return "r" + hashlib.sha256(json.dumps(choices, sort_keys=True).encode()).hexdigest()[:10]


def reading_label(space: dict, reading: Mapping[str, int]) -> str:
    """Human label: ``"default"`` or ``"axis=value; ..."`` over the non-default choices."""
    choices = _choices(space, reading)
    return "; ".join(f"{k}={v}" for k, v in choices.items()) or DEFAULT_READING_ID


def axes_touching(space: dict, section_names: Sequence[str]) -> list[str]:
    """The axes some value of which sets a key in one of the top-level config ``section_names``
    (e.g. the sections the calibration stage reads: the axes that make a reading recalibrate)."""
    names = set(section_names)
    return [a["id"] for a in space["axes"] if any(set(v["set"]) & names for v in a["values"])]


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


def neighbours(space: dict, reading: Mapping[str, int], axis: str | None = None) -> list[dict]:
    """The readings that differ from ``reading`` on exactly one axis (only ``axis``, if given),
    in file order of axes and values."""
    current = full_reading(space, reading)
    return [{**current, a["id"]: v} for a in space["axes"] if axis in (None, a["id"])
            for v in range(len(a["values"])) if v != current[a["id"]]]


def _ascent(space: dict, start: Mapping[str, int], scores: Callable[[list[dict]], list[int]], method: str,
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


def hill_climb(space: dict, start: Mapping[str, int], evaluate: Callable[[dict], pd.DataFrame], *,
                      max_rounds: int, known: Mapping[str, pd.DataFrame] | None = None,
                      method: str = "coordinate") -> dict:
    """Search for the best-fitting reading, the one whose audit reproduces most result claims
    (:func:`score`).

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
    evaluated: dict[str, int] = {}

    def scores(batch: list[dict]) -> list[int]:
        out = []
        for reading in batch:
            rid = reading_id(space, reading)
            if rid not in audits:
                audits[rid] = evaluate(dict(reading))
            evaluated[rid] = score(audits[rid])
            out.append(evaluated[rid])
        return out

    res = _ascent(space, start, scores, method, max_rounds)
    return {**res, "evaluated": evaluated, "audits": {k: audits[k] for k in evaluated}}


def search_frontier(space: dict, start: Mapping[str, int], audits: Mapping[str, pd.DataFrame], *,
                    max_rounds: int, method: str) -> tuple[list[dict], dict | None]:
    """The search of :func:`hill_climb` replayed on the audits run so far.

    Returns ``(to_run, result)``: the readings whose audits the search needs next (one batch:
    all neighbours for ``steepest``, one axis's values for ``coordinate``) and ``None``; or
    ``([], result)`` once the search is complete (``result`` as :func:`hill_climb`
    returns it, without ``audits``). A workflow loops: run ``to_run``, add their audits, call
    again; with the same audits it gives the same answer as :func:`hill_climb`.
    """
    evaluated: dict[str, int] = {}

    def scores(batch: list[dict]) -> list[int]:
        missing = [r for r in batch if reading_id(space, r) not in audits]
        if missing:
            raise _Pending(missing)
        for r in batch:
            evaluated[reading_id(space, r)] = score(audits[reading_id(space, r)])
        return [evaluated[reading_id(space, r)] for r in batch]

    try:
        res = _ascent(space, start, scores, method, max_rounds)
    except _Pending as p:
        return p.readings, None
    return [], {**res, "evaluated": evaluated}


def best_reading(audits: Mapping[str, pd.DataFrame]) -> str:
    """The id of the audited reading with the highest :func:`score` (the first, in ``audits``
    order, among ties): the start of the search."""
    if not audits:
        raise ReadingsError("no audits to choose from")
    return max(audits, key=lambda rid: (score(audits[rid]), -list(audits).index(rid)))


# ------------------------------------------------------------------ report tables
def verdict_matrix(audits: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Result verdicts, one row per claim, one column per reading (in the order of ``audits``).

    Claims are in the order of the first audit, then any new ones; a claim a reading did not
    audit is NaN there.
    """
    cols = {}
    for rid, audit in audits.items():
        r = result_claims(audit)
        cols[rid] = pd.Series(r["verdict"].to_numpy(), index=r["claim_id"].to_numpy())
    order = list(dict.fromkeys(itertools.chain.from_iterable(s.index for s in cols.values())))
    return pd.DataFrame(cols).reindex(order)


def readings_table(space: dict, rows: Sequence[dict], audits: Mapping[str, pd.DataFrame],
                   refuted: Mapping[str, Sequence[str]] | None = None) -> pd.DataFrame:
    """``reports/tables/readings.csv``: ``reading_id``, one column per axis (value id), the result
    verdict counts (``n_result, n_reproduced, n_partly, n_not_reproduced, n_not_checkable``),
    then ``role``, ``label`` and ``refuted_by`` (check ids, ``;``-joined). Readings without an
    audit are left out."""
    base = design_table(space, [r for r in rows if r["reading_id"] in audits])
    counts = pd.DataFrame([result_counts(audits[rid]) for rid in base["reading_id"]])
    refuted = refuted or {}
    out = pd.concat([base[["reading_id", *axis_ids(space)]], counts, base[["role", "label"]]], axis=1)
    out["refuted_by"] = [";".join(refuted.get(rid, ())) for rid in out["reading_id"]]
    return out


def claim_robustness(audits: Mapping[str, pd.DataFrame], default_id: str = DEFAULT_READING_ID,
                     *, threshold: float, searched: Mapping[str, pd.DataFrame] | None = None) -> pd.DataFrame:
    """``reports/tables/claim_robustness.csv``, one row per result claim.

    Columns ``claim_id, verdict_default, n_readings, n_reproduced, fraction_reproduced,
    best_reading_id, verdict_best, robustness``, then ``fraction_same_as_default``.
    ``n_readings`` counts the readings that audited the claim. ``best_reading_id`` is the reading
    giving the claim its best verdict (reproduced > partly > not reproduced > not checkable),
    ties broken by the reading's overall :func:`score`, then by the order of ``audits``; so it is
    the overall best-fitting reading whenever that one gives the claim its best verdict.
    ``robustness`` is ``robust`` when at least ``threshold`` of the readings give the default's
    verdict, else ``depends on reading``.

    ``searched`` (optional): audits of readings the search for the best fit ran beyond the
    design. They may be the claim's ``best_reading_id`` but do not enter the counts and
    fractions, which describe the design (the search is a fit, not a sample of the space).
    """
    if default_id not in audits:
        raise ReadingsError(f"the default reading {default_id!r} has no audit")
    m = verdict_matrix(audits)
    every = dict(audits)                                   # the design first, then the searched readings
    for rid, a in (searched or {}).items():
        every.setdefault(rid, a)
    allm = verdict_matrix(every).reindex(m.index)
    fit = {rid: score(a) for rid, a in every.items()}
    order = {rid: i for i, rid in enumerate(every)}
    recs = []
    for cid, row in m.iterrows():
        got = row.dropna()
        vd = row.get(default_id)
        cand = allm.loc[cid].dropna()
        best = (max(cand.index, key=lambda r: (VERDICT_RANK.get(cand[r], -1), fit[r], -order[r]))
                if len(cand) else None)
        n = len(got)
        same = float((got == vd).mean()) if n and isinstance(vd, str) else float("nan")
        recs.append({"claim_id": cid, "verdict_default": vd, "n_readings": n,
                     "n_reproduced": int((got == "reproduced").sum()),
                     "fraction_reproduced": float((got == "reproduced").mean()) if n else float("nan"),
                     "best_reading_id": best, "verdict_best": cand[best] if best is not None else None,
                     "robustness": ROBUST if same >= threshold else DEPENDS,
                     "fraction_same_as_default": same})
    return pd.DataFrame(recs, columns=["claim_id", "verdict_default", "n_readings", "n_reproduced",
                                       "fraction_reproduced", "best_reading_id", "verdict_best", "robustness",
                                       "fraction_same_as_default"])


def joint_inconsistency(audits: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """``reports/tables/joint_inconsistency.csv``: pairs of result claims that are each reproduced
    by some reading but never by the same reading.

    Columns ``claim_a, claim_b, n_reproduced_a, n_reproduced_b, reading_a, reading_b`` (the first
    reading, in ``audits`` order, reproducing each). Pairs follow the claim order of
    :func:`verdict_matrix`, ``claim_a`` first.
    """
    m = verdict_matrix(audits)
    rep = (m == "reproduced").to_numpy()              # claims x readings
    both = rep.astype(int) @ rep.T.astype(int)        # readings reproducing both claims
    n = rep.sum(axis=1)
    claims, readings = list(m.index), list(m.columns)
    recs = []
    for i, j in itertools.combinations(range(len(claims)), 2):
        if n[i] and n[j] and not both[i, j]:
            recs.append({"claim_a": claims[i], "claim_b": claims[j], "n_reproduced_a": int(n[i]),
                         "n_reproduced_b": int(n[j]), "reading_a": readings[int(np.argmax(rep[i]))],
                         "reading_b": readings[int(np.argmax(rep[j]))]})
    return pd.DataFrame(recs, columns=["claim_a", "claim_b", "n_reproduced_a", "n_reproduced_b",
                                       "reading_a", "reading_b"])


def _number(x) -> float:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return float("nan")
    return v if math.isfinite(v) else float("nan")


def _combine(kind: str, a: float, b: float) -> float:
    if kind == "width":
        return b - a
    return a / b if b else float("nan")


def refutations(checks: Sequence[dict], audits: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Each declared check on each reading: is a number the paper reports out of the reading's reach?

    For a check on claims ``(a, b)`` the reproduced quantity is ``b − a`` (``width``) or ``a / b``
    (``ratio``) of the claims' ``reproduced_value``, the paper's the same of their
    ``paper_value``. ``factor = reproduced / paper``; the reading is ``refuted`` when
    ``factor > max_factor`` or ``factor < 1 / max_factor`` (so a degenerate, zero-width
    interval is refuted). A value that is missing or not a
    number gives ``factor`` NaN and ``refuted`` False. Columns ``reading_id, check_id,
    reproduced, paper, factor, refuted``.
    """
    recs = []
    for rid, audit in audits.items():
        by_id = audit.set_index("claim_id")
        for c in checks:
            a, b = c["claims"]
            vals = {}
            for col in ("reproduced_value", "paper_value"):
                if a in by_id.index and b in by_id.index and col in by_id.columns:
                    vals[col] = _combine(c["kind"], _number(by_id.at[a, col]), _number(by_id.at[b, col]))
                else:
                    vals[col] = float("nan")
            rep, pap = vals["reproduced_value"], vals["paper_value"]
            factor = rep / pap if pap and math.isfinite(pap) else float("nan")
            refuted = bool(math.isfinite(factor) and (factor > c["max_factor"] or factor < 1.0 / c["max_factor"]))
            recs.append({"reading_id": rid, "check_id": c["id"], "reproduced": rep, "paper": pap,
                         "factor": factor, "refuted": refuted})
    return pd.DataFrame(recs, columns=["reading_id", "check_id", "reproduced", "paper", "factor", "refuted"])


def refuted_by(refutation_df: pd.DataFrame) -> dict[str, list[str]]:
    """``{reading_id: [check ids that refute it]}`` (readings no check refutes are left out)."""
    hit = refutation_df[refutation_df["refuted"].astype(bool)]
    return {rid: list(g["check_id"]) for rid, g in hit.groupby("reading_id", sort=False)}


def report_tables(space: dict, rows: Sequence[dict], audits: Mapping[str, pd.DataFrame], *, threshold: float,
                  default_id: str = DEFAULT_READING_ID) -> dict[str, pd.DataFrame]:
    """Every table of the reading space from the audits of ``rows``: the design, then any readings
    the search ran (role ``search``). Returns ``readings`` (every row with an audit),
    ``claim_robustness`` (counts and fractions over the design only; the searched readings can
    be a claim's best reading), ``joint_inconsistency`` (every audited reading) and
    ``refutations`` (one row per reading and check). ``threshold`` is config
    ``readings.robust_fraction``."""
    order = [r["reading_id"] for r in rows if r["reading_id"] in audits]
    ordered = {rid: audits[rid] for rid in dict.fromkeys(order)}
    design_ids = [r["reading_id"] for r in rows if r.get("role") != "search" and r["reading_id"] in audits]
    in_design = {rid: ordered[rid] for rid in dict.fromkeys(design_ids)}
    searched = {rid: a for rid, a in ordered.items() if rid not in in_design}
    ref = refutations(space["checks"], ordered)
    first = list({r["reading_id"]: r for r in reversed(rows)}.values())[::-1]   # each reading once
    first = sorted(first, key=lambda r: order.index(r["reading_id"]) if r["reading_id"] in order else len(order))
    return {"readings": readings_table(space, first, ordered, refuted_by(ref)),
            "claim_robustness": claim_robustness(in_design, default_id, threshold=threshold, searched=searched),
            "joint_inconsistency": joint_inconsistency(ordered), "refutations": ref}
