# Final stage: the paper's tables and figures, the audit, and the reproduction report, under the config's
# reports_dir (reports/ for the default config). They show the default variant's results.
from pdnstudy.audit.causes import stand_in_axes  # the reading-space axes that vary a stand-in input
from pdnstudy.readings.page import PAGE_TABLES  # the reading-space tables the report pages read
from pdnstudy.report.table_rows import TABLE_ROWS  # what a row of each published table is (the HTML report's label)

TABLE_SOURCES = {
    **table_paths(KEY),  # the default's result tables (pdnstudy_workflow.registry.TABLES, in the report's order)
    "table2_literature": "data/table2_literature.csv",
    "sensitivity": f"results/sensitivity/{SENSITIVITY_KEY}/sensitivity.csv",
    # the audit over the default's draws and its margin curve (rule audit_draws)
    "draws": f"results/audit_draws/{DRAWS_KEY}/draws.csv",
    "draw_counts": f"results/audit_draws/{DRAWS_KEY}/count_range.csv",
    "margin_curve": f"results/audit_draws/{DRAWS_KEY}/margin_curve.csv",
}
TABLES = ("table1_parameters", *TABLE_SOURCES)
# The tables the default's audit read, whole (the published tables above keep only their contract columns):
# reports/audit_inputs/ lets anyone recompute every verdict from the committed files alone.
AUDIT_INPUTS = audit_table_paths(KEY)


rule tables:
    """The paper's tables and ours as CSV + Markdown, and the claims audit of the default config."""
    input:
        **TABLE_SOURCES,
        audit=default_file("audit", "audit"),
        **{f"audit_input_{t}": path for t, path in AUDIT_INPUTS.items()},
        claims="data/claims.yaml",
        # the evidence of the causes (pdnstudy.audit.causes): the reading space's, when it ran
        **({"claim_robustness": f"{REPORTS}/tables/claim_robustness.csv",
            "axis_reach": f"{REPORTS}/tables/axis_reach.csv"} if READINGS_ON else {}),
        manifests=[stage_path(stage, key, "manifest") for stage, key in KEY.items()],
        cfg=snapshot("plant", "definitions"),
        lib=lib("publish_tables"),
    output:
        **{f"{t}_csv": report(f"{REPORTS}/tables/{t}.csv", category="Tables", caption="../report/table.rst",
                              labels={"table": t, "a row": TABLE_ROWS.get(t, "see docs/architecture.md")}) for t in TABLES},
        **{f"{t}_md": f"{REPORTS}/tables/{t}.md" for t in TABLES},
        audit_csv=report(f"{REPORTS}/claims_audit.csv", category="Claims audit", caption="../report/claims_audit.rst"),
        audit_md=f"{REPORTS}/claims_audit.md",
        **{f"input_{t}": f"{REPORTS}/audit_inputs/{t}.csv" for t in AUDIT_INPUTS},
    params:
        tables=TABLES,
        audit_inputs=list(AUDIT_INPUTS),
        stand_in_axes=stand_in_axes(SPACE),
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
        png=report(f"{REPORTS}/figures/{{figure}}.png", category=lambda w: FIGURE_STAGE[w.figure],
                   labels=figure_report_labels, caption="../report/figure.rst"),
        pdf=f"{REPORTS}/figures/{{figure}}.pdf",
    wildcard_constraints:
        figure="|".join(FIGURE_NAMES),
    params:
        caption=figure_caption,
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/figure/{figure}.log",
    script:
        "../scripts/figures.py"


rule report_readme:
    """The reproduction report's pages (README.md, the headline, and the detail pages), every number read
    from the files above."""
    input:
        audit=f"{REPORTS}/claims_audit.csv",
        sensitivity=f"{REPORTS}/tables/sensitivity.csv",
        regulation=f"{REPORTS}/tables/regulation.csv",
        tracking=f"{REPORTS}/tables/tracking.csv",
        rbf_fit=f"{REPORTS}/tables/rbf_fit.csv",
        figures=expand(f"{REPORTS}/figures/{{f}}.png", f=FIGURE_NAMES),
        engines="data/engine_check.csv",
        draw_counts=f"{REPORTS}/tables/draw_counts.csv",
        margin_curve=f"{REPORTS}/tables/margin_curve.csv",
        **({f"readings_{t}": f"{REPORTS}/tables/{t}.csv" for t in PAGE_TABLES} if READINGS_ON else {}),
        cfg=snapshot(),
        lib=lib("report_readme"),
    output:
        # in the order of pdnstudy.report.pages.PAGES: the headline, then the detail pages
        **{page.removesuffix(".md").lower(): f"{REPORTS}/{page}" for page in REPORT_PAGES},
        # the HTML report's landing text (workflow/report/workflow.rst includes it)
        landing=f"{REPORTS}/report_landing.rst",
    params:
        figures=FIGURE_NAMES,
        tables=TABLES,
        n_axes=len(SPACE["axes"]) if READINGS_ON else 0,
        # the axis values the paper's own numbers pin (data/readings.yaml, a check's `implies`)
        pins=[{"check_id": c["id"], **c["implies"]} for c in SPACE["checks"] if "implies" in c] if READINGS_ON else [],
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/report_readme.log",
    script:
        "../scripts/report_readme.py"
