"""Stage `readings`: the reading space's tables and figures from every reading's audit.

Under ``results/readings/<key>/`` (copied to the reports folder by the rule ``readings``): the tables of
``pdnstudy.readings.report_tables`` (``readings``, ``claim_robustness``, ``family_robustness``,
``axis_influence``, ``joint_inconsistency``, ``refutations``, ``seed_replicates``, ``axis_reach``,
``reading_fit``),
``readings_search.csv`` (the search for the best-fitting admissible reading, one row),
``best_reading_audit.csv`` (that reading's whole audit) and the figures ``figR1_readings_spec_curve``
(specification curve) and ``figR2_readings_axis_effects`` (axis x family influence).
"""
import json
from pathlib import Path

import matplotlib.style
import pandas as pd

from pdnstudy import readings as R
from pdnstudy.io import write_csv
from pdnstudy.plots.output import save
from pdnstudy.plots.readings import axis_effects, specification_curve
from pdnstudy_workflow.job import run_script
from pdnstudy_workflow.readings import load_space, read_row_audits


def main(sm, log):
    rows = sm.params.rows
    space = load_space(sm.input.space, sm.params.settings["axes"])
    audits = read_row_audits(rows)  # checked against their manifests
    plan = json.loads(Path(sm.input.plan).read_text())
    if not plan["done"]:
        raise ValueError(f"{sm.input.plan}: the search is not complete")
    result = plan["result"]
    tables = R.report_tables(space, rows, audits, settings=sm.params.settings, converged=bool(result["converged"]))
    # the sample left out what its plan says, by the rule axis_reach states (one source: refuted_by)
    reach = tables["axis_reach"][tables["axis_reach"]["sample_pruned"].astype(bool)]
    pruned = set(zip(reach["axis"], reach["value"]))
    planned = {(a, v) for a, vs in json.loads(Path(sm.input.sample).read_text())["pruned"].items() for v in vs}
    if pruned != planned:
        raise ValueError(f"{sm.input.sample}: the sample left out {sorted(planned)}, but the audits refute "
                         f"{sorted(pruned)} one at a time (a stale sample plan: rerun readings_sample)")
    n_design = sum(r["role"] != "search" for r in rows)
    best = tables["readings"].set_index("reading_id").loc[result["best_id"]] if result["best_id"] in audits else None
    tables["readings_search"] = pd.DataFrame([{
        "method": sm.params.settings["search_method"], "max_rounds": sm.params.settings["search_max_rounds"],
        "rounds": result["rounds"], "start_id": result["start_id"],
        "start_distance": -result["start_score"] if result["start_score"] is not None else float("nan"),
        "best_id": result["best_id"],
        "best_distance": -result["score"] if result["score"] is not None else float("nan"), "n_design": n_design,
        "n_search_extra": len(rows) - n_design, "n_evaluated": len(result["evaluated"]),
        "n_invalid": len(plan["invalid"]), "path": " > ".join(result["path"]),
        "best_label": best["label"] if best is not None else "", "converged": bool(result["converged"]),
        "n_starts": len(result.get("starts", [])) or 1,
        "start_ends": " ; ".join(f"{s['start_id']} > {s['best_id']}" for s in result.get("starts", []))}])
    tables["best_reading_audit"] = audits[result["best_id"]]  # the best-fitting reading's whole audit
    for name, df in tables.items():
        write_csv(df, getattr(sm.output, name))
    table = tables["readings"]
    with matplotlib.style.context(str(sm.input.style)):
        fig = specification_curve(R.verdict_matrix({rid: audits[rid] for rid in table["reading_id"]}),
                                  best_id=result["best_id"], readings=table, space=space)
        save(fig, Path(sm.output.figR1_readings_spec_curve).with_suffix(""))
        fig = axis_effects(tables["axis_influence"], tables["family_robustness"])
        save(fig, Path(sm.output.figR2_readings_axis_effects).with_suffix(""))
    rob = tables["claim_robustness"]
    log.info("%d readings (%d searched beyond the design), %d admissible; best %s; %d of %d claims depend on the "
             "reading", len(table), len(rows) - n_design, int(table["admissible"].sum()), result["best_id"],
             int((rob["robustness"] == R.DEPENDS).sum()), len(rob))


run_script(snakemake, main)  # noqa: F821
