"""Decision boundaries of the result claims, for the tests that every result claim can fail:
``probe_tables`` moves the cells a claim reads (real or synthetic tables) to just either side of
each boundary of its rule (docs/verdict_rules.md), with the verdict each side must give."""

from __future__ import annotations

import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from pdnstudy.audit import verdicts as V
from pdnstudy.audit.claims import claim_columns, paper_interval, paper_p
from pdnstudy.audit.evaluators import _all_names, _friedman_row, _margin, _stated_pairs
from pdnstudy.audit.lookup import row_mask, sample_period_of
from pdnstudy.audit.margins import load_margins

ROOT = Path(__file__).resolve().parents[1]
#: The study's relevance margins (data/margins.yaml): the tests' audits run under them.
MARGINS = load_margins(ROOT / "data" / "margins.yaml")


def _set(tables, q, values: Mapping[str, Any], row_values=None):
    """A deep copy of ``tables`` with the cells of the rows ``q`` selects set to ``values``
    (column -> value) or, per row, to ``row_values`` (list of column -> value, in row order)."""
    out = {k: v.copy() for k, v in tables.items()}
    df, mask = row_mask(out, q)
    df = df.copy()
    cols = set(values) | {k for vals in (row_values or []) for k in vals}
    for col in cols:  # a probe's value need not fit the column's dtype (a count read as int, a flag)
        if col in df.columns and (df[col].dtype == bool or pd.api.types.is_integer_dtype(df[col])):
            df[col] = df[col].astype(object if df[col].dtype == bool else float)
    for col, val in values.items():
        df.loc[mask, col] = val
    if row_values is not None:
        for i, vals in zip(df.index[mask], row_values):
            for col, val in vals.items():
                df.loc[i, col] = val
    out[q["table"]] = df
    return out


def probe_tables(c: Mapping, tables: Mapping[str, pd.DataFrame]) -> list[tuple[dict, str]]:
    """For a result claim, table sets whose cells (the ones the claim reads) sit just on either
    side of each decision boundary, with the verdict each must give: ``[(tables, verdict), ...]``.
    Built from the claim's rule alone (docs/verdict_rules.md); the test runs the audit on each."""
    check, q, rule = c["check"], c.get("quantity"), c.get("rule") or {}
    cols = claim_columns(q) if q else []
    if check == "value":
        lo, hi = paper_interval(c)
        centre, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
        fam = rule.get("family", "deterministic")
        column = cols[0] if fam == "deterministic" else ("pct" if q["column"] == "pct" else q["where"]["metric"])
        scale = abs(centre - rule["reference"]) if "reference" in rule else abs(centre)
        margin, _ = _margin(column, scale, tables, MARGINS)
        if fam == "deterministic":
            h = sample_period_of(tables) if column.endswith("_s") else 0.0
            num = V.numerical_error(column, centre, h)
            u, w = half + num, 0.0
            eps = 1e-3 * min(margin, half + num) if half + num > 0 else 1e-3 * margin
            # reproduced up to the margin's inner edge, or while the printed interval is matched
            r_edge, n_edge = max(margin - u, half + num), margin + u
            pts = [(centre + r_edge - eps, "reproduced")]
            pts += ([(centre + r_edge + eps, "partly"), (centre + n_edge - eps, "partly"),
                     (centre + n_edge + eps, "not reproduced")] if r_edge < n_edge - 2 * eps
                    else [(centre + r_edge + eps, "not reproduced")])
            return [(_set(tables, q, {cols[0]: x}), v) for x, v in pts]
        else:  # a degenerate CI at x (mc) or a CI of half-width w around our bound (mc_bound)
            w = 0.0 if fam == "mc" else 0.1 * margin
            u_paper = 0.5 * (rule["paper_ci"][1] - rule["paper_ci"][0]) if "paper_ci" in rule else w
            u = float(np.hypot(w, u_paper)) + half
        eps = 1e-3 * margin
        pts = [(centre + margin + u - eps, "partly"), (centre + margin + u + eps, "not reproduced")]
        if margin - u > 2 * eps:  # reproduced is reachable: the whole uncertainty fits inside the margin
            pts = [(centre + margin - u - eps, "reproduced"), (centre + margin - u + eps, "partly")] + pts
        lo_c, hi_c = q["ci"]
        if fam == "mc":
            out = [_set(tables, q, {cols[0]: x, lo_c: x, hi_c: x}) for x, _ in pts]
        else:
            other = hi_c if cols[0] == lo_c else lo_c
            sign = 1 if other == hi_c else -1
            out = [_set(tables, q, {cols[0]: x, other: x + sign * 2 * w}) for x, _ in pts]
        for t in out:  # the bootstrap error is not probed
            t[q["table"]] = t[q["table"]].drop(columns=["n_resamples"], errors="ignore")
        return list(zip(out, [v for _, v in pts]))
    if check == "bound":
        red, op, limit = q.get("reduce"), rule["op"], rule["limit"]
        if red in ("all", "fraction_below", "fraction_above"):
            thr = q.get("threshold", 0)
            good = {"all": 1, "fraction_below": thr - 1, "fraction_above": thr + 1}[red]
            bad = {"all": 0, "fraction_below": thr + 1, "fraction_above": thr - 1}[red]
            n = int(row_mask(tables, q)[1].sum())
            return [(_set(tables, q, {col: good for col in cols}), "reproduced"),
                    (_set(tables, q, {}, [{col: bad for col in cols}] + [{col: good for col in cols}] * (n - 1)),
                     "not reproduced")]
        col = cols[0]
        num = V.numerical_error(col, limit, sample_period_of(tables) if col.endswith("_s") else 0.0)
        sign = -1 if op in ("<", "<=") else 1  # the holding side of the limit
        if num > 0:
            pts = [(limit + sign * 2 * num, "reproduced"), (limit + sign * 0.5 * num, "partly"),
                   (limit - sign * 0.5 * num, "partly"), (limit - sign * 2 * num, "not reproduced")]
        else:  # no numerical error (a count, a closed form): the limit itself is the boundary
            eps = 1e-9 * max(1.0, abs(limit))
            pts = [(limit + sign * eps, "reproduced"), (limit - sign * eps, "not reproduced")]
        out = []
        for x, v in pts:
            val = abs(x) if q.get("key") == "abs" and x < 0 and limit >= 0 else x
            out.append((_set(tables, q, {col: val}), v))
        return out
    if check == "ranking":
        lower = rule["lower_is_better"]
        stated = _stated_pairs(c)
        names = _all_names(c)
        # an order consistent with every statement: sort by how many stated pairs each wins
        wins = {n: sum(1 for a, _ in stated if a == n) - sum(1 for _, b in stated if b == n) for n in names}
        order = sorted(names, key=lambda n: -wins[n])
        first = stated[0]
        if rule["evidence"] == "paired":
            # paired differences a - b far beyond any margin (1 unit), or a tie CI well inside it (1e-4)
            def paired(rank, tie_pair=None):
                sign = 1 if lower else -1
                out = tables
                scen = [q["where"]["scenario"]]
                if scen[0] == "pooled":  # the set-points agree with the pooled order
                    scen += sorted({s for s in tables[q["table"]]["scenario"].astype(str) if re.fullmatch(r"sp\d+", s)})
                for sc in scen:
                    qs = {**q, "where": {**q["where"], "scenario": sc}}
                    df, mask = row_mask(out, qs, extra=("a", "b"))
                    rows = []
                    for i in df.index[mask]:
                        a, b = df.loc[i, "a"], df.loc[i, "b"]
                        d = sign * float(rank[a] - rank[b])
                        w = 1e-4
                        if tie_pair is not None and frozenset((a, b)) == tie_pair:
                            d, w = 0.0, 1e-4
                        rows.append({"median_diff": d, "diff_ci_low": d - w, "diff_ci_high": d + w,
                                     **({"hl_diff": d, "hl_ci_low": d - w, "hl_ci_high": d + w}
                                        if "hl_diff" in df.columns else {}),
                                     "median_a": 1.0 + rank[a], "median_b": 1.0 + rank[b],
                                     "direction": int(np.sign(d)), "p_holm": 1e-6 if d else 0.9})
                    out = _set(out, qs, {}, rows)
                return out
            rank = {n: i for i, n in enumerate(order)}
            rev = dict(rank)
            rev[first[0]], rev[first[1]] = rank[first[1]], rank[first[0]]
            return [(paired(rank), "reproduced"), (paired(rank, frozenset(first)), "partly"),
                    (paired(rev), "not reproduced")]
        col = cols[0]
        df, mask = row_mask(tables, q)
        # a factor 10 between neighbours: beyond every margin, and beyond the sd standard error of a
        # dispersion ranking from as few as 4 trials (2 (10 - 1) / (10 + 1) = 164 % relative)
        base = {n: 10.0 ** i if lower else 10.0 ** (len(order) - i) for i, n in enumerate(order)}

        def numeric(vals):
            rows = [{col: vals[str(df.loc[i, q["by"]])]} for i in df.index[mask]]
            return _set(tables, q, {}, rows)
        tied = dict(base)
        tied[first[0]] = tied[first[1]]
        rev = dict(base)
        rev[first[0]], rev[first[1]] = base[first[1]], base[first[0]]
        return [(numeric(base), "reproduced"), (numeric(tied), "partly"), (numeric(rev), "not reproduced")]
    if check == "significance":  # decided by the paired Friedman p (table paired)
        alpha = rule["alpha"]
        paper_sig = paper_p(c["value"], alpha)[0]
        below, above = alpha * (1 - 1e-6), alpha * (1 + 1e-6)
        i, _ = _friedman_row(tables, q.get("where") or {})

        def friedman(p):
            out = {k: v.copy() for k, v in tables.items()}
            out["paired"].loc[i, "p"] = p
            return out
        return [(friedman(below), "reproduced" if paper_sig else "not reproduced"),
                (friedman(above), "not reproduced" if paper_sig else "reproduced")]
    raise ValueError(f"claim {c['id']!r}: no decision boundary for check {check!r}")


def _pairs(names):
    return [(a, b) for i, a in enumerate(names) for b in names[i + 1:]]
