# Final stage: the paper's tables and figures, the audit, and the reproduction report, under reports/.
from pdnstudy.figures import FIGURE_NAMES, FIGURE_STAGE, FIGURES, config_subset

# The files behind each input name of the figure registry (pdnstudy.figures.INPUT_KINDS).
FIGURE_INPUT_PATHS = {
    "points": "results/workspace/points.csv",
    "network": "results/rbf/network.json",
    "regulation_series": "results/default/regulation/timeseries.npz",
    "regulation_table": "results/default/regulation/regulation.csv",
    "bands": "results/default/montecarlo/bands.npz",
    "trials": "results/default/montecarlo/trials.csv",
    "disturbance_series": "results/disturbance/timeseries.npz",
    "tracking_series": "results/default/tracking/timeseries.npz",
    "tracking_table": "results/default/tracking/tracking.csv",
    "owl": "results/default/tracking/owl.csv",
    "claims": "data/claims.yaml",
}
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


def figure_inputs(wildcards):
    """What one figure reads (its registry entry's inputs), its style, and the code that draws it."""
    spec = FIGURES[wildcards.figure]
    code = ["figures", "plots/__init__", "plots/style", "plots/panels", "plots/output", f"plots/{spec.module}",
            "model", "rbf", "simulate"]
    return {**{k: FIGURE_INPUT_PATHS[k] for k in spec.inputs}, "style": "workflow/report/pdnstudy.mplstyle",
            "lib": lib(*code)}


def figure_caption(wildcards):
    """The figure's caption (workflow/report/<figure>.rst), passed to the report through ../report/figure.rst."""
    return Path(workflow.basedir, "workflow/report", f"{wildcards.figure}.rst").read_text()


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
