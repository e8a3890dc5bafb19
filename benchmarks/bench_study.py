"""Cost of the reading space: the marginal wall time per reading and the share of stages reused.

Run on demand (not collected by pytest), from the repository root:

    PYTHONPATH=src python benchmarks/bench_readings.py                    # the paper config (long)
    PYTHONPATH=src python benchmarks/bench_readings.py --configfile .test/config/config.yaml
    PYTHONPATH=src python benchmarks/bench_readings.py --cores 2 --set readings.axes='[mc_sd,ci_method]'

In one invocation, two temporary copies of the project (no results, logs or Snakemake state) run
``snakemake --cores N`` from nothing: one with ``readings.run: false`` (the default reading alone,
``default_wall_s``) and one with the reading space (``wall_s``). The number of readings is the
design's (``pdnstudy_workflow.readings.design_rows``: the default, one axis at a time, the factor grid, the
seed replicates), known before any job runs.
``reused_stage_fraction`` is 1 − (stage jobs the reading space adds) / (readings × stages): the share
of the readings' (reading, stage) pairs that no job of their own serves, counted from the keys
(``pdnstudy_workflow.readings``) of every reading run. The marginal cost per reading is
(wall_s − default_wall_s) / (readings − 1).

Per stage (rule), for each run: the jobs Snakemake finished (its log) and the seconds their bodies took
(first to last line of each job's log; process start-up, imports and Snakemake's own scheduling are the
rest of wall × cores). The table is printed and written to ``benchmarks/results/bench_readings.csv``
(git-ignored). ``--from-run DIR`` prints it for a run already made in DIR (no new run).

The last line printed is machine-readable:
``RESULT readings=<int> wall_s=<float> default_wall_s=<float> reused_stage_fraction=<float>``
"""

from __future__ import annotations

import argparse
import collections
import datetime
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
from pdnstudy.readings import reading_config  # noqa: E402
from pdnstudy_workflow.keys import stage_records  # noqa: E402
from pdnstudy_workflow.readings import added_stage_keys, design_rows, load_space, reused_stage_fraction  # noqa: E402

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


def _body_s(log: Path) -> float | None:
    """Seconds from a job log's first to its last time-stamped line (``pdnstudy_workflow.job.job_log``)."""
    stamps = [m.group(1) for line in log.read_text(errors="replace").splitlines() if (m := _STAMP.match(line))]
    if not stamps:
        return None
    t0, t1 = (datetime.datetime.strptime(t, "%Y-%m-%d %H:%M:%S,%f") for t in (stamps[0], stamps[-1]))
    return (t1 - t0).total_seconds()


def stage_breakdown(root: Path) -> list[dict]:
    """One row per rule of the run in ``root``: ``jobs`` (finished, from Snakemake's newest log),
    ``body_s`` (the job logs' seconds under ``logs/<rule>/``), sorted by ``body_s``, largest first."""
    logs = sorted((root / ".snakemake/log").glob("*.snakemake.log"))
    jobs = collections.Counter(_FINISHED.findall(logs[-1].read_text())) if logs else collections.Counter()
    body = collections.Counter()
    for f in (root / "logs").rglob("*.log"):
        rule = f.relative_to(root / "logs").parts[0].removesuffix(".log")
        if (t := _body_s(f)) is not None:
            body[rule] += t
    rows = [{"rule": r, "jobs": jobs.get(r, 0), "body_s": round(body.get(r, 0.0), 1)} for r in set(jobs) | set(body)
            if jobs.get(r) or body.get(r)]  # a log folder named otherwise than its rule, with one line per job
    return sorted(rows, key=lambda r: (-r["body_s"], r["rule"]))


def print_breakdown(title: str, rows: list[dict]) -> None:
    print(f"{title}: jobs and job-body seconds per rule")
    for r in rows:
        print(f"  {r['rule']:<22}{r['jobs']:>6} jobs{r['body_s']:>9.1f} s")


def write_breakdown(path: Path, runs: dict[str, list[dict]]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = ["run,rule,jobs,body_s"] + [f"{run},{r['rule']},{r['jobs']},{r['body_s']}" for run, rows in runs.items()
                                        for r in rows]
    path.write_text("\n".join(lines) + "\n")


def _children_cpu_s() -> float:
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def run(root: Path, configfiles: list[Path], cores: int) -> tuple[float, float]:
    """Wall time and CPU time (user + system, every process of the run) of ``snakemake`` from nothing."""
    args = [sys.executable, "-m", "snakemake", "--cores", str(cores), "--configfile", *map(str, configfiles)]
    t0, c0 = time.perf_counter(), _children_cpu_s()
    proc = subprocess.run(args, cwd=root, capture_output=True, text=True)
    wall, cpu = time.perf_counter() - t0, _children_cpu_s() - c0
    if proc.returncode:
        sys.exit(f"bench_readings: snakemake failed in {root}:\n{proc.stderr[-3000:]}")
    return wall, cpu


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--configfile", action="append", default=[], help="extra config files (merged in order)")
    ap.add_argument("--set", action="append", default=[],
                    help="dotted.key=value overrides, e.g. readings.posterior.sbc_papers=5")
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--keep", action="store_true", help="keep the temporary copies")
    ap.add_argument("--from-run", type=Path, help="print the per-rule breakdown of a run made in this folder")
    a = ap.parse_args()
    if a.from_run:
        print_breakdown(str(a.from_run), stage_breakdown(a.from_run))
        return
    tmp = Path(tempfile.mkdtemp(prefix="bench_readings_"))
    extra = tmp / "overrides.yaml"
    extra.write_text(yaml.safe_dump(overrides(a.set)))
    alone = tmp / "alone.yaml"
    alone.write_text(yaml.safe_dump({"readings": {"run": False}}))
    files = [REPO / "config/config.yaml", *(Path(f).resolve() for f in a.configfile), extra]
    cfg = load_config(*files)
    try:
        default_root = copy_project(tmp / "default")
        default_wall, default_cpu = run(default_root, [*files[1:], alone], a.cores)
        root = copy_project(tmp / "readings")
        wall, cpu = run(root, files[1:], a.cores)
        runs = {"default": stage_breakdown(default_root), "readings": stage_breakdown(root)}
        for name, rows in runs.items():
            print_breakdown(name, rows)
        write_breakdown(REPO / "benchmarks/results/bench_readings.csv", runs)
        space = load_space(REPO / "data/readings.yaml", cfg["readings"]["axes"])
        rows = design_rows(cfg, space)  # the whole design: known before any job runs
        records = {r["reading_id"]: stage_records(reading_config(cfg, space, r["reading"])) for r in rows}
        new = added_stage_keys(records)
        pairs = (len(records) - 1) * len(records["default"])
        reused = reused_stage_fraction(records)
        n = len(records)
        print(f"design {len(rows)} readings ({sum(r['role'] == 'grid' for r in rows)} on the factor grid); "
              f"{len(new)} stage jobs added for {pairs} "
              f"(reading, stage) pairs; marginal cost {(wall - default_wall) / max(n - 1, 1):.2f} s per reading")
        print(f"default alone: {default_wall:.1f} s wall, {default_cpu:.0f} CPU-s; with the reading space: "
              f"{wall:.1f} s wall, {cpu:.0f} CPU-s ({a.cores} cores)")
        print(f"RESULT readings={n} wall_s={wall:.1f} default_wall_s={default_wall:.1f} "
              f"reused_stage_fraction={reused:.3f}")
    finally:
        if not a.keep:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
