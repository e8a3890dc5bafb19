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
"""

from __future__ import annotations

import multiprocessing
import os
import threading
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from importlib import import_module

from pdnstudy_workflow.job import run_job

ENV = "PDNSTUDY_WORKERS"
PRELOAD = ["numpy", "scipy.stats", "scipy.integrate", "pandas", "pdnstudy_workflow.job"]

_POOL: ProcessPoolExecutor | None = None
_POOL_SIZE = 0
_LOCK = threading.Lock()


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
        if _POOL is None or _POOL_SIZE != n:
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


def run_stage(name: str, input, output, params, wildcards, log, rule: str, workers: int) -> None:
    """A `run:` block's job: its stage's body in a worker process (``workers`` > 0) or in this thread.

    Failures are the body's own (``job.JobFailed``, one line, traceback in the job's log). A worker
    that dies (killed, out of memory) fails the job it ran with one line and the next job starts a
    fresh pool."""
    if workers <= 0:
        run_body(name, input, output, params, wildcards, log, rule)
        return
    pool = _pool(workers)
    try:
        future = pool.submit(run_body, name, plain(input), plain(output), plain(params, paths=False),
                             plain(wildcards), plain(log), rule, os.getcwd())
        future.result()
    except BrokenProcessPool as exc:
        _discard(pool)
        raise RuntimeError(f"pdnstudy [{rule}]: its worker process died ({exc}); see {log[0]}") from None
