"""The reading space's batches (pdnstudy.batch): each stage key runs in exactly one batch, a batch
waits for the batches whose keys it reads, and the runner leaves nothing half-written."""

import hashlib
import json
import logging
import os

import pytest

from pdnstudy import batch as B


def _rec(key, **inputs):
    return {"key": key, "inputs": inputs}


def _records():
    """Three readings over a shared calibration; r1 and r2 share their Monte Carlo (and statistics)."""
    def reading(mc, stats, audit, track):
        return {"calibration": _rec("cal0"), "montecarlo": _rec(mc, calibration="cal0"),
                "tracking": _rec(track, calibration="cal0"),
                "statistics": _rec(stats, montecarlo=mc),
                "audit": _rec(audit, statistics=stats, tracking=track)}
    return {"default": reading("mc0", "st0", "au0", "tr0"), "r1": reading("mc1", "st1", "au1", "tr0"),
            "r2": reading("mc1", "st1", "au2", "tr2"), "r3": reading("mc3", "st3", "au3", "tr2")}


def _rows(*ids):
    return [{"reading_id": r} for r in ids]


def test_each_key_runs_once_in_the_first_batch_that_needs_it():
    recs = _records()
    base = {(s, r["key"]) for s, r in recs["default"].items()}
    batches = B.plan_batches(_rows("default", "r1", "r2", "r3"), recs, base, size=2)
    keys = [tuple(p) for b in batches for p in b["keys"]]
    assert len(keys) == len(set(keys))  # no key in two batches
    # every key a reading needs beyond the default's is in some batch
    assert set(keys) == {(s, r["key"]) for rid in ("r1", "r2", "r3") for s, r in recs[rid].items()} - base
    first, second = batches
    assert first["readings"] == ["default", "r1"] and second["readings"] == ["r2", "r3"]
    assert ("montecarlo", "mc1") in {tuple(p) for p in first["keys"]}
    assert ("montecarlo", "mc1") not in {tuple(p) for p in second["keys"]}  # r2 reuses r1's
    # r2's statistics (st1) is r1's: the second batch reads the first one's keys only through audit au2's
    # statistics input, so it needs the first batch
    assert second["needs"] == [first["id"]]
    assert first["needs"] == []


def test_keys_come_in_stage_order_and_ids_are_content_addresses():
    recs = _records()
    base = {(s, r["key"]) for s, r in recs["default"].items()}
    (b,) = B.plan_batches(_rows("r3"), recs, base, size=5)
    stages = [p[0] for p in b["keys"]]
    assert stages == sorted(stages, key=B.STAGE_ORDER.index)
    again = B.plan_batches(_rows("r3"), recs, base, size=5)[0]
    assert again["id"] == b["id"]
    other = B.plan_batches(_rows("r2"), recs, base, size=5)[0]
    assert other["id"] != b["id"]


def test_owned_keys_of_earlier_batches_are_not_planned_again():
    recs = _records()
    base = {(s, r["key"]) for s, r in recs["default"].items()}
    design = B.plan_batches(_rows("r1"), recs, base, size=4)
    later = B.plan_batches(_rows("r2"), recs, base, size=4, owned=B.ownership(design), prefix="s0-")
    (b,) = later
    assert b["id"].startswith("s0-")
    assert {tuple(p) for p in b["keys"]} == {("tracking", "tr2"), ("audit", "au2")}
    assert b["needs"] == [design[0]["id"]]  # au2 reads st1, which the design's batch runs


def test_readings_needing_nothing_new_make_no_batch():
    recs = _records()
    base = {(s, r["key"]) for rid in recs for s, r in recs[rid].items()}
    assert B.plan_batches(_rows("r1", "r2"), recs, base, size=1) == []
    with pytest.raises(ValueError, match="batch size"):
        B.plan_batches(_rows("r1"), recs, base, size=0)


def _job(tmp_path, script_body, name="out"):
    script = tmp_path / f"{name}.py"
    script.write_text(script_body)
    return {"rule": "toy", "script": str(script), "input": {"x": str(tmp_path / "in.txt"), "lib": []},
            "output": {"out": str(tmp_path / "results" / "toy" / "k1" / f"{name}.txt")},
            "params": {"record": {"n": 3}}, "wildcards": {"key": "k1"}, "log": str(tmp_path / "logs" / f"{name}.log")}


WRITER = """
from pathlib import Path
sm = snakemake  # noqa: F821
text = Path(sm.input.x).read_text() * sm.params.record["n"]
Path(sm.output.out).write_text(text + sm.wildcards.key + sm.log[0][-3:] + sm.input[0][-6:])
"""


def test_runner_gives_a_script_what_its_rule_would(tmp_path):
    (tmp_path / "in.txt").write_text("ab")
    job = _job(tmp_path, WRITER)
    done = B.run_jobs([{"stage": "toy", "key": "k1", "jobs": [job]}], logging.getLogger("t"), root="/")
    assert done == {"ran": ["toy k1"], "reused": []}
    assert (tmp_path / "results/toy/k1/out.txt").read_text() == "ababab" + "k1" + "log" + "in.txt"


def test_runner_reuses_a_complete_stage_unless_an_input_is_newer(tmp_path, monkeypatch):
    (tmp_path / "in.txt").write_text("ab")
    job = _job(tmp_path, WRITER)
    folder = tmp_path / "results" / "toy" / "k1"
    folder.mkdir(parents=True)
    sha = hashlib.sha256(b"old").hexdigest()
    manifest = folder / "manifest.json"

    def write(text):
        (folder / "out.txt").write_text(text)
        manifest.write_text(json.dumps({"files": {"out.txt": {"bytes": 3, "sha256": sha}}}))

    write("old")
    stages = [{"stage": "toy", "key": "k1", "jobs": [job]}]
    monkeypatch.chdir(tmp_path)
    assert B.run_jobs(stages, logging.getLogger("t"))["reused"] == ["toy k1"]
    assert (folder / "out.txt").read_text() == "old"
    # a damaged file (same size, other bytes) is not complete: the stage runs again
    write("odd")
    assert B.run_jobs(stages, logging.getLogger("t"))["ran"] == ["toy k1"]
    assert (folder / "out.txt").read_text().startswith("ababab")
    # an input newer than the manifest (an edited library file): the stage runs again
    write("old")
    os.utime(manifest, (1, 1))
    assert B.run_jobs(stages, logging.getLogger("t"))["ran"] == ["toy k1"]


def test_a_failing_job_leaves_no_output_and_names_its_log(tmp_path):
    (tmp_path / "in.txt").write_text("ab")
    job = _job(tmp_path, WRITER + "\nraise ValueError('broken table')\n")
    with pytest.raises(B.BatchJobError, match=r"job toy \(key=k1\) failed: broken table \(traceback in .*out\.log\)"):
        B.run_jobs([{"stage": "toy", "key": "k1", "jobs": [job]}], logging.getLogger("t"), root="/")
    assert not (tmp_path / "results/toy/k1/out.txt").exists()
    assert "ValueError: broken table" in (tmp_path / "logs/out.log").read_text()


def test_a_job_that_writes_nothing_fails(tmp_path):
    (tmp_path / "in.txt").write_text("ab")
    job = _job(tmp_path, "pass\n")
    with pytest.raises(B.BatchJobError, match="did not write"):
        B.run_jobs([{"stage": "toy", "key": "k1", "jobs": [job]}], logging.getLogger("t"), root="/")


def test_stage_keys_of_paths_and_mappings():
    from pdnstudy.verify import stage_keys_of

    paths = ["results/rbf/abc/network.json", "data/claims.yaml", ["results/regulation/def/timeseries.npz"],
             "results/readings/k/tables/x.csv"]
    assert stage_keys_of(paths) == {"rbf": "abc", "regulation": "def"}
    assert stage_keys_of({"a": paths[0], "b": paths[2]}) == {"rbf": "abc", "regulation": "def"}
