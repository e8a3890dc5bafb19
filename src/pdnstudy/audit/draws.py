"""The audit over independent Monte Carlo draws of the default (config ``draws``; docs/verdict_rules.md,
"Draws"): how often each verdict comes out, and the range of the headline's counts.

Draw 0 is the study's (the verdict the report gives); draws 1… are the same study under the independent
streams ``[seed, r]`` (``pdnstudy.config.study_entropy``). Pure functions over audit tables.
"""

from __future__ import annotations

from collections.abc import Sequence

import pandas as pd

from pdnstudy.audit import verdicts as V
from pdnstudy.audit.evaluate import family_counts

__all__ = ["DRAW_COLUMNS", "draw_table", "stability", "count_range", "with_stability"]

#: One row per result claim and draw.
DRAW_COLUMNS = ["claim_id", "draw", "verdict", "family", "family_verdict", "reproduced_value", "rel_diff"]


def draw_table(audits: Sequence[pd.DataFrame]) -> pd.DataFrame:
    """The result claims of every draw's audit (``audits[r]`` is draw ``r``), in :data:`DRAW_COLUMNS`.
    Every audit must hold the same claims in the same order (``ValueError`` otherwise)."""
    if not audits:
        raise ValueError("no draws")
    ids = list(audits[0]["claim_id"])
    parts = []
    for r, a in enumerate(audits):
        if list(a["claim_id"]) != ids:
            raise ValueError(f"draw {r}: its audit holds other claims than draw 0's")
        res = a[a["kind"] == "result"]
        parts.append(res.assign(draw=r)[DRAW_COLUMNS])
    return pd.concat(parts, ignore_index=True)


def stability(draws: pd.DataFrame) -> pd.DataFrame:
    """Per result claim: ``n_draws``, ``stability`` (the share of draws giving draw 0's verdict),
    ``family_stability`` (the same for its family's verdict) and ``verdicts`` (how many draws gave each
    verdict, worst first)."""
    rows = []
    for cid, sub in draws.groupby("claim_id", sort=False):
        main = sub[sub["draw"] == 0].iloc[0]
        counts = sub["verdict"].value_counts()
        order = [v for v in (V.NOT, V.PARTLY, V.REPRODUCED) if v in counts] + \
            sorted(v for v in counts.index if v not in (V.NOT, V.PARTLY, V.REPRODUCED))
        rows.append({"claim_id": cid, "n_draws": len(sub),
                     "stability": float((sub["verdict"] == main["verdict"]).mean()),
                     "family_stability": float((sub["family_verdict"] == main["family_verdict"]).mean()),
                     "verdicts": "; ".join(f"{v} {int(counts[v])}" for v in order)})
    return pd.DataFrame(rows, columns=["claim_id", "n_draws", "stability", "family_stability", "verdicts"])


def count_range(draws: pd.DataFrame) -> pd.DataFrame:
    """The headline's family counts per verdict: ``study`` (draw 0's), ``min`` and ``max`` over the draws."""
    per = {r: family_counts(sub.assign(kind="result")) for r, sub in draws.groupby("draw")}
    rows = [{"family_verdict": v, "study": per[0][v], "min": min(c[v] for c in per.values()),
             "max": max(c[v] for c in per.values())} for v in V.FAMILY_VERDICTS]
    return pd.DataFrame(rows, columns=["family_verdict", "study", "min", "max"])


def with_stability(audit: pd.DataFrame, stab: pd.DataFrame, source: str = "stability") -> pd.DataFrame:
    """The audit with ``n_draws``, ``stability`` and ``family_stability`` after its columns (NaN for the
    claims that are not results); ``ValueError`` naming ``source`` when a result claim has no row in ``stab``."""
    res = audit.loc[audit["kind"] == "result", "claim_id"]
    if missing := sorted(set(res) - set(stab["claim_id"])):
        raise ValueError(f"{source}: no stability for {len(missing)} result claim(s), e.g. {missing[0]}")
    s = stab.set_index("claim_id")
    return audit.assign(n_draws=audit["claim_id"].map(s["n_draws"]), stability=audit["claim_id"].map(s["stability"]),
                        family_stability=audit["claim_id"].map(s["family_stability"]))
