"""Where the workflow keeps its results (shared by the Snakemake rules and the CLI).

Every stage writes under ``results/<stage>/<key>/`` (``pdnstudy_workflow.keys``), with a
``manifest.json`` saying what the key covers and what the stage wrote.
"""

from __future__ import annotations

from pdnstudy_workflow.registry import AUDITED, STAGES, TABLES

MANIFEST = "manifest.json"
__all__ = ["MANIFEST", "audit_batches", "audit_table_paths", "chunk_path", "stage_path", "table_paths"]


def stage_path(stage: str, key: str, name: str) -> str:
    """``results/<stage>/<key>/<file>`` of one of the stage's files (``registry.STAGES``), or its manifest."""
    leaf = MANIFEST if name == "manifest" else STAGES[stage].files[name]
    return f"results/{stage}/{key}/{leaf}"


def chunk_path(stage: str, key: str, **where) -> str:
    """``results/<stage>/<key>/<chunk file>`` of one chunk job (``registry.STAGES[stage].chunks``)."""
    return f"results/{stage}/{key}/" + STAGES[stage].chunks.format(**where)


def table_paths(keys: dict[str, str], tables=tuple(TABLES)) -> dict[str, str]:
    """The result tables of one reading (``registry.TABLES``), keyed by table name; ``keys``: its
    ``{stage: key}`` (``pdnstudy_workflow.keys.stage_keys``)."""
    return {t: stage_path(TABLES[t][0], keys[TABLES[t][0]], TABLES[t][1]) for t in tables}


def audit_table_paths(keys: dict[str, str]) -> dict[str, str]:
    """The result tables the audit reads (``registry.AUDITED``), keyed as in ``pdnstudy.audit.TABLE_COLUMNS``."""
    return table_paths(keys, AUDITED)


def audit_batches(records: dict[str, dict], size: int) -> dict[str, list[str]]:
    """The audit keys of ``records`` (``{key: audit record}``) in batches of at most ``size`` (one job each,
    ``workflow/rules/audit.smk``): keys that read the same statistics are together (a batch reads each table
    once), ordered by key; named ``<statistics key>_<n>``, so a reading added changes its own group's
    batches only."""
    if size < 1:
        raise ValueError(f"audit batch size must be >= 1, got {size}")
    groups: dict[str, list[str]] = {}
    for key in sorted(records):
        groups.setdefault(records[key]["inputs"]["statistics"], []).append(key)
    return {f"{stat}_{n}": keys[i:i + size] for stat, keys in sorted(groups.items())
            for n, i in enumerate(range(0, len(keys), size))}
