"""Numeric drift between two folders of result tables (CI's "newest versions" step).

The committed reports are reproduced byte for byte in the locked environment (``requirements/lock.txt``);
with the newest versions ``pyproject.toml`` allows, a table may differ in its last digits. This module
says by how much, table by table: the largest absolute and relative difference of the numeric cells, the
count of other cells that differ, and tables or shapes that do not match. It reports; it never judges.

``python tools/drift.py --committed reports/tables --new <other>/reports/tables``
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd

COLUMNS = ("table", "status", "rows", "numeric_cells", "max_abs_diff", "max_rel_diff", "other_cells_differing")


def table_drift(committed: pd.DataFrame, new: pd.DataFrame) -> dict:
    """One row of the drift report for two versions of one table (same columns and rows expected).

    ``status`` is ``identical``, ``numeric drift`` (only numeric cells differ), ``differs`` (other cells
    differ) or ``shape differs`` (columns or row count); the relative difference is taken against the
    committed value's magnitude (cells where it is 0 count in the absolute difference only).
    """
    if list(committed.columns) != list(new.columns) or len(committed) != len(new):
        return {"status": "shape differs", "rows": f"{len(committed)} -> {len(new)}", "numeric_cells": 0,
                "max_abs_diff": np.nan, "max_rel_diff": np.nan, "other_cells_differing": np.nan}
    numeric = [c for c in committed.columns
               if pd.api.types.is_numeric_dtype(committed[c]) and pd.api.types.is_numeric_dtype(new[c])]
    a = committed[numeric].to_numpy(float)
    b = new[numeric].to_numpy(float)
    same = (np.isnan(a) & np.isnan(b)) | (a == b)  # equal infinities too (inf - inf is NaN, not 0)
    with np.errstate(invalid="ignore"):
        diff = np.where(same, 0.0, np.abs(a - b))
    diff = np.where(np.isnan(diff), np.inf, diff)  # a value appeared or vanished
    scale = np.abs(a)
    with np.errstate(invalid="ignore"):
        rel = np.divide(diff, scale, out=np.zeros_like(diff), where=(scale > 0) & np.isfinite(scale))
    others = [c for c in committed.columns if c not in numeric]
    other = int((_text(committed[others]) != _text(new[others])).sum())
    max_abs = float(diff.max()) if diff.size else 0.0
    status = "differs" if other else ("numeric drift" if max_abs > 0 else "identical")
    return {"status": status, "rows": str(len(committed)), "numeric_cells": int(a.size), "max_abs_diff": max_abs,
            "max_rel_diff": float(rel.max()) if rel.size else 0.0, "other_cells_differing": other}


def _text(df: pd.DataFrame) -> np.ndarray:
    """The cells as plain strings, a missing cell as one marker (so two missing cells are equal)."""
    return df.astype(object).where(df.notna(), "<missing>").astype(str).to_numpy(dtype=object)


def folder_drift(committed_dir: Path, new_dir: Path) -> pd.DataFrame:
    """The drift of every CSV table of ``committed_dir`` against the same-named table of ``new_dir``."""
    rows = []
    for path in sorted(Path(committed_dir).glob("*.csv")):
        other = Path(new_dir) / path.name
        if not other.exists():
            rows.append({"table": path.name, "status": "missing in new", "rows": "", "numeric_cells": 0,
                         "max_abs_diff": np.nan, "max_rel_diff": np.nan, "other_cells_differing": np.nan})
            continue
        rows.append({"table": path.name, **table_drift(pd.read_csv(path), pd.read_csv(other))})
    return pd.DataFrame(rows, columns=list(COLUMNS))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python tools/drift.py", description=__doc__.splitlines()[0])
    parser.add_argument("--committed", type=Path, required=True, help="the committed tables (reports/tables)")
    parser.add_argument("--new", type=Path, required=True, help="the same tables from another environment")
    args = parser.parse_args(argv)
    for d in (args.committed, args.new):
        if not d.is_dir():
            print(f"drift: {d}: no such folder", file=sys.stderr)
            return 2
    report = folder_drift(args.committed, args.new)
    compared = report[report["status"] != "missing in new"]
    print(report.to_string(index=False))
    print(f"drift: {int((compared['status'] == 'identical').sum())} of {len(compared)} tables identical; "
          f"largest relative difference {compared['max_rel_diff'].max():.3g}; "
          f"{int((report['status'] == 'missing in new').sum())} committed tables not made by the new run")
    return 0


if __name__ == "__main__":
    sys.exit(main())
