# Final stage: the paper's tables and figures, the audit, and the reproduction report, under reports/.
FIGURES = ("fig01a_arm", "fig01b_workspace", "fig02_gains", "fig03_regulation", "fig04_torques_speeds",
           "fig05_montecarlo_bands", "fig06_boxplots", "fig07_disturbance", "fig08_tracking")
FIGURE_STAGE = {"fig01a_arm": "1 Model", "fig01b_workspace": "2 Calibration and RBF", "fig02_gains": "2 Calibration and RBF",
                "fig03_regulation": "3 Regulation", "fig04_torques_speeds": "3 Regulation",
                "fig05_montecarlo_bands": "4 Monte Carlo", "fig06_boxplots": "4 Monte Carlo",
                "fig07_disturbance": "5 Disturbance", "fig08_tracking": "6 Tracking"}
TABLE_SOURCES = {
    "regulation": "results/default/regulation/regulation.csv",
    "montecarlo_summary": "results/default/stats/summary.csv",
    **{t: f"results/default/stats/{t}.csv" for t in STAT_TABLES if t != "summary"},
    "disturbance": "results/disturbance/disturbance.csv",
    "tracking": "results/default/tracking/tracking.csv",
    "calibration": "results/calibration/gains.csv",
    "rbf_fit": "results/rbf/rbf_fit.csv",
    "rbf_validation": "results/rbf/validation.csv",
    "tuning_rule": "results/default/regulation/tuning_rule.csv",
    "stability": "results/default/regulation/stability.csv",
    "table2_literature": "data/table2_literature.csv",
    "sensitivity": "results/sensitivity.csv",
}
TABLES = ("table1_parameters", *TABLE_SOURCES)


rule tables:
    """The paper's tables and ours as CSV + Markdown, and the claims audit of the default config."""
    input:
        **TABLE_SOURCES,
        audit="results/default/audit.csv",
        lib=lib("tables", "audit"),
    output:
        **{f"{t}_csv": report(f"reports/tables/{t}.csv", category="Tables", labels={"table": t}) for t in TABLES},
        **{f"{t}_md": f"reports/tables/{t}.md" for t in TABLES},
        audit_csv=report("reports/claims_audit.csv", category="Claims audit", caption="../report/claims_audit.rst"),
        audit_md="reports/claims_audit.md",
    params:
        cfg=sections(config, "plant"),
        tables=TABLES,
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/tables.log",
    script:
        "../scripts/publish_tables.py"


rule figures:
    """One PNG and one PDF per paper figure."""
    input:
        points="results/workspace/points.csv",
        network="results/rbf/network.json",
        regulation_series="results/default/regulation/timeseries.npz",
        regulation_table="results/default/regulation/regulation.csv",
        bands="results/default/montecarlo/bands.npz",
        trials="results/default/montecarlo/trials.csv",
        disturbance_series="results/disturbance/timeseries.npz",
        tracking_series="results/default/tracking/timeseries.npz",
        tracking_table="results/default/tracking/tracking.csv",
        owl="results/default/tracking/owl.csv",
        claims="data/claims.yaml",
        style="workflow/report/pdnstudy.mplstyle",
        lib=lib("plots", "model", "rbf"),
    output:
        **{f"{f}_{ext}": report(f"reports/figures/{f}.{ext}", category=FIGURE_STAGE[f], labels={"figure": f},
                                                caption=f"../report/{f}.rst")
           if ext == "png" else f"reports/figures/{f}.{ext}" for f in FIGURES for ext in ("png", "pdf")},
    params:
        cfg=sections(config, "plant", "calibration", "workspace", "regulation", "montecarlo", "disturbance", "rbf"),
        figures=FIGURES,
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/figures.log",
    script:
        "../scripts/figures.py"


rule report_readme:
    """reports/README.md: the reproduction report, every number read from the files above."""
    input:
        audit="reports/claims_audit.csv",
        sensitivity="reports/tables/sensitivity.csv",
        regulation="reports/tables/regulation.csv",
        tracking="reports/tables/tracking.csv",
        rbf_fit="reports/tables/rbf_fit.csv",
        figures=expand("reports/figures/{f}.png", f=FIGURES),
        lib=lib("report"),
    output:
        readme="reports/README.md",
    params:
        cfg=config,
        figures=FIGURES,
        tables=TABLES,
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/report.log",
    script:
        "../scripts/report_readme.py"
