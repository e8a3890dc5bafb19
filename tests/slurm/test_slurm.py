"""The slurm profile against a real SLURM (tests/slurm/local_cluster.sh makes one; conftest.py says when these run).

One run of the ``.test`` config through ``workflow/profiles/slurm`` (up to the ``tables`` rule: the paper's
tables and the claims audit, every stage rule on the way; the reading space adds more jobs of the same rules,
which the cluster-generic test in tests/workflow/test_pipeline.py runs, and would take this run past its time limit
at ~30 s per sbatch job on a one-node test cluster) is made once and read by several tests:
its tables must be byte-identical to a local run's of the same targets; the resources of its jobs, as
``scontrol show job`` reports them, must be the ones the profile and the command line declare; and one of
its jobs is made to outlive its time limit (tests/slurm/fault_hook/), so SLURM kills it and the run
must resubmit it and still end with the same tables. The local reference run goes alongside the SLURM
run (the SLURM run mostly waits for status checks).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time
import uuid
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml

import helpers_pipeline as hp
from helpers_pipeline import TEST_CONFIG, TEST_REPORTS

pytestmark = pytest.mark.slurm

HERE = Path(__file__).resolve().parent
SLURM_PROFILE = "workflow/profiles/slurm"
TARGETS = ("tables",)
REPORT_CSVS = (f"{TEST_REPORTS}/tables/*.csv", f"{TEST_REPORTS}/claims_audit.csv")
# Bundles of the many tiny jobs (as tests/workflow/test_pipeline.py's cluster run; docs/cluster.md shows --groups).
# statistics and montecarlo stay single jobs: their profile resources are checked on them. A group
# job asks for the threads of all its parallel parts; --cores caps that at what one node has (else a group
# wider than the node waits in the queue forever, Reason=PartitionConfig).
GROUPS = ("--groups", "montecarlo_chunk=mc", "calibration_sweep_chunk=cal", "regulation=exp", "disturbance=exp",
          "tracking=exp", "audit=audit", "--group-components", "mc=30", "cal=8", "exp=9", "audit=6",
          "--cores")  # + the smallest node's CPUs (node_cores)
# Resources the command line gives one job, to see them arrive in SLURM (the profile's defaults differ).
PROBE_RULE, PROBE_THREADS, PROBE_MEM_MB, PROBE_RUNTIME_MIN = "workspace", 2, 1500, 7
# The job the time-limit fault hits: a mid-DAG job with other work beside it. 1 minute is SLURM's smallest
# time limit; the retry (attempt 2) gets the profile's limit back.
SLOW_RULE = "montecarlo"
SLOW_RUNTIME = "1 if attempt == 1 else 60"
# The plugin waits at most 180 s between two status checks (max_sleep_time in its check_active_jobs), so
# squeue needs finished jobs kept longer than that: MinJobAge >= 300 s, SLURM's default.
SQUEUE_MIN_JOB_AGE_S = 300
SUBMITTED = re.compile(r"Job (\S+) has been submitted with SLURM jobid (\d+) \(log: (\S+)\)")


# --- helpers -------------------------------------------------------------------------------------

def node_cores() -> int:
    """CPUs of the cluster's smallest node (sinfo)."""
    out = subprocess.run(["sinfo", "-h", "-N", "-o", "%c"], check=True, capture_output=True, text=True).stdout
    return min(int(c) for c in out.split())


def profile() -> dict:
    return yaml.safe_load((hp.REPO / SLURM_PROFILE / "config.yaml").read_text())


def set_resources() -> list[str]:
    """The profile's set-resources plus the test's (a --set-resources on the command line replaces the profile's)."""
    merged = {rule: dict(res) for rule, res in profile()["set-resources"].items()}
    merged.setdefault(PROBE_RULE, {}).update(mem_mb=PROBE_MEM_MB, runtime=PROBE_RUNTIME_MIN)
    merged.setdefault(SLOW_RULE, {})["runtime"] = SLOW_RUNTIME
    return [f"{rule}:{name}={value}" for rule, res in merged.items() for name, value in res.items()]


def scontrol_job(jobid: str) -> dict[str, str]:
    """``scontrol show job -o`` as a dict (key=value fields); slurmctld keeps a finished job for MinJobAge."""
    out = subprocess.run(["scontrol", "show", "job", "-o", jobid], check=True, capture_output=True,
                         text=True).stdout
    return dict(field.split("=", 1) for field in out.split() if "=" in field)


def minutes(limit: str) -> int:
    """SLURM's TimeLimit ``[D-]HH:MM:SS`` in minutes."""
    days, _, hms = limit.rpartition("-")
    h, m, s = (int(x) for x in hms.split(":"))
    return (int(days) if days else 0) * 1440 + h * 60 + m + (1 if s else 0)


def mem_mb(value: str) -> float:
    units = {"K": 1 / 1024, "M": 1, "G": 1024, "T": 1024 ** 2}
    return float(value[:-1]) * units[value[-1]]


def slurm_config() -> dict[str, str]:
    out = subprocess.run(["scontrol", "show", "config"], check=True, capture_output=True, text=True).stdout
    return {k.strip(): v.strip() for k, _, v in (line.partition("=") for line in out.splitlines()) if v}


def wait_until_ended(jobid: str, timeout_s: float = 120) -> str:
    """The final state of a job, as `squeue --states=all` (what the plugin reads) reports it."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout_s:
        state = subprocess.run(["squeue", "-h", "--states=all", "-j", jobid, "-o", "%T"], capture_output=True,
                               text=True).stdout.strip()
        if state and state not in {"PENDING", "RUNNING", "COMPLETING", "CONFIGURING"}:
            return state
        time.sleep(0.5)
    raise AssertionError(f"SLURM job {jobid} did not end within {timeout_s} s")


@dataclass
class Run:
    root: Path
    local: Path
    returncode: int
    output: str
    wall_s: float
    marker: Path

    def submissions(self) -> list[tuple[str, str, str]]:
        """(SLURM job id, rule or group name, log path) of every sbatch the run made, in order."""
        out = []
        for _, slurm_id, log in SUBMITTED.findall(self.output):
            m = re.search(r"slurm_logs/(?:rule|group)_([^/]+)/", log)
            out.append((slurm_id, m.group(1) if m else "?", log))
        return out


_RUN: dict[str, Run] = {}


@pytest.fixture(scope="session")
def slurm_run(slurm_cluster, tmp_path_factory) -> Run:
    if "run" in _RUN:
        return _RUN["run"]
    base = tmp_path_factory.mktemp("slurm")
    local = hp.copy_project(base / "local")
    root = hp.copy_project(base / "project")
    local_log = (base / "local.log").open("w")
    reference = subprocess.Popen([sys.executable, "-m", "snakemake", "--cores", "2", "--configfile", TEST_CONFIG,
                                  "--", *TARGETS], cwd=local, env=hp.env(), stdout=local_log,
                                 stderr=subprocess.STDOUT, text=True)
    marker = base / "slow_job.marker"
    env = hp.env()
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(HERE / "fault_hook"), env.get("PYTHONPATH")) if p)
    env.update(PDNSTUDY_SLOW_RULE=SLOW_RULE, PDNSTUDY_SLOW_MARKER=str(marker))
    cmd = [sys.executable, "-m", "snakemake", "--profile", SLURM_PROFILE, "--configfile", TEST_CONFIG, *GROUPS,
           str(node_cores()), "--set-threads", f"{PROBE_RULE}={PROBE_THREADS}", "--set-resources", *set_resources(),
           "--", *TARGETS]
    t0 = time.perf_counter()
    try:
        proc = subprocess.run(cmd, cwd=root, env=env, text=True, capture_output=True, timeout=hp.RUN_TIMEOUT_S)
    finally:
        rc_local = reference.wait(timeout=hp.RUN_TIMEOUT_S)
        local_log.close()
    wall_s = time.perf_counter() - t0
    if rc_local != 0:
        raise AssertionError("the local reference run failed:\n" + (base / "local.log").read_text()[-4000:])
    _RUN["run"] = Run(root, local, proc.returncode, proc.stdout + proc.stderr, wall_s, marker)
    print(f"\nslurm .test run ({' '.join(TARGETS)}): {wall_s:.0f} s wall, "
          f"{len(_RUN['run'].submissions())} sbatch jobs")
    return _RUN["run"]


def succeeded(run: Run) -> Run:
    if run.returncode != 0:
        tail = "\n".join(run.output.splitlines()[-80:])
        raise AssertionError(f"the slurm run failed with exit code {run.returncode}:\n{tail}")
    return run


# --- the cluster and the status command ----------------------------------------------------------

def test_status_command_sees_a_finished_job(slurm_cluster, tmp_path):
    """The profile's status command, run as the plugin runs it, reports a finished job of this cluster."""
    from snakemake_executor_plugin_slurm.job_status_query import (
        get_min_job_age,
        query_job_status_sacct,
        query_job_status_squeue,
    )

    name = f"pdnstudy-status-{uuid.uuid4().hex[:12]}"
    jobid = subprocess.run(["sbatch", "--parsable", "--job-name", name, "-o", str(tmp_path / "job.out"),
                            "--wrap", "true"], check=True, capture_output=True, text=True).stdout.strip()
    assert wait_until_ended(jobid) == "COMPLETED"

    def listed(command: str) -> dict[str, str]:
        proc = subprocess.run(command, shell=True, capture_output=True, text=True)
        return dict(line.split("|", 1) for line in proc.stdout.splitlines() if "|" in line) if proc.returncode == 0 \
            else {}

    chosen = profile()["slurm-status-command"]
    accounting = slurm_config().get("AccountingStorageType")
    by_squeue = listed(query_job_status_squeue(name))
    by_sacct = listed(query_job_status_sacct(name))
    if accounting == "accounting_storage/none":
        # sacct cannot see any job here: with it the run would wait forever (issue 22), so squeue it is
        assert jobid not in by_sacct
        assert chosen == "squeue"
    else:
        assert by_sacct.get(jobid) == "COMPLETED"
    if chosen == "squeue":
        assert by_squeue.get(jobid) == "COMPLETED"
        assert get_min_job_age() >= SQUEUE_MIN_JOB_AGE_S, "squeue forgets finished jobs before the plugin looks"


def test_local_cluster_start_is_idempotent(slurm_cluster):
    conf = os.environ.get("SLURM_CONF", "")
    if not conf.endswith("/etc/slurm.conf") or not (Path(conf).parents[1] / "run/slurmctld.pid").is_file():
        pytest.skip("the cluster is not one of tests/slurm/local_cluster.sh")
    env = dict(os.environ, PDNSTUDY_SLURM_DIR=str(Path(conf).parents[1]))
    pids = {p.name: p.read_text() for p in (Path(conf).parents[1] / "run").glob("*.pid")}
    script = str(HERE / "local_cluster.sh")
    again = subprocess.run(["bash", script, "start"], env=env, capture_output=True, text=True, timeout=120)
    assert again.returncode == 0 and "already running" in again.stderr
    assert {p.name: p.read_text() for p in (Path(conf).parents[1] / "run").glob("*.pid")} == pids
    assert len(pids) == 3  # munged, slurmctld, slurmd
    status = subprocess.run(["bash", script, "status"], env=env, capture_output=True, text=True)
    assert status.stdout.strip() == "running"


# --- the .test pipeline through the slurm profile --------------------------------------------------

def test_tables_through_slurm_are_byte_identical_to_a_local_run(slurm_run):
    run = succeeded(slurm_run)
    jobs = run.submissions()
    assert len(jobs) >= 10, "the jobs did not go through sbatch"
    local, slurm = hp.digests(run.local, REPORT_CSVS), hp.digests(run.root, REPORT_CSVS)
    assert len(local) >= 10 and local.keys() == slurm.keys()
    differ = [k for k in local if local[k] != slurm[k]]
    assert not differ, f"not byte-identical between the SLURM and the local run: {differ}"
    assert hp.stray_temp_files(run.root) == []


def test_sbatch_receives_the_declared_resources(slurm_run):
    """threads -> CPUs/Task, mem_mb -> memory, runtime -> TimeLimit, read back from slurmctld."""
    run = succeeded(slurm_run)
    by_rule: dict[str, list[str]] = {}
    for slurm_id, rule, _ in run.submissions():
        by_rule.setdefault(rule, []).append(slurm_id)
    probe = scontrol_job(by_rule[PROBE_RULE][0])
    assert probe["CPUs/Task"] == str(PROBE_THREADS)
    assert mem_mb(probe["MinMemoryNode"]) == PROBE_MEM_MB
    assert minutes(probe["TimeLimit"]) == PROBE_RUNTIME_MIN
    declared = profile()
    stats = declared["set-resources"]["statistics"]
    for slurm_id in by_rule["statistics"]:
        job = scontrol_job(slurm_id)
        assert job["CPUs/Task"] == str(declared["default-resources"]["threads"])
        assert mem_mb(job["MinMemoryNode"]) == stats["mem_mb"]
        assert minutes(job["TimeLimit"]) == stats["runtime"]
    # a job with nothing of its own gets the profile's default-resources
    default = scontrol_job(by_rule["rbf"][0])
    assert mem_mb(default["MinMemoryNode"]) == declared["default-resources"]["mem_mb"]
    assert minutes(default["TimeLimit"]) == declared["default-resources"]["runtime"]


def test_a_job_killed_at_its_time_limit_is_resubmitted(slurm_run):
    """SLURM ends the slowed job (TIMEOUT); Snakemake drops its outputs, resubmits it, and the run ends."""
    run = succeeded(slurm_run)
    assert run.marker.is_file(), f"no {SLOW_RULE} job was slowed (the fault hook did not fire)"
    killed = run.marker.read_text().strip()
    job = scontrol_job(killed)
    assert job["JobState"] == "TIMEOUT" and minutes(job["TimeLimit"]) == 1
    assert f"SLURM-job '{killed}' failed, SLURM status is: 'TIMEOUT'" in run.output
    assert f"Removing output files of failed job {SLOW_RULE}" in run.output  # written, then not trusted
    logs = {log: slurm_id for slurm_id, rule, log in run.submissions() if rule == SLOW_RULE}
    killed_log = next(log for log, slurm_id in logs.items() if slurm_id == killed)
    again = [slurm_id for slurm_id, rule, log in run.submissions()
             if rule == SLOW_RULE and Path(log).parent == Path(killed_log).parent and slurm_id != killed]
    assert len(again) == 1 and scontrol_job(again[0])["JobState"] == "COMPLETED"
    assert minutes(scontrol_job(again[0])["TimeLimit"]) > 1  # the retry got its time back (attempt 2)


# --- scancel of a whole run ------------------------------------------------------------------------

def _cancel_the_run_once_a_job_of(rule: str, main: subprocess.Popen, timeout_s: float = 600) -> str:
    """Wait for a running job of ``rule``, then ``scancel`` every job of its run until the run gives up."""
    t0, name = time.monotonic(), None
    while name is None:
        if main.poll() is not None or time.monotonic() - t0 > timeout_s:
            raise AssertionError(f"no {rule} job was seen running (run exit code {main.returncode})")
        rows = subprocess.run(["squeue", "-h", "-t", "RUNNING", "-o", "%j|%k"], capture_output=True,
                              text=True).stdout.split()
        name = next((row.split("|")[0] for row in rows if f"rule_{rule}_" in row), None)
        time.sleep(0.5)
    while main.poll() is None:  # the profile's retry resubmits a cancelled job: cancel that one too
        if time.monotonic() - t0 > timeout_s:
            main.kill()
            raise AssertionError("the run did not stop after scancel")
        subprocess.run(["scancel", "--name", name], capture_output=True)
        time.sleep(1)
    return name


def test_scancel_of_the_whole_run_is_recovered_by_the_same_command(slurm_cluster, tmp_path):
    """All jobs of a run cancelled mid-way: the run stops; the same command again finishes it, same network."""
    target = hp.stage_file("rbf", "network")
    local, root = hp.copy_project(tmp_path / "local"), hp.copy_project(tmp_path / "project")
    reference = subprocess.Popen([sys.executable, "-m", "snakemake", "--cores", "2", "--configfile", TEST_CONFIG,
                                  "--", target], cwd=local, env=hp.env(), stdout=subprocess.DEVNULL,
                                 stderr=subprocess.DEVNULL)
    cmd = [sys.executable, "-m", "snakemake", "--profile", SLURM_PROFILE, "--configfile", TEST_CONFIG, "--", target]
    t0 = time.perf_counter()
    with (tmp_path / "first.log").open("w") as log:
        first = subprocess.Popen(cmd, cwd=root, env=hp.env(), stdout=log, stderr=subprocess.STDOUT, text=True)
        name = _cancel_the_run_once_a_job_of("calibration_sweep_chunk", first)
    out_first = (tmp_path / "first.log").read_text()
    assert first.returncode != 0 and "CANCELLED" in out_first, out_first[-3000:]
    assert not (root / target).exists()
    assert not subprocess.run(["squeue", "-h", "--name", name], capture_output=True, text=True).stdout.strip()
    second = subprocess.run(cmd, cwd=root, env=hp.env(), text=True, capture_output=True, timeout=hp.RUN_TIMEOUT_S)
    print(f"\nscancel and recovery: {time.perf_counter() - t0:.0f} s")
    assert second.returncode == 0, (second.stdout + second.stderr)[-3000:]
    assert "calibration_sweep_chunk" in second.stdout + second.stderr  # the cancelled jobs ran again
    assert reference.wait(timeout=hp.RUN_TIMEOUT_S) == 0
    assert (root / target).read_bytes() == (local / target).read_bytes()
    assert hp.stray_temp_files(root) == []
