"""The engine check's line in the report: the committed ``data/engine_check.csv`` (made on demand by
``tools/engine_check.py``: the simulator and the model against MuJoCo and Pinocchio) summed up in one line."""

from __future__ import annotations

import pandas as pd


def read_engine_table(path) -> pd.DataFrame:
    """The committed engine table as written (versions as text, an empty controller as "")."""
    return pd.read_csv(path, keep_default_na=False, dtype={"engine_version": str})


def engine_check_line(df: pd.DataFrame) -> str:
    """One report line from the engine table, e.g.

    "checked against MuJoCo 4.0.1 and Pinocchio 4.1.0: largest relative difference 3e-12 (L2_deg, PD) in
    the regulation and 2e-16 (M) in M, C q̇, g; all 21 comparisons within tolerance".
    """
    versions = df.groupby("engine", sort=False)["engine_version"].first()
    parts = []
    for engine, what in (("MuJoCo", "the regulation"), ("Pinocchio", "M, C q̇, g")):
        sub = df[df["engine"] == engine]
        if sub.empty:
            continue
        worst = sub.loc[sub["rel_diff"].idxmax()]
        label = worst["quantity"] + (f", {worst['controller']}" if worst["controller"] else "")
        parts.append(f"{worst['rel_diff']:.1g} ({label}) in {what}")
    n_fail = int((~df["passes"].astype(bool)).sum())
    verdict = (f"all {len(df)} comparisons within tolerance" if n_fail == 0
               else f"{n_fail} of {len(df)} comparisons OUTSIDE tolerance")
    engines = " and ".join(f"{e} {v}" for e, v in versions.items())
    return f"checked against {engines}: largest relative difference {' and '.join(parts)}; {verdict}"

