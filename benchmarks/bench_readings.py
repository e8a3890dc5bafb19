"""Cost of the reading space: the marginal wall time per reading and the share of stages reused.

Run on demand (not collected by pytest), from the repository root:

    PYTHONPATH=src python benchmarks/bench_readings.py                    # the paper config (long)
    PYTHONPATH=src python benchmarks/bench_readings.py --configfile .test/config/config.yaml
    PYTHONPATH=src python benchmarks/bench_readings.py --cores 2 --set readings.n_sample=16

In one invocation, two temporary copies of the project (no results, logs or Snakemake state) run
``snakemake --cores N`` from nothing: one with ``readings.run: false`` (the default reading alone,
``default_wall_s``) and one with the reading space (``wall_s``). The number of readings is the
design plus the readings the search ran (``results/readings/<key>/search/step*.json``).
``reused_stage_fraction`` is 1 − (stage jobs the reading space adds) / (readings × stages): the share
of the readings' (reading, stage) pairs that no job of their own serves, counted from the keys
(``pdnstudy.readings.jobs``) of every reading run. The marginal cost per reading is
(wall_s − default_wall_s) / (readings − 1).

The last line printed is machine-readable:
``RESULT readings=<int> wall_s=<float> default_wall_s=<float> reused_stage_fraction=<float>``
"""

from __future__ import annotations

import argparse
import json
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
from pdnstudy.keys import stage_records  # noqa: E402
from pdnstudy.readings import reading_config  # noqa: E402
from pdnstudy.readings.jobs import added_stage_keys, design_rows, load_space, reused_stage_fraction  # noqa: E402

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
    ap.add_argument("--set", action="append", default=[], help="dotted.key=value overrides, e.g. readings.n_sample=16")
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--keep", action="store_true", help="keep the temporary copies")
    a = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="bench_readings_"))
    extra = tmp / "overrides.yaml"
    extra.write_text(yaml.safe_dump(overrides(a.set)))
    alone = tmp / "alone.yaml"
    alone.write_text(yaml.safe_dump({"readings": {"run": False}}))
    files = [REPO / "config/config.yaml", *(Path(f).resolve() for f in a.configfile), extra]
    cfg = load_config(*files)
    try:
        default_wall, default_cpu = run(copy_project(tmp / "default"), [*files[1:], alone], a.cores)
        root = copy_project(tmp / "readings")
        wall, cpu = run(root, files[1:], a.cores)
        space = load_space(REPO / "data/readings.yaml", cfg["readings"]["axes"])
        rows = design_rows(cfg, space)
        for step in sorted(root.glob("results/readings/*/search/step*.json")):
            rows += json.loads(step.read_text())["to_run"]
        records = {r["reading_id"]: stage_records(reading_config(cfg, space, r["reading"])) for r in rows}
        new = added_stage_keys(records)
        pairs = (len(records) - 1) * len(records["default"])
        reused = reused_stage_fraction(records)
        n = len(records)
        print(f"design {len(rows) - sum(r['role'] == 'search' for r in rows)} readings, search "
              f"{sum(r['role'] == 'search' for r in rows)} more; {len(new)} stage jobs added for {pairs} "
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
