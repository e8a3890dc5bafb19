"""The audit of every claim: one row per claim (the contract columns, its kind and family columns), the
family verdicts and the counts the headline gives."""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence

import pandas as pd

from pdnstudy.audit import verdicts as V
from pdnstudy.audit.claims import COLUMNS, KIND_VERDICTS, VERDICTS, NotCheckable, validate_claim
from pdnstudy.audit.evaluators import EVALUATORS, SETUP_VERDICTS
from pdnstudy.audit.lookup import indexed, matching_rows, paper_value_text, quantity_text
from pdnstudy.audit.margins import scaled


# ----------------------------------------------------------------- audit
def _pooled_duplicate(c: Mapping, tables: Mapping[str, pd.DataFrame]) -> str | None:
    """The set-point whose value a pooled value claim's reproduced value equals arithmetically, else
    None. It is a duplicate only when every controller's pooled median of the metric is that
    set-point's (the set-points' ranges do not overlap, so the pooled median is one set-point's), not
    when one value coincides on the sample grid."""
    q = c.get("quantity")
    where = (q.get("where") or {}) if isinstance(q, Mapping) else {}
    summ = tables.get("montecarlo_summary")
    if c["check"] != "value" or where.get("scenario") != "pooled" or summ is None or "metric" not in where:
        return None
    try:
        ours = float(matching_rows(tables, q, one=True)[1].iloc[0])
    except NotCheckable:
        return None
    med = summ[summ["metric"].astype(str) == str(where["metric"])].set_index(["scenario", "controller"])["median"]
    for sp in sorted({s for s in summ["scenario"].astype(str) if re.fullmatch(r"sp\d+", s)}):
        try:
            v = float(matching_rows(tables, {**q, "where": {**where, "scenario": sp}}, one=True)[1].iloc[0])
            same = all(med[("pooled", k)] == med[(sp, k)] for k in med.loc["pooled"].index)
        except (NotCheckable, KeyError):
            continue
        if same and math.isfinite(ours) and math.isclose(v, ours, rel_tol=1e-12, abs_tol=1e-12):
            return sp
    return None


def audit_claim(c: Mapping, tables: Mapping[str, pd.DataFrame], margins: Mapping) -> dict:
    """One audit row (:data:`COLUMNS`; ``cause``, ``family_verdict`` and ``cause_evidence`` are filled by
    :func:`run_audit`) under the relevance ``margins`` (:func:`pdnstudy.audit.margins.parse_margins`)."""
    validate_claim(c)
    try:
        ours, verdict, note, extra = EVALUATORS[c["check"]](c, tables, margins)
    except NotCheckable as e:
        ours, verdict, note, extra = "", "not checkable", str(e), {}
    if c["kind"] == "setup":
        verdict = SETUP_VERDICTS.get(verdict, verdict)
    role = c.get("role", "primary")
    if (sp := _pooled_duplicate(c, tables)) is not None:
        role = "duplicate"
        note += (f"; pooled value equals {sp}'s arithmetically (the set-points' ranges do not overlap): "
                 "not counted twice")
    if c.get("stand_in"):
        note += f"; rests on a stand-in input ({V.STAND_IN[c['stand_in']]}): this verdict is the stand-in's"
    note += f"; caveat: {c['caveat']}" if c.get("caveat") else ""
    return dict(zip(COLUMNS, [c["id"], str(c["section"]), quantity_text(c), paper_value_text(c), ours,
                              str(c["unit"]), verdict, note, c["kind"], c.get("family", c["id"]),
                              " ".join(str(c["quote"]).split()), "", "", role,
                              extra.get("rel_diff", math.nan), extra.get("margin", math.nan),
                              extra.get("margin_source", ""), "", extra.get("u_ours", math.nan),
                              extra.get("u_paper", math.nan)]))


def family_table(df: pd.DataFrame, claims: Sequence[Mapping] | None = None) -> pd.DataFrame:
    """One row per family of result claims: ``family``, ``verdict`` (:func:`verdicts.family_verdict`),
    ``cause`` (declared in the claims, ``stand-in input`` for a stand-in family, ``unexplained`` when a
    family not reproduced declares none), ``n_members``, ``members`` (claim: role verdict)."""
    by_id = {c["id"]: c for c in claims or ()}
    res = df[df["kind"] == "result"] if "kind" in df.columns else df
    rows = []
    for fam, sub in res.groupby("family", sort=False):
        cs = [by_id.get(i, {}) for i in sub["claim_id"]]
        stand_in = any(c.get("stand_in") for c in cs)
        verdict = V.family_verdict(list(zip(sub["role"], sub["verdict"])), stand_in=stand_in)
        declared = [str(c["cause"]) for c in cs if c.get("cause")]
        if verdict == V.STAND_IN_VERDICT:
            cause = "stand-in input"
        elif verdict in (V.NOT, V.PARTLY):
            cause = declared[0] if declared else ("unexplained" if verdict == V.NOT else "")
        else:
            cause = ""
        evidence = "; ".join(sorted({V.STAND_IN[c["stand_in"]] for c in cs if c.get("stand_in")})) \
            if verdict == V.STAND_IN_VERDICT else ""
        rows.append({"family": fam, "verdict": verdict, "cause": cause, "cause_evidence": evidence,
                     "n_members": len(sub),
                     "members": "; ".join(f"{i} ({r}: {v})" for i, r, v in
                                          zip(sub["claim_id"], sub["role"], sub["verdict"]))})
    return pd.DataFrame(rows, columns=["family", "verdict", "cause", "cause_evidence", "n_members", "members"])


def run_audit(claims: Sequence[Mapping], tables: Mapping[str, pd.DataFrame], margins: Mapping) -> pd.DataFrame:
    """One row per claim (file order) with :data:`COLUMNS` (the contract columns, then ``kind``, then
    :data:`FAMILY_COLUMNS`). A missing table, column or row makes that claim ``not checkable``; it
    never stops the audit. A result claim's ``family_verdict`` and ``cause`` are its family's
    (:func:`family_table`); another kind's family is itself."""
    tables = indexed(tables)  # each look-up column's text made once for all the claims
    df = pd.DataFrame([audit_claim(c, tables, margins) for c in claims], columns=COLUMNS)
    fams = family_table(df, claims).set_index("family")
    res = df["kind"] == "result"
    df.loc[res, "family_verdict"] = df.loc[res, "family"].map(fams["verdict"])
    df.loc[res, "cause"] = df.loc[res, "family"].map(fams["cause"])
    df.loc[~res, "family_verdict"] = df.loc[~res, "verdict"]
    df.loc[res, "cause_evidence"] = df.loc[res, "family"].map(fams["cause_evidence"])
    return df


def family_counts(df: pd.DataFrame) -> dict[str, int]:
    """Number of result families per family verdict (:data:`verdicts.FAMILY_VERDICTS`, zeros included)."""
    res = df[df["kind"] == "result"].drop_duplicates("family")
    return {v: int((res["family_verdict"] == v).sum()) for v in V.FAMILY_VERDICTS}


def stand_in_counts(df: pd.DataFrame) -> dict[str, int]:
    """The families on a stand-in input by the verdict their members give on our stand-in (the headline's
    own column for them: their verdict is the stand-in's, not the paper's)."""
    res = df[(df["kind"] == "result") & (df["family_verdict"] == V.STAND_IN_VERDICT)]
    own = [V.family_verdict(list(zip(sub["role"], sub["verdict"]))) for _, sub in res.groupby("family", sort=False)]
    return {v: own.count(v) for v in (V.REPRODUCED, V.PARTLY, V.NOT, "not checkable") if own.count(v)}


def verdict_counts(df: pd.DataFrame, kind: str | None = None) -> dict[str, int]:
    """Number of claims per verdict of ``kind`` (every verdict of that kind listed, zeros
    included, then ``not checkable``); all verdicts when ``kind`` is None."""
    sub = df if kind is None or "kind" not in df.columns else df[df["kind"] == kind]
    names = VERDICTS if kind is None else (*KIND_VERDICTS[kind], "not checkable")
    return {v: int((sub["verdict"] == v).sum()) for v in names}


def margin_curve(claims: Sequence[Mapping], tables: Mapping[str, pd.DataFrame], margins: Mapping) -> pd.DataFrame:
    """The family counts of one draw's audit (draw 0's, before the pooled decisions of
    ``pdnstudy.audit.draws``) under every margin scaled by each of ``margins["curve_factors"]``: one row per
    (``factor``, ``family_verdict``) with ``n_families`` and ``n_claims`` (result claims with that verdict),
    so a reader sees how much the headline rests on the margins' sizes."""
    rows = []
    for f in margins["curve_factors"]:
        df = run_audit(claims, tables, scaled(margins, f))
        res = df[df["kind"] == "result"]
        for v, n in family_counts(df).items():
            rows.append({"factor": f, "family_verdict": v, "n_families": n,
                         "n_claims": int((res["verdict"] == v).sum())})
    return pd.DataFrame(rows, columns=["factor", "family_verdict", "n_families", "n_claims"])
