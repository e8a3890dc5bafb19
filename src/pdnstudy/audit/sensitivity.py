"""Sensitivity of the audit's verdicts to defensible alternative analysis choices.

Each variant (``sensitivity.variants`` in the config) reruns only the stages
whose config it changes and is audited like the default; this module lines
the verdicts up, claim by claim.
"""

from __future__ import annotations

import pandas as pd

from pdnstudy.config import DEFAULT_VARIANT


def sensitivity_table(audits: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """Claim x variant -> verdict (wide), with ``flips`` (variants whose verdict
    differs from the default's) and ``flipped_in``; claims that flip come first."""
    base = audits[DEFAULT_VARIANT].set_index("claim_id")
    out = base[["section", "quantity"]].copy()
    out[DEFAULT_VARIANT] = base["verdict"]
    others = [v for v in audits if v != DEFAULT_VARIANT]
    for v in others:
        a = audits[v].set_index("claim_id")
        out[v] = a["verdict"].reindex(out.index)
        out[f"{v}_value"] = a["reproduced_value"].reindex(out.index)
    changed = pd.DataFrame({v: out[v] != out[DEFAULT_VARIANT] for v in others})
    out["flips"] = changed.sum(axis=1).astype(int)
    out["flipped_in"] = changed.apply(lambda r: " ".join(v for v in others if r[v]), axis=1)
    out["default_value"] = base["reproduced_value"]
    order = out.reset_index().reset_index(names="_order")
    order = order.sort_values(["flips", "_order"], ascending=[False, True], kind="stable").drop(columns="_order")
    cols = ["claim_id", "section", "quantity", "flips", "flipped_in", DEFAULT_VARIANT, *others,
            "default_value", *[f"{v}_value" for v in others]]
    return order[cols].reset_index(drop=True)
