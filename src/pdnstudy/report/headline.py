"""The headline's first screen (``reports/README.md``): three sentences that answer, the verdict table by experiment,
and the glossary every page links to. Pure functions over the claims audit (``claims_audit.csv``): every count is
computed from its result families (``pdnstudy.audit.evaluate.family_table`` semantics: one verdict per family)."""

from __future__ import annotations

import re

import pandas as pd

from pdnstudy.audit import verdicts as V
from pdnstudy.plots.figures import experiment_of

#: The verdict table's count columns: a family verdict -> its column head.
TABLE_VERDICTS = {V.REPRODUCED: "reproduced", V.PARTLY: "partly", V.NOT: "not reproduced",
                  V.STAND_IN_VERDICT: "stand-in input (not checkable)", "not checkable": "not checkable"}
GLOSSARY_PAGE = "glossary.md"

#: Every term the pages use, one line each (``glossary.md``).
GLOSSARY = [
    ("claim", "one number or statement of the paper, written down in `data/claims.yaml` with the rule that decides it"),
    ("family", "the claims that test one finding (a median and its CI bounds, a value and its twin): a family is "
               "counted once, by its **primary** members; **bound** (a CI end), **implied** (derived from primaries), "
               "**twin** (the same table value under another name) and **probe** (a reading kept to show it fails) "
               "members only add evidence; **duplicate**: a pooled value that is arithmetically one set-point's"),
    ("verdict", "reproduced / partly / not reproduced for a result; consistent / inconsistent in paper for the paper's "
                "numbers against each other; as configured / differs for a setup value; not checkable when the "
                "pipeline has no number for it"),
    ("stand-in input", "an input the paper does not publish (its 100 workspace points, its owl path), replaced by "
                       "ours: a family resting on one is counted *not checkable: stand-in input*, whatever our number "
                       "says"),
    ("margin", "how far our number may lie from the paper's and still reproduce it (`data/margins.yaml`), beside the "
               "uncertainty of both; **Δ %** is our number's relative difference from the paper's"),
    ("reading", "one choice for each thing the paper leaves open (a settling band, a horizon, ...; "
                "`data/readings.yaml`); the **default** reading is the config's; **plausible**: allowed by the "
                "paper's text; **admissible**: not refuted by the paper's own printed numbers"),
    ("misreport", "a reading that assumes the paper printed a number wrongly (kept apart from the plausible ones)"),
    ("moot", "an axis that changes no verdict at the default (it may still act together with other axes)"),
    ("sp1, sp2, sp3; pooled", "the Monte Carlo's three set-points and all of them together; `mc1_*` claims are on the "
                              "paper's first set-point, `mcp_*` on the pooled trials"),
    ("draw", "an independent repetition of the Monte Carlo with another seed (config `draws`): a verdict that moves "
             "between draws is decided on the pooled evidence"),
]


def result_families(audit: pd.DataFrame) -> pd.DataFrame:
    """One row per result family (``family``, ``experiment``, ``verdict``, ``cause``, ``members``), in audit order.
    An audit without family columns (before audit v3) has one family per claim."""
    res = audit[audit["kind"] == "result"]
    family = res["family"] if "family" in res.columns else res["claim_id"]
    verdict = res["family_verdict"] if "family_verdict" in res.columns else res["verdict"]
    cause = res["cause"] if "cause" in res.columns else pd.Series("", index=res.index)
    first = ~family.duplicated()
    return pd.DataFrame({"family": family[first].to_numpy(),
                         "experiment": res.loc[first, "claim_id"].map(experiment_of).to_numpy(),
                         "verdict": verdict[first].to_numpy(),
                         "cause": cause[first].fillna("").astype(str).to_numpy(),
                         "members": family.value_counts(sort=False).reindex(family[first]).to_numpy()})


def verdict_rows(audit: pd.DataFrame) -> list[list[str]]:
    """The result families by experiment: a header, one row per experiment (counts per family verdict, then the
    member claims), a total row. A duplicate family (a pooled value that is arithmetically one set-point's) is not
    a family of its own, as in the counts line (``pdnstudy.audit.markdown.counts_line``); its members are among the
    claims."""
    every = result_families(audit)
    fams = every[every["verdict"] != "duplicate"]
    shown = [v for v in TABLE_VERDICTS if (fams["verdict"] == v).any() or v != "not checkable"]

    def row(name, part, claims):
        return [name, str(len(part)), *(str(int((part["verdict"] == v).sum())) for v in shown),
                str(int(claims["members"].sum()))]

    rows = [["experiment", "families", *(TABLE_VERDICTS[v] for v in shown), "claims"]]
    rows += [row(experiment.split(" ", 1)[-1], part[part["verdict"] != "duplicate"], part)
             for experiment, part in every.groupby("experiment", sort=True)]
    return rows + [row("all", fams, every)]


def verdict_table(audit: pd.DataFrame) -> list[str]:
    """:func:`verdict_rows` as Markdown lines (the total row in bold)."""
    head, *body = verdict_rows(audit)
    body[-1][0] = f"**{body[-1][0]}**"
    return ["| " + " | ".join(head) + " |", "|---|" + "---:|" * (len(head) - 1),
            *("| " + " | ".join(r) + " |" for r in body)]


def landing_rst(audit: pd.DataFrame, what_ran: str) -> str:
    """The HTML report's landing text (reST, included by ``workflow/report/workflow.rst``): the headline's three
    sentences and its verdict table, from the same functions as the headline."""
    sentences = [re.sub(r"`([^`]+)`", r"``\1``", t) for t in answer_sentences(audit, what_ran)]  # reST literals
    head, *body = verdict_rows(audit)
    table = [".. list-table:: Result families by experiment (each family counted once; the member claims are in the "
             "Claims audit category and reports/audit.md)", "   :header-rows: 1", ""]
    for r in [head, *body]:
        table += [f"   * - {r[0]}", *(f"     - {c}" for c in r[1:])]
    return "\n\n".join(sentences) + "\n\n" + "\n".join(table) + "\n"


def answer_sentences(audit: pd.DataFrame, what_ran: str) -> list[str]:
    """Three sentences: what was re-run, what holds, what does not and why (counted by cause)."""
    fams = result_families(audit)
    fams = fams[fams["verdict"] != "duplicate"]
    n = {v: int((fams["verdict"] == v).sum()) for v in TABLE_VERDICTS}
    bad = fams[fams["verdict"] == V.NOT]
    causes = bad["cause"].map(lambda c: next((k for k in V.CAUSES if c.startswith(k)), "unexplained"))
    by_cause = [f"{int((causes == k).sum())} {k}" for k in V.CAUSES if (causes == k).any()]
    stand_in = n[V.STAND_IN_VERDICT]
    third = (f"{n[V.NOT]} are not reproduced (by cause: {', '.join(by_cause)})" if n[V.NOT]
             else "none is not reproduced")
    third += (f", and {stand_in} cannot be checked because they rest on inputs the paper does not publish "
              "(its workspace points and its owl path), which we replaced by stand-ins" if stand_in else "")
    return [f"**What was re-run.** {what_ran}",
            f"**What holds.** Of the paper's {len(fams)} independent result findings (claim families), "
            f"{n[V.REPRODUCED]} are reproduced and {n[V.PARTLY]} partly.",
            f"**What does not, and why.** {third[0].upper() + third[1:]}."]


def glossary_lines() -> list[str]:
    """The glossary page's lines (``glossary.md``)."""
    return [f"- **{term}**: {text}." for term, text in GLOSSARY]
