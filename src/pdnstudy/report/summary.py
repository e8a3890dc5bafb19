"""The rows of the at-a-glance figures (``pdnstudy.plots.summary``), built from the pipeline's tables.

* :func:`forest_rows`: every Monte Carlo median the paper prints (a ``value`` claim on a
  ``montecarlo_summary`` median), its printed CI where it gives one, our median and bootstrap CI
  from the same table row the audit read, and the audit's verdict;
* :func:`dashboard_families`: one row per claim family of the audit's result claims.

Pure functions over DataFrames and the claims list; the paper's numbers are only shown.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from pdnstudy.plots.figures import experiment_of

# How the metrics of montecarlo_summary are named on a panel (name [unit]).
METRIC_PANELS = {"Ts1_s": "Ts(q1) [s]", "Ts2_s": "Ts(q2) [s]", "e1_final_deg": "e1(ts) [deg]",
                 "e2_final_deg": "e2(ts) [deg]", "ISE_deg2s": "ISE [deg²·s]", "ISE_over_T_deg2": "ISE/T [deg²]",
                 "L2_deg": "L2 (RMS) [deg]"}


def scenario_label(scenario: str, setpoints_deg: Sequence[Sequence[float]]) -> str:
    """``single``/``sp<i>`` -> the set-point ``(q1°, q2°)``; ``pooled`` -> ``pooled``."""
    if scenario == "pooled":
        return "pooled"
    i = 0 if scenario == "single" else int(scenario.removeprefix("sp")) - 1
    q1, q2 = setpoints_deg[i]
    return f"({q1:g}°, {q2:g}°)".replace("-", "−")


def _is_printed_median(claim: Mapping) -> bool:
    q = claim.get("quantity")
    return (claim.get("kind") == "result" and claim.get("check") == "value" and isinstance(q, Mapping)
            and q.get("table") == "montecarlo_summary" and q.get("column") == "median"
            and isinstance(claim.get("value"), (int, float)) and not isinstance(claim.get("value"), bool))


def forest_rows(claims: Sequence[Mapping], summary: pd.DataFrame, audit: pd.DataFrame,
                setpoints_deg: Sequence[Sequence[float]]) -> pd.DataFrame:
    """One row per Monte Carlo median the paper prints: ``pdnstudy.plots.summary.FOREST_COLUMNS``.

    Our value and CI come from the ``montecarlo_summary`` row the claim's ``quantity.where`` names
    (exactly one row, else ``ValueError``); the verdict from the audit row of the claim. A printed
    number that several claims hold against different metrics (a probe of another reading, e.g. the
    RMS beside ISE/T) is shown once, with the first claim that states it.
    """
    verdicts = audit.set_index("claim_id")["verdict"]
    rows, shown = [], set()
    for c in filter(_is_printed_median, claims):
        where = c["quantity"]["where"]
        number = (float(c["value"]), where["scenario"], where["controller"])
        if number in shown:
            continue
        shown.add(number)
        hit = summary
        for k, v in where.items():
            hit = hit[hit[k].astype(str) == str(v)]
        if len(hit) != 1:
            raise ValueError(f"claim {c['id']}: {len(hit)} montecarlo_summary rows match {dict(where)}")
        r = hit.iloc[0]
        paper_ci = (c.get("rule") or {}).get("paper_ci") or [np.nan, np.nan]
        rows.append({"panel": METRIC_PANELS.get(where["metric"], where["metric"]),
                     "label": f"{where['controller']} {scenario_label(where['scenario'], setpoints_deg)}",
                     "paper": float(c["value"]), "paper_low": float(paper_ci[0]), "paper_high": float(paper_ci[1]),
                     "ours": float(r["median"]), "ours_low": float(r["ci_low"]), "ours_high": float(r["ci_high"]),
                     "verdict": verdicts.get(c["id"], "not audited"), "claim_id": c["id"]})
    if not rows:
        raise ValueError("no claim states a Monte Carlo median")
    return pd.DataFrame(rows)


def dashboard_families(audit: pd.DataFrame, robustness: pd.DataFrame | None = None,
                       seeds: pd.DataFrame | None = None) -> pd.DataFrame:
    """One row per family of result claims, in audit order: ``pdnstudy.plots.summary.DASHBOARD_COLUMNS``.

    ``audit``: the claims audit (``family``, ``family_verdict``, ``cause``; the family's verdict and cause
    are on every member row). ``robustness`` (the reading space's ``claim_robustness``, optional): a
    family's share of readings that reproduce it is the mean over its members of
    ``fraction_reproduced_admissible`` (all readings' ``fraction_reproduced`` where the table has no
    admissibility yet). ``seeds`` (optional, ``claim_id, seed, verdict``): the share of seeds whose
    verdict is the most common one, averaged over the members. Without them the columns are NaN.
    """
    missing = [c for c in ("claim_id", "kind", "family", "family_verdict", "cause") if c not in audit.columns]
    if missing:
        raise ValueError(f"the claims audit has no columns {missing} (audit v3: docs/verdict_rules.md)")
    result = audit[audit["kind"] == "result"]
    share = _per_claim(robustness, ("fraction_reproduced_admissible", "fraction_reproduced"))
    stable = None
    if seeds is not None and len(seeds):
        stable = seeds.groupby("claim_id")["verdict"].agg(lambda v: v.value_counts().iloc[0] / len(v))
    rows = []
    for family, members in result.groupby("family", sort=False):
        first = members.iloc[0]
        ids = members["claim_id"]
        rows.append({"experiment": experiment_of(first["claim_id"]), "family": family,
                     "verdict": first["family_verdict"], "cause": first["cause"],
                     "share_admissible": _mean_of(share, ids), "seed_stability": _mean_of(stable, ids)})
    out = pd.DataFrame(rows).sort_values("experiment", kind="stable").reset_index(drop=True)
    out.attrs["share_of"] = share.attrs.get("of", "readings") if share is not None else "readings"
    return out


def _per_claim(table: pd.DataFrame | None, columns) -> pd.Series | None:
    if table is None or not len(table):
        return None
    column = next((c for c in columns if c in table.columns), None)
    if column is None:
        raise ValueError(f"claim_robustness has none of the columns {list(columns)}")
    values = table.set_index("claim_id")[column].astype(float)
    values.attrs["of"] = "admissible readings" if column.endswith("_admissible") else "readings"
    return values


def _mean_of(values: pd.Series | None, ids) -> float:
    if values is None:
        return float("nan")
    hit = values.reindex(ids).dropna()
    return float(hit.mean()) if len(hit) else float("nan")
