"""Which measured definition of a metric the claims read (config ``definitions``), and over which rows.

The Monte Carlo measures every definition of ``pdnstudy.dynamics.metric_bank`` in one pass and the statistics stage
summarises them all; the regulation and tracking stages write theirs as extra columns. :func:`apply_definitions`
gives the audit the tables as if the chosen definitions were the study's own: the statistics' rows under
the canonical metric names, Holm's adjustment over the family they then form; the experiments' bank
columns under the canonical column names; and, with ``ranking: medians``, rankings decided by the marginal
medians instead of the paired differences.
"""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

from pdnstudy.dynamics.metric_bank import (
    BANK_METRICS,
    CANONICAL,
    DEFINITIONS,
    RANKING_DEFINITIONS,
    TABLE_DEFINITIONS,
    row_filters,
    table_substitutions,
)
from pdnstudy.stats.analysis import holm_over_family

#: Every definition axis of config ``definitions`` and its values.
AXES = {**{a: tuple(v) for a, v in DEFINITIONS.items()}, **TABLE_DEFINITIONS, "ranking": RANKING_DEFINITIONS}


#: Per definition value, the paper values implied by a formula (a claim's ``value: {expr, inputs}``) that it
#: reads another way: with ``percent_of: better`` "x % better than the worst" is x % of the better median,
#: so the worse median the paper implies is ``best (1 + x/100)``, not ``best / (1 − x/100)``.
IMPLIED = {("percent_of", "better"): {"best / (1 - pct / 100)": "best * (1 + pct / 100)"}}


def claims_under(claims, definitions: Mapping[str, str]) -> list[dict]:
    """The claims as ``definitions`` read them: each implied paper value whose formula :data:`IMPLIED`
    rewrites for a chosen definition gets the rewritten formula (the claims pass unchanged under the
    study's own definitions)."""
    rewrites: dict[str, str] = {}
    for (axis, value), table in IMPLIED.items():
        if definitions.get(axis) == value:
            rewrites.update(table)
    out = []
    for c in claims:
        v = c.get("value")
        if rewrites and isinstance(v, Mapping) and v.get("expr") in rewrites:
            c = {**c, "value": {**v, "expr": rewrites[v["expr"]]}}
        out.append(c)
    return out


def check_definitions(definitions: Mapping[str, str]) -> None:
    """Raise ``ValueError`` naming the first unknown definition axis or value."""
    for axis, value in definitions.items():
        if axis not in AXES or value not in AXES[axis]:
            raise ValueError(f"definitions.{axis} = {value!r}: expected one of "
                             f"{list(AXES.get(axis, ()))} for an axis of {list(AXES)}")


def substitutions(definitions: Mapping[str, str]) -> dict[str, str]:
    """``{canonical metric: bank metric}`` of the statistics tables that ``definitions`` ask for."""
    check_definitions(definitions)
    out = {}
    for axis, value in definitions.items():
        col = DEFINITIONS[axis][value] if axis in DEFINITIONS else None
        if col:
            out.update({CANONICAL[axis].format(j=j): col.format(j=j) for j in (1, 2)})
    return out


def by_medians(pairwise: pd.DataFrame) -> pd.DataFrame:
    """The pairwise table with each pair's deciding difference the difference of the marginal medians
    (``median_a − median_b``) and no interval around it, so a paired-evidence ranking compares the
    medians against the equivalence margin (``definitions.ranking: medians``); column ``decided_by``
    says so."""
    out = pairwise.copy()
    d = out["median_a"].astype(float) - out["median_b"].astype(float)
    out["median_diff"], out["diff_ci_low"], out["diff_ci_high"] = d, d, d
    out["decided_by"] = "medians"
    return out


def apply_definitions(tables: Mapping[str, pd.DataFrame], definitions: Mapping[str, str]) -> dict[str, pd.DataFrame]:
    """The tables as the audit reads them under ``definitions``: in every table with a ``metric`` column,
    the rows of each substituted canonical metric are replaced by those of its bank metric, renamed to
    the canonical name (so the claims read the chosen definition), and every bank row is dropped; in the
    regulation, tracking, ``kruskal_wallis`` and ``pairwise`` tables, the canonical columns take the values
    of the bank columns that ``metric_bank.table_substitutions`` names (Holm's adjustment follows a
    substituted Kruskal–Wallis p); the tables of ``metric_bank.row_filters`` keep the rows it names
    (first); with ``ranking: medians`` the pairwise table goes through :func:`by_medians`. Other tables
    pass unchanged."""
    subs = substitutions(definitions)
    columns = table_substitutions(definitions)
    rows = row_filters(definitions)
    bank = set(BANK_METRICS)
    out = {}
    for name, df in tables.items():
        if name in rows:
            col, value = rows[name]
            if col not in df.columns:
                raise ValueError(f"table {name!r} has no column {col!r} for the definitions asked")
            df = df[df[col].astype(str) == value].reset_index(drop=True)
        if "metric" in df.columns:
            metric = df["metric"].astype(str)
            keep = df[~metric.isin(bank) & ~metric.isin(list(subs))]
            chosen = df[metric.isin(list(subs.values()))].copy()
            chosen["metric"] = chosen["metric"].map({v: k for k, v in subs.items()})
            df = pd.concat([keep, chosen], ignore_index=True) if len(chosen) else keep.reset_index(drop=True)
        out[name] = _columns_replaced(df, columns[name], name) if name in columns else df
    if (subs or "kruskal_wallis" in columns) and all(t in out for t in ("kruskal_wallis", "paired", "pairwise")):
        _rehold(out)
    if definitions.get("ranking", RANKING_DEFINITIONS[0]) == "medians" and "pairwise" in out:
        out["pairwise"] = by_medians(out["pairwise"])
    return out


def _columns_replaced(df: pd.DataFrame, columns: Mapping[str, str], name: str) -> pd.DataFrame:
    """``df`` with each canonical column's values replaced by its bank column's."""
    missing = sorted(set(columns.values()) - set(df.columns))
    if missing:
        raise ValueError(f"table {name!r} has no column {missing} for the definitions asked "
                         "(a table written before the bank columns: rerun its stage)")
    out = df.copy()
    for canonical, col in columns.items():
        out[canonical] = out[col]
    return out


def _rehold(tables: dict[str, pd.DataFrame]) -> None:
    """Holm's adjustment again, per scenario, over the family the substituted metrics now form."""
    parts: dict[str, list] = {k: [] for k in ("kruskal_wallis", "paired", "pairwise")}
    for scenario in dict.fromkeys(tables["kruskal_wallis"]["scenario"]):
        sub = {k: tables[k][tables[k]["scenario"] == scenario].copy() for k in parts}
        holm_over_family(sub, set(sub["kruskal_wallis"]["metric"]))
        for k in parts:
            parts[k].append(sub[k])
    for k, frames in parts.items():
        tables[k] = pd.concat(frames).sort_index(kind="stable").reset_index(drop=True)
