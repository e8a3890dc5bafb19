"""Stage bodies in warm worker processes (pdnstudy_workflow.workers): the same files as in a thread, failures
as one line, and the named lists a rule gives its job kept whole on the way to the worker."""

from __future__ import annotations

import os
import pickle

import pandas as pd
import pytest

from helpers_pipeline import REPO, TEST_CONFIG
from pdnstudy.config import load_config
from pdnstudy_workflow import workers
from pdnstudy_workflow.job import JobFailed
from pdnstudy_workflow.keys import stage_records


def _workspace_job(folder):
    rec = stage_records(load_config(REPO / "config/config.yaml", REPO / TEST_CONFIG))["workspace"]
    out = {"points": f"results/workspace/{rec['key']}/points.csv",
           "manifest": f"results/workspace/{rec['key']}/manifest.json"}
    return dict(input={}, output=out, params={"record": rec}, wildcards={"key": rec["key"]},
                log=[f"logs/workspace/{rec['key']}.log"], rule="workspace")


@pytest.mark.parametrize(("env", "cores", "main_local", "expected"), [
    (None, 2, True, 2), (None, 8, True, 8), (None, 2, False, 0), (None, 1, True, 0),
    ("0", 2, True, 0), ("3", 2, False, 3),
])
def test_worker_count(monkeypatch, env, cores, main_local, expected):
    if env is None:
        monkeypatch.delenv(workers.ENV, raising=False)
    else:
        monkeypatch.setenv(workers.ENV, env)
    assert workers.worker_count(cores, main_local) == expected


@pytest.mark.parametrize("env", ["two", "-1"])
def test_a_bad_worker_count_is_refused_in_one_line(monkeypatch, env):
    monkeypatch.setenv(workers.ENV, env)
    with pytest.raises(ValueError, match=workers.ENV):
        workers.worker_count(2, True)


class _Path(str):
    """A path object that is a str but carries more (as Snakemake's file objects carry their rule)."""

    def __new__(cls, value, rule):
        obj = super().__new__(cls, value)
        obj.rule = rule
        return obj


class _Named(list):
    """The shape of a Snakemake named list: items in order, names by attribute and in items()."""

    def __init__(self, named):
        flat = [x for v in named.values() for x in (v if isinstance(v, list) else [v])]
        super().__init__(flat)
        self._named = named

    def items(self):
        return self._named.items()


def test_plain_keeps_order_names_and_lists_and_pickles():
    rule = object()  # not picklable by design of the test: it must not travel
    named = _Named({"trials": _Path("a/trials.csv", rule), "chunks": [_Path("c0.npz", rule), _Path("c1.npz", rule)]})
    files = pickle.loads(pickle.dumps(workers.plain(named)))
    assert list(files) == ["a/trials.csv", "c0.npz", "c1.npz"]
    assert all(type(p) is str for p in files)
    assert files.trials == files["trials"] == "a/trials.csv"
    assert files.chunks == ["c0.npz", "c1.npz"] and type(files.chunks[0]) is str
    assert dict(files.items()) == {"trials": "a/trials.csv", "chunks": ["c0.npz", "c1.npz"]}
    assert files[0] == "a/trials.csv" and files.get("missing") is None
    with pytest.raises(AttributeError):
        files.missing  # noqa: B018


def test_plain_params_keep_their_values():
    record = {"key": "abc", "config": {"sigma": 0.5}}
    params = workers.plain({"record": record, "n": 3}, paths=False)
    assert params.record == record and params.n == 3 and list(params) == [record, 3]


def test_a_stage_in_a_worker_writes_what_it_writes_in_a_thread(tmp_path, monkeypatch):
    monkeypatch.delenv(workers.ENV, raising=False)
    results = {}
    for mode, n in (("thread", 0), ("worker", 1)):
        folder = tmp_path / mode
        folder.mkdir()
        monkeypatch.chdir(folder)
        job = _workspace_job(folder)
        as_snakemake_gives = {k: workers.plain(v, paths=k != "params") if k != "rule" else v for k, v in job.items()}
        workers.run_stage("workspace", **as_snakemake_gives, workers=n)
        results[mode] = (folder / job["output"]["points"]).read_bytes()
        assert "wrote 100 points" in (folder / job["log"][0]).read_text()
    assert results["thread"] == results["worker"]
    assert len(pd.read_csv(tmp_path / "worker" / job["output"]["points"])) == 100
    assert workers._pool(1).submit(os.getpid).result() != os.getpid()  # the body ran in another process


def test_a_stage_failing_in_a_worker_fails_its_job_in_one_line(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    job = _workspace_job(tmp_path)
    job["params"]["record"] = dict(job["params"]["record"], inputs={"rbf": "0123456789ab"})  # an input it lacks
    with pytest.raises(JobFailed) as err:
        workers.run_stage("workspace", **job, workers=1)
    assert "\n" not in str(err.value) and str(err.value).startswith("pdnstudy [workspace ")
    assert "Traceback" in (tmp_path / job["log"][0]).read_text()
    assert not any((tmp_path / p).exists() for p in job["output"].values())
