"""The reading space's audits in batches (rules audit_batch_*, pdnstudy_workflow.stages.audit.run_batch): the
batches cover every key once, and a key's files are the same bytes whether its batch or the one-key rule wrote
them."""

from __future__ import annotations

import json
import logging
import shutil
from pathlib import Path
from types import SimpleNamespace

import pytest

from helpers_pipeline import TEST_CONFIG, summary_outputs
from pdnstudy_workflow.layout import audit_batches, audit_table_paths, stage_path
from pdnstudy_workflow.registry import STAGES
from pdnstudy_workflow.stages import audit as audit_stage
from pdnstudy_workflow.workers import Files  # what a job body reads of Snakemake's named lists

RECORD_FIELDS = ("stage", "config", "inputs", "key")


def _rec(key, stat):
    return {"stage": "audit", "key": key, "config": {}, "inputs": {"statistics": stat}}


def test_batches_cover_every_key_once_grouped_by_statistics_and_bounded_in_size():
    recs = {f"{i:012x}": _rec(f"{i:012x}", "s1" if i % 3 else "s2") for i in range(23)}
    batches = audit_batches(recs, 5)
    flat = [k for keys in batches.values() for k in keys]
    assert sorted(flat) == sorted(recs) and len(flat) == len(set(flat))
    assert all(1 <= len(keys) <= 5 for keys in batches.values())
    for name, keys in batches.items():  # one statistics key per batch, named after it
        assert {recs[k]["inputs"]["statistics"] for k in keys} == {name.split("_")[0]}
    assert len(batches) == 2 + 3  # s2: 8 keys -> 2 batches; s1: 15 keys -> 3
    # a key added to one group leaves the other group's batches as they were
    more = {**recs, "f" * 12: _rec("f" * 12, "s2")}
    assert {n: k for n, k in audit_batches(more, 5).items() if "s1" in n} == \
        {n: k for n, k in batches.items() if "s1" in n}


def _manifest(root: Path, key: str) -> dict:
    return json.loads((root / stage_path("audit", key, "manifest")).read_text())


@pytest.mark.slow
def test_a_batch_writes_each_key_as_the_one_key_rule_does(completed_run, tmp_path, monkeypatch):
    """Keys the one-key rule wrote, and keys a batch wrote, audited again by one batch in another order: the same
    audit bytes and the same manifest (but for the rule named in it)."""
    audits = sorted(p.parent.name for p in (completed_run / "results/audit").glob("*/audit.csv"))
    written = {k: _manifest(completed_run, k)["written_by"] for k in audits}
    single = [k for k, r in written.items() if r == "audit"]
    batched = [k for k, r in written.items() if r.startswith("audit_batch_")]
    assert single and batched, written  # the .test run has both kinds
    keys = [*batched[:3], *single[:2]][::-1]
    records = [{f: _manifest(completed_run, k)[f] for f in RECORD_FIELDS} for k in keys]
    # a copy of the run's results, without the audits to be written again
    shutil.copytree(completed_run / "results", tmp_path / "results",
                    ignore=shutil.ignore_patterns("audit", "readings", "benchmarks"))
    monkeypatch.chdir(tmp_path)
    inputs = sorted({p for r in records for p in audit_table_paths(r["inputs"]).values()})
    outputs = [stage_path("audit", k, n) for k in keys for n in ("audit", "manifest")]
    for p in outputs:
        Path(p).parent.mkdir(parents=True, exist_ok=True)
    repo_data = Path(audit_stage.__file__).parents[3] / "data"
    named = {"claims": str(repo_data / "claims.yaml"), "margins": str(repo_data / "margins.yaml")}
    job = SimpleNamespace(input=Files([*inputs, *named.values()], named), output=Files(outputs),
                          params=Files([records], {"records": records}), rule="audit_batch_test",
                          logger=logging.getLogger("test_audit_batch"))
    audit_stage.run(job)
    for k in keys:
        assert Path(stage_path("audit", k, "audit")).read_bytes() == \
            (completed_run / stage_path("audit", k, "audit")).read_bytes(), k
        new, old = _manifest(tmp_path, k), _manifest(completed_run, k)
        assert new.pop("written_by") == "audit_batch_test"
        old.pop("written_by")
        assert new == old, k


@pytest.mark.slow
def test_every_batched_audit_is_a_declared_output_that_summary_lists(completed_run):
    """`snakemake --summary` names a batch rule for every audit a batch wrote, and the one-key rule for the rest."""
    rows = {path: rule for path, rule in summary_outputs(completed_run, "--configfile", TEST_CONFIG)
            if path.startswith("results/audit/")}
    audits = {p: r for p, r in rows.items() if p.endswith("/audit.csv")}
    assert audits and set(audits.values()) <= {"audit"} | {r for r in audits.values() if r.startswith("audit_batch_")}
    for path, rule in audits.items():
        assert _manifest(completed_run, Path(path).parent.name)["written_by"] == rule, path
    assert any(r.startswith("audit_batch_") for r in audits.values())
    assert STAGES["audit"].batch > 1
