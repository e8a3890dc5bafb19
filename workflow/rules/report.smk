# Final stage: the paper's tables and figures, the audit, and the reproduction report, under reports/.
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


rule figure:
    """One paper figure as PNG (in the report, under its stage) and PDF; each reruns alone."""
    input:
        unpack(figure_inputs),
    output:
        png=report("reports/figures/{figure}.png", category=lambda w: FIGURE_STAGE[w.figure],
                   labels={"figure": "{figure}"}, caption="../report/figure.rst"),
        pdf="reports/figures/{figure}.pdf",
    wildcard_constraints:
        figure="|".join(FIGURE_NAMES),
    params:
        cfg=lambda w: config_subset(config, FIGURES[w.figure].config),
        caption=figure_caption,
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/figures/{figure}.log",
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
        figures=expand("reports/figures/{f}.png", f=FIGURE_NAMES),
        lib=lib("report"),
    output:
        readme="reports/README.md",
    params:
        cfg=config,
        figures=FIGURE_NAMES,
        tables=TABLES,
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/report.log",
    script:
        "../scripts/report_readme.py"
