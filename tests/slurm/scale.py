"""Measure a 10^4-trial Monte Carlo through SLURM, then extrapolate to 10^5 trials x 1,000 readings.

    bash tests/slurm/local_cluster.sh start && eval "$(bash tests/slurm/local_cluster.sh env)"
    PYTHONPATH=src python tests/slurm/scale.py          # ~5 min on 2 cores; writes the two files below

It runs the ``.test`` config with ``montecarlo.trials`` = ``chunk_size`` = 10^4 (one chunk job per
set-point; no sensitivity variants, no reading space) up to the default variant's statistics, in a
temporary copy of the project, through ``--profile workflow/profiles/slurm``. From the run's own benchmark
files (``results/benchmarks/``, written by Snakemake for ``montecarlo_chunk`` and ``statistics``) and the
sizes of what it wrote, it records the measurements in ``tests/slurm/scale_measured.csv`` and rewrites the
block between the ``scale:begin`` / ``scale:end`` markers of ``docs/cluster.md``: the arithmetic for
10^5 trials x 1,000 readings. Every number of that block comes from the CSV; nothing is typed in.

The extrapolation is linear and says so: a chunk of 10^4 trials costs what the measured one cost, the
statistics job grows with trials x bootstrap resamples (the .test config uses fewer resamples than the
paper run's config/config.yaml), storage grows with trials; and each reading is taken to have its own
Monte Carlo key (an upper bound: readings that share a key share its jobs).
"""

from __future__ import annotations

import csv
import math
import subprocess
import sys
import time
from pathlib import Path

import yaml

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
import helpers_pipeline as hp  # noqa: E402

MEASURED_CSV = HERE / "scale_measured.csv"
DOC = hp.REPO / "docs/cluster.md"
BEGIN, END = "<!-- scale:begin (written by tests/slurm/scale.py) -->", "<!-- scale:end -->"
MEASURED_TRIALS = 10_000
TARGET_TRIALS, TARGET_READINGS, TARGET_CHUNK = 100_000, 1_000, 10_000


def benchmark_rows(root: Path, rule: str) -> list[dict]:
    rows = []
    for tsv in sorted((root / "results/benchmarks" / rule).rglob("*.tsv")):
        with tsv.open() as fh:
            rows.extend(csv.DictReader(fh, delimiter="\t"))
    if not rows:
        raise SystemExit(f"scale.py: no benchmark files under {root / 'results/benchmarks' / rule}")
    return rows


def du_bytes(path: Path) -> int:
    return sum(p.stat().st_size for p in path.rglob("*") if p.is_file()) if path.is_dir() else path.stat().st_size


def measure(work: Path) -> dict:
    root = hp.copy_project(work / "project")
    override = hp.write_yaml(work / "mc_1e4.yaml", {
        "montecarlo": {"trials": MEASURED_TRIALS, "chunk_size": MEASURED_TRIALS},
        "sensitivity": {"run": []}, "readings": {"run": False}})
    target = hp.stage_file("statistics", "summary", override)
    trials = hp.stage_file("montecarlo", "trials", override)
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--profile", "workflow/profiles/slurm",
                           "--configfile", hp.TEST_CONFIG, str(override), "--", target],
                          cwd=root, env=hp.env(), text=True, capture_output=True, timeout=3600)
    wall_s = time.perf_counter() - t0
    hp.check(proc, "the 10^4-trial Monte Carlo through SLURM")
    out = proc.stdout + proc.stderr
    chunks, stats = benchmark_rows(root, "montecarlo_chunk"), benchmark_rows(root, "statistics")
    cfg = hp.run_config(override)
    mc_dir = (root / trials).parent
    return {
        "trials_per_setpoint": MEASURED_TRIALS,
        "setpoints": len(cfg["montecarlo"]["setpoints_deg"]),
        "chunk_size": MEASURED_TRIALS,
        "bootstrap_resamples": cfg["statistics"]["bootstrap_resamples"],
        "sbatch_jobs": out.count("has been submitted with SLURM jobid"),
        "run_wall_s": round(wall_s, 1),
        "load_average_1min": Path("/proc/loadavg").read_text().split()[0],
        "chunk_jobs": len(chunks),
        "chunk_wall_s_max": max(float(r["s"]) for r in chunks),
        "chunk_cpu_s_mean": round(sum(float(r["cpu_time"]) for r in chunks) / len(chunks), 2),
        "chunk_max_rss_mb": max(float(r["max_rss"]) for r in chunks),
        "statistics_wall_s": max(float(r["s"]) for r in stats),
        "statistics_cpu_s": max(float(r["cpu_time"]) for r in stats),
        "statistics_max_rss_mb": max(float(r["max_rss"]) for r in stats),
        "montecarlo_bytes": du_bytes(mc_dir),
        "statistics_bytes": du_bytes((root / target).parent),
    }


def write_measured(m: dict) -> None:
    with MEASURED_CSV.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["quantity", "value"])
        w.writerows(m.items())


def read_measured() -> dict:
    with MEASURED_CSV.open() as fh:
        return {row["quantity"]: float(row["value"]) for row in csv.DictReader(fh)}


def extrapolation(m: dict) -> str:
    """The markdown block: measured, then 10^5 trials x 1,000 readings (linear in trials and resamples)."""
    paper_resamples = yaml.safe_load((hp.REPO / "config/config.yaml").read_text())["statistics"]["bootstrap_resamples"]
    sp = int(m["setpoints"])
    trial_scale = TARGET_TRIALS / m["trials_per_setpoint"]
    chunks_per_reading = sp * math.ceil(TARGET_TRIALS / TARGET_CHUNK)
    chunk_cpu_s = m["chunk_cpu_s_mean"] * TARGET_CHUNK / m["chunk_size"]
    stats_cpu_s = m["statistics_cpu_s"] * trial_scale * paper_resamples / m["bootstrap_resamples"]
    core_h = TARGET_READINGS * (chunks_per_reading * chunk_cpu_s + stats_cpu_s) / 3600
    storage_gb = TARGET_READINGS * (m["montecarlo_bytes"] * trial_scale + m["statistics_bytes"]) / 1e9
    rows = [
        ("Monte Carlo chunk jobs", f"{int(m['chunk_jobs'])} ({sp} set-points x 1 chunk of 10^4)",
         f"{chunks_per_reading} per reading x {TARGET_READINGS} = {chunks_per_reading * TARGET_READINGS}"),
        ("statistics jobs", "1", f"1 per reading = {TARGET_READINGS}"),
        ("CPU time per chunk job", f"{m['chunk_cpu_s_mean']:.1f} s (wall {m['chunk_wall_s_max']:.1f} s)",
         f"{chunk_cpu_s:.1f} s (10^4 trials per chunk)"),
        ("memory per chunk job (max RSS)", f"{m['chunk_max_rss_mb']:.0f} MB", f"{m['chunk_max_rss_mb']:.0f} MB"),
        ("CPU time per statistics job", f"{m['statistics_cpu_s']:.1f} s ({int(m['bootstrap_resamples'])} resamples)",
         f"{stats_cpu_s / 60:.1f} min ({paper_resamples} resamples, x{trial_scale:.0f} trials)"),
        ("memory per statistics job (max RSS)", f"{m['statistics_max_rss_mb']:.0f} MB",
         "bounded by the bootstrap's batches; the profile gives 16 GB"),
        ("core-hours (chunks + statistics)", "", f"{core_h:.0f}"),
        ("storage (Monte Carlo + statistics outputs)",
         f"{(m['montecarlo_bytes'] + m['statistics_bytes']) / 1e6:.1f} MB",
         f"{storage_gb:.0f} GB"),
    ]
    lines = [BEGIN, "",
             f"Measured: {int(m['sbatch_jobs'])} `sbatch` jobs in {m['run_wall_s']:.0f} s wall time (load average "
             f"{m['load_average_1min']} on the 2-core test machine; wall times are inflated by it, CPU times much "
             "less).", "",
             "| quantity | measured (10^4 trials per set-point, one reading) | 10^5 trials x 1,000 readings |",
             "|---|---|---|"]
    lines += [f"| {a} | {b} | {c} |" for a, b, c in rows]
    lines += ["", END]
    return "\n".join(lines)


def write_doc(block: str) -> None:
    text = DOC.read_text()
    if BEGIN not in text or END not in text:
        raise SystemExit(f"scale.py: {DOC} has no {BEGIN} ... {END} block")
    head, rest = text.split(BEGIN, 1)
    DOC.write_text(head + block + rest.split(END, 1)[1])


def main() -> None:
    import tempfile

    if "--report-only" not in sys.argv:
        with tempfile.TemporaryDirectory(prefix="pdnstudy-scale-") as work:
            write_measured(measure(Path(work)))
    write_doc(extrapolation(read_measured()))
    print(f"scale.py: wrote {MEASURED_CSV.relative_to(hp.REPO)} and the block in {DOC.relative_to(hp.REPO)}")


if __name__ == "__main__":
    main()
