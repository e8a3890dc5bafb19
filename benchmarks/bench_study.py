"""The whole study's cost on this machine: a fresh full run, the default reading alone, the reading space's share.

Run on demand (not collected by pytest), from the repository root:

    PYTHONPATH=src python benchmarks/bench_study.py                      # the paper config (~10-20 min)
    PYTHONPATH=src python benchmarks/bench_study.py --configfile .test/config/config.yaml
    PYTHONPATH=src python benchmarks/bench_study.py --from-run DIR        # the breakdown of a run made in DIR

In one invocation, two temporary copies of the project (no results, logs or Snakemake state) run
``snakemake --cores N`` from nothing: one with ``readings.run: false`` (the default reading alone,
``default_s``) and one with the reading space (``full_s``); ``readings_ratio`` = full_s / default_s. The full run's
committed-report files are compared with the repository's (``reports_identical``).

Per rule, for each run: the jobs Snakemake finished (its log), the wall and CPU seconds of their bodies and the
trajectory-steps they simulated (each job's ``job done in`` log line, ``pdnstudy_workflow.job``; a rule whose jobs
have no such line is timed from its log's first to last line). Snakemake's own CPU (its main process, threads included)
is sampled from /proc while it runs: scheduling, DAG updates, job bookkeeping (the job bodies run in worker
processes, the ``job done in`` lines).

The floor: the trajectory-steps the full run simulated (``steps_G``, billions), at the simulator's throughput measured
here in this process (the Monte Carlo workload of ``bench_simulator.py``: 600 trajectories, 3 s), on N cores
(``floor_s``). The table is printed and written to ``benchmarks/results/bench_study.csv`` (git-ignored).

``--record`` also writes the RESULT's numbers, with the config hash, commit and date, to ``benchmarks/measured.json``
(committed): the README's times and the run's opening line (the Snakefile's ``onstart``) quote that file.

The last line printed is machine-readable:
``RESULT full_s=<float> default_s=<float> readings_ratio=<float> steps_G=<float> floor_s=<float>``
"""

from __future__ import annotations

import argparse
import collections
import datetime
import filecmp
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from pdnstudy.config import load_config  # noqa: E402
from pdnstudy_workflow.readings import design_rows, load_space  # noqa: E402

ITEMS = ("Snakefile", "profiles", "workflow", "config", "data", "src", ".test", ".gitignore")


def copy_project(dst: Path) -> Path:
    ignore = shutil.ignore_patterns("__pycache__", ".snakemake", "results", "logs", "reports")
    dst.mkdir(parents=True)
    for item in ITEMS:
        src = REPO / item
        if src.is_dir():
            shutil.copytree(src, dst / item, ignore=ignore, symlinks=True)
        elif src.exists():
            shutil.copy2(src, dst / item)
    return dst


def overrides(sets: list[str]) -> dict:
    """``a.b=3`` (YAML values) as a nested partial config."""
    out: dict = {}
    for s in sets:
        dotted, value = s.split("=", 1)
        *head, last = dotted.split(".")
        node = out
        for part in head:
            node = node.setdefault(part, {})
        node[last] = yaml.safe_load(value)
    return out


_STAMP = re.compile(r"^(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d,\d{3}) ")
_FINISHED = re.compile(r"Finished jobid: \d+ \(Rule: (\w+)\)")
_DONE = re.compile(r"job done in ([\d.]+) s wall, ([\d.]+) CPU-s of its process(?:, (\d+) trajectory-steps)?")


def _span_s(text: str) -> float | None:
    """Seconds from a job log's first to its last time-stamped line (``pdnstudy_workflow.job.job_log``)."""
    stamps = [m.group(1) for line in text.splitlines() if (m := _STAMP.match(line))]
    if not stamps:
        return None
    t0, t1 = (datetime.datetime.strptime(t, "%Y-%m-%d %H:%M:%S,%f") for t in (stamps[0], stamps[-1]))
    return (t1 - t0).total_seconds()


def job_costs(text: str) -> tuple[float, float, int] | None:
    """(wall s, CPU s, trajectory-steps) of one job log: its ``job done in`` line, else its first-to-last span
    (CPU and steps unknown: 0)."""
    if m := _DONE.search(text):
        return float(m.group(1)), float(m.group(2)), int(m.group(3) or 0)
    span = _span_s(text)
    return None if span is None else (span, 0.0, 0)


def stage_breakdown(root: Path) -> list[dict]:
    """One row per rule of the run in ``root``: ``jobs`` (finished, from Snakemake's newest log), ``body_s``,
    ``body_cpu_s`` and ``steps`` (the job logs under ``logs/<rule>/``), largest ``body_s`` first. The batch rules of a
    family (``audit_batch_*``) are one row."""
    logs = sorted((root / ".snakemake/log").glob("*.snakemake.log"))
    finished = _FINISHED.findall(logs[-1].read_text()) if logs else []
    jobs = collections.Counter(re.sub(r"^(\w+?_batch)_\w+$", r"\1", r) for r in finished)
    cost = collections.defaultdict(lambda: [0.0, 0.0, 0])
    for f in (root / "logs").rglob("*.log"):
        rule = f.relative_to(root / "logs").parts[0].removesuffix(".log")
        if (c := job_costs(f.read_text(errors="replace"))) is not None:
            for i, v in enumerate(c):
                cost[rule][i] += v
    rows = [{"rule": r, "jobs": jobs.get(r, 0), "body_s": round(cost[r][0], 1), "body_cpu_s": round(cost[r][1], 1),
             "steps": cost[r][2]} for r in set(jobs) | set(cost) if jobs.get(r) or cost[r][0]]
    return sorted(rows, key=lambda r: (-r["body_s"], r["rule"]))


def print_breakdown(title: str, rows: list[dict]) -> None:
    print(f"{title}: jobs, job-body wall and CPU seconds, trajectory-steps per rule")
    for r in rows:
        print(f"  {r['rule']:<24}{r['jobs']:>6} jobs{r['body_s']:>9.1f} s{r['body_cpu_s']:>9.1f} CPU-s"
              f"{r['steps'] / 1e6:>10.1f} M steps")


def write_breakdown(path: Path, runs: dict[str, list[dict]]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = ["run,rule,jobs,body_s,body_cpu_s,steps"] + [
        f"{run},{r['rule']},{r['jobs']},{r['body_s']},{r['body_cpu_s']},{r['steps']}"
        for run, rows in runs.items() for r in rows]
    path.write_text("\n".join(lines) + "\n")


def _children_cpu_s() -> float:
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def _own_cpu_s(pid: int) -> float | None:
    """User + system CPU seconds of process ``pid`` itself, its threads included, its children not (/proc)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return None
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def run(root: Path, configfiles: list[Path], cores: int) -> tuple[float, float]:
    """Wall time and the CPU of Snakemake's own process (its scheduling, DAG and job bookkeeping; sampled from /proc
    until it ends: the job bodies run in worker processes, the forkserver's children, which its rusage never sees;
    their CPU is in the job logs)."""
    args = [sys.executable, "-m", "snakemake", "--cores", str(cores), "--configfile", *map(str, configfiles)]
    t0 = time.perf_counter()
    with open(root / "snakemake.out", "w") as out:
        proc = subprocess.Popen(args, cwd=root, stdout=out, stderr=subprocess.STDOUT)
        own = 0.0
        while proc.poll() is None:
            own = _own_cpu_s(proc.pid) or own
            time.sleep(0.5)
    wall = time.perf_counter() - t0
    if proc.returncode:
        sys.exit(f"bench_study: snakemake failed in {root}:\n{(root / 'snakemake.out').read_text()[-3000:]}")
    return wall, own


def simulator_rate() -> float:
    """Trajectory-steps per second of the simulator on the Monte Carlo workload (``bench_simulator.py``), best of 3."""
    sys.path.insert(0, str(REPO / "benchmarks"))
    import numpy as np
    from bench_simulator import bench_simulator

    return bench_simulator(600, np.random.default_rng(0))[0]


def reports_identical(root: Path) -> bool:
    """The run's reports folder holds every committed report file, byte for byte."""
    committed = [p for p in (REPO / "reports").rglob("*") if p.is_file() and p.name != "snakemake-report.html"]
    return all((root / "reports" / p.relative_to(REPO / "reports")).is_file()
               and filecmp.cmp(p, root / "reports" / p.relative_to(REPO / "reports"), shallow=False)
               for p in committed)


def summary(name: str, wall: float, own_cpu: float, rows: list[dict], cores: int) -> None:
    body_wall, body_cpu = sum(r["body_s"] for r in rows), sum(r["body_cpu_s"] for r in rows)
    print(f"{name}: {wall:.1f} s wall on {cores} cores, {sum(r['jobs'] for r in rows)} jobs; job bodies "
          f"{body_wall:.0f} s wall ({body_wall / wall / cores:.0%} of the cores' time), {body_cpu:.0f} CPU-s; "
          f"Snakemake's own process {own_cpu:.0f} CPU-s ({own_cpu / wall:.2f} of a core)")


MEASURED = REPO / "benchmarks/measured.json"


def record(result: dict, cfg: dict, cores: int) -> None:
    """``benchmarks/measured.json``: the RESULT, the config hash it holds for, the commit, the date and the cores."""
    import json

    from pdnstudy_workflow.measured import study_hash

    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=REPO, capture_output=True,
                            text=True).stdout.strip()
    old = json.loads(MEASURED.read_text()) if MEASURED.is_file() else {}  # bench_install.py's numbers stay
    MEASURED.write_text(json.dumps({**old, **result, "study_hash": study_hash(cfg), "cores": cores, "commit": commit,
                                    "date": datetime.date.today().isoformat()},
                                   indent=1) + "\n")
    print(f"recorded in {MEASURED}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], allow_abbrev=False)
    ap.add_argument("--configfile", action="append", default=[], help="extra config files (merged in order)")
    ap.add_argument("--set", action="append", default=[],
                    help="dotted.key=value overrides, e.g. readings.posterior.sbc_papers=5")
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--keep", action="store_true", help="keep the temporary copies")
    ap.add_argument("--from-run", type=Path, help="print the per-rule breakdown of a run made in this folder")
    ap.add_argument("--record", action="store_true", help="write the RESULT to benchmarks/measured.json")
    a = ap.parse_args()
    if a.from_run:
        print_breakdown(str(a.from_run), stage_breakdown(a.from_run))
        return
    tmp = Path(tempfile.mkdtemp(prefix="bench_study_"))
    extra = tmp / "overrides.yaml"
    extra.write_text(yaml.safe_dump(overrides(a.set)))
    alone = tmp / "alone.yaml"
    alone.write_text(yaml.safe_dump({"readings": {"run": False}}))
    files = [REPO / "config/config.yaml", *(Path(f).resolve() for f in a.configfile), extra]
    cfg = load_config(*files)
    try:
        print(f"bench_study: the default reading alone, from nothing, in {tmp}/default", flush=True)
        default_root = copy_project(tmp / "default")
        default_wall, default_own = run(default_root, [*files[1:], alone], a.cores)
        print(f"bench_study: the whole study, from nothing, in {tmp}/full", flush=True)
        root = copy_project(tmp / "full")
        wall, own = run(root, files[1:], a.cores)
        runs = {"default": stage_breakdown(default_root), "full": stage_breakdown(root)}
        for name, rows in runs.items():
            print_breakdown(name, rows)
        write_breakdown(REPO / "benchmarks/results/bench_study.csv", runs)
        summary("default alone", default_wall, default_own, runs["default"], a.cores)
        summary("whole study", wall, own, runs["full"], a.cores)
        rows = design_rows(cfg, load_space(REPO / "data/readings.yaml", cfg["readings"]["axes"]))
        print(f"design: {len(rows)} readings ({sum(r['role'] == 'grid' for r in rows)} on the factor grid)")
        same = reports_identical(root) if not a.configfile and not a.set else None
        print(f"the full run's reports equal the committed ones: {same} (compared on the default config only)")
        steps = sum(r["steps"] for r in runs["full"])
        rate = simulator_rate()
        floor = steps / rate / a.cores
        print(f"trajectory-steps simulated: {steps / 1e9:.3f} G; simulator {rate / 1e6:.2f} M steps/s a core; "
              f"floor {floor:.0f} s on {a.cores} cores")
        result = {"full_s": round(wall, 1), "default_s": round(default_wall, 1),
                  "readings_ratio": round(wall / default_wall, 2), "steps_G": round(steps / 1e9, 3),
                  "floor_s": round(floor, 1)}
        print("RESULT " + " ".join(f"{k}={v}" for k, v in result.items()))
        if a.record:
            record(result, cfg, a.cores)
    finally:
        if not a.keep:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
