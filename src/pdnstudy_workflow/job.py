"""One job of a rule, run in this process: its log for its duration, its failure in one line.

The stage functions (``pdnstudy_workflow.stages.<rule>.run``) are called from the rules' ``run:`` blocks, which
the default profile (``force-use-threads``) runs in threads of the Snakemake process itself, so many
jobs share one interpreter and its imports. Nothing here is process-global:

- ``job_log`` gives the job a logger of its own (not registered with ``logging``), writing to the
  rule's ``log:`` file, and warnings (one-line messages) to stderr; the handlers are removed and
  closed when the job ends, however it ends.
- A job that ends well says in its log how long it took: wall seconds and the CPU seconds of the process
  it ran in (a worker runs one job at a time, so there they are the job's own; in a thread, the process's).
  Snakemake's ``benchmark:`` of a ``run:`` job measures the Snakemake process and its children, which is the
  job alone only where the job has a Snakemake process of its own: a cluster job, ``--cores 1``.
- A job that fails writes its traceback to its log, deletes any of its outputs it wrote and raises
  ``JobFailed`` with one line naming the job, the error and the log (``run_job``), which Snakemake
  shows; a script job (``run_script``) prints that line and exits with status 1.
"""

from __future__ import annotations

import contextlib
import logging
import sys
import time
from pathlib import Path
from types import SimpleNamespace


def job_label(log_path) -> str:
    """The job a rule log belongs to, from its path: ``logs/montecarlo_chunk/<key>/sp0_chunk1.log`` ->
    ``montecarlo_chunk <key> sp0_chunk1``."""
    parts = list(Path(log_path).with_suffix("").parts)
    if "logs" in parts:
        parts = parts[parts.index("logs") + 1:]
    return " ".join(parts)


class JobFailed(RuntimeError):
    """A job failed: its one-line message names the job, the error and the log with the traceback."""


class _OneLine(logging.Filter):
    """Console: one-line messages only; tables and other multi-line messages stay in the rule log."""

    def filter(self, record):
        return "\n" not in record.getMessage()


def failure_line(label: str, exc: BaseException, log_path) -> str:
    """``pdnstudy [<job>]: <error> (traceback in <log>)``; an error whose message is made to be read
    alone (``one_line``, e.g. ``pdnstudy_workflow.verify.StageInputError``) is given as it is."""
    if getattr(type(exc), "one_line", False):
        return f"pdnstudy [{label}]: {exc}"
    return f"pdnstudy [{label}]: {type(exc).__name__}: {exc} (traceback in {log_path})"


@contextlib.contextmanager
def job_log(log_path, console=None):
    """A logger for one job: every line to ``log_path`` (truncated), named by the job (``job_label``);
    warnings of one line also to ``console`` (default: stderr). On an exception its traceback goes to
    the log and the exception is re-raised as ``JobFailed`` (one line). The handlers are closed at the end.
    """
    label = job_label(log_path)
    Path(log_path).parent.mkdir(parents=True, exist_ok=True)
    logger = logging.Logger(f"pdnstudy.job [{label}]", logging.INFO)  # private: not in logging's registry
    fmt = logging.Formatter(f"%(asctime)s %(levelname)s [{label}] %(message)s")
    to_file = logging.FileHandler(log_path, mode="w")
    to_console = logging.StreamHandler(console if console is not None else sys.stderr)
    to_console.setLevel(logging.WARNING)
    to_console.addFilter(_OneLine())
    for h in (to_file, to_console):
        h.setFormatter(fmt)
        logger.addHandler(h)
    try:
        yield logger
    except Exception as exc:
        logger.removeHandler(to_console)  # the traceback goes to the log only
        logger.error("job failed", exc_info=True)
        raise JobFailed(failure_line(label, exc, log_path)) from exc
    finally:
        for h in (to_file, to_console):
            logger.removeHandler(h)
            h.close()


def job_namespace(input, output, params, wildcards, log, rule: str, logger=None) -> SimpleNamespace:
    """What a stage function reads, as a script reads its ``snakemake`` object (input, output, params,
    wildcards, log, rule), and the job's logger."""
    return SimpleNamespace(input=input, output=output, params=params, wildcards=wildcards, log=log, rule=rule,
                           logger=logger)


def _outputs(output) -> list[Path]:
    values = output.values() if hasattr(output, "values") else output
    return [Path(p) for v in values for p in (v if isinstance(v, list) else [v])]


def trajectory_steps() -> int:
    """The simulator's count of trajectory-steps in this process (``pdnstudy.dynamics.simulate.TRAJECTORY_STEPS``),
    0 before it is imported; read from ``sys.modules``, so that a job's code inputs do not include the simulator."""
    sim = sys.modules.get("pdnstudy.dynamics.simulate")
    return sim.TRAJECTORY_STEPS[0] if sim is not None else 0


def run_job(stage, input, output, params, wildcards, log, rule: str) -> None:
    """Run ``stage(job)`` (a stage function) as the job of ``rule`` with these files, in this process.

    ``input`` … ``log``: what Snakemake gives a ``run:`` block (or plain mappings). On failure the
    traceback is in the log, none of the outputs is left and ``JobFailed`` says so in one line (the
    cause chained for a caller that wants it; Snakemake prints the line).
    """
    with job_log(log[0]) as logger:
        wall, cpu, steps = time.perf_counter(), time.process_time(), trajectory_steps()
        try:
            stage(job_namespace(input, output, params, wildcards, log, rule, logger))
            missing = [str(p) for p in _outputs(output) if not p.is_file()]
            if missing:
                raise RuntimeError(f"the job did not write {missing}")
        except BaseException:
            for p in _outputs(output):
                p.unlink(missing_ok=True)
            raise
        logger.info("job done in %.3f s wall, %.3f CPU-s of its process, %d trajectory-steps",
                    time.perf_counter() - wall, time.process_time() - cpu, trajectory_steps() - steps)


def run_script(sm, main) -> None:
    """The body of a ``script:`` job: ``main(sm, logger)`` inside ``job_log``; a failure prints its one
    line (the traceback is in the log) and exits with status 1."""
    try:
        with job_log(sm.log[0]) as logger:
            wall, cpu, steps = time.perf_counter(), time.process_time(), trajectory_steps()
            main(sm, logger)
            logger.info("job done in %.3f s wall, %.3f CPU-s of its process, %d trajectory-steps",
                        time.perf_counter() - wall, time.process_time() - cpu, trajectory_steps() - steps)
    except JobFailed as exc:
        print(exc, file=sys.stderr)
        sys.exit(1)
