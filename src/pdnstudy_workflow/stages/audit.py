"""Stage `audit`: hold every claim of the paper against one key's results, under the configured metric
definitions (``pdnstudy.audit.definitions``)."""

from __future__ import annotations

from pdnstudy.audit import load_claims, load_margins, run_audit, verdict_counts
from pdnstudy.audit.definitions import apply_definitions, claims_under
from pdnstudy.io import read_csv, write_csv
from pdnstudy_workflow.verify import finish_job, start_job

#: The stage's registry entry (pdnstudy_workflow.registry reads it from this file, without importing it).
STAGE = {
    "rank": 100,
    # the definitions of the metrics it reads (pdnstudy.dynamics.metric_bank): a definition reading is a new audit
    # only (and the files data/claims.yaml and data/margins.yaml, inputs of the rule)
    "config": ("definitions",),
    "inputs": ("statistics", "regulation", "disturbance", "tracking", "rbf", "calibration"),
    "files": {"audit": "audit.csv"},
    "rule": "audit",
}


def run(job) -> None:
    cfg, log = start_job(job)
    inp = job.input
    skip = {"claims", "margins", "lib", "manifests"}
    tables = {name: read_csv(path) for name, path in inp.items() if name not in skip}
    # the statistics of every measured definition are in the tables; the claims read the configured one
    tables = apply_definitions(tables, cfg["definitions"])
    claims, margins = claims_under(load_claims(inp.claims), cfg["definitions"]), load_margins(inp.margins)
    audit = run_audit(claims, tables, margins)
    write_csv(audit, job.output.audit)
    finish_job(job, {"claims": len(audit)})
    log.info("%s", verdict_counts(audit))
