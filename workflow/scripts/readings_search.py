"""Stage `readings_search_step`: one step of the search for the best-fitting reading
(``pdnstudy_workflow.readings.search_step``): the readings it needs next, or its result."""
import json
from pathlib import Path

from pdnstudy.io import write_json
from pdnstudy_workflow.job import run_script
from pdnstudy_workflow.readings import load_space, read_row_audits, search_step, without_variants


def main(sm, log):
    rows, settings = sm.params.rows, sm.params.settings
    space = load_space(sm.input.space, settings["axes"])
    cfg = without_variants(json.loads(Path(sm.input.cfg).read_text()))  # the snapshot leaves them out
    audits = read_row_audits(rows)  # checked against their manifests
    plan = search_step(cfg, space, rows, audits, step=int(sm.wildcards.n), max_rounds=settings["search_max_rounds"],
                       method=settings["search_method"], log=log)
    write_json(plan, sm.output.plan)
    result = plan["result"]
    log.info("search step %s from %s: %s", plan["step"], plan["start_id"],
             (f"done, best {result['best_id']} (distance {-result['score']:.3g})"
              if result and result["score"] is not None else "done, no admissible reading" if result
              else f"{len(plan['to_run'])} to run"))


run_script(snakemake, main)  # noqa: F821
