"""Stage functions run in-process as the rules' `run:` blocks run them (pdnstudy_workflow.job): per-job
logging that leaves nothing behind, and failures that leave a traceback in the log and no output."""

from __future__ import annotations

import io
import json
import logging
import sys
import threading

import pandas as pd
import pytest

from helpers_pipeline import REPO, TEST_CONFIG
from pdnstudy.config import load_config
from pdnstudy_workflow.job import JobFailed, run_job
from pdnstudy_workflow.keys import stage_records
from pdnstudy_workflow.stages import workspace


class Files(dict):
    """A rule's named files as a `run:` block sees them (``output.points``, ``.items()``)."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None


def _logging_state():
    """Every handler logging knows of (root and registered loggers), and the excepthook."""
    loggers = [logging.getLogger(), *(lg for lg in logging.Logger.manager.loggerDict.values()
                                      if isinstance(lg, logging.Logger))]
    return {lg.name: list(lg.handlers) for lg in loggers}, sys.excepthook


@pytest.fixture
def file_handlers(monkeypatch):
    """Every file handler a job makes (kept alive here, so an unclosed one is seen)."""
    made = []

    class Recorded(logging.FileHandler):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            made.append(self)

    monkeypatch.setattr(logging, "FileHandler", Recorded)
    return made


def _open(handlers):
    return [h for h in handlers if h.stream is not None]


@pytest.fixture
def workspace_job(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # a stage reads and writes relative to the run folder
    rec = stage_records(load_config(REPO / "config/config.yaml", REPO / TEST_CONFIG))["workspace"]
    out = Files(points=f"results/workspace/{rec['key']}/points.csv",
                manifest=f"results/workspace/{rec['key']}/manifest.json")
    return dict(input=Files(), output=out, params=Files(record=rec), wildcards=Files(key=rec["key"]),
                log=[f"logs/workspace/{rec['key']}.log"], rule="workspace")


def test_a_stage_run_in_process_leaves_no_logging_handler_behind(workspace_job, tmp_path, file_handlers):
    before = _logging_state()
    run_job(workspace.run, **workspace_job)
    assert _logging_state() == before  # no handler added to any logger, the excepthook untouched
    log = tmp_path / workspace_job["log"][0]
    assert len(file_handlers) == 1 and _open(file_handlers) == []  # the job's file handler is closed
    assert f"[workspace {workspace_job['wildcards']['key']}] wrote 100 points" in log.read_text()
    points = pd.read_csv(tmp_path / workspace_job["output"]["points"])
    assert len(points) == 100
    manifest = json.loads((tmp_path / workspace_job["output"]["manifest"]).read_text())
    assert manifest["written_by"] == "workspace" and manifest["key"] == workspace_job["wildcards"]["key"]


def test_a_failing_stage_writes_its_traceback_to_its_log_and_leaves_none_of_its_outputs(workspace_job, tmp_path,
                                                                                       file_handlers):
    def half_then_fail(job):
        workspace.run(job)  # writes both outputs and the manifest
        job.logger.info("about to fail")
        raise ZeroDivisionError("the stage broke")

    before = _logging_state()
    with pytest.raises(JobFailed) as err:
        run_job(half_then_fail, **workspace_job)
    message = str(err.value)
    assert "\n" not in message  # one line for the console
    assert message.startswith("pdnstudy [workspace ") and "ZeroDivisionError: the stage broke" in message
    assert workspace_job["log"][0] in message
    log = (tmp_path / workspace_job["log"][0]).read_text()
    assert "about to fail" in log and "Traceback" in log and "in half_then_fail" in log
    assert not any((tmp_path / p).exists() for p in workspace_job["output"].values())
    assert _logging_state() == before
    assert len(file_handlers) == 1 and _open(file_handlers) == []


def test_a_stage_input_error_keeps_its_own_one_line_message(workspace_job, tmp_path):
    """A damaged input (StageInputError) says itself which file and how to recover: no type, no log path."""
    from pdnstudy_workflow.verify import fail

    def damaged(job):
        raise fail("results/x/abc/points.csv", "100 rows", "99 rows", "workspace")

    with pytest.raises(JobFailed) as err:
        run_job(damaged, **workspace_job)
    assert str(err.value).startswith("pdnstudy [workspace ")
    assert "results/x/abc/points.csv: expected 100 rows, found 99 rows" in str(err.value)
    assert "traceback in" not in str(err.value)


def test_jobs_in_threads_write_only_to_their_own_logs(tmp_path):
    """Two jobs at once in threads of one process (as with force-use-threads): no line crosses over."""
    barrier = threading.Barrier(2)

    def stage(job):
        for i in range(50):
            if i == 1:
                barrier.wait(timeout=10)
            job.logger.info("line %d of %s", i, job.wildcards["key"])
        with open(job.output["out"], "w") as fh:
            fh.write(job.wildcards["key"])

    def one(key):
        run_job(stage, Files(), Files(out=str(tmp_path / f"{key}.txt")), Files(), Files(key=key),
                [str(tmp_path / f"logs/{key}.log")], "test")

    threads = [threading.Thread(target=one, args=(k,)) for k in ("aaa", "bbb")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for mine, other in (("aaa", "bbb"), ("bbb", "aaa")):
        text = (tmp_path / f"logs/{mine}.log").read_text()
        assert text.count(f"of {mine}") == 50 and f"of {other}" not in text


def test_warnings_reach_the_console_in_one_line_and_tables_stay_in_the_log(tmp_path):
    console = io.StringIO()

    def stage(job):
        job.logger.warning("one-line warning")
        job.logger.warning("a table:\nrow 1\nrow 2")
        job.logger.info("progress")
        open(job.output["out"], "w").close()

    from pdnstudy_workflow.job import job_log

    log = tmp_path / "logs/x.log"
    with job_log(log, console=console) as logger:
        stage(type("Job", (), {"logger": logger, "output": {"out": str(tmp_path / "o")}}))
    assert "one-line warning" in console.getvalue()
    assert "row 1" not in console.getvalue() and "progress" not in console.getvalue()
    assert "row 1" in log.read_text() and "progress" in log.read_text()


def test_a_job_s_log_counts_the_trajectory_steps_it_simulated(tmp_path, paper_cfg):
    """The `job done in` line names the trajectory-steps (trajectories x sample periods) the job asked the simulator
    for: benchmarks/bench_study.py adds them up against the floor."""
    from pdnstudy.config import nominal_coefficients
    from pdnstudy.dynamics.simulate import constant_schedule, simulate

    nominal = nominal_coefficients(paper_cfg)

    def stage(job):
        for n_traj, t_end_s in ((3, 0.5), (5, 0.25)):
            simulate(nominal, nominal, "pd", constant_schedule([0.1, 0.2], [100.0, 5.0], [30.0, 2.0]),
                     t_end_s=t_end_s, sample_period_s=0.0025, n_traj=n_traj)
        with open(job.output["out"], "w") as fh:
            fh.write("done")

    log = tmp_path / "logs/sim.log"
    run_job(stage, Files(), Files(out=str(tmp_path / "out.txt")), Files(), Files(), [str(log)], "test")
    assert f", {3 * 200 + 5 * 100} trajectory-steps" in log.read_text().splitlines()[-1]
