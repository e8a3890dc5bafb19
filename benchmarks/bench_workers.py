"""Stage bodies in worker processes against bodies in Snakemake's job threads (pdnstudy_workflow.workers).

Run on demand (not collected by pytest), from the repository root:

    PYTHONPATH=src python benchmarks/bench_workers.py                                   # the default reading
    PYTHONPATH=src python benchmarks/bench_workers.py --configfile .test/config/config.yaml --target tables readings

Two temporary copies of the project run ``snakemake --cores N`` from nothing, one after the other in this
process: the baseline with ``PDNSTUDY_WORKERS=0`` (every body in a thread of the Snakemake process, as
before the pool) and one with the worker pool (the default). Printed: wall and CPU seconds of each, their
ratio, and whether the two runs' published tables are byte-identical (they must be: the pool changes
where a body runs, never what it computes).

The last line printed is machine-readable:
``RESULT threads_wall_s=<float> workers_wall_s=<float> ratio=<float> identical=<bool>``
"""

from __future__ import annotations

import argparse
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_study import _children_cpu_s, copy_project


def run(root: Path, args: list[str], workers: str | None) -> tuple[float, float]:
    env = dict(os.environ)
    env.pop("PDNSTUDY_WORKERS", None)
    if workers is not None:
        env["PDNSTUDY_WORKERS"] = workers
    t0, c0 = time.perf_counter(), _children_cpu_s()
    proc = subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=root, env=env, capture_output=True,
                          text=True)
    if proc.returncode:
        sys.exit(f"bench_workers: snakemake failed in {root}:\n{proc.stderr[-3000:]}")
    return time.perf_counter() - t0, _children_cpu_s() - c0


def digests(root: Path, reports: str) -> dict[str, str]:
    return {str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted((root / reports).rglob("*.csv"))}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--configfile", default="config/default_only.yaml")
    ap.add_argument("--target", nargs="*", default=[], help="rules or files (default: the workflow's default)")
    ap.add_argument("--reports", default=None, help="reports folder to compare (default: from the config file)")
    ap.add_argument("--cores", type=int, default=2)
    a = ap.parse_args()
    reports = a.reports or (".test/reports" if a.configfile.startswith(".test") else "reports")
    args = ["--cores", str(a.cores), "--configfile", a.configfile, "--", *a.target]
    tmp = Path(tempfile.mkdtemp(prefix="bench_workers_"))
    try:
        out = {}
        for name, workers in (("threads", "0"), ("workers", None)):
            root = copy_project(tmp / name)
            wall, cpu = run(root, args, workers)
            out[name] = (wall, cpu, digests(root, reports))
            print(f"{name:<8} {wall:8.1f} s wall {cpu:8.0f} CPU-s (children reaped)")
        identical = out["threads"][2] == out["workers"][2] and bool(out["threads"][2])
        ratio = out["workers"][0] / out["threads"][0]
        print(f"workers / threads wall: {ratio:.2f}; published tables identical: {identical}")
        print(f"RESULT threads_wall_s={out['threads'][0]:.1f} workers_wall_s={out['workers'][0]:.1f} "
              f"ratio={ratio:.3f} identical={identical}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
