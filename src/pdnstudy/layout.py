"""Where the workflow keeps its results (shared by the Snakemake rules and the CLI).

Every stage writes under ``results/<stage>/<key>/`` (``pdnstudy.keys``), with a
``manifest.json`` saying what the key covers and what the stage wrote.
"""

from __future__ import annotations

STAT_TABLES = ("summary", "lilliefors", "kruskal_wallis", "dunn", "paired", "improvement", "robustness",
               "pairwise")
MANIFEST = "manifest.json"

# The files of each stage, relative to its folder results/<stage>/<key>/ (chunks are not listed).
STAGE_FILES = {
    "workspace": {"points": "points.csv"},
    "calibration_sweep": {"sweep": "sweep.npz"},
    "calibration": {"gains": "gains.csv"},
    "rbf": {"network": "network.json", "validation": "validation.csv", "fit": "rbf_fit.csv"},
    "regulation": {"series": "timeseries.npz", "table": "regulation.csv", "stability": "stability.csv",
                   "tuning": "tuning_rule.csv"},
    "montecarlo": {"trials": "trials.csv", "bands": "bands.npz"},
    "disturbance": {"series": "timeseries.npz", "table": "disturbance.csv"},
    "tracking": {"owl": "owl.csv", "series": "timeseries.npz", "table": "tracking.csv"},
    "statistics": {t: f"{t}.csv" for t in STAT_TABLES},
    "audit": {"audit": "audit.csv"},
}


def stage_path(stage: str, key: str, name: str) -> str:
    """``results/<stage>/<key>/<file>`` of one of the stage's files (``STAGE_FILES``), or its manifest."""
    leaf = MANIFEST if name == "manifest" else STAGE_FILES[stage][name]
    return f"results/{stage}/{key}/{leaf}"


def stage_outputs(stage: str, key: str = "{key}") -> dict[str, str]:
    """Every output of a stage's last job (its files and its manifest), keyed by name."""
    files = {n: stage_path(stage, key, n) for n in STAGE_FILES[stage]}
    return {**files, "manifest": stage_path(stage, key, "manifest")}


def audit_table_paths(keys: dict[str, str]) -> dict[str, str]:
    """Result tables the audit reads, keyed as in ``pdnstudy.audit.TABLE_COLUMNS``.

    ``keys``: ``{stage: key}`` of the variant audited (``pdnstudy.keys.stage_keys``).
    """
    tables = {t: stage_path("statistics", keys["statistics"], t) for t in STAT_TABLES if t != "summary"}
    return {
        **tables,
        "montecarlo_summary": stage_path("statistics", keys["statistics"], "summary"),
        "regulation": stage_path("regulation", keys["regulation"], "table"),
        "stability": stage_path("regulation", keys["regulation"], "stability"),
        "tuning_rule": stage_path("regulation", keys["regulation"], "tuning"),
        "disturbance": stage_path("disturbance", keys["disturbance"], "table"),
        "tracking": stage_path("tracking", keys["tracking"], "table"),
        "rbf_fit": stage_path("rbf", keys["rbf"], "fit"),
        "calibration": stage_path("calibration", keys["calibration"], "gains"),
    }
