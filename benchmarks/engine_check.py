"""Write ``data/engine_check.csv``: the simulator and the model against MuJoCo and Pinocchio.

Run on demand (needs the ``test`` extra: ``mujoco``, ``pin``):

    PYTHONPATH=src python benchmarks/engine_check.py [--config config/config.yaml] [--out data/engine_check.csv]

The comparisons are ``pdnstudy.engine_check.engine_table``; ``tests/test_engines.py``
recomputes the table and fails when the committed one is stale. The last line printed
is the report line (``engine_check_line``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import yaml

from pdnstudy.checks import check_config
from pdnstudy.engine_check import engine_check_line, engine_table
from pdnstudy.io import write_csv

REPO = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=str(REPO / "config/config.yaml"))
    ap.add_argument("--out", default=str(REPO / "data/engine_check.csv"))
    args = ap.parse_args()
    cfg = yaml.safe_load(Path(args.config).read_text())
    check_config(cfg, yaml.safe_load((REPO / "workflow/schemas/config.schema.yaml").read_text()))
    df = engine_table(cfg)
    write_csv(df, args.out)
    print(df.to_string(index=False))
    print(engine_check_line(df))


if __name__ == "__main__":
    main()
