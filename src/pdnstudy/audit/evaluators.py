"""One evaluator per check (value, bound, ranking, significance, formula): ``(ours, verdict, note, extra)``
for a claim against the tables under the margins of ``data/margins.yaml`` (``extra``: ``rel_diff``, ``margin``,
``margin_source`` where the check has them), by the rules of :mod:`pdnstudy.audit.verdicts` (docs/verdict_rules.md)."""

from __future__ import annotations

import math
import re
from collections.abc import Mapping

import numpy as np
from scipy.stats import norm

from pdnstudy.audit import margins as M
from pdnstudy.audit import verdicts as V
from pdnstudy.audit.claims import COMPARISON_OPS, EPS, NotCheckable, claim_columns, paper_interval, paper_p, safe_eval
from pdnstudy.audit.lookup import fmt_number, matching_rows, ranking_separator, row_mask, sample_period_of, where_text


# ----------------------------------------------------------------- evaluators: (ours, verdict, note)
def _margin(column: str, scale: float, tables, margins) -> tuple[float, str]:
    """(margin, source) of a quantity of ``column``'s type at ``scale`` (:func:`margins.margin_of`)."""
    qtype = M.quantity_type(column)
    return M.margin_of(qtype, scale, margins, sample_period_of(tables) if qtype == "time" else 0.0)


def value_column(c) -> str:
    """The column whose quantity type (``margins.quantity_type``) a value claim has: a deterministic claim's own
    column, a Monte Carlo percentage ``pct``, any other Monte Carlo value its metric."""
    q, fam = c["quantity"], c["rule"].get("family", "deterministic")
    if fam == "deterministic":
        return claim_columns(q)[0]
    return "pct" if q["column"] == "pct" else q["where"]["metric"]


def _extra(paper, ours, margin, source, u_ours=0.0, u_paper=0.0) -> dict:
    """The evidence columns of a value claim: its relative difference, margin and the 95 % half-widths of
    ours and the paper's (0 for a deterministic number; the likelihood of docs/reading_space.md reads them)."""
    return {"rel_diff": V.rel_diff(paper, ours), "margin": margin, "margin_source": source, "u_ours": u_ours,
            "u_paper": u_paper}


def _eval_value(c, tables, margins):
    """A number of the paper against ours by the one rule (:func:`verdicts.value_verdict`): our 95 %
    half-width (with its bootstrap error) and the paper's (its own CI where it states one, else ours: the
    spread of an estimate from as many trials) for a Monte Carlo value; the printed precision and the
    numerical error for a deterministic one; the relevance margin of its quantity type."""
    q, rule = c["quantity"], c["rule"]
    fam = rule.get("family", "deterministic")
    paper = paper_interval(c)
    centre = 0.5 * (paper[0] + paper[1])
    red = q.get("reduce")
    sub, vals = matching_rows(tables, q, one=red is None)
    if red in ("min", "max"):  # one value: the extreme row
        i = vals.idxmax() if red == "max" else vals.idxmin()
        sub, vals = sub.loc[[i]], vals.loc[[i]]
    column = value_column(c)
    scale = abs(centre - rule["reference"]) if rule.get("reference") is not None else abs(centre)
    margin, source = _margin(column, scale, tables, margins)
    base = f" of |paper - {fmt_number(rule['reference'])}|" if rule.get("reference") is not None else ""
    results = []
    for i in vals.index:
        ours = float(vals[i])
        if fam == "deterministic":
            if not math.isfinite(ours):
                raise NotCheckable(f"non-finite value {ours} in {q['table']}.{q['column']}")
            h = sample_period_of(tables) if column.endswith("_s") else 0.0
            verdict, note = V.value_verdict(paper, ours, margin, num_err=V.numerical_error(column, centre, h))
            results.append((ours, verdict, f"{note} ({source}{base})", _extra(paper, ours, margin, source)))
            continue
        lo, hi = (float(sub.loc[i, col]) for col in q["ci"])
        if math.isnan(lo) or math.isnan(hi):
            raise NotCheckable(f"no CI in {q['table']}.{q['ci']} where {where_text(q.get('where') or {})}")
        if math.isinf(ours):
            verdict = V.NOT
            note = ("half or more of the trials are censored at the horizon: the median is not a settling time"
                    if fam == "mc" else f"our {q['column']} is censored at the horizon (+inf)")
        else:
            w = 0.5 * (hi - lo)
            if fam != "mc" and not math.isfinite(w) and "median" in sub.columns \
                    and math.isfinite(float(sub.loc[i, "median"])):
                w = abs(ours - float(sub.loc[i, "median"]))  # the CI is open at the horizon: use our side
            err = 0.0
            if "n_resamples" in sub.columns and math.isfinite(w):
                grid = sample_period_of(tables) if column.endswith("_s") else 0.0
                err = V.bootstrap_error((lo, hi), int(sub.loc[i, "n_resamples"]), grid=grid)
            u_paper = 0.5 * (rule["paper_ci"][1] - rule["paper_ci"][0]) if "paper_ci" in rule else w
            verdict, note = V.value_verdict(paper, ours, margin, u_ours=w + err, u_paper=u_paper)
            paper_u = "the paper's CI half-width" if "paper_ci" in rule else "a paper-sized draw's (ours)"
            note += (f" (ours: 95 % CI [{fmt_number(lo)}, {fmt_number(hi)}], half-width {fmt_number(w)} + "
                     f"bootstrap error {fmt_number(err)}; the paper's: {paper_u} {fmt_number(u_paper)})")
        note += f" (margin: {source}{base})"
        if "n_censored" in sub.columns and "n" in sub.columns and sub.loc[i, "n_censored"] > 0:
            note += f"; {int(sub.loc[i, 'n_censored'])} of {int(sub.loc[i, 'n'])} trials censored at the horizon"
        if {"n_censored_a", "n_censored_b", "a", "b"} <= set(sub.columns) and \
                sub.loc[i, "n_censored_a"] + sub.loc[i, "n_censored_b"] > 0:
            note += (f"; censored at the horizon: {sub.loc[i, 'a']} {int(sub.loc[i, 'n_censored_a'])}, "
                     f"{sub.loc[i, 'b']} {int(sub.loc[i, 'n_censored_b'])} of {int(sub.loc[i, 'n'])} plants")
        u = (w + err, u_paper) if not math.isinf(ours) else (math.nan, math.nan)
        results.append((ours, verdict, note, _extra(paper, ours, margin, source, *u)))
    if isinstance(c["value"], Mapping):
        ins = ", ".join(f"{k}={x}" for k, x in c["value"]["inputs"].items())
        implied = f"paper value implied by {c['value']['expr']} with {ins}; "
    else:
        implied = ""
    if len(results) == 1:
        ours, verdict, note, extra = results[0]
        return fmt_number(ours), verdict, implied + note, extra
    label = sub[q.get("by", "controller")].astype(str) if q.get("by", "controller") in sub.columns else vals.index
    shown = "; ".join(f"{label[i]} {fmt_number(r[0])}" for i, r in zip(vals.index, results))
    worst = V.worst(r[1] for r in results)
    # the extras of the row that decides: the worst verdict, the largest difference among those
    decider = max((r for r in results if r[1] == worst), key=lambda r: abs(np.nan_to_num(r[3]["rel_diff"])))
    return shown, worst, implied + "; ".join(f"{label[i]}: {r[2]}" for i, r in zip(vals.index, results)), \
        decider[3]


def _eval_bound(c, tables, margins):
    q, rule, red = c["quantity"], c["rule"], c["quantity"].get("reduce")
    vals = matching_rows(tables, q, one=red is None)[1]
    n = len(vals)
    op = COMPARISON_OPS[rule["op"]]
    if red in ("all", "fraction_below", "fraction_above"):
        thr = q.get("threshold")
        hit = (vals != 0) if red == "all" else (vals < thr) if red == "fraction_below" else (vals > thr)
        k = int(hit.sum())
        ours = float(k == n) if red == "all" else k / n
        shown = f"{k} of {n} " + ("true" if red == "all" else
                                  f"{'below' if red == 'fraction_below' else 'above'} {fmt_number(thr)}")
        holds = op(ours, rule["limit"])
        note = (f"{shown}; {fmt_number(ours)} {rule['op']} {fmt_number(rule['limit'])} "
                + ("holds" if holds else "does not hold"))
        return shown, "reproduced" if holds else "not reproduced", note, {}
    ours = float(getattr(vals, red)() if red else vals.iloc[0])
    col = claim_columns(q)[0]
    err = V.numerical_error(col, rule["limit"], sample_period_of(tables) if col.endswith("_s") else 0.0)
    verdict, note = V.limit_verdict(ours, op, rule["op"], rule["limit"], err)
    rel = (ours - rule["limit"]) / abs(rule["limit"]) if rule["limit"] else math.nan
    extra = {"rel_diff": rel, "margin": err, "margin_source": "a limit: the numerical error"}
    return fmt_number(ours), verdict, (f"{red} over {n} row(s): " if red else "") + note, extra


def _stated_pairs(c) -> list[tuple[str, str]]:
    """(better, worse) pairs the ranking claim states."""
    v = c["value"]
    if isinstance(v, list):
        return [(v[i], v[j]) for i in range(len(v)) for j in range(i + 1, len(v))]
    others = [x for x in _all_names(c) if x not in v.values()]
    pairs = []
    if "best" in v:
        pairs += [(v["best"], o) for o in [*others, v.get("worst")] if o]
    if "worst" in v:
        pairs += [(o, v["worst"]) for o in others]
    return pairs


def _all_names(c) -> list[str]:
    from pdnstudy.dynamics.controllers import CONTROLLERS  # the claims rank the study's controllers
    return list(CONTROLLERS)


_SYMBOL = {"holds": "<", "tie": "=", "undecided": "<?", "reversed": ">"}


def _order_text(names, relation, score, lower: bool) -> str:
    """The order the evidence gives: controllers sorted by ``score`` (lower first), each separator the
    relation of the neighbours (``<`` holds, ``=`` equivalent within the margin, ``<?`` undecided); with
    higher-is-better the signs are mirrored."""
    order = sorted(names, key=lambda k: score[k])
    out = order[0]
    for a, b in zip(order, order[1:]):
        sym = _SYMBOL[relation[(a, b)]]
        out += " " + (sym if lower else sym.replace("<", ">")) + " " + b
    return out


def _pair_note(a, b, lo, hi, d, margin, rel, unit="") -> str:
    return (f"{a}-{b} {fmt_number(d)} [{fmt_number(lo)}, {fmt_number(hi)}]{unit}, margin {fmt_number(margin)}: {rel}")


def _pair_margin(column, a, b, h, margins) -> tuple[float, str]:
    """(margin, source) of an order between the values ``a`` and ``b`` of ``column``: relative to their mean."""
    ref = 0.5 * (abs(a) + abs(b)) if math.isfinite(a) and math.isfinite(b) else 0.0
    return M.margin_of(M.quantity_type(column), ref, margins, h)


def _decided_by_hl(sub, r) -> bool:
    """Whether a pair's order is decided by the Hodges-Lehmann estimate and its signed-rank CI: a grid-valued
    metric (a time, :func:`margins.quantity_type`) whose table has them, unless the ranking definition
    decides on the marginal medians. (The median of a grid-valued difference and its bootstrap CI collapse
    onto one grid step when many plants differ by the same step.)"""
    if M.quantity_type(str(r.metric)) != "time" or "hl_diff" not in sub.columns:
        return False
    if "decided_by" in sub.columns and str(r.decided_by) == "medians":
        return False
    return not any(math.isnan(float(x)) for x in (r.hl_diff, r.hl_ci_low, r.hl_ci_high))


def _paired_relations(df, mask, lower, h, margins):
    """From the ``pairwise`` rows of one (scenario, metric): per ordered pair (a, b) the relation of
    "a better than b" (:func:`verdicts.pair_relation` on the paired bootstrap CI of the median of the
    paired differences), the oriented median difference, its CI and the margin; the marginal medians."""
    sub = df[mask]
    meds, rel = {}, {}
    for r in sub.itertuples():
        meds[r.a] = float(r.median_a)
        d, lo, hi = float(r.median_diff), float(r.diff_ci_low), float(r.diff_ci_high)
        if _decided_by_hl(sub, r):
            d, lo, hi = float(r.hl_diff), float(r.hl_ci_low), float(r.hl_ci_high)
        if not lower:
            d, lo, hi = -d, -hi, -lo
        margin, why = _pair_margin(r.metric, float(r.median_a), float(r.median_b), h, margins)
        rel[(r.a, r.b)] = (V.pair_relation(lo, hi, margin), d, lo, hi, margin, why,
                           float(r.p_holm), str(r.test), float(getattr(r, "dunn_p_holm", np.nan)))
    return meds, rel


def _eval_ranking(c, tables, margins):
    q, rule = c["quantity"], c["rule"]
    lower, ev = rule["lower_is_better"], rule["evidence"]
    stated = _stated_pairs(c)
    extra_note = ""
    if ev == "paired":
        h = sample_period_of(tables) if q["where"]["metric"].endswith("_s") else 0.0
        df, mask = row_mask(tables, q, extra=("a", "b", "median_a", "median_b", "median_diff", "diff_ci_low",
                                           "diff_ci_high", "p_holm", "test"))
        vals, full = _paired_relations(df, mask, lower, h, margins)
        if miss := sorted({x for p in stated for x in p} - set(vals)):
            raise NotCheckable(f"{', '.join(miss)} not in table {q['table']!r}")
        relation = {k: v[0] for k, v in full.items()}
        # the deciding quantity: the median of the paired differences (Copeland score over the pairs)
        # an undecidable pair (NaN difference: both censored) counts as a tie
        score = {n: sum(np.nan_to_num(np.sign(full[(n, m)][1])) for m in vals if m != n) for n in vals}
        score = {n: (score[n], vals[n] if lower else -vals[n]) for n in vals}
        parts = []
        for a, b in stated:
            rel, d, lo, hi, margin, why, p, test, dunn = full[(a, b)]
            txt = _pair_note(a, b, lo, hi, d, margin, rel)
            dunn_txt = f"; the paper's Dunn p_holm {dunn:.3g}" if np.isfinite(dunn) else ""
            txt += f" ({test} p_holm {p:.3g}{dunn_txt})"
            parts.append(txt)
        why = full[stated[0]][5]
        if "decided_by" in df.columns and (df.loc[mask, "decided_by"] == "medians").all():
            how = f"decided by the difference of the marginal medians against the equivalence margin ({why})"
        elif all(_decided_by_hl(df[mask], r) for r in df[mask].itertuples()):
            how = ("decided by the Hodges-Lehmann estimate of the paired differences and its signed-rank CI (a "
                   f"grid-valued metric) against the equivalence margin ({why})")
        else:
            how = (f"decided by the median of the paired differences and its paired bootstrap CI against the "
                   f"equivalence margin ({why})")
        if q["where"].get("scenario") == "pooled":
            rev = []
            for sp in sorted({s for s in df["scenario"].astype(str) if re.fullmatch(r"sp\d+", s)}):
                qs = {**q, "where": {**q["where"], "scenario": sp}}
                try:
                    dfs, ms = row_mask(tables, qs)
                except NotCheckable:
                    continue
                _, f_sp = _paired_relations(dfs, ms, lower, h, margins)
                for a, b in stated:
                    if (a, b) in f_sp and f_sp[(a, b)][0] == "reversed":
                        r_, d_, lo_, hi_, m_ = f_sp[(a, b)][:5]
                        pair = _pair_note(a, b, lo_, hi_, d_, m_, r_)
                        rev.append(f"{a}{ranking_separator(c).strip()}{b} reversed at {sp} ({pair})")
            if rev:
                extra_note = "; the pooled order reverses at a single set-point: " + "; ".join(rev) + \
                    " (a pooled ranking that reverses at a set-point is at most partly)"
    else:
        sub, v = matching_rows(tables, q)
        by = sub[q["by"]].astype(str)
        if by.duplicated().any():
            raise NotCheckable(f"several rows per {q['by']} in table {q['table']!r} "
                                f"where {where_text(q.get('where') or {})}")
        vals = {by[i]: float(v[i]) for i in v.index}
        if miss := sorted({x for p in stated for x in p} - set(vals)):
            raise NotCheckable(f"{', '.join(miss)} not in table {q['table']!r}")
        col = claim_columns(q)[0]
        h = sample_period_of(tables) if col.endswith("_s") else 0.0
        if ev == "dispersion":
            n = int(sub["n_trials"].min()) if "n_trials" in sub.columns else 0
            if n < 2:
                raise NotCheckable("dispersion ranking needs n_trials")
            z = float(norm.ppf(1 - rule["alpha"] / 2))
            rel_se = z * math.sqrt(2.0) / math.sqrt(2.0 * (n - 1))  # two sd estimates, each rel. SE 1/sqrt(2(n-1))
            how = (f"an order holds beyond {rel_se:.1%}, else undecided (two sd estimates from {n} trials, "
                   f"alpha {rule['alpha']:g})")
        else:
            how = "deterministic differences against the equivalence margin of the quantity type"
        full = {}
        for a in vals:
            for b in vals:
                if a == b:
                    continue
                d = (vals[a] - vals[b]) * (1 if lower else -1)
                if ev == "dispersion":
                    margin, why = rel_se * 0.5 * (abs(vals[a]) + abs(vals[b])), "sd standard error"
                    r = "holds" if d < -margin else "reversed" if d > margin else "undecided"
                else:
                    margin, why = _pair_margin(col, vals[a], vals[b], h, margins)
                    margin = max(margin, V.numerical_error(col, max(abs(vals[a]), abs(vals[b])), h))
                    r = V.pair_relation(d, d, margin)
                full[(a, b)] = (r, d, d, d, margin, why)
        relation = {k: x[0] for k, x in full.items()}
        score = {n: vals[n] if lower else -vals[n] for n in vals}
        parts = [f"{a}-{b} {fmt_number(full[(a, b)][1])}, margin {fmt_number(full[(a, b)][4])}: {full[(a, b)][0]}"
                 for a, b in stated]
        if ev == "numerical":
            how += f" ({full[stated[0]][5]})"
    verdict = V.equivalence_ranking_verdict(relation[p] for p in stated)
    if extra_note and verdict == V.REPRODUCED:
        verdict = V.PARTLY
    ours = _order_text(list(vals), relation, score, lower)
    what = "marginal medians" if ev == "paired" else q["column"]
    note = (f"{how}; {what} ({'lower' if lower else 'higher'} is better): "
            + ", ".join(f"{k} {fmt_number(x)}" for k, x in vals.items())
            + "; stated (difference oriented so that negative favours the statement): " + "; ".join(parts)
            + extra_note)
    first = full[stated[0]]
    return ours, verdict, note, {"rel_diff": math.nan, "margin": first[4], "margin_source": first[5]}


def _friedman_row(tables, where):
    """The paired Friedman row (table ``paired``) of ``where``'s scenario and metric."""
    paired = tables.get("paired")
    if paired is None or not {"scenario", "metric", "test", "p"} <= set(paired.columns):
        raise NotCheckable("the paired Friedman test (table 'paired') is not available: Kruskal-Wallis never decides")
    fr = paired[(paired["scenario"].astype(str) == str(where.get("scenario")))
                & (paired["metric"].astype(str) == str(where.get("metric"))) & (paired["test"] == "friedman")]
    if len(fr) != 1 or not np.isfinite(float(fr["p"].iloc[0])):
        raise NotCheckable(f"no paired Friedman p for {where_text(where)}")
    return fr.index[0], float(fr["p"].iloc[0])


def _eval_significance(c, tables, margins):
    """Decided by the paired Friedman test (blocked by plant; for the pooled scenario every block is one
    plant at one set-point, so stratified by set-point); the paper's Kruskal-Wallis is shown beside it."""
    alpha = c["rule"]["alpha"]
    paper_sig, paper_txt, exact = paper_p(c["value"], alpha)
    where = c["quantity"].get("where") or {}
    _, pf = _friedman_row(tables, where)
    ours_sig = bool(pf < alpha)
    side = lambda s: "significant" if s else "not significant"  # noqa: E731
    strat = " (blocked by plant" + (", so stratified by set-point)" if where.get("scenario") == "pooled" else ")")
    note = (f"decided by the paired Friedman test{strat}: p = {pf:.3g} {'<' if ours_sig else '>='} alpha = "
            f"{alpha:g} ({side(ours_sig)}); paper {paper_txt} ({side(paper_sig)})")
    if exact is not None and ours_sig == paper_sig:
        note += f"; same side of alpha, exact p: paper {exact:g}, ours {pf:.3g}"
    try:
        sub, vals = matching_rows(tables, c["quantity"], one=True)
        p = float(vals.iloc[0])
        note += f"; the paper's Kruskal-Wallis (independent samples, not deciding): p = {p:.3g}"
        if (p < alpha) != ours_sig:
            note += " (on the other side of alpha)"
        if "p_holm" in sub.columns and np.isfinite(sub["p_holm"].iloc[0]):
            note += f", Holm over the metric family p = {float(sub['p_holm'].iloc[0]):.3g}"
    except NotCheckable:
        pass
    return f"p = {pf:.4g}", "reproduced" if ours_sig == paper_sig else "not reproduced", note, {}


def _eval_formula(c, tables, margins):
    rule = c["rule"]
    got = safe_eval(rule["expr"], c["inputs"])
    d = abs(got - rule["expect"])
    ok = d <= rule["tol"] + EPS
    ins = ", ".join(f"{k}={fmt_number(x)}" for k, x in c["inputs"].items())
    note = (f"from the paper's own numbers ({ins}): {rule['expr']} = {fmt_number(got)}; expected "
            f"{fmt_number(rule['expect'])}, |difference| {fmt_number(d)} {'<=' if ok else '>'} tolerance "
            f"{fmt_number(rule['tol'])}")
    return fmt_number(got), "consistent" if ok else "inconsistent in paper", note, {}


EVALUATORS = {"value": _eval_value, "bound": _eval_bound, "ranking": _eval_ranking,
         "significance": _eval_significance, "formula": _eval_formula,
         "not_checkable": lambda c, tables, margins: ("", "not checkable", str(c["reason"]), {})}
SETUP_VERDICTS = {"reproduced": "as configured", "partly": "differs", "not reproduced": "differs"}
