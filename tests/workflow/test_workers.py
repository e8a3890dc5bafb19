"""Stage bodies in warm worker processes (pdnstudy_workflow.workers): the same files as in a thread, failures
as one line, and the named lists a rule gives its job kept whole on the way to the worker."""

from __future__ import annotations

import os
import pickle
import re
import signal
import sys
import threading
import time
from pathlib import Path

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


# --- a worker that ends under its job: interrupted from outside, or died -----------------------------------

@pytest.mark.parametrize(("codes", "says", "not_says"), [
    ([-15], "the run was interrupted: its worker processes got SIGTERM from outside", "died"),
    ([-15, -2, 0, None], "got SIGINT and SIGTERM from outside", "died"),
    ([-9, -15], "died (killed by SIGKILL, the signal of the kernel's out-of-memory killer)", "interrupted"),
    ([-11, -15], "died (killed by SIGSEGV)", "interrupted"),
    ([1, -15], "died (exit status 1)", "interrupted"),
    ([], "died (no exit status known)", "interrupted"),
])
def test_a_broken_pool_says_whether_the_run_was_interrupted_or_a_worker_died(codes, says, not_says):
    line = workers.broken_pool_line("statistics 0123456789ab", codes, "logs/statistics/0123456789ab.log")
    assert line.startswith("pdnstudy [statistics 0123456789ab]: ") and "\n" not in line
    assert says in line and not_says not in line


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL])
def test_a_job_whose_worker_is_signalled_fails_in_one_line_that_names_the_signal(tmp_path, sig):
    """The worker of a running job gets a signal (SIGTERM: the run's process group stopped by `timeout`;
    SIGKILL: the out-of-memory killer): the job fails with the line that says which, the line is in its log,
    and the output it had begun is gone."""
    log, out = tmp_path / "job.log", tmp_path / "out.csv"
    log.write_text("INFO started\n")
    out.write_text("half")
    pool = workers._pool(1)
    pid = pool.submit(os.getpid).result()
    threading.Timer(0.5, os.kill, (pid, sig)).start()
    with pytest.raises(JobFailed) as err:
        workers.call_in_pool(pool, time.sleep, (30,), "tracking 0123456789ab", {"table": str(out)}, [str(log)])
    line = str(err.value)
    assert ("interrupted" in line and "SIGTERM" in line) if sig == signal.SIGTERM else "killed by SIGKILL" in line, line
    assert log.read_text().splitlines()[-1] == line and not out.exists()
    assert workers._pool(1).submit(os.getpid).result() != pid  # the next job gets a fresh pool


def test_a_stage_in_its_own_process_writes_what_it_writes_in_a_thread(tmp_path, monkeypatch, subprocesses):
    """The body as `--sdm conda` runs it (a process of its own; here in this environment's python), and its
    failure as one line."""
    monkeypatch.delenv(workers.ENV, raising=False)
    got = {}
    for mode in ("thread", "process"):
        folder = tmp_path / mode
        folder.mkdir()
        monkeypatch.chdir(folder)
        job = _workspace_job(folder)
        job = {k: workers.plain(v, paths=k != "params") if k != "rule" else v for k, v in job.items()}
        if mode == "thread":
            workers.run_stage("workspace", **job, workers=0)
        else:
            workers.run_in_env("workspace", **job, conda_env=None, python=sys.executable)
            assert not Path(workers.job_file(job["log"])).exists()
        got[mode] = (folder / job["output"]["points"]).read_bytes()
    assert got["thread"] == got["process"]
    bad = _workspace_job(folder)
    bad["params"]["record"] = dict(bad["params"]["record"], inputs={"rbf": "0123456789ab"})  # an input it lacks
    bad = {k: workers.plain(v, paths=k != "params") if k != "rule" else v for k, v in bad.items()}
    with pytest.raises(JobFailed) as err:
        workers.run_in_env("workspace", **bad, conda_env=None, python=sys.executable)
    assert str(err.value).startswith("pdnstudy [workspace ") and "\n" not in str(err.value)


def test_every_rule_that_runs_a_stage_takes_a_conda_environment():
    """`--sdm conda` reaches every rule that runs project code: each `run:` rule hands its `conda_env` to the
    stage, each `script:` rule declares the environment."""
    rules = {}
    for smk in sorted((REPO / "workflow/rules").glob("*.smk")):
        for block in re.split(r"\n(?=(?:rule|checkpoint) \w+:)", smk.read_text()):
            m = re.match(r"(?:rule|checkpoint) (\w+):", block)
            if m and ("run_stage(" in block or "script:" in block):
                rules[m.group(1)] = block
    assert {"regulation", "montecarlo_chunk", "statistics", "audit", "calibration_sweep_chunk", "figure"} <= set(rules)
    no_env = sorted(r for r, b in rules.items() if "conda:" not in b)
    not_passed = sorted(r for r, b in rules.items() if "run_stage(" in b and "conda_env" not in b)
    assert no_env == [] and not_passed == []


def test_the_exit_codes_of_a_broken_pool_are_read_once_whoever_asks():
    """Every job of a pool that broke asks for its workers' exit codes at once: the pool is shut down (which
    reaps them) once, under the lock, and every job reads the same codes."""
    class FakeProc:
        def __init__(self, code):
            self.exitcode = code

    class FakePool:
        shutdowns = 0

        def shutdown(self, wait):
            time.sleep(0.05)  # long enough for the other threads to arrive
            FakePool.shutdowns += 1

    pool, table, got = FakePool(), {1: FakeProc(-9), 2: FakeProc(-15)}, []
    threads = [threading.Thread(target=lambda: got.append(workers._exitcodes(pool, table))) for _ in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join(5)
    assert FakePool.shutdowns == 1 and got == [[-9, -15]] * 4


def test_a_signal_to_the_whole_run_reaches_the_forkserver_and_says_interrupted(tmp_path):
    """`timeout` signals the run's process group: the workers and their forkserver get SIGTERM, and the
    workers' exit codes are then unreadable (255). The forkserver's own end says the run was interrupted; the
    next job still gets a pool (multiprocessing starts a new forkserver)."""
    from multiprocessing import forkserver

    pool = workers._pool(1)
    worker = pool.submit(os.getpid).result()
    server = forkserver._forkserver._forkserver_pid

    def group_signal():
        os.kill(server, signal.SIGTERM)
        os.kill(worker, signal.SIGTERM)

    threading.Timer(0.5, group_signal).start()
    with pytest.raises(JobFailed) as err:
        workers.call_in_pool(pool, time.sleep, (30,), "statistics 0123456789ab", {}, [str(tmp_path / "job.log")])
    assert "the run was interrupted" in str(err.value) and "SIGTERM" in str(err.value), str(err.value)
    line = workers.broken_pool_line("x", [255], "log", signal.SIGTERM)
    assert line.startswith("pdnstudy [x]: the run was interrupted")
    assert "died (exit status 255)" in workers.broken_pool_line("x", [255], "log", None)
    assert workers._pool(1).submit(os.getpid).result() not in (worker, os.getpid())


def test_the_forkserver_is_waited_for_when_the_workers_codes_are_unreadable():
    """The forkserver may end after the pool broke (its sockets close before its exit is visible, wider on a
    loaded machine): with a grace the job still reads its signal; without one it would say a worker died."""
    from multiprocessing import forkserver

    pool = workers._pool(1)
    pool.submit(os.getpid).result()
    server = forkserver._forkserver._forkserver_pid
    threading.Timer(0.3, os.kill, (server, signal.SIGTERM)).start()
    assert workers.forkserver_signal(0.0) is None  # still running
    assert workers.forkserver_signal(5.0) == signal.SIGTERM
    assert workers._unreadable([255]) and workers._unreadable([None, 0]) and not workers._unreadable([-9])
    workers._discard(pool)
    assert workers._pool(1).submit(os.getpid).result() != os.getpid()  # a new forkserver serves the next job
