"""The slurm tests need a SLURM cluster: ``bash tests/slurm/local_cluster.sh start`` makes one on this machine
and ``eval "$(bash tests/slurm/local_cluster.sh env)"`` points the client commands at it (.ci/slurm.sh does
both). Without ``sbatch`` or without a controller that answers, the tests are skipped with the reason;
under ``CI=true`` that is an error instead, so CI cannot pass without having run them.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # helpers_pipeline, beside tests/test_*.py

START_HINT = 'bash tests/slurm/local_cluster.sh start && eval "$(bash tests/slurm/local_cluster.sh env)"'


def cluster_problem() -> str | None:
    """Why no SLURM cluster can take jobs from here, or None when one can."""
    if shutil.which("sbatch") is None:
        return f"no sbatch on PATH (a one-node SLURM for the tests: {START_HINT})"
    proc = subprocess.run(["sinfo", "-h", "-o", "%t"], capture_output=True, text=True, timeout=30)
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or ["no output"])[-1]
        return f"sbatch found, but no SLURM controller answers (sinfo: {last}); {START_HINT}"
    if not any(state.strip("*~#") in {"idle", "mix", "alloc"} for state in proc.stdout.split()):
        return f"the SLURM cluster has no node that takes jobs (sinfo states: {proc.stdout.split()})"
    return None


@pytest.fixture(scope="session")
def slurm_cluster(subprocesses):
    problem = cluster_problem()
    if problem:
        if os.environ.get("CI") == "true":
            pytest.fail(f"CI=true and the slurm tests cannot run: {problem}")
        pytest.skip(problem)
