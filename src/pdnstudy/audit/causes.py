"""Causes with evidence (docs/verdict_rules.md, "Causes"): a family not (or partly) reproduced keeps the cause
data/claims.yaml declares for it only when the study's own runs support it, and names what does.

- ``interpretation``: a named sensitivity variant, or an admissible reading of the reading space, reproduces a
  primary member the study does not reproduce (cited: the variant, or the count of admissible readings);
- ``stand-in input``: the family rests on a stand-in input (the claim's ``stand_in``), or an axis of the
  reading space that varies a stand-in input (:func:`stand_in_axes`) moves it beyond noise (cited: the axis
  value);
- ``inconsistent in paper``: the declared cause names a consistency claim that the audit finds
  ``inconsistent in paper`` (cited);
- anything else, or a declared cause without its evidence: ``unexplained`` (the evidence column then says what
  was declared and what is missing).

Pure functions over the audit and the tables that hold the evidence.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence

import pandas as pd

from pdnstudy.audit import verdicts as V

__all__ = ["STAND_IN_SECTIONS", "stand_in_axes", "with_cause_evidence"]

#: The config entries that hold each stand-in input of :data:`verdicts.STAND_IN`: an axis setting one of
#: them varies that stand-in.
STAND_IN_SECTIONS = {"points": ("workspace",), "owl": ("tracking.owl_",)}


def stand_in_axes(space: Mapping) -> dict[str, str]:
    """``{axis id: stand-in}`` of the reading space's axes whose values set a stand-in input's config entries."""
    out = {}
    for axis in space.get("axes", []):
        paths = {f"{sec}.{k}" for v in axis["values"] for sec, sub in v["set"].items()
                 for k in (sub if isinstance(sub, Mapping) else {"": None})}
        for name, prefixes in STAND_IN_SECTIONS.items():
            starts = [pre if pre.endswith("_") else pre + "." for pre in prefixes]
            if any(p.startswith(tuple(starts)) for p in paths):
                out[axis["id"]] = name
    return out


def _interpretation(ids: Sequence[str], sensitivity: pd.DataFrame | None, robustness: pd.DataFrame | None) -> str:
    found = []
    if sensitivity is not None and len(sensitivity):
        variants = [c for c in sensitivity.columns if f"{c}_value" in sensitivity.columns and c != "default"]
        sens = sensitivity.set_index("claim_id")
        for cid in ids:
            if cid in sens.index:
                found += [f"variant {v} reproduces {cid}" for v in variants if sens.loc[cid, v] == V.REPRODUCED]
    if robustness is not None and len(robustness) and "n_reproduced_admissible" in robustness.columns:
        rob = robustness.set_index("claim_id")
        for cid in ids:
            if cid in rob.index and rob.loc[cid, "n_reproduced_admissible"] > 0:
                r = rob.loc[cid]
                found.append(f"{int(r['n_reproduced_admissible'])} of {int(r['n_admissible'])} admissible readings "
                             f"reproduce {cid}")
    return "; ".join(found)


def _stand_in(family: str, axes: Mapping[str, str], reach: pd.DataFrame | None) -> str:
    if reach is None or not len(reach) or not axes:
        return ""
    hits = []
    for r in reach.itertuples():
        fams = str(r.families).split(";") if isinstance(r.families, str) else []
        if r.axis in axes and family in fams:
            hits.append(f"{r.axis}={r.value} ({axes[r.axis]}) moves it")
    return "; ".join(hits)


def _consistency(declared: str, audit: pd.DataFrame) -> str:
    cons = audit[audit["kind"] == "consistency"].set_index("claim_id")["verdict"]
    named = [i for i in cons.index if re.search(rf"(?<![\w]){re.escape(str(i))}(?![\w])", declared)]
    return "; ".join(f"{i}: {cons[i]}" for i in named if cons[i] == "inconsistent in paper")


def with_cause_evidence(audit: pd.DataFrame, *, sensitivity: pd.DataFrame | None = None,
                        robustness: pd.DataFrame | None = None, axis_reach: pd.DataFrame | None = None,
                        stand_in: Mapping[str, str] | None = None) -> pd.DataFrame:
    """The audit with every result family's ``cause`` and ``cause_evidence`` decided by the rules of this
    module: ``sensitivity`` (one row per claim, a verdict column per variant), ``robustness`` (the reading
    space's ``claim_robustness``), ``axis_reach`` (what each axis value moves) and ``stand_in``
    (:func:`stand_in_axes`) are the evidence; any of them may be missing (then it supports no cause)."""
    out = audit.copy()
    out["cause_evidence"] = out["cause_evidence"].fillna("").astype(str)
    res = out[out["kind"] == "result"]
    for fam, sub in res.groupby("family", sort=False):
        verdict = sub["family_verdict"].iloc[0]
        declared = str(sub["cause"].iloc[0]) if pd.notna(sub["cause"].iloc[0]) else ""
        if verdict not in (V.NOT, V.PARTLY, V.STAND_IN_VERDICT):
            continue
        if verdict == V.STAND_IN_VERDICT:  # the stand-in it rests on (set by the audit), and what moves it
            m = (out["family"] == fam) & (out["kind"] == "result")
            if axis_reach is not None and stand_in:
                hits = _stand_in(fam, stand_in, axis_reach)
                out.loc[m, "cause_evidence"] = out.loc[m, "cause_evidence"] + (
                    f"; measured: {hits}" if hits else "; measured: no stand-in axis of the reading space moves it "
                                                     "beyond noise")
            else:
                out.loc[m, "cause_evidence"] = out.loc[m, "cause_evidence"] + \
                    "; not measured: the reading space did not run"
            continue
        # the primaries the study does not reproduce: what an interpretation would have to reproduce
        primaries = list(sub.loc[(sub["role"] == "primary") & (sub["verdict"] != V.REPRODUCED), "claim_id"])
        kind = next((c for c in V.CAUSES if declared.startswith(c)), "")
        if kind == "interpretation":
            evidence = _interpretation(primaries, sensitivity, robustness)
        elif kind == "stand-in input":
            evidence = _stand_in(fam, stand_in or {}, axis_reach)
        elif kind == "inconsistent in paper":
            evidence = _consistency(declared, out)
        else:
            evidence = ""
        if evidence:
            cause = declared
        elif declared and kind != "unexplained":
            cause = "unexplained"
            unmeasured = (kind == "interpretation" and robustness is None) or \
                (kind == "stand-in input" and axis_reach is None)
            evidence = f"declared '{kind}', but {_missing(kind)}" + (
                " (the reading space did not run: its readings were not measured)" if unmeasured else "")
        else:
            cause = declared if kind == "unexplained" else ("unexplained" if verdict == V.NOT else declared)
        mask = out["family"] == fam
        out.loc[mask & (out["kind"] == "result"), "cause"] = cause
        out.loc[mask & (out["kind"] == "result"), "cause_evidence"] = evidence
    return out


def _missing(kind: str) -> str:
    return {"interpretation": "no sensitivity variant and no admissible reading reproduces a primary member",
            "stand-in input": "no reading-space axis varying a stand-in input moves it beyond noise",
            "inconsistent in paper": "the cause names no consistency claim the audit finds inconsistent"}.get(
        kind, "its kind needs evidence this study does not collect")
