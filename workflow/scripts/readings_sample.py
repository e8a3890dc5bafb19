"""Stage `readings_sample`: the design's second stage (``pdnstudy_workflow.readings.sample_plan``): the balanced
sample of the plausible readings, without the values that the first stage's audits refute one at a time."""
import json
from pathlib import Path

from pdnstudy.checks import load_schema
from pdnstudy.io import write_json
from pdnstudy_workflow.job import run_script
from pdnstudy_workflow.readings import load_space, read_row_audits, sample_plan, without_variants


def main(sm, log):
    rows, settings = sm.params.rows, sm.params.settings
    space = load_space(sm.input.space, settings["axes"])
    cfg = without_variants(json.loads(Path(sm.input.cfg).read_text()))  # the snapshot leaves them out
    audits = read_row_audits(rows)  # checked against their manifests
    plan = sample_plan(cfg, space, rows, audits, load_schema())
    write_json(plan, sm.output.plan)
    pruned = "; ".join(f"{a}: {', '.join(v)}" for a, v in plan["pruned"].items()) or "none"
    log.info("sample of %d readings; left out, refuted one at a time: %s", len(plan["to_run"]), pruned)


run_script(snakemake, main)  # noqa: F821
