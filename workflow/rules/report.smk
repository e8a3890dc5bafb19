# Final stage: the paper's tables and figures, the audit, and the reproduction report, under the config's
# reports_dir (reports/ for the default config). They show the default variant's results.
FIGURES = ("fig01a_arm", "fig01b_workspace", "fig02_gains", "fig03_regulation", "fig04_torques_speeds",
           "fig05_montecarlo_bands", "fig06_boxplots", "fig07_disturbance", "fig08_tracking")
FIGURE_STAGE = {"fig01a_arm": "1 Model", "fig01b_workspace": "2 Calibration and RBF", "fig02_gains": "2 Calibration and RBF",
                "fig03_regulation": "3 Regulation", "fig04_torques_speeds": "3 Regulation",
                "fig05_montecarlo_bands": "4 Monte Carlo", "fig06_boxplots": "4 Monte Carlo",
                "fig07_disturbance": "5 Disturbance", "fig08_tracking": "6 Tracking"}
TABLE_SOURCES = {
    "regulation": default_file("regulation", "table"),
    "montecarlo_summary": default_file("statistics", "summary"),
    **{t: default_file("statistics", t) for t in STAT_TABLES if t != "summary"},
    "disturbance": default_file("disturbance", "table"),
    "tracking": default_file("tracking", "table"),
    "calibration": default_file("calibration", "gains"),
    "rbf_fit": default_file("rbf", "fit"),
    "rbf_validation": default_file("rbf", "validation"),
    "tuning_rule": default_file("regulation", "tuning"),
    "stability": default_file("regulation", "stability"),
    "table2_literature": "data/table2_literature.csv",
    "sensitivity": f"results/sensitivity/{SENSITIVITY_KEY}/sensitivity.csv",
}
TABLES = ("table1_parameters", *TABLE_SOURCES)


rule tables:
    """The paper's tables and ours as CSV + Markdown, and the claims audit of the default config."""
    input:
        **TABLE_SOURCES,
        audit=default_file("audit", "audit"),
        manifests=[stage_path(stage, key, "manifest") for stage, key in KEY.items()],
        cfg=snapshot("plant"),
        lib=lib("publish_tables"),
    output:
        **{f"{t}_csv": report(f"{REPORTS}/tables/{t}.csv", category="Tables", labels={"table": t}) for t in TABLES},
        **{f"{t}_md": f"{REPORTS}/tables/{t}.md" for t in TABLES},
        audit_csv=report(f"{REPORTS}/claims_audit.csv", category="Claims audit", caption="../report/claims_audit.rst"),
        audit_md=f"{REPORTS}/claims_audit.md",
    params:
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
        points=default_file("workspace", "points"),
        network=default_file("rbf", "network"),
        regulation_series=default_file("regulation", "series"),
        regulation_table=default_file("regulation", "table"),
        bands=default_file("montecarlo", "bands"),
        trials=default_file("montecarlo", "trials"),
        disturbance_series=default_file("disturbance", "series"),
        tracking_series=default_file("tracking", "series"),
        tracking_table=default_file("tracking", "table"),
        owl=default_file("tracking", "owl"),
        claims="data/claims.yaml",
        style="workflow/report/pdnstudy.mplstyle",
        lib=lib("figures"),
    output:
        **{f"{f}_{ext}": report(f"{REPORTS}/figures/{f}.{ext}", category=FIGURE_STAGE[f], labels={"figure": f},
                                                caption=f"../report/{f}.rst")
           if ext == "png" else f"{REPORTS}/figures/{f}.{ext}" for f in FIGURES for ext in ("png", "pdf")},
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
    """The reproduction report (README.md of the reports folder), every number read from the files above."""
    input:
        audit=f"{REPORTS}/claims_audit.csv",
        sensitivity=f"{REPORTS}/tables/sensitivity.csv",
        regulation=f"{REPORTS}/tables/regulation.csv",
        tracking=f"{REPORTS}/tables/tracking.csv",
        rbf_fit=f"{REPORTS}/tables/rbf_fit.csv",
        figures=expand(f"{REPORTS}/figures/{{f}}.png", f=FIGURES),
        cfg=snapshot(),
        lib=lib("report_readme"),
    output:
        readme=f"{REPORTS}/README.md",
    params:
        figures=FIGURES,
        tables=TABLES,
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/report.log",
    script:
        "../scripts/report_readme.py"
