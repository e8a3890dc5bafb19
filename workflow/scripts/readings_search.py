"""Stage `readings_search_step`: one batch of the search for the best-fitting reading.

Replays the search (``pdnstudy.readings.search_frontier``) from the design's best reading on every
audit run so far and writes the readings it needs next (``to_run``), or its result (``done``).
A candidate whose merged config fails ``check_config`` cannot run: it enters the search with an
empty audit (it reproduces nothing) and is listed under ``invalid``.
"""
import json
from pathlib import Path

import pandas as pd

from pdnstudy import readings as R
from pdnstudy.io import write_json
from pdnstudy.readings_dag import json_reading, load_space, read_row_audits, reading_valid, without_variants
from pdnstudy.stages.job import run_script


def main(sm, log):
    rows, settings = sm.params.rows, sm.params.settings
    space = load_space(sm.input.space, sm.params.settings["axes"])
    cfg = without_variants(json.loads(Path(sm.input.cfg).read_text()))  # the snapshot leaves them out
    audits = read_row_audits(rows)  # checked against their manifests
    empty = pd.DataFrame(columns=["claim_id", "verdict", "kind"])
    design = {r["reading_id"]: audits[r["reading_id"]] for r in rows if r["role"] != "search"}
    start_id = R.best_reading(design)
    start = next(r["reading"] for r in rows if r["reading_id"] == start_id)
    invalid: dict[str, dict] = {}
    while True:   # each pass either finishes or meets only candidates that cannot run
        to_run, result = R.search_frontier(space, start, {**audits, **{k: empty for k in invalid}},
                                           max_rounds=settings["search_max_rounds"], method=settings["search_method"])
        runnable = {}
        for reading in to_run:
            canon = R.canonical_reading(space, reading)
            rid = R.reading_id(space, canon)
            if reading_valid(cfg, space, canon):
                runnable[rid] = canon
            else:
                invalid[rid] = canon
                log.info("search candidate %s cannot run: its config fails check_config", rid)
        if runnable or result is not None:
            break
    plan = {"step": int(sm.wildcards.n), "start_id": start_id, "done": result is not None,
            "to_run": [{"reading_id": rid, "role": "search", "reading": json_reading(r)}
                       for rid, r in runnable.items()],
            "invalid": sorted(invalid), "result": result and {**result, "best": json_reading(result["best"])}}
    write_json(plan, sm.output.plan)
    log.info("search step %s from %s: %s", plan["step"], start_id,
             f"done, best {result['best_id']} ({result['score']} reproduced)" if result else f"{len(runnable)} to run")


run_script(snakemake, main)  # noqa: F821
