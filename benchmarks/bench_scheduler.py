"""Snakemake's own cost per job under its two schedulers (``--scheduler ilp``, the default, and ``greedy``).

Run on demand (not collected by pytest):

    python benchmarks/bench_scheduler.py            # 1200 jobs
    python benchmarks/bench_scheduler.py --jobs 400

A temporary workflow of ``--jobs`` trivial ``run:`` jobs (in threads, as the default profile runs them; each writes
one small file) in groups of 40 that feed a gather each, then one target, runs from nothing with ``--cores 2`` under
each scheduler, interleaved (best of ``--repeats``). The jobs do no work, so the wall time is Snakemake's: DAG,
scheduling passes, job bookkeeping. The study's DAG has the same shape (many small keyed jobs, their gathers):
``profiles/default`` ships the faster.

The last line printed is machine-readable: ``RESULT jobs=<int> ilp_ms_per_job=<float> greedy_ms_per_job=<float>``
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SNAKEFILE = """
N, GROUP = {jobs}, 40
rule all:
    input: expand("g/{{g}}.txt", g=range(N // GROUP))
rule leaf:
    output: "x/{{i}}.txt"
    run:
        open(output[0], "w").write(wildcards.i)
rule gather:
    input: lambda w: expand("x/{{i}}.txt", i=range(int(w.g) * GROUP, (int(w.g) + 1) * GROUP))
    output: "g/{{g}}.txt"
    run:
        open(output[0], "w").write(str(len(input)))
"""


def run_once(root: Path, scheduler: str) -> float:
    for d in ("x", "g", ".snakemake"):
        shutil.rmtree(root / d, ignore_errors=True)
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "2", "--quiet", "--force-use-threads",
                           "--scheduler", scheduler],
                          cwd=root, capture_output=True, text=True)
    if proc.returncode:
        sys.exit(f"bench_scheduler: snakemake failed ({scheduler}):\n{proc.stderr[-2000:]}")
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], allow_abbrev=False)
    ap.add_argument("--jobs", type=int, default=1200, help="leaf jobs (a multiple of 40)")
    ap.add_argument("--repeats", type=int, default=2)
    a = ap.parse_args()
    if a.jobs % 40 or a.jobs <= 0:
        sys.exit("bench_scheduler: --jobs must be a positive multiple of 40")
    root = Path(tempfile.mkdtemp(prefix="bench_scheduler_"))
    try:
        (root / "Snakefile").write_text(SNAKEFILE.format(jobs=a.jobs))
        n = a.jobs + a.jobs // 40 + 1
        best = {"ilp": float("inf"), "greedy": float("inf")}
        for _ in range(a.repeats):
            for s in best:
                best[s] = min(best[s], run_once(root, s))
        for s, t in best.items():
            print(f"{s:>6}: {t:.1f} s for {n} jobs, {1000 * t / n:.1f} ms a job")
        print(f"greedy / ilp: {best['greedy'] / best['ilp']:.2f}")
        print(f"RESULT jobs={n} ilp_ms_per_job={1000 * best['ilp'] / n:.1f} "
              f"greedy_ms_per_job={1000 * best['greedy'] / n:.1f}")
    finally:
        shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    main()
