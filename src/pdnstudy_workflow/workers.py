"""Stage job bodies in warm worker processes: Snakemake's `run:` jobs on every core, no process per job.

The default profile runs `run:` jobs in threads of the Snakemake process (``force-use-threads``: a
fresh process per job costs 2-3 CPU-s of imports, measured in #19's closing note), so their bodies
share one interpreter lock: the Python-bound stages (the Monte Carlo's integrator loop, the bootstrap,
the audit) ran at little more than one core on two, and the statistics stage one job at a time (its
warning capture is process-global). Here a job's thread hands its body to one of ``n`` persistent
worker processes (a ``concurrent.futures.ProcessPoolExecutor`` started once per Snakemake run, from a
forkserver that imported numpy, scipy, pandas and the stages once) and waits for it.

Snakemake stays the only scheduler: it decides which job runs and when (at most ``--cores`` at once,
so never more bodies than workers); the pool keeps interpreters warm and knows nothing of files,
keys or dependencies. What a body reads is what a thread would have read: Snakemake's own named lists,
with every path a plain string (:class:`Files`), pickled to the worker.
``PDNSTUDY_WORKERS=0`` runs the bodies in the job threads, as before (``benchmarks/bench_workers.py``
measures one against the other).

Under ``--sdm conda`` a rule's ``run:`` block has the path of its conda environment (``conda_env``); its body
then runs in that environment, in a process of its own (``python -m pdnstudy_workflow.workers JOB``, the
job pickled to a file beside its log), started through Snakemake's ``shell``, which activates the environment.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import pickle
import shlex
import signal
import sys
import threading
import time
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from importlib import import_module

from pdnstudy_workflow.job import JobFailed, run_job

ENV = "PDNSTUDY_WORKERS"
PRELOAD = ["numpy", "scipy.stats", "scipy.integrate", "pandas", "pdnstudy_workflow.job"]

_POOL: ProcessPoolExecutor | None = None
_POOL_SIZE = 0
_LOCK = threading.Lock()
FORKSERVER_GRACE_S = 2.0  # how long a job whose workers' codes are unreadable waits for the forkserver's end


def worker_count(cores: int, main_local: bool) -> int:
    """Workers for a Snakemake process with ``cores`` that runs its jobs itself (``main_local``: the main
    process of a local run, not a cluster job); 0 = bodies in the job threads. ``PDNSTUDY_WORKERS``
    overrides (0 switches the pool off)."""
    value = os.environ.get(ENV, "").strip()
    if value:
        try:
            n = int(value)
        except ValueError:
            raise ValueError(f"{ENV} must be an integer (0 = no worker processes), got {value!r}") from None
        if n < 0:
            raise ValueError(f"{ENV} must be >= 0, got {n}")
        return n
    return cores if main_local and cores > 1 else 0


def _pool(n: int) -> ProcessPoolExecutor:
    global _POOL, _POOL_SIZE
    with _LOCK:
        if _POOL is None or _POOL_SIZE != n or getattr(_POOL, "_broken", False):  # never hand out a broken pool
            if _POOL is not None:
                _POOL.shutdown(wait=False)
            ctx = multiprocessing.get_context("forkserver")
            ctx.set_forkserver_preload(PRELOAD)
            _POOL, _POOL_SIZE = ProcessPoolExecutor(max_workers=n, mp_context=ctx), n
        return _POOL


def _discard(pool: ProcessPoolExecutor) -> None:
    global _POOL
    with _LOCK:
        if _POOL is pool:
            _POOL = None
    pool.shutdown(wait=False)


class Files(list):
    """What a body reads of Snakemake's named lists (``input``, ``output``, ``params``, ``wildcards``,
    ``log``), picklable: the items in order, each name by attribute, by key and in ``items()``/``keys()``."""

    def __init__(self, items=(), named=None):
        super().__init__(items)
        self._named = dict(named or {})

    def __getattr__(self, name):
        try:
            return self.__dict__["_named"][name]
        except KeyError:
            raise AttributeError(name) from None

    def __getitem__(self, key):
        return self._named[key] if isinstance(key, str) else super().__getitem__(key)

    def items(self):
        return self._named.items()

    def keys(self):
        return self._named.keys()

    def get(self, key, default=None):
        return self._named.get(key, default)


def plain(named, paths: bool = True) -> Files:
    """``named`` (a Snakemake named list, a mapping or a plain list) as :class:`Files`; ``paths``: every item a plain
    string (Snakemake's file objects carry their rule and workflow, which do not travel)."""
    conv = str if paths else (lambda v: v)

    def value(v):
        return [conv(x) for x in v] if isinstance(v, list) else conv(v)

    named_items = {k: value(v) for k, v in named.items()} if hasattr(named, "items") else {}
    items = named_items.values() if isinstance(named, dict) else (conv(x) for x in named)
    return Files(items, named_items)


def run_body(name: str, input, output, params, wildcards, log, rule: str, cwd: str | None = None) -> None:
    """In a worker: the job of ``rule`` running ``pdnstudy_workflow.stages.<name>.run`` (``job.run_job``), in the
    job's folder ``cwd`` (a rule's paths are relative to Snakemake's working directory)."""
    if cwd is not None and os.getcwd() != cwd:
        os.chdir(cwd)
    run_job(import_module(f"pdnstudy_workflow.stages.{name}").run, input, output, params, wildcards, log, rule)


#: Signals that stop a run from outside (``timeout``, ``kill``, Ctrl-C, a cluster's time limit, a closed terminal).
INTERRUPTS = (signal.SIGTERM, signal.SIGINT, signal.SIGHUP)


def _signal_name(code: int) -> str:
    try:
        return signal.Signals(-code).name
    except ValueError:
        return f"signal {-code}"


def broken_pool_line(rule: str, exitcodes, log_path, server_signal: int | None = None) -> str:
    """The one line of a job whose worker process ended under it, from the pool's exit codes (negative: the
    signal that ended a worker) and the signal that ended the pool's forkserver, if one did. The forkserver
    (or every worker) ended by an interrupt (SIGTERM, SIGINT, SIGHUP): the run was stopped from outside (a
    signal to the run's process group reaches the forkserver too, and then the workers' codes cannot be read:
    255). Otherwise a worker died (another signal, e.g. SIGKILL from the out-of-memory killer, or an exit
    status); the pool then ends the others with SIGTERM, so an interrupt beside it is not the cause."""
    codes = [c for c in exitcodes if c]  # 0 or None: a worker that ended cleanly or is still ending
    if server_signal in INTERRUPTS or (codes and all(c < 0 and -c in INTERRUPTS for c in codes)):
        names = " and ".join(sorted({_signal_name(c) for c in codes if c < 0}
                                    | ({_signal_name(-server_signal)} if server_signal else set())))
        return (f"pdnstudy [{rule}]: the run was interrupted: its worker processes got {names} from outside (the "
                f"run's processes were signalled, e.g. by `timeout`, `kill` or a cluster's time limit); none of "
                f"the job's outputs was kept; the same command resumes the run")
    causes = sorted({f"killed by {_signal_name(c)}" for c in codes if c < 0 and -c not in INTERRUPTS}
                    | {f"exit status {c}" for c in codes if c > 0})
    cause = ", ".join(causes) or "no exit status known"
    oom = ", the signal of the kernel's out-of-memory killer" if "killed by SIGKILL" in causes else ""
    return f"pdnstudy [{rule}]: its worker process died ({cause}{oom}); none of its outputs was kept; see {log_path}"


def _process_table(pool: ProcessPoolExecutor) -> dict:
    """The pool's own table of its worker processes (pid -> process): it gains every worker the pool starts
    and keeps them when the pool breaks; the pool drops the table itself on shutdown, so it is taken first."""
    return getattr(pool, "_processes", None) or {}


def _exitcodes(pool: ProcessPoolExecutor, table: dict) -> list[int | None]:
    """The exit codes of a broken pool's workers, read once its own thread has reaped them (read beside it,
    each status is raced for and the loser reads 255), and once per pool (kept on it): every job of the pool
    that broke asks, and ``shutdown`` is not safe to call from two threads at once."""
    with _LOCK:
        if not hasattr(pool, "pdnstudy_exitcodes"):
            pool.shutdown(wait=True)
            pool.pdnstudy_exitcodes = [proc.exitcode for proc in list(table.values())]
        return pool.pdnstudy_exitcodes


def forkserver_signal(grace_s: float = 0.0) -> int | None:
    """The signal that ended this process's multiprocessing forkserver, if it has ended by one (read with
    ``WNOWAIT``: it stays for multiprocessing to reap and restart); None while it runs, or if unknown.

    ``grace_s``: how long to wait for it to end. A signal to the run's process group reaches the workers and
    the forkserver at once, but a loaded machine may end the worker (and break the pool) well before the
    forkserver; without the wait the interrupt would be reported as a worker that died."""
    from multiprocessing import forkserver

    pid = getattr(getattr(forkserver, "_forkserver", None), "_forkserver_pid", None)
    if not pid or not hasattr(os, "waitid"):
        return None
    deadline = time.monotonic() + grace_s
    while True:
        try:
            res = os.waitid(os.P_PID, pid, os.WEXITED | os.WNOHANG | os.WNOWAIT)
        except ChildProcessError:
            return None
        if res is not None:
            return res.si_status if res.si_code in (os.CLD_KILLED, os.CLD_DUMPED) else None
        if time.monotonic() >= deadline:
            return None
        time.sleep(0.02)


def _unreadable(exitcodes) -> bool:
    """Whether no worker's exit code says why it ended (255: its status was taken by the forkserver's end)."""
    return not any(c and c != 255 for c in exitcodes)


def _fail_broken(rule: str, output, log, exitcodes, server_signal: int | None = None) -> None:
    line = broken_pool_line(rule, exitcodes, log[0], server_signal)
    for path in (v for _, vs in output.items() for v in (vs if isinstance(vs, list) else [vs])):
        with contextlib.suppress(OSError):
            os.unlink(path)
    with contextlib.suppress(OSError), open(log[0], "a") as fh:  # the worker died before it could say so
        fh.write(line + "\n")
    raise JobFailed(line)


def job_file(log) -> str:
    """Where a job in its own process finds its arguments: beside its log."""
    return f"{log[0]}.job.pickle"


def run_in_env(name: str, input, output, params, wildcards, log, rule: str, conda_env, conda_base_path=None,
               python: str = "python") -> None:
    """The body in a process of its own, in the conda environment ``conda_env`` when one is given (the rule's
    ``conda:``, under ``--sdm conda``), else in this environment's ``python``."""
    path = job_file(log)
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "wb") as fh:
        pickle.dump((name, plain(input), plain(output), plain(params, paths=False), plain(wildcards), plain(log),
                     rule, os.getcwd()), fh)
    try:
        if conda_env:
            from snakemake.shell import shell  # the workflow side only: Snakemake activates the environment

            shell(f"python -m pdnstudy_workflow.workers {shlex.quote(path)}", conda_env=conda_env,
                  conda_base_path=conda_base_path)
        else:
            import subprocess

            done = subprocess.run([python, "-m", "pdnstudy_workflow.workers", path], stderr=subprocess.PIPE,
                                  text=True)
            if done.returncode < 0:  # ended by a signal, as a pool's worker can be
                _fail_broken(rule, plain(output), plain(log), [done.returncode])
            if done.returncode:
                raise JobFailed(done.stderr.strip().splitlines()[-1] if done.stderr.strip()
                                else f"pdnstudy [{rule}]: exit status {done.returncode}; see {log[0]}")
    except JobFailed:
        raise
    except Exception as exc:  # noqa: BLE001 (the shell's CalledProcessError: the body printed its one line)
        code = getattr(exc, "returncode", 0)
        if code > 128 and code - 128 in {s.value for s in signal.Signals}:  # bash reports a signal as 128 + n
            _fail_broken(rule, plain(output), plain(log), [128 - code])
        where = f" in the conda environment {conda_env}" if conda_env else ""
        raise JobFailed(f"pdnstudy [{rule}]: its process{where} failed ({exc}); see {log[0]}") from None
    finally:
        with contextlib.suppress(OSError):
            os.unlink(path)


def run_stage(name: str, input, output, params, wildcards, log, rule: str, workers: int, conda_env=None,
              conda_base_path=None) -> None:
    """A `run:` block's job: its stage's body in a worker process (``workers`` > 0), in this thread, or, with a
    conda environment (``conda_env``, under ``--sdm conda``), in a process of its own in that environment.

    Failures are the body's own (``job.JobFailed``, one line, traceback in the job's log). A worker
    that ends under its job fails the job with one line (the run interrupted from outside, or the worker
    died: :func:`broken_pool_line`), also written to the job's log; the next job starts a fresh pool."""
    if conda_env:
        run_in_env(name, input, output, params, wildcards, log, rule, conda_env, conda_base_path)
        return
    if workers <= 0:
        run_body(name, input, output, params, wildcards, log, rule)
        return
    call_in_pool(_pool(workers), run_body, (name, plain(input), plain(output), plain(params, paths=False),
                                            plain(wildcards), plain(log), rule, os.getcwd()), rule, output, log)


def call_in_pool(pool: ProcessPoolExecutor, fn, args: tuple, rule: str, output, log) -> None:
    """``fn(*args)`` in a worker of ``pool``, waited for; a worker ending under it fails the job of ``rule`` in
    one line (:func:`broken_pool_line`), its ``output`` removed and the line added to its ``log``."""
    table = _process_table(pool)
    try:
        future = pool.submit(fn, *args)
        table = _process_table(pool)  # the same table, now with the worker this job may have started
        future.result()
    except BrokenProcessPool:
        codes = _exitcodes(pool, table)  # before _discard, whose shutdown forgets the pool's thread
        _discard(pool)
        grace_s = FORKSERVER_GRACE_S if _unreadable(codes) else 0.0
        _fail_broken(rule, plain(output), plain(log), codes, forkserver_signal(grace_s))


def main(argv=None) -> int:
    """``python -m pdnstudy_workflow.workers JOB``: the job pickled by :func:`run_in_env`, in this process; a
    failure prints its one line (the traceback is in the job's log) and exits with status 1."""
    argv = sys.argv[1:] if argv is None else argv
    with open(argv[0], "rb") as fh:
        job = pickle.load(fh)
    try:
        run_body(*job)
    except JobFailed as exc:
        print(exc, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
