"""Where the workflow keeps its results (shared by the Snakemake rules and the CLI)."""

from __future__ import annotations

STAT_TABLES = ("summary", "lilliefors", "kruskal_wallis", "dunn", "paired", "improvement", "robustness")
NETWORK = "results/rbf/network.json"


def audit_table_paths(variant: str = "default", tracking_variant: str = "default") -> dict[str, str]:
    """Result tables the audit reads, keyed as in ``pdnstudy.audit.TABLE_COLUMNS``."""
    tables = {t: f"results/{variant}/stats/{t}.csv" for t in STAT_TABLES if t != "summary"}
    return {
        **tables,
        "montecarlo_summary": f"results/{variant}/stats/summary.csv",
        "regulation": "results/regulation/regulation.csv",
        "stability": "results/regulation/stability.csv",
        "tuning_rule": "results/regulation/tuning_rule.csv",
        "disturbance": "results/disturbance/disturbance.csv",
        "tracking": f"results/{tracking_variant}/tracking/tracking.csv",
        "rbf_fit": "results/rbf/rbf_fit.csv",
    }
