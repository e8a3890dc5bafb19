"""Stage `report`: the report's pages (README.md, the headline, and its detail pages) from the tables."""
import json
import platform
from importlib.metadata import version
from pathlib import Path

from pdnstudy import __version__
from pdnstudy.config import config_hash
from pdnstudy.io import read_csv, write_text
from pdnstudy.readings.page import PAGE_TABLES
from pdnstudy.report.engines import engine_check_line, read_engine_table
from pdnstudy.report.headline import landing_rst
from pdnstudy.report.pages import PAGES, render_pages, report_settings, what_ran
from pdnstudy_workflow.job import run_script


def main(sm, log):
    inp = sm.input
    cfg = json.loads(Path(inp.cfg).read_text())
    # The committed report names the package version and the config hash; the exact commit goes to
    # Snakemake's own log (the Snakefile's onstart), so a run never makes the checkout look dirty.
    packages = ["numpy", "scipy", "pandas", "statsmodels", "scikit-posthocs", "snakemake", "matplotlib"]
    run_info = {"config hash": config_hash(cfg), "seed": cfg["seed"], "pdnstudy version": __version__,
                "python": platform.python_version(), **{p: version(p) for p in packages},
                "independent engines": engine_check_line(read_engine_table(inp.engines)),
                "Monte Carlo": f"{cfg['montecarlo']['trials']} trials x "
                               f"{len(cfg['montecarlo']['setpoints_deg'])} set-points, "
                               f"{cfg['montecarlo']['mode']} mode, sd {cfg['montecarlo']['rel_sd']}, "
                               f"bound {cfg['montecarlo']['rel_bound']}, horizon {cfg['montecarlo']['horizon_s']} s"}
    readings = None
    if "readings_readings" in inp.keys():  # the reading space ran (config readings.run)
        readings = {t: read_csv(inp[f"readings_{t}"]) for t in PAGE_TABLES}
        readings.update(n_axes=sm.params.n_axes, robust_fraction=cfg["readings"]["robust_fraction"],
                        pins=list(sm.params.pins))
    audit, settings = read_csv(inp.audit), report_settings(cfg)
    pages = render_pages(audit=audit, sensitivity=read_csv(inp.sensitivity),
                         regulation=read_csv(inp.regulation), tracking=read_csv(inp.tracking),
                         rbf_fit=read_csv(inp.rbf_fit), run_info=run_info, figures=list(sm.params.figures),
                         tables=list(sm.params.tables), settings=settings,
                         variants={v: cfg["sensitivity"]["variants"][v] for v in cfg["sensitivity"]["run"]},
                         readings=readings, draw_counts=read_csv(inp.draw_counts),
                         margin_curve=read_csv(inp.margin_curve))
    for name in PAGES:
        path = sm.output[name.removesuffix(".md").lower()]
        write_text(pages[name], path)
        log.info("wrote %s (%d lines)", path, pages[name].count("\n"))
    write_text(landing_rst(audit, what_ran(settings)), sm.output.landing)


run_script(snakemake, main)  # noqa: F821
