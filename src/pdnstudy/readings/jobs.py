"""The readings' stage jobs: each reading's stage records among the workflow's (``docs/reading_space.md``).

Each reading of ``data/readings.yaml`` is a partial config over the default
(``pdnstudy.readings.reading_config``); its stage records (``pdnstudy.keys.stage_records``)
join the workflow's records, so a stage whose inputs two readings (or a reading and the
default) share has one key and runs once. Functions over configs and records, and the reading of
the readings' audits back from their files (``read_row_audits``, ``load_space``), and one step of the
search (``search_step``, the plan the checkpoint writes); the rules live in ``workflow/rules/readings.smk``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import pandas as pd

from ..checks import check_config
from ..config import ConfigError, config_hash, load_yaml
from ..keys import STAGES, stage_records
from .design import design
from .search import best_reading, search_frontier
from .space import ReadingsError, axes_touching, axis_ids, canonical_reading, reading_config, reading_id

#: The stages whose config sections decide the blocking of the sample: a reading that changes one
#: of them recalibrates, so the sample shares few combinations of them (``readings.design``).
BLOCKED_STAGES = ("workspace", "calibration_sweep", "calibration")
READING_PREFIX = "reading:"  # readings' names among the variants (logs/variants.tsv)


def restrict_space(space: dict, axes: Sequence[str]) -> dict:
    """The space with only the axes ``axes`` (config ``readings.axes``; empty: every axis). Reading ids
    depend only on non-default choices, so a reading keeps its id in the restricted space."""
    if not axes:
        return space
    unknown = sorted(set(axes) - set(axis_ids(space)))
    if unknown:
        raise ReadingsError(f"readings.axes: unknown axis id(s) {unknown}; known: {axis_ids(space)}")
    return {**space, "axes": [a for a in space["axes"] if a["id"] in set(axes)]}


def load_space(path, axes: Sequence[str]) -> dict:
    """``data/readings.yaml`` restricted to ``axes`` (config ``readings.axes``; see ``restrict_space``)."""
    return restrict_space(load_yaml(Path(path).read_text()), axes)


def read_row_audits(rows: Sequence[Mapping]) -> dict:
    """``{reading_id: audit}`` of the rows (``{"reading_id", "audit_key", ...}``), each audit read from
    ``results/audit/<key>/audit.csv`` after checking it against its manifest."""
    from ..io import read_csv
    from ..layout import stage_path
    from ..verify import check_inputs

    paths = [stage_path("audit", r["audit_key"], "audit") for r in rows]
    for key in {r["audit_key"] for r in rows}:
        check_inputs(paths, {"audit": key})
    return {r["reading_id"]: read_csv(p) for r, p in zip(rows, paths, strict=True)}


def blocked_sections() -> list[str]:
    """The top-level config sections the stages of ``BLOCKED_STAGES`` read (dotted paths cut to
    their section)."""
    return sorted({p.split(".")[0] for s in BLOCKED_STAGES for p in STAGES[s][0]})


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


def design_rows(cfg: dict, space: dict, schema: dict | None = None) -> list[dict]:
    """The design of the config: the default, every axis one at a time, and ``readings.n_sample``
    sampled readings blocked over the axes touching the calibration's and workspace's sections
    (``readings.n_blocks`` combinations). A sampled reading whose merged config fails
    ``check_config`` is redrawn."""
    rc = cfg["readings"]

    def valid(reading: dict) -> bool:
        return reading_valid(cfg, space, reading, schema)

    return design(space, cfg["seed"], rc["n_sample"], valid,
                  blocked_axes=axes_touching(space, blocked_sections()), n_blocks=rc["n_blocks"])


def reading_records(cfg: dict, space: dict, rows: Sequence[Mapping]) -> dict[str, dict[str, dict]]:
    """``{reading_id: {stage: record}}`` of the readings ``rows`` (each ``{"reading_id", "reading"}``)."""
    return {r["reading_id"]: stage_records(reading_config(cfg, space, r["reading"])) for r in rows}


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


def search_step(cfg: dict, space: dict, rows: Sequence[Mapping], audits: Mapping, *, step: int, max_rounds: int,
                method: str, log=None) -> dict:
    """One step of the search for the best-fitting reading (``readings_search_step``): the search
    (:func:`pdnstudy.readings.search.search_frontier`) replayed from the design's best reading on every
    audit run so far, as the plan the checkpoint writes: the readings it needs next (``to_run``) or its
    result (``done``). A candidate whose merged config fails ``check_config`` cannot run: it enters the
    search with an empty audit (it reproduces nothing) and is listed under ``invalid``."""
    empty = pd.DataFrame(columns=["claim_id", "verdict", "kind"])
    start_id = best_reading({r["reading_id"]: audits[r["reading_id"]] for r in rows if r["role"] != "search"})
    start = next(r["reading"] for r in rows if r["reading_id"] == start_id)
    invalid: dict[str, dict] = {}
    while True:   # each pass either finishes or meets only candidates that cannot run
        to_run, result = search_frontier(space, start, {**audits, **{k: empty for k in invalid}},
                                         max_rounds=max_rounds, method=method)
        runnable = {}
        for reading in to_run:
            canon = canonical_reading(space, reading)
            rid = reading_id(space, canon)
            if reading_valid(cfg, space, canon):
                runnable[rid] = canon
            else:
                invalid[rid] = canon
                if log is not None:
                    log.info("search candidate %s cannot run: its config fails check_config", rid)
        if runnable or result is not None:
            break
    return {"step": int(step), "start_id": start_id, "done": result is not None,
            "to_run": [{"reading_id": rid, "role": "search", "reading": json_reading(r)}
                       for rid, r in runnable.items()],
            "invalid": sorted(invalid), "result": result and {**result, "best": json_reading(result["best"])}}
