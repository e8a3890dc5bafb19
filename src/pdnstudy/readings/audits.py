"""A reading's audit read as the reading space counts it: its result claims and their verdict counts."""

from __future__ import annotations

import pandas as pd

from pdnstudy.audit import verdict_counts


def result_claims(audit: pd.DataFrame) -> pd.DataFrame:
    """The ``result`` claims of an audit (a missing ``kind`` column or value counts as result)."""
    if "kind" not in audit.columns:
        return audit
    kind = audit["kind"].fillna("result").astype(str)
    return audit[kind == "result"]


def result_counts(audit: pd.DataFrame) -> dict[str, int]:
    """One reading's result verdicts as the columns of the reading tables: ``n_result``, then
    ``n_reproduced``, ``n_partly``, ``n_not_reproduced``, ``n_not_checkable`` (``audit.verdict_counts``
    of its result claims)."""
    res = result_claims(audit).assign(kind="result")
    counts = verdict_counts(res, "result")
    return {"n_result": len(res), **{"n_" + v.replace(" ", "_"): n for v, n in counts.items()}}
