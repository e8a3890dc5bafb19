"""Stage `readings`: the reading space's tables, posterior and figures from every reading's audit
(``pdnstudy_workflow.readings.posterior_report``).

Under ``results/readings/<key>/`` (copied to the reports folder by the rule ``readings``): the tables of
``pdnstudy.readings.tables.PUBLISHED_TABLES`` and the figures ``figR1_readings_spec_curve`` (specification
curve, the most likely admissible reading marked) and ``figR2_readings_axis_effects`` (axis x family influence).
"""
import json
from pathlib import Path

import matplotlib.style

from pdnstudy import readings as R
from pdnstudy.dynamics.simulate import SimResult
from pdnstudy.io import write_csv
from pdnstudy.plots.output import save
from pdnstudy.plots.readings import axis_effects, specification_curve
from pdnstudy.readings.tables import PUBLISHED_TABLES
from pdnstudy_workflow.job import run_script
from pdnstudy_workflow.readings import load_likelihood, load_space, posterior_report, read_row_audits
from pdnstudy_workflow.verify import check_inputs, stage_keys_of


def main(sm, log):
    rows, settings = sm.params.rows, sm.params.settings
    space = load_space(sm.input.space, settings["axes"])
    audits = read_row_audits(rows)  # checked against their manifests
    cfg = json.loads(Path(sm.input.cfg).read_text())
    check_inputs([sm.input.series], stage_keys_of([sm.input.series]))  # the default regulation's, whole
    tables = posterior_report(cfg, space, rows, audits, Path(sm.input.claims).read_text(),
                              load_likelihood(sm.input.likelihood), SimResult.load(sm.input.series), settings)
    for name in PUBLISHED_TABLES:
        write_csv(tables[name], getattr(sm.output, name))
    table = tables["readings"]
    ok = table[table["admissible"].astype(bool)]
    best = str(ok.loc[ok["loglik"].idxmax(), "reading_id"]) if len(ok) and ok["loglik"].notna().any() else None
    with matplotlib.style.context(str(sm.input.style)):
        fig = specification_curve(R.verdict_matrix({rid: audits[rid] for rid in table["reading_id"]}),
                                  best_id=best, readings=table, space=space)
        save(fig, Path(sm.output.figR1_readings_spec_curve).with_suffix(""))
        fig = axis_effects(tables["axis_influence"], tables["family_robustness"])
        save(fig, Path(sm.output.figR2_readings_axis_effects).with_suffix(""))
    axes = tables["posterior_axes"]
    log.info("%d readings, %d admissible; most likely %s; identified axes: %s; SBC coverage %.2f; left out of "
             "the likelihood, no reading gives their number: %s", len(table), len(ok), best,
             ", ".join(sorted(set(axes.loc[axes["identified"].astype(bool), "axis"]))) or "none",
             float(tables["sbc"]["covered"].mean()) if len(tables["sbc"]) else float("nan"),
             ", ".join(tables["uninformative"]) or "none")


run_script(snakemake, main)  # noqa: F821
