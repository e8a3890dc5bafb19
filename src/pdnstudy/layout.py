"""Where the workflow keeps its results (shared by the Snakemake rules and the CLI)."""

from __future__ import annotations

STAT_TABLES = ("summary", "lilliefors", "kruskal_wallis", "dunn", "paired", "improvement", "robustness",
               "pairwise")
NETWORK = "results/rbf/network.json"


def audit_table_paths(variant: str = "default", tracking_variant: str = "default",
                      regulation_variant: str = "default") -> dict[str, str]:
    """Result tables the audit reads, keyed as in ``pdnstudy.audit.TABLE_COLUMNS``.

    ``tracking_variant`` / ``regulation_variant``: whose output those stages use for ``variant``
    (``config.effective_variant``).
    """
    tables = {t: f"results/{variant}/stats/{t}.csv" for t in STAT_TABLES if t != "summary"}
    return {
        **tables,
        "montecarlo_summary": f"results/{variant}/stats/summary.csv",
        "regulation": f"results/{regulation_variant}/regulation/regulation.csv",
        "stability": f"results/{regulation_variant}/regulation/stability.csv",
        "tuning_rule": f"results/{regulation_variant}/regulation/tuning_rule.csv",
        "disturbance": "results/disturbance/disturbance.csv",
        "tracking": f"results/{tracking_variant}/tracking/tracking.csv",
        "rbf_fit": "results/rbf/rbf_fit.csv",
        "calibration": "results/calibration/gains.csv",
    }
