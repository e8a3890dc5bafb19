"""The audit over independent Monte Carlo draws of the default (config ``draws``; docs/verdict_rules.md,
"Draws"): how often each verdict comes out, and the range of the headline's counts.

Draw 0 is the study's (the verdict the report gives); draws 1… are the same study under the independent
streams ``[seed, r]`` (``pdnstudy.config.study_entropy``). Pure functions over audit tables.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import pandas as pd

from pdnstudy.audit import verdicts as V
from pdnstudy.audit.claims import paper_interval
from pdnstudy.audit.evaluate import family_counts, family_table

__all__ = ["DRAW_COLUMNS", "POOLED_FAMILIES", "MIN_POOLED_DRAWS", "draw_table", "stability", "count_range",
           "pooled_verdicts", "with_pooled"]

#: One row per result claim and draw.
DRAW_COLUMNS = ["claim_id", "draw", "verdict", "family", "family_verdict", "reproduced_value", "rel_diff", "margin"]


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


#: The families of value claims decided on the pooled evidence when their verdict moves between draws.
POOLED_FAMILIES = ("mc", "mc_bound")


#: Fewer draws than this do not estimate the spread of a draw well enough to decide on it.
MIN_POOLED_DRAWS = 5


def pooled_verdicts(draws: pd.DataFrame, claims: Sequence[Mapping], level: float = 0.95) -> pd.DataFrame:
    """The one rule (:func:`verdicts.value_verdict`) on the pooled evidence of the draws, for every Monte
    Carlo value claim of one number: our estimate is the mean over the R draws, the paper's one paper-sized
    draw of the same process (or its own stated CI), so their difference is uncertain by ``t s sqrt(1 + 1/R)``
    = ``hypot(t s / sqrt(R), t s)`` with ``s`` the standard deviation of our draws (each from as many trials)
    and ``t`` Student's two-sided ``level`` quantile with R − 1 degrees of freedom; against the claim's
    margin. Columns ``claim_id``, ``verdict_pooled``, ``note_pooled``; claims it does not decide (and every
    claim with fewer than :data:`MIN_POOLED_DRAWS` draws) are left out."""
    from scipy.stats import t as student_t

    by_id = {c["id"]: c for c in claims}
    rows = []
    for cid, sub in draws.groupby("claim_id", sort=False):
        c = by_id.get(cid, {})
        rule = c.get("rule") or {}
        if c.get("check") != "value" or rule.get("family") not in POOLED_FAMILIES or len(sub) < MIN_POOLED_DRAWS:
            continue
        if sub["reproduced_value"].astype(str).str.contains(";").any() or sub["rel_diff"].isna().any():
            continue
        paper = paper_interval(c)
        centre = 0.5 * (paper[0] + paper[1])
        values = centre + sub["rel_diff"].to_numpy(float) * abs(centre)
        sd = float(values.std(ddof=1))
        t = float(student_t.ppf(0.5 + level / 2, len(values) - 1))
        u_paper = 0.5 * (rule["paper_ci"][1] - rule["paper_ci"][0]) if "paper_ci" in rule else t * sd
        margin = float(sub["margin"].iloc[0])
        verdict, note = V.value_verdict(paper, float(values.mean()), margin, u_ours=t * sd / len(values) ** 0.5,
                                        u_paper=u_paper)
        rows.append({"claim_id": cid, "verdict_pooled": verdict,
                     "note_pooled": f"pooled over {len(values)} draws (mean; draw sd {sd:.4g}, t {t:.3g}): {note}"})
    return pd.DataFrame(rows, columns=["claim_id", "verdict_pooled", "note_pooled"])


def with_pooled(audit: pd.DataFrame, draws: pd.DataFrame, claims: Sequence[Mapping]) -> pd.DataFrame:
    """The audit with every result claim whose verdict moves between the draws (stability below 1) decided
    on the pooled evidence where :func:`pooled_verdicts` decides it (its note says so), the families'
    verdicts derived again, and ``n_draws``, ``stability`` (the share of draws giving the stated verdict)
    and ``family_stability``; ``verdict_draw0`` keeps the study's own draw's verdict."""
    st = stability(draws).set_index("claim_id")
    res_ids = audit.loc[audit["kind"] == "result", "claim_id"]
    if missing := sorted(set(res_ids) - set(st.index)):
        raise ValueError(f"the draws hold no verdict of {len(missing)} result claim(s), e.g. {missing[0]}")
    pooled = pooled_verdicts(draws, claims).set_index("claim_id")
    out = audit.copy()
    out["verdict_draw0"] = out["verdict"].where(out["kind"] == "result")
    for i, cid in out["claim_id"].items():
        if cid in pooled.index and cid in st.index and st.loc[cid, "stability"] < 1:
            out.loc[i, "verdict"] = pooled.loc[cid, "verdict_pooled"]
            moves = f"the verdict moves between draws ({st.loc[cid, 'verdicts']})"
            out.loc[i, "note"] = f"{out.loc[i, 'note']}; {moves}: decided on the {pooled.loc[cid, 'note_pooled']}"
    res = out["kind"] == "result"
    fams = family_table(out[res], claims).set_index("family")
    out.loc[res, "family_verdict"] = out.loc[res, "family"].map(fams["verdict"])
    moved = res & (out["verdict"] != out["verdict_draw0"])
    for fam in set(out.loc[moved, "family"]):  # a family whose verdict changed: its cause as the audit gives it
        m = res & (out["family"] == fam)
        out.loc[m, "cause"] = fams.loc[fam, "cause"]
    per = draws.set_index(["claim_id", "draw"])
    share = {cid: float((per.loc[cid, "verdict"] == v).mean()) for cid, v in zip(out.loc[res, "claim_id"],
                                                                                 out.loc[res, "verdict"])
             if cid in per.index.get_level_values(0)}
    fam_of = dict(zip(out.loc[res, "claim_id"], out.loc[res, "family_verdict"]))
    fshare = {cid: float((per.loc[cid, "family_verdict"] == fam_of[cid]).mean()) for cid in share}
    return out.assign(n_draws=out["claim_id"].map(st["n_draws"]).where(res),
                      stability=out["claim_id"].map(share).where(res),
                      family_stability=out["claim_id"].map(fshare).where(res))
