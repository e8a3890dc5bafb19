"""The audit as Markdown: the headline's counts line, the claims table and "why not reproduced" by cause."""

from __future__ import annotations

import math

import pandas as pd

from pdnstudy.audit import verdicts as V
from pdnstudy.audit.claims import COLUMNS, KINDS
from pdnstudy.audit.evaluate import family_counts, stand_in_counts, verdict_counts
from pdnstudy.io import markdown_table


def counts_line(df: pd.DataFrame, kind: str, bold: bool = False) -> str:
    """``"N result claims: a reproduced, b partly, ..."`` for one kind; for ``result`` (with family
    columns) the independent findings first: ``"F result families: ...; pooled duplicates ...; members: N
    result claims: ..."``."""
    counts = verdict_counts(df, kind)
    head = f"{sum(counts.values())} {kind} claims"
    line = (f"**{head}**" if bold else head) + ": " + ", ".join(f"{n} {v}" for v, n in counts.items())
    if kind != "result" or "family_verdict" not in df.columns or not (df["kind"] == "result").any():
        return line
    fc = family_counts(df)
    dup = fc.pop("duplicate")
    n = sum(fc.values())
    fam = f"{n} result families (independent findings)"
    own = stand_in_counts(df)
    parts = [f"{k} {v}" + (f" (on our stand-in: {', '.join(f'{n} {w}' for w, n in own.items())})"
                           if v == V.STAND_IN_VERDICT and own else "") for v, k in fc.items()]
    fam = (f"**{fam}**" if bold else fam) + ": " + ", ".join(parts)
    fam += (f"; {dup} pooled famil{'y' if dup == 1 else 'ies'} arithmetically a single set-point's value, "
            "counted once (under the set-point)") if dup else ""
    return f"{fam}. Members: {line}"


def audit_markdown(df: pd.DataFrame) -> str:
    """A Markdown report: one counts line per kind (results first), then the audit table (empty cells, not "nan";
    whole numbers, such as a section, without ".0")."""
    heads = [counts_line(df, k, bold=True) for k in KINDS]
    cols = [c for c in COLUMNS if c in df.columns]
    return "\n\n".join(heads) + "\n\n" + markdown_table(df[cols].map(_cell))


def _cell(x):
    """A cell as text: NaN empty, a whole float without its ".0", line breaks as spaces."""
    if isinstance(x, float):
        return "" if math.isnan(x) else (f"{x:.0f}" if x.is_integer() and abs(x) < 1e15 else f"{x:.6g}")
    return str(x).replace("\n", " ")


def why_markdown(df: pd.DataFrame) -> list[str]:
    """*What could not be reproduced, and why*, as Markdown lines: the result families that are not
    reproduced, partly reproduced or rest on a stand-in input, grouped by cause (the fixed list
    :data:`verdicts.CAUSES`), each with its members; then the other kinds' failing rows."""
    res = df[df["kind"] == "result"]
    bad = res[res["family_verdict"].isin([V.NOT, V.PARTLY, V.STAND_IN_VERDICT])]
    lines = []
    for cause in V.CAUSES:
        fams = bad[bad["cause"].astype(str).str.startswith(cause)]
        fams_p = bad[(bad["cause"].astype(str) == "") & (cause == "unexplained")]
        fams = pd.concat([fams, fams_p])
        if not len(fams):
            continue
        lines += [f"### Cause: {cause}", ""]
        for fam, sub in fams.groupby("family", sort=False):
            r0 = sub.iloc[0]
            detail = str(r0["cause"])[len(cause):].strip(" :;,-") if str(r0["cause"]).startswith(cause) else ""
            shown = lambda x: x if str(x).strip() not in ("", "nan", "None") else "none"  # noqa: E731
            members = "; ".join(f"{r.claim_id} ({r.role}, {r.verdict}): paper {r.paper_value}, ours "
                                f"{shown(r.reproduced_value)}" for r in sub.itertuples())
            ev = str(r0.get("cause_evidence", "") or "").strip()
            ev = f" Evidence: {ev}." if ev and ev != "nan" else ""
            lines.append(f"- **{fam}** ({r0['family_verdict']}{'; ' + detail if detail else ''}): {members}.{ev}")
        lines.append("")
    other = df[(df["kind"] != "result") & df["verdict"].isin(["inconsistent in paper", "differs", "not checkable"])]
    if len(other):
        lines += ["### Consistency and setup rows that do not hold", ""]
        lines += [f"- **{r.claim_id}** ({r.verdict}): paper {r.paper_value}. {r.note}" for r in other.itertuples()]
        lines.append("")
    return lines
