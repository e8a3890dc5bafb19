"""Stage `audit`: hold every claim of the paper against one key's results, under the configured metric
definitions (``pdnstudy.audit.definitions``).

A job audits one key (rule ``audit``: the default, the config's variants and draws) or a batch of keys (the
reading space's ``audit_batch_*`` rules, ``workflow/rules/audit.smk``): each key's ``audit.csv`` and manifest are
the same either way (``tests/workflow/test_audit_batch.py``); a batch reads the claims once, each input table once
and checks each input stage's manifest once, so an audit costs its claims' evaluation and little else.
"""

from __future__ import annotations

import functools

from pdnstudy.audit import load_claims, load_margins, run_audit, verdict_counts
from pdnstudy.audit.definitions import apply_definitions, claims_under
from pdnstudy.io import read_csv, write_csv
from pdnstudy_workflow.layout import audit_table_paths, stage_path
from pdnstudy_workflow.verify import check_inputs, finish_job, start_job, write_manifest

#: The stage's registry entry (pdnstudy_workflow.registry reads it from this file, without importing it).
STAGE = {
    "rank": 100,
    # the definitions of the metrics it reads (pdnstudy.dynamics.metric_bank): a definition reading is a new audit
    # only (and the files data/claims.yaml and data/margins.yaml, inputs of the rule)
    "config": ("definitions",),
    "inputs": ("statistics", "regulation", "disturbance", "tracking", "rbf", "calibration"),
    "files": {"audit": "audit.csv"},
    "rule": "audit",
    # keys per job of the reading space's batch rules (audit_batch_*): ~50 audits amortise a job's reads and
    # Snakemake's scheduling of it while leaving ~15 jobs to share the cores
    "batch": 48,
}


def audit_of(record: dict, read, claims: list, margins: dict):
    """One key's audit (``record``: its stage record) from the tables ``read(path)`` returns."""
    tables = {name: read(path) for name, path in audit_table_paths(record["inputs"]).items()}
    # the statistics of every measured definition are in the tables; the claims read the configured one
    tables = apply_definitions(tables, record["config"]["definitions"])
    return run_audit(claims_under(claims, record["config"]["definitions"]), tables, margins)


def run(job) -> None:
    if "records" in job.params.keys():
        return run_batch(job)
    _, log = start_job(job)
    claims, margins = load_claims(job.input.claims), load_margins(job.input.margins)
    audit = audit_of(job.params.record, read_csv, claims, margins)
    write_csv(audit, job.output.audit)
    finish_job(job, {"claims": len(audit)})
    log.info("%s", verdict_counts(audit))


def run_batch(job) -> None:
    """The audits of the batch's keys (``params.records``), each written with its manifest as a keyed job's."""
    log, records = job.logger, job.params.records
    outputs = set(map(str, job.output))
    claims, margins = load_claims(job.input.claims), load_margins(job.input.margins)
    read = functools.cache(read_csv)  # the frames are shared read-only: apply_definitions and the audit copy
    checked: set = set()
    for i, rec in enumerate(records, 1):
        for stage, key in rec["inputs"].items():  # each input stage's manifest and files once per batch
            if (stage, key) not in checked:
                check_inputs(list(job.input), {stage: key})
                checked.add((stage, key))
        paths = {name: stage_path("audit", rec["key"], name) for name in ("audit", "manifest")}
        if not set(paths.values()) <= outputs:
            raise RuntimeError(f"the batch's outputs do not list {sorted(set(paths.values()) - outputs)}")
        audit = audit_of(rec, read, claims, margins)
        write_csv(audit, paths["audit"])
        write_manifest(paths["manifest"], rec, job.rule, {"audit": paths["audit"]}, {"claims": len(audit)})
        log.info("audit %d of %d: key %s, %s", i, len(records), rec["key"], verdict_counts(audit))
