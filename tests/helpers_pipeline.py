"""Shared helpers for the operational tests: temporary project copies and Snakemake runs.

Every test works in a copy of the project under pytest's tmp_path, never in the repository, so the
repository's results/, reports/ and .snakemake/ are never touched. Snakemake is always the one of
the running interpreter (``python -m snakemake``), with that interpreter's bin/ first on PATH.

The completed ``.test`` runs are expensive (a minute or more), so they are made once per test session
and cached here (``completed_run``, ``cluster_run``, shared by pytest-xdist workers through a file lock);
tests get them through the session fixtures of ``tests/conftest.py``.
Tests that change a run copy it first (``copy_run``) and never modify the cached tree.
"""

from __future__ import annotations

import ast
import fcntl
import hashlib
import os
import re
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
PROJECT_ITEMS = ("Snakefile", "profiles", "workflow", "config", "data", "src", ".test", ".gitignore")
TEST_CONFIG = ".test/config/config.yaml"
# The files of CONTRIBUTING.md's worked example of a stage: a doc may name them (tests/workflow/test_docs.py),
# tests/workflow/test_contributing.py writes them into a copy of the project.
EXAMPLE_STAGE_FILES = ("src/pdnstudy_workflow/stages/trial_counts.py", "workflow/rules/trial_counts.smk")
TEST_REPORTS = ".test/reports"  # the .test config's reports_dir (git-ignored; never the committed reports/)
AUDIT_COLUMNS = ["claim_id", "section", "quantity", "paper_value", "reproduced_value", "unit", "verdict", "note",
                 "kind", "family", "quote", "cause", "family_verdict", "role",
                 "rel_diff", "margin", "margin_source", "cause_evidence",               # audit v4: the evidence
                 "u_ours", "u_paper",                                                   # the likelihood's inputs
                 "verdict_draw0", "n_draws", "stability", "family_stability"]           # over the draws
VERDICTS = {"reproduced", "partly", "not reproduced", "consistent", "inconsistent in paper", "as configured",
            "differs", "not checkable"}
CLUSTER_PROFILE = "workflow/profiles/cluster-generic-local"
RUN_TIMEOUT_S = 900

# Wall times of the expensive runs of this pytest process (printed by the tests that use them).
TIMINGS: dict[str, float] = {}
_CACHE: dict[str, Path] = {}

_IGNORE = shutil.ignore_patterns("__pycache__", "*.pyc", ".snakemake", "results", "logs", "reports")


def copy_project(dst: Path) -> Path:
    """A fresh copy of the project's sources (no results, logs, reports or Snakemake state)."""
    dst.mkdir(parents=True, exist_ok=True)
    for item in PROJECT_ITEMS:
        src = REPO / item
        if src.is_dir():
            shutil.copytree(src, dst / item, ignore=_IGNORE)
        elif src.is_file():
            shutil.copy2(src, dst / item)
    return dst


def git_init(root: Path) -> None:
    """Make ``root`` a git checkout with everything committed (to see what a run leaves behind)."""
    for args in (["init", "-q"], ["add", "-A"], ["-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "copy"]):
        subprocess.run(["git", *args], cwd=root, check=True, capture_output=True)


def git_status(root: Path) -> str:
    return subprocess.run(["git", "status", "--porcelain"], cwd=root, check=True, capture_output=True,
                          text=True).stdout


def run_config(*extra: Path) -> dict:
    """The config a run with ``--configfile .test/config/config.yaml *extra`` uses (merged as Snakemake does)."""
    from pdnstudy.config import load_config

    return load_config(REPO / "config/config.yaml", REPO / TEST_CONFIG, *extra)


def stage_file(stage: str, name: str, *extra: Path, variant: str = "default") -> str:
    """Where the .test run (with ``extra`` config files) keeps a stage's file, e.g. ("rbf", "network")."""
    from pdnstudy.config import variant_config
    from pdnstudy_workflow.keys import stage_keys
    from pdnstudy_workflow.layout import stage_path

    return stage_path(stage, stage_keys(variant_config(run_config(*extra), variant))[stage], name)


def copy_run(src: Path, dst: Path) -> Path:
    """A copy of a finished run (sources, results, reports and .snakemake metadata, mtimes kept)."""
    shutil.copytree(src, dst, symlinks=True, ignore=shutil.ignore_patterns("__pycache__", "locks"))
    return dst


def env() -> dict:
    e = dict(os.environ)
    e["PATH"] = os.pathsep.join([str(Path(sys.executable).parent), e.get("PATH", "")])
    e.pop("SNAKEMAKE_PROFILE", None)  # a user's global profile must not change what the tests run
    e.pop("PYTHONDONTWRITEBYTECODE", None)  # let the ~60 job processes reuse the copy's compiled src/
    if e.get("PYTHONPATH"):  # `PYTHONPATH=src pytest`: a subprocess in another folder must find the same src/
        e["PYTHONPATH"] = os.pathsep.join(str(Path(p).resolve()) for p in e["PYTHONPATH"].split(os.pathsep) if p)
    return e


def snakemake(cwd: Path, *args: str, timeout: float = RUN_TIMEOUT_S) -> subprocess.CompletedProcess:
    """Run ``python -m snakemake *args`` in ``cwd``; stdout and stderr are captured as text."""
    return subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=cwd, env=env(), text=True,
                          capture_output=True, timeout=timeout)


def output(proc: subprocess.CompletedProcess) -> str:
    return (proc.stdout or "") + (proc.stderr or "")


def check(proc: subprocess.CompletedProcess, what: str) -> subprocess.CompletedProcess:
    """Fail with the tail of Snakemake's output when ``proc`` did not succeed."""
    if proc.returncode != 0:
        tail = "\n".join(output(proc).splitlines()[-80:])
        raise AssertionError(f"{what} failed with exit code {proc.returncode}:\n{tail}")
    return proc


def write_yaml(path: Path, data: dict) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def load_test_config() -> dict:
    return yaml.safe_load((REPO / TEST_CONFIG).read_text())


# --- dry runs -------------------------------------------------------------------------------------

@dataclass
class Plan:
    """What a ``snakemake -n`` would run: job counts per rule and the reasons Snakemake gives."""
    jobs: dict[str, int]
    reasons: dict[str, list[str]] = field(default_factory=dict)
    text: str = ""

    @property
    def rules(self) -> set[str]:
        return set(self.jobs) - {"all", "total"}


def parse_plan(text: str) -> Plan:
    jobs: dict[str, int] = {}
    m = re.search(r"^Job stats:\n.*?\n-+\s+-+\n(.*?)(?:\n\s*\n|\Z)", text, flags=re.DOTALL | re.MULTILINE)
    if m:
        for line in m.group(1).splitlines():
            parts = line.split()
            if len(parts) == 2 and parts[1].isdigit():
                jobs[parts[0]] = int(parts[1])
    reasons: dict[str, list[str]] = {}
    rule = None
    for line in text.splitlines():
        hit = re.match(r"^(?:local)?rule (\w+):", line)
        if hit:
            rule = hit.group(1)
        elif rule and line.strip().startswith("reason:"):
            reasons.setdefault(rule, []).append(line.strip()[len("reason:"):].strip())
    return Plan(jobs=jobs, reasons=reasons, text=text)


def dry_run(cwd: Path, *args: str) -> Plan:
    """``snakemake -n --cores 1 *args`` in ``cwd``; the plan it prints."""
    proc = check(snakemake(cwd, "-n", "--cores", "1", *args), "dry run")
    plan = parse_plan(output(proc))
    if not plan.jobs and "Nothing to be done" not in plan.text:
        raise AssertionError("could not read the dry run's job stats:\n" + plan.text[-3000:])
    return plan


# --- what a run produces --------------------------------------------------------------------------

def report_smk_constant(name: str):
    """A literal constant of workflow/rules/report.smk (e.g. FIGURES; the file is Snakemake, not Python)."""
    text = (REPO / "workflow/rules/report.smk").read_text()
    m = re.search(rf"^{name}\s*=\s*(\(.*?\))\s*$", text, flags=re.DOTALL | re.MULTILINE)
    if not m:
        raise KeyError(name)
    return ast.literal_eval(m.group(1))


def summary_outputs(cwd: Path, *args: str) -> list[tuple[str, str]]:
    """(output file, rule) of every output of the DAG, from ``snakemake --summary``."""
    proc = check(snakemake(cwd, "--summary", "--cores", "1", *args), "snakemake --summary")
    rows = []
    for line in proc.stdout.splitlines()[1:]:
        parts = line.split("\t")
        if len(parts) >= 3:
            rows.append((parts[0], parts[2]))
    return rows


def digests(root: Path, patterns) -> dict[str, str]:
    """sha256 of every file under ``root`` matching the glob ``patterns``, keyed by relative path."""
    out = {}
    for pattern in patterns:
        for p in sorted(root.glob(pattern)):
            if p.is_file():
                out[str(p.relative_to(root))] = hashlib.sha256(p.read_bytes()).hexdigest()
    return out


def mtimes(root: Path, patterns) -> dict[str, int]:
    return {str(p.relative_to(root)): p.stat().st_mtime_ns for pattern in patterns
            for p in sorted(root.glob(pattern)) if p.is_file()}


def stray_temp_files(root: Path) -> list[str]:
    """Temporary files an interrupted writer could leave (pdnstudy.io writes .<name>.<rand>.tmp)."""
    return [str(p.relative_to(root)) for sub in ("results", "reports", TEST_REPORTS) if (root / sub).exists()
            for p in (root / sub).rglob("*.tmp")]


# --- the expensive runs, once per pytest process -------------------------------------------------

def shared_run(tmp_path_factory, name: str, build) -> Path:
    """``build(root)`` once per test session: cached in this process, and under pytest-xdist made by the
    first worker that asks (a file lock in the session's shared temporary folder) and reused by the others."""
    if name in _CACHE:
        return _CACHE[name]
    if os.environ.get("PYTEST_XDIST_WORKER") is None:
        root = tmp_path_factory.mktemp(name) / "project"
        build(root)
    else:
        base = tmp_path_factory.getbasetemp().parent / f"shared_{name}"
        base.mkdir(exist_ok=True)
        root, done = base / "project", base / "done"
        with open(base / "lock", "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file closes
            if not done.exists():
                shutil.rmtree(root, ignore_errors=True)  # a worker that failed earlier left it half-made
                build(root)
                done.write_text("made\n")
    _CACHE[name] = root
    return root


def completed_run(tmp_path_factory) -> Path:
    """A copy of the project where ``snakemake --cores 2 --configfile .test/...`` ran from nothing."""
    def build(root):
        copy_project(root)
        git_init(root)  # a clean checkout: the run must leave `git status` clean
        t0 = time.perf_counter()
        check(snakemake(root, "--cores", "2", "--configfile", TEST_CONFIG), "the .test pipeline (local)")
        TIMINGS["local .test run"] = time.perf_counter() - t0
    return shared_run(tmp_path_factory, "local_run", build)


# Monte Carlo chunks, statistics and audits are many tiny jobs; on a real cluster one would bundle
# them the same way. Each bundle is still one job script run by a fresh process via submit.sh.
CLUSTER_GROUPS = ("--groups", "montecarlo_chunk=mc", "montecarlo=gather", "statistics=stats",
                  "audit=audit", "calibration_sweep_chunk=cal", "regulation=exp", "disturbance=exp", "tracking=exp",
                  "--group-components", "mc=30", "gather=5", "stats=6", "audit=6", "cal=8", "exp=9")


def cluster_run(tmp_path_factory) -> Path:
    """A second copy, run from nothing through the cluster-generic executor (submit.sh, 2 jobs).

    It stops at the `tables` and `readings` rules (every table, the claims audit and the reading space, whose
    design every job in its own process must find again at parse time; the paper's figures and the README,
    which the local run covers, are left out to keep the suite fast).
    """
    def build(root):
        copy_project(root)
        t0 = time.perf_counter()
        check(snakemake(root, "--profile", CLUSTER_PROFILE, "--jobs", "2", "--configfile", TEST_CONFIG,
                        *CLUSTER_GROUPS, "--", "tables", "readings"),
              "the .test pipeline up to `tables` and `readings` (cluster-generic)")
        TIMINGS["cluster-generic .test run"] = time.perf_counter() - t0
    return shared_run(tmp_path_factory, "cluster_run", build)


def network_run(tmp_path_factory) -> Path:
    """A project copy holding the network of the .test config (the completed run if any)."""
    if "local_run" in _CACHE:
        return _CACHE["local_run"]

    def build(root):
        copy_project(root)
        target = stage_file("rbf", "network")
        check(snakemake(root, "--cores", "2", "--configfile", TEST_CONFIG, "--", target), f"snakemake {target}")
    return shared_run(tmp_path_factory, "network_run", build)
