"""Content addresses of the pipeline's stages (see docs/architecture.md).

Every stage writes under ``results/<stage>/<key>/``. The key is a short hash of
exactly the config entries the stage reads (``pdnstudy_workflow.registry.STAGES``: dotted
paths into the config, a whole section or a sub-key) and of the keys of the stages it reads
from. So a stage reruns when, and only when, something it reads changes, and two
variants (readings) whose effective inputs to a stage are equal share its output:
the DAG holds one job for both.

A config change that leaves a stage's inputs alone leaves its key alone; a code
change does not change keys (Snakemake reruns such a stage in place, from the
library files its script imports, ``pdnstudy_workflow.deps``).
"""

from __future__ import annotations

from pdnstudy.config import config_hash, variant_config, variant_names
from pdnstudy_workflow.registry import STAGES


def lookup(cfg: dict, dotted: str):
    """``cfg["a"]["b"]`` for ``"a.b"``."""
    node = cfg
    for part in dotted.split("."):
        node = node[part]
    return node


def select(cfg: dict, paths) -> dict:
    """The nested sub-config holding only ``paths`` (dotted), in the config's own shape."""
    out: dict = {}
    for dotted in paths:
        *head, last = dotted.split(".")
        node = out
        for part in head:
            node = node.setdefault(part, {})
        node[last] = lookup(cfg, dotted)
    return out


def stage_record(cfg: dict, stage: str, upstream_keys: dict[str, str]) -> dict:
    """What a stage's key covers: its stage name, the config entries it reads and its inputs' keys."""
    paths, inputs = STAGES[stage].config, STAGES[stage].inputs
    return {"stage": stage, "config": select(cfg, paths), "inputs": {s: upstream_keys[s] for s in inputs}}


def stage_keys(cfg: dict) -> dict[str, str]:
    """``{stage: key}`` for one (merged) config."""
    return {stage: rec["key"] for stage, rec in stage_records(cfg).items()}


def stage_records(cfg: dict) -> dict[str, dict]:
    """``{stage: record}`` (``stage_record`` plus its ``key``) for one (merged) config."""
    keys: dict[str, str] = {}
    out = {}
    for stage in STAGES:
        rec = stage_record(cfg, stage, keys)
        keys[stage] = rec["key"] = config_hash({k: rec[k] for k in ("stage", "config", "inputs")})
        out[stage] = rec
    return out


def variant_records(cfg: dict) -> dict[str, dict[str, dict]]:
    """``{variant: {stage: record}}`` for the default and every variant of ``sensitivity.run``."""
    return {v: stage_records(variant_config(cfg, v)) for v in variant_names(cfg)}
