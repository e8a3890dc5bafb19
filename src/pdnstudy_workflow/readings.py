"""The readings' stage jobs: each reading's stage records among the workflow's (``docs/reading_space.md``).

Each reading of ``data/readings.yaml`` is a partial config over the default
(``pdnstudy.readings.reading_config``); its stage records (``pdnstudy_workflow.keys.stage_records``)
join the workflow's records, so a stage whose inputs two readings (or a reading and the
default) share has one key and runs once. Functions over configs and records, and the reading of
the readings' audits back from their files (``read_row_audits``, ``load_space``), the design's second
stage (``sample_plan``: the sample, drawn once the one-at-a-time readings are audited) and one step of the
search (``search_step``, the plans the checkpoints write); the rules live in ``workflow/rules/readings.smk``.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping, Sequence
from pathlib import Path

import pandas as pd

from pdnstudy.checks import check_config
from pdnstudy.config import ConfigError, config_hash, deep_merge, load_yaml
from pdnstudy.readings.design import design
from pdnstudy.readings.fit import refutations, refuted_by, scorer, seed_audits_of
from pdnstudy.readings.search import ranked_readings, search_frontier
from pdnstudy.readings.space import (
    ReadingsError,
    axes_touching,
    axis_ids,
    canonical_reading,
    reading_config,
    reading_id,
)
from pdnstudy_workflow.keys import stage_records
from pdnstudy_workflow.registry import STAGES

#: The stages whose config sections decide the blocking of the sample: a reading that changes one
#: of them recalibrates, so the sample shares few combinations of them (``readings.design``).
BLOCKED_STAGES = ("workspace", "calibration_sweep", "calibration")
READING_PREFIX = "reading:"  # readings' names among the variants (logs/variants.tsv)


def restrict_space(space: dict, axes: Sequence[str]) -> dict:
    """The space with only the axes ``axes`` (config ``readings.axes``; empty: every axis); a check's
    ``implies`` of an axis left out is dropped (the check still refutes). Reading ids depend only on
    non-default choices, so a reading keeps its id in the restricted space."""
    if not axes:
        return space
    unknown = sorted(set(axes) - set(axis_ids(space)))
    if unknown:
        raise ReadingsError(f"readings.axes: unknown axis id(s) {unknown}; known: {axis_ids(space)}")
    keep = set(axes)
    checks = [{k: v for k, v in c.items() if k != "implies" or v["axis"] in keep} for c in space["checks"]]
    return {**space, "axes": [a for a in space["axes"] if a["id"] in keep], "checks": checks}


def load_space(path, axes: Sequence[str]) -> dict:
    """``data/readings.yaml`` restricted to ``axes`` (config ``readings.axes``; see ``restrict_space``)."""
    return restrict_space(load_yaml(Path(path).read_text()), axes)


def read_row_audits(rows: Sequence[Mapping]) -> dict:
    """``{reading_id: audit}`` of the rows (``{"reading_id", "audit_key", ...}``), each audit read from
    ``results/audit/<key>/audit.csv`` after checking it against its manifest. ``paper_value`` stays text:
    its printed digits are the paper's precision (``fit.printed_number``)."""
    from pdnstudy_workflow.layout import stage_path
    from pdnstudy_workflow.verify import check_inputs

    paths = [stage_path("audit", r["audit_key"], "audit") for r in rows]
    for key in {r["audit_key"] for r in rows}:
        check_inputs(paths, {"audit": key})
    return {r["reading_id"]: pd.read_csv(p, dtype={"paper_value": str}) for r, p in zip(rows, paths, strict=True)}


def blocked_sections() -> list[str]:
    """The top-level config sections the stages of ``BLOCKED_STAGES`` read (dotted paths cut to
    their section)."""
    return sorted({p.split(".")[0] for s in BLOCKED_STAGES for p in STAGES[s].config})


def without_variants(cfg: dict) -> dict:
    """The config with no sensitivity variant: what a reading's own validity depends on."""
    return {**cfg, "sensitivity": {"run": [], "variants": {}}}


def reading_valid(cfg: dict, space: dict, reading: Mapping[str, int], schema: dict | None = None) -> bool:
    """Whether the reading's merged config passes ``check_config`` (its own config, not the variants')."""
    try:
        check_config(reading_config(without_variants(cfg), space, reading), schema)
    except ConfigError:
        return False
    return True


SEED_PREFIX = "seed"  # the seed replicates' reading ids: seed1, seed2, ...


def seed_rows(n: int) -> list[dict]:
    """The noise baseline: the default reading under ``n`` further Monte Carlo draws (role ``seed``, ids
    ``seed1`` ... ``seed<n>``, each overriding ``montecarlo.replicate``; ``pdnstudy.config.study_entropy``).
    The default's calibration, networks and deterministic experiments are shared; its Monte Carlo,
    statistics and audit run once per replicate."""
    return [{"reading_id": f"{SEED_PREFIX}{r}", "role": "seed", "reading": {},
             "overrides": {"montecarlo": {"replicate": r}}} for r in range(1, n + 1)]


def design_rows(cfg: dict, space: dict, schema: dict | None = None, exclude=None, *, sample: bool = True
                ) -> list[dict]:
    """The design of the config: the default, every axis one at a time (the contradicted values as
    ``misreport``), ``readings.n_sample`` balanced sampled readings blocked over the axes touching the
    calibration's and workspace's sections (``readings.n_blocks`` combinations) over the plausible values
    not in ``exclude`` (``{axis id: value indices}``), then the default's further Monte Carlo draws
    (``draws`` − 1 seed replicates, :func:`seed_rows`; the audit's stability reads the same draws). A
    sampled reading whose merged config fails ``check_config`` is left out. ``sample=False``: the design's
    first stage alone, what the workflow knows before any audit (the sample follows from its audits,
    :func:`sample_plan`)."""
    rc = cfg["readings"]

    def valid(reading: dict) -> bool:
        return reading_valid(cfg, space, reading, schema)

    rows = design(space, cfg["seed"], rc["n_sample"] if sample else 0, valid,
                  blocked_axes=axes_touching(space, blocked_sections()), n_blocks=rc["n_blocks"], exclude=exclude)
    return rows + seed_rows(cfg["draws"] - 1)


def refuted_one_at_a_time(space: dict, rows: Sequence[Mapping], refuted: Collection[str]) -> dict[str, list[int]]:
    """``{axis id: value indices}`` of the plausible values whose one-at-a-time reading (role
    ``one_at_a_time`` among ``rows``) is in ``refuted`` (reading ids a check refutes): the values the paper's
    own numbers exclude on the default, which the sample leaves out."""
    out: dict[str, list[int]] = {}
    for r in rows:
        if r["role"] != "one_at_a_time" or r["reading_id"] not in refuted:
            continue
        moved = [a["id"] for a in space["axes"] if r["reading"].get(a["id"], 0) != 0]
        if len(moved) == 1:
            out.setdefault(moved[0], []).append(int(r["reading"][moved[0]]))
    return {a["id"]: sorted(out[a["id"]]) for a in space["axes"] if a["id"] in out}


def sample_plan(cfg: dict, space: dict, rows: Sequence[Mapping], audits: Mapping, schema: dict | None = None
                ) -> dict:
    """The design's second stage (checkpoint ``readings_sample``): from the audits of the first stage
    (``rows``: the default, the one-at-a-time readings and the seed replicates), the plausible values whose
    one-at-a-time reading a check refutes (:func:`refuted_one_at_a_time`, ``fit.refutations`` against the
    seed replicates' spread) are left out of the balanced sample, so the sample's readings are not refuted
    by what already refutes them alone, and its fractions are over readings that can be admissible. Returns
    ``{"pruned": {axis id: [value ids]}, "to_run": the sample's rows}``."""
    seeds = seed_audits_of(rows, audits)
    ref = refutations(space["checks"], {r["reading_id"]: audits[r["reading_id"]] for r in rows
                                        if r["role"] == "one_at_a_time" and r["reading_id"] in audits},
                      seeds, level=cfg["readings"]["refute_level"])
    exclude = refuted_one_at_a_time(space, rows, set(refuted_by(ref)))
    sample = [r for r in design_rows(cfg, space, schema, exclude) if r["role"] == "sample"]
    by_id = {a["id"]: a for a in space["axes"]}
    return {"pruned": {a: [by_id[a]["values"][v]["id"] for v in vs] for a, vs in exclude.items()},
            "to_run": [{"reading_id": r["reading_id"], "role": "sample", "reading": json_reading(r["reading"])}
                       for r in sample]}


def reading_records(cfg: dict, space: dict, rows: Sequence[Mapping]) -> dict[str, dict[str, dict]]:
    """``{reading_id: {stage: record}}`` of the readings ``rows`` (each ``{"reading_id", "reading"}``, and
    optional ``overrides``, a partial config merged last, as the seed replicates have)."""
    return {r["reading_id"]: stage_records(deep_merge(reading_config(cfg, space, r["reading"]),
                                                      r.get("overrides", {}))) for r in rows}


def added_stage_keys(records: Mapping[str, Mapping[str, Mapping]], baseline: str = "default") -> set:
    """The ``(stage, key)`` pairs the readings other than ``baseline`` need beyond the baseline's: each runs
    once (its jobs), however many readings share it."""
    base = {(s, rec["key"]) for s, rec in records[baseline].items()}
    return {(s, rec["key"]) for rid, r in records.items() if rid != baseline for s, rec in r.items()} - base


def reused_stage_fraction(records: Mapping[str, Mapping[str, Mapping]], baseline: str = "default") -> float:
    """The share of the other readings' (reading, stage) pairs that no job of their own serves:
    ``1 − len(added_stage_keys) / ((readings − 1) × stages)`` (0 with no other reading)."""
    pairs = sum(len(r) for rid, r in records.items() if rid != baseline)
    return 1.0 - len(added_stage_keys(records, baseline)) / pairs if pairs else 0.0


def design_key(cfg: dict, rows: Sequence[Mapping], records: Mapping[str, Mapping[str, Mapping]]) -> str:
    """The key of the reading-space stage: the readings (id → audit key), the search settings and
    the robustness threshold, so a change of any of them is a new folder."""
    return config_hash({"readings": {r["reading_id"]: records[r["reading_id"]]["audit"]["key"] for r in rows},
                        "settings": cfg["readings"]})


def json_reading(reading: Mapping[str, int]) -> dict[str, int]:
    """A reading as plain ints (JSON)."""
    return {k: int(v) for k, v in reading.items()}


#: The roles of the rows the search may start from: the plausible readings of the design.
START_ROLES = ("default", "one_at_a_time", "sample")


def search_step(cfg: dict, space: dict, rows: Sequence[Mapping], audits: Mapping, *, step: int, max_rounds: int,
                method: str, log=None) -> dict:
    """One step of the search for the best-fitting reading (``readings_search_step``): the search
    (:func:`pdnstudy.readings.search.search_frontier`, scored by :func:`pdnstudy.readings.fit.scorer`:
    minus the distance to the paper, refuted or contradicted readings at ``-inf``) replayed on every audit
    run so far from each of the design's ``readings.search_starts`` best plausible readings (the climbs
    share their audits and move in step), as the plan the checkpoint writes: the readings they need next
    (``to_run``, every climb's) or, once every climb has ended, the result of the one that ends best
    (``done``; ``starts`` says where each began and ended; ``converged`` only when every climb did). A
    candidate whose merged config fails ``check_config`` cannot run: it enters the search with an empty
    audit (scored ``-inf``) and is listed under ``invalid``."""
    empty = pd.DataFrame(columns=["claim_id", "verdict", "kind", "family", "role", "paper_value",
                                  "reproduced_value"])
    score_fn = scorer(space, rows, audits, cfg["readings"])

    def scored(rid, reading, audit):
        return -math.inf if rid in invalid else score_fn(rid, reading, audit)

    invalid: dict[str, dict] = {}
    pool = {r["reading_id"]: audits[r["reading_id"]] for r in rows if r["role"] in START_ROLES}
    readings = {r["reading_id"]: r["reading"] for r in rows}
    start_ids = ranked_readings(pool, readings, score_fn)[:max(1, int(cfg["readings"]["search_starts"]))]
    runnable: dict[str, dict] = {}
    results = []
    for start_id in start_ids:
        while True:   # each pass either finishes or meets only candidates that cannot run
            to_run, result = search_frontier(space, readings[start_id], {**audits, **{k: empty for k in invalid}},
                                             max_rounds=max_rounds, method=method, score_fn=scored)
            fresh = {}
            for reading in to_run:
                canon = canonical_reading(space, reading)
                rid = reading_id(space, canon)
                if reading_valid(cfg, space, canon):
                    fresh[rid] = canon
                else:
                    invalid[rid] = canon
                    if log is not None:
                        log.info("search candidate %s cannot run: its config fails check_config", rid)
            if fresh or result is not None:
                break
        runnable.update(fresh)
        results.append(result)
    result = None
    if not runnable:   # every climb has ended: the best end (the first start's among ties)
        result = max(results, key=lambda r: (r["score"], -results.index(r)))
        evaluated = {k: v for r in results for k, v in r["evaluated"].items()}
        result = {**result, "evaluated": evaluated, "converged": all(r["converged"] for r in results),
                  "starts": [{"start_id": r["start_id"], "best_id": r["best_id"], "rounds": r["rounds"],
                              "converged": r["converged"],
                              **{k: (r[k] if math.isfinite(r[k]) else None) for k in ("start_score", "score")}}
                             for r in results]}
        # JSON has no infinity: an inadmissible reading's score is null
        result = {**result, "best": json_reading(result["best"]),
                  "evaluated": {k: (v if math.isfinite(v) else None) for k, v in result["evaluated"].items()},
                  "score": result["score"] if math.isfinite(result["score"]) else None,
                  "start_score": result["start_score"] if math.isfinite(result["start_score"]) else None}
    return {"step": int(step), "start_id": start_ids[0], "start_ids": start_ids, "done": result is not None,
            "to_run": [{"reading_id": rid, "role": "search", "reading": json_reading(r)}
                       for rid, r in runnable.items()],
            "invalid": sorted(invalid), "result": result}
