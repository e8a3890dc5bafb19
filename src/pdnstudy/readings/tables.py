"""The report tables of the reading space: verdicts by reading, robustness per claim, joint inconsistency,
refutations."""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from .design import design_table
from .search import result_claims, result_counts, score
from .space import DEFAULT_READING_ID, DEPENDS, ROBUST, VERDICT_RANK, ReadingsError, axis_ids


# ------------------------------------------------------------------ report tables
def verdict_matrix(audits: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Result verdicts, one row per claim, one column per reading (in the order of ``audits``).

    Claims are in the order of the first audit, then any new ones; a claim a reading did not
    audit is NaN there.
    """
    cols = {}
    for rid, audit in audits.items():
        r = result_claims(audit)
        cols[rid] = pd.Series(r["verdict"].to_numpy(), index=r["claim_id"].to_numpy())
    order = list(dict.fromkeys(itertools.chain.from_iterable(s.index for s in cols.values())))
    return pd.DataFrame(cols).reindex(order)


def readings_table(space: dict, rows: Sequence[dict], audits: Mapping[str, pd.DataFrame],
                   refuted: Mapping[str, Sequence[str]] | None = None) -> pd.DataFrame:
    """``reports/tables/readings.csv``: ``reading_id``, one column per axis (value id), the result
    verdict counts (``n_result, n_reproduced, n_partly, n_not_reproduced, n_not_checkable``),
    then ``role``, ``label`` and ``refuted_by`` (check ids, ``;``-joined). Readings without an
    audit are left out."""
    base = design_table(space, [r for r in rows if r["reading_id"] in audits])
    counts = pd.DataFrame([result_counts(audits[rid]) for rid in base["reading_id"]])
    refuted = refuted or {}
    out = pd.concat([base[["reading_id", *axis_ids(space)]], counts, base[["role", "label"]]], axis=1)
    out["refuted_by"] = [";".join(refuted.get(rid, ())) for rid in out["reading_id"]]
    return out


def claim_robustness(audits: Mapping[str, pd.DataFrame], default_id: str = DEFAULT_READING_ID,
                     *, threshold: float, searched: Mapping[str, pd.DataFrame] | None = None) -> pd.DataFrame:
    """``reports/tables/claim_robustness.csv``, one row per result claim.

    Columns ``claim_id, verdict_default, n_readings, n_reproduced, fraction_reproduced,
    best_reading_id, verdict_best, robustness``, then ``fraction_same_as_default``.
    ``n_readings`` counts the readings that audited the claim. ``best_reading_id`` is the reading
    giving the claim its best verdict (reproduced > partly > not reproduced > not checkable),
    ties broken by the reading's overall :func:`score`, then by the order of ``audits``; so it is
    the overall best-fitting reading whenever that one gives the claim its best verdict.
    ``robustness`` is ``robust`` when at least ``threshold`` of the readings give the default's
    verdict, else ``depends on reading``.

    ``searched`` (optional): audits of readings the search for the best fit ran beyond the
    design. They may be the claim's ``best_reading_id`` but do not enter the counts and
    fractions, which describe the design (the search is a fit, not a sample of the space).
    """
    if default_id not in audits:
        raise ReadingsError(f"the default reading {default_id!r} has no audit")
    m = verdict_matrix(audits)
    every = dict(audits)                                   # the design first, then the searched readings
    for rid, a in (searched or {}).items():
        every.setdefault(rid, a)
    allm = verdict_matrix(every).reindex(m.index)
    fit = {rid: score(a) for rid, a in every.items()}
    order = {rid: i for i, rid in enumerate(every)}
    recs = []
    for cid, row in m.iterrows():
        got = row.dropna()
        vd = row.get(default_id)
        cand = allm.loc[cid].dropna()
        best = (max(cand.index, key=lambda r: (VERDICT_RANK.get(cand[r], -1), fit[r], -order[r]))
                if len(cand) else None)
        n = len(got)
        same = float((got == vd).mean()) if n and isinstance(vd, str) else float("nan")
        recs.append({"claim_id": cid, "verdict_default": vd, "n_readings": n,
                     "n_reproduced": int((got == "reproduced").sum()),
                     "fraction_reproduced": float((got == "reproduced").mean()) if n else float("nan"),
                     "best_reading_id": best, "verdict_best": cand[best] if best is not None else None,
                     "robustness": ROBUST if same >= threshold else DEPENDS,
                     "fraction_same_as_default": same})
    return pd.DataFrame(recs, columns=["claim_id", "verdict_default", "n_readings", "n_reproduced",
                                       "fraction_reproduced", "best_reading_id", "verdict_best", "robustness",
                                       "fraction_same_as_default"])


def joint_inconsistency(audits: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """``reports/tables/joint_inconsistency.csv``: pairs of result claims that are each reproduced
    by some reading but never by the same reading.

    Columns ``claim_a, claim_b, n_reproduced_a, n_reproduced_b, reading_a, reading_b`` (the first
    reading, in ``audits`` order, reproducing each). Pairs follow the claim order of
    :func:`verdict_matrix`, ``claim_a`` first.
    """
    m = verdict_matrix(audits)
    rep = (m == "reproduced").to_numpy()              # claims x readings
    both = rep.astype(int) @ rep.T.astype(int)        # readings reproducing both claims
    n = rep.sum(axis=1)
    claims, readings = list(m.index), list(m.columns)
    recs = []
    for i, j in itertools.combinations(range(len(claims)), 2):
        if n[i] and n[j] and not both[i, j]:
            recs.append({"claim_a": claims[i], "claim_b": claims[j], "n_reproduced_a": int(n[i]),
                         "n_reproduced_b": int(n[j]), "reading_a": readings[int(np.argmax(rep[i]))],
                         "reading_b": readings[int(np.argmax(rep[j]))]})
    return pd.DataFrame(recs, columns=["claim_a", "claim_b", "n_reproduced_a", "n_reproduced_b",
                                       "reading_a", "reading_b"])


def _number(x) -> float:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return float("nan")
    return v if math.isfinite(v) else float("nan")


def _combine(kind: str, a: float, b: float) -> float:
    if kind == "width":
        return b - a
    return a / b if b else float("nan")


def refutations(checks: Sequence[dict], audits: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Each declared check on each reading: is a number the paper reports out of the reading's reach?

    For a check on claims ``(a, b)`` the reproduced quantity is ``b − a`` (``width``) or ``a / b``
    (``ratio``) of the claims' ``reproduced_value``, the paper's the same of their
    ``paper_value``. ``factor = reproduced / paper``; the reading is ``refuted`` when
    ``factor > max_factor`` or ``factor < 1 / max_factor`` (so a degenerate, zero-width
    interval is refuted). A value that is missing or not a
    number gives ``factor`` NaN and ``refuted`` False. Columns ``reading_id, check_id,
    reproduced, paper, factor, refuted``.
    """
    recs = []
    for rid, audit in audits.items():
        by_id = audit.set_index("claim_id")
        for c in checks:
            a, b = c["claims"]
            vals = {}
            for col in ("reproduced_value", "paper_value"):
                if a in by_id.index and b in by_id.index and col in by_id.columns:
                    vals[col] = _combine(c["kind"], _number(by_id.at[a, col]), _number(by_id.at[b, col]))
                else:
                    vals[col] = float("nan")
            rep, pap = vals["reproduced_value"], vals["paper_value"]
            factor = rep / pap if pap and math.isfinite(pap) else float("nan")
            refuted = bool(math.isfinite(factor) and (factor > c["max_factor"] or factor < 1.0 / c["max_factor"]))
            recs.append({"reading_id": rid, "check_id": c["id"], "reproduced": rep, "paper": pap,
                         "factor": factor, "refuted": refuted})
    return pd.DataFrame(recs, columns=["reading_id", "check_id", "reproduced", "paper", "factor", "refuted"])


def refuted_by(refutation_df: pd.DataFrame) -> dict[str, list[str]]:
    """``{reading_id: [check ids that refute it]}`` (readings no check refutes are left out)."""
    hit = refutation_df[refutation_df["refuted"].astype(bool)]
    return {rid: list(g["check_id"]) for rid, g in hit.groupby("reading_id", sort=False)}


def report_tables(space: dict, rows: Sequence[dict], audits: Mapping[str, pd.DataFrame], *, threshold: float,
                  default_id: str = DEFAULT_READING_ID) -> dict[str, pd.DataFrame]:
    """Every table of the reading space from the audits of ``rows``: the design, then any readings
    the search ran (role ``search``). Returns ``readings`` (every row with an audit),
    ``claim_robustness`` (counts and fractions over the design only; the searched readings can
    be a claim's best reading), ``joint_inconsistency`` (every audited reading) and
    ``refutations`` (one row per reading and check). ``threshold`` is config
    ``readings.robust_fraction``."""
    order = [r["reading_id"] for r in rows if r["reading_id"] in audits]
    ordered = {rid: audits[rid] for rid in dict.fromkeys(order)}
    design_ids = [r["reading_id"] for r in rows if r.get("role") != "search" and r["reading_id"] in audits]
    in_design = {rid: ordered[rid] for rid in dict.fromkeys(design_ids)}
    searched = {rid: a for rid, a in ordered.items() if rid not in in_design}
    ref = refutations(space["checks"], ordered)
    first = list({r["reading_id"]: r for r in reversed(rows)}.values())[::-1]   # each reading once
    first = sorted(first, key=lambda r: order.index(r["reading_id"]) if r["reading_id"] in order else len(order))
    return {"readings": readings_table(space, first, ordered, refuted_by(ref)),
            "claim_robustness": claim_robustness(in_design, default_id, threshold=threshold, searched=searched),
            "joint_inconsistency": joint_inconsistency(ordered), "refutations": ref}
