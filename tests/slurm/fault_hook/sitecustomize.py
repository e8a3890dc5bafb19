"""Fault injection for tests/slurm/test_slurm.py: one job that outlives its SLURM time limit.

This directory is put on PYTHONPATH of one Snakemake run only, so Python imports this module at every
start, in the main process and in every process of every job (sbatch exports the environment). It does
nothing unless ``PDNSTUDY_SLOW_RULE`` and ``PDNSTUDY_SLOW_MARKER`` are set and the process runs inside a
SLURM job (``SLURM_JOB_ID``) for that rule (``<rule>:`` in its command line: the jobstep's
``--target-jobs``). The first such process to create the marker file (atomically) sleeps at exit, after
the job has written its outputs, until SLURM kills the job at its time limit. Every later attempt finds
the marker and runs normally. Nothing here reads or changes what a rule computes.
"""

import atexit
import os
import time

_RULE = os.environ.get("PDNSTUDY_SLOW_RULE")
_MARKER = os.environ.get("PDNSTUDY_SLOW_MARKER")
_SLEEP_S = 3600  # far beyond any time limit the test sets: SLURM ends it, not the clock


def _in_a_job_of_the_rule() -> bool:
    try:
        with open("/proc/self/cmdline", "rb") as fh:
            cmdline = fh.read()
    except OSError:
        return False
    return f"{_RULE}:".encode() in cmdline


def _claim_marker() -> bool:
    try:
        fd = os.open(_MARKER, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        return False
    os.write(fd, f"{os.environ['SLURM_JOB_ID']}\n".encode())
    os.close(fd)
    return True


if _RULE and _MARKER and os.environ.get("SLURM_JOB_ID") and _in_a_job_of_the_rule() and _claim_marker():
    atexit.register(time.sleep, _SLEEP_S)
