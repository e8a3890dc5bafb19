"""Claims audit: hold each number the paper states against a table the pipeline made.

``load_claims`` reads and validates ``data/claims.yaml``; ``run_audit`` compares every claim with
the reproduced tables (``name -> DataFrame``, columns as in :data:`TABLE_COLUMNS`);
``verdict_counts`` and ``audit_markdown`` summarise. Pure functions, no file paths. The paper's
numbers are only compared against, never used to compute a reproduced value. The ``consistency``
kind (statcheck-style) recomputes what the paper states from what it states, with the small safe
evaluator :func:`safe_eval`, and reads no table.
"""

from __future__ import annotations

import ast
import math
import operator
import re
from typing import Any, Mapping, Sequence

import pandas as pd
import yaml

__all__ = ["TABLE_COLUMNS", "COLUMNS", "VERDICTS", "KINDS", "safe_eval", "validate_claim",
           "load_claims", "run_audit", "verdict_counts", "audit_markdown"]

#: Tables the audit may read, with their columns (the pipeline checks its outputs against this).
TABLE_COLUMNS: dict[str, tuple[str, ...]] = {name: tuple(cols.split()) for name, cols in {
    "regulation": "controller kp1 kp2 kv1 kv2 L2_deg L2_pct_of_PDN ISE_deg2s energy_J tau1_peak_Nm "
                  "tau2_peak_Nm tau1_final_Nm tau2_final_Nm Ts1_s Ts2_s overshoot1_pct "
                  "overshoot2_pct qdot1_max_dps qdot2_max_dps tau1_initial_Nm tau2_initial_Nm",
    "montecarlo_summary": "scenario metric controller n median ci_low ci_high lilliefors_p kw_H kw_p",
    "improvement": "scenario metric best worst best_median worst_median pct test p significant",
    "kruskal_wallis": "scenario metric H df p epsilon2 n",
    "lilliefors": "scenario metric controller n stat p p_text",
    "dunn": "scenario metric a b z p_unadj p_holm cliffs_delta",
    "paired": "scenario metric test a b stat df p p_holm",
    "disturbance": "controller q2_min_deg recovery_s q1_max_abs_deg ISE_after_deg2s",
    "tracking": "controller L2_deg L2_pct_of_PD energy_J energy_pct_of_Tanh qdot1_max_dps "
                "qdot2_max_dps tau1_peak_Nm tau2_peak_Nm",
    "rbf_fit": "joint sigma_deg max_offdiag_activation condition11_holds condition_number "
               "kp_min_workspace floor_fraction heldout_rel_err_median heldout_rel_err_max "
               "n_train n_heldout",
    "tuning_rule": "joint tau_max_Nm kg_Nm initial_error_deg kp_rule kp_pd",
    "robustness": "scenario controller n_trials fraction_settled q1_band_sd_mean_deg "
                  "q2_band_sd_mean_deg",
    "stability": "controller V0 max_V_increase_rel dVdt_max passes",
}.items()}
COLUMNS = ["claim_id", "section", "quantity", "paper_value", "reproduced_value", "unit",
           "verdict", "note"]
VERDICTS = ("reproduced", "partly", "not reproduced", "inconsistent in paper", "not checkable")
KINDS = ("value", "bound", "ranking", "significance", "consistency", "not_checkable")
_TABLE_KINDS = KINDS[:4]
_FIELDS = set("id section quote kind unit value rule quantity inputs reason caveat paper_text".split())
_QFIELDS = set("table where column by reduce key threshold label".split())
_OPS = {"<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge, "==": operator.eq}
_REDUCE = ("min", "max", "all", "fraction_below")
_EPS = 1e-12


class _NotCheckable(Exception):
    """The claim cannot be compared (a table, column or row is missing)."""


# ----------------------------------------------------------------- safe arithmetic
_BIN = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
        ast.Div: operator.truediv, ast.Pow: operator.pow}
_FUNCS = {"min": min, "max": max, "abs": abs, "sqrt": math.sqrt, "sin": math.sin,
          "cos": math.cos, "radians": math.radians}


def safe_eval(expr: str, names: Mapping[str, float] | None = None) -> float:
    """Evaluate numbers, ``names``, ``pi``, ``+ - * / **``, parentheses and the functions
    ``min max abs sqrt sin cos radians``. Anything else (attributes, other calls, imports,
    comparisons, strings ...) raises ValueError; so do overflow and division by zero."""
    names = {"pi": math.pi, **(names or {})}

    def ev(n: ast.AST) -> float:
        if isinstance(n, ast.Constant) and type(n.value) in (int, float):
            return float(n.value)
        if isinstance(n, ast.Name) and n.id in names:
            return float(names[n.id])
        if isinstance(n, ast.UnaryOp) and isinstance(n.op, (ast.USub, ast.UAdd)):
            return -ev(n.operand) if isinstance(n.op, ast.USub) else ev(n.operand)
        if isinstance(n, ast.BinOp) and type(n.op) in _BIN:
            a, b = ev(n.left), ev(n.right)
            if isinstance(n.op, ast.Pow) and abs(b) > 64:
                raise ValueError(f"exponent too large in {expr!r}")
            return _BIN[type(n.op)](a, b)
        if (isinstance(n, ast.Call) and isinstance(n.func, ast.Name) and n.func.id in _FUNCS
                and n.args and not n.keywords and not any(isinstance(a, ast.Starred) for a in n.args)):
            return _FUNCS[n.func.id](*[ev(a) for a in n.args])
        what = f"name {n.id!r}" if isinstance(n, ast.Name) else type(n).__name__
        raise ValueError(f"{what} not allowed in {expr!r}")

    try:
        return float(ev(ast.parse(str(expr), mode="eval").body))  # complex -> TypeError
    except SyntaxError as e:
        raise ValueError(f"cannot parse {expr!r}: {e.msg}") from None
    except (ArithmeticError, TypeError) as e:
        raise ValueError(f"cannot evaluate {expr!r}: {e}") from None


# ----------------------------------------------------------------- validation
def _is_num(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def _paper_number(c: Mapping) -> float:
    """A value claim's paper number: a literal, or ``{expr, inputs}`` (a value the paper implies)."""
    v = c["value"]
    return safe_eval(v["expr"], v["inputs"]) if isinstance(v, Mapping) else float(v)


def _paper_p(value: Any, alpha: float) -> tuple[bool, str, float | None]:
    """(paper says significant?, display text, exact p or None) for a significance claim."""
    if _is_num(value):
        return value < alpha, f"p = {value:g}", float(value)
    m = re.fullmatch(r"\s*p\s*(<=|>=|<|>|=)\s*([0-9.eE+-]+)\s*", str(value))
    if not m:
        raise ValueError(f"cannot read significance {value!r} (use 'p < 0.05', 'p >= 0.05' or a number)")
    op, thr = m.group(1), float(m.group(2))
    if op == "=":
        return thr < alpha, f"p = {thr:g}", thr
    if (op[0] == "<" and thr > alpha) or (op[0] == ">" and thr < alpha):
        raise ValueError(f"{value!r} does not say on which side of alpha = {alpha:g} p lies")
    return op[0] == "<", f"p {op} {thr:g}", None


def validate_claim(c: Any) -> None:
    """Raise ValueError naming the claim id and the problem if ``c`` is malformed."""
    if not isinstance(c, Mapping):
        raise ValueError(f"claim is not a mapping: {c!r}")
    cid, kind, rule = c.get("id", "<missing id>"), c.get("kind"), c.get("rule") or {}

    def need(ok: Any, msg: str) -> None:
        if not ok:
            raise ValueError(f"claim {cid!r}: {msg}")

    fields = ["id", "section", "quote", "kind", "unit", "value"]
    fields += ["reason"] if kind == "not_checkable" else ["rule"]
    fields += ["quantity"] if kind in _TABLE_KINDS else ["inputs"] if kind == "consistency" else []
    need(not (miss := [f for f in fields if f not in c]), f"missing field(s) {', '.join(miss)}")
    need(not (bad := sorted(set(c) - _FIELDS)), f"unknown field(s) {', '.join(bad)}")
    need(isinstance(cid, str) and re.fullmatch(r"[A-Za-z0-9_]+", cid), "id must be a slug")
    need(kind in KINDS, f"unknown kind {kind!r} (known: {', '.join(KINDS)})")
    need(isinstance(rule, Mapping), "rule must be a mapping")
    if kind in _TABLE_KINDS:
        q = c["quantity"]
        need(isinstance(q, Mapping) and "table" in q and "column" in q,
             "quantity must be a mapping with table and column")
        need(not (bad := sorted(set(q) - _QFIELDS)), f"unknown quantity field(s) {', '.join(bad)}")
        need(q["table"] in TABLE_COLUMNS, f"unknown table {q['table']!r}")
        need(isinstance(q.get("where", {}), Mapping), "quantity.where must be a mapping")
        refs = [q["column"], *q.get("where", {}), *([q["by"]] if "by" in q else [])]
        bad = [str(r) for r in refs if r not in TABLE_COLUMNS[q["table"]]]
        need(not bad, f"table {q['table']!r} has no column(s) {', '.join(bad)}")
        need(q.get("key") in (None, "abs"), f"unknown key {q.get('key')!r} (only 'abs')")
    try:
        if kind == "value":
            tols = [k for k in ("rel_tol", "abs_tol") if k in rule]
            need(len(tols) == 1 and _is_num(rule[tols[0]]) and rule[tols[0]] >= 0,
                 "value rule needs exactly one non-negative rel_tol or abs_tol")
            f = rule.get("partly_factor", 3)
            need(_is_num(f) and f >= 1, "partly_factor must be a number >= 1")
            need(tols == ["abs_tol"] or _paper_number(c) != 0, "rel_tol against 0; use abs_tol")
        elif kind == "bound":
            need(rule.get("op") in _OPS and _is_num(rule.get("limit")),
                 f"bound rule needs op in {list(_OPS)} and a numeric limit")
            red = c["quantity"].get("reduce")
            need(red in (None, *_REDUCE), f"unknown reduce {red!r}")
            need(red != "fraction_below" or _is_num(c["quantity"].get("threshold")),
                 "reduce fraction_below needs a numeric quantity.threshold")
        elif kind == "ranking":
            v = c["value"]
            need((isinstance(v, list) and len(v) >= 2 and len(set(v)) == len(v))
                 or (isinstance(v, Mapping) and v and set(v) <= {"best", "worst"}),
                 "ranking value must be a list best->worst or a mapping {best, worst}")
            need("by" in c["quantity"] and isinstance(rule.get("lower_is_better"), bool),
                 "ranking needs quantity.by and rule.lower_is_better (bool)")
        elif kind == "significance":
            need(_is_num(rule.get("alpha")) and 0 < rule["alpha"] < 1, "alpha must be in (0, 1)")
            _paper_p(c["value"], rule["alpha"])
        elif kind == "consistency":
            need(isinstance(c["inputs"], Mapping) and all(map(_is_num, c["inputs"].values())),
                 "inputs must map names to numbers")
            need(all(k in rule for k in ("expr", "expect", "tol")) and _is_num(rule["expect"])
                 and _is_num(rule["tol"]) and rule["tol"] >= 0,
                 "consistency rule needs expr, numeric expect and tol >= 0")
            safe_eval(rule["expr"], c["inputs"])
        elif kind == "not_checkable":
            need(str(c["reason"]).strip(), "reason must not be empty")
    except (KeyError, TypeError) as e:
        need(False, f"malformed ({type(e).__name__}: {e})")
    except ValueError as e:
        need(str(e).startswith(f"claim {cid!r}"), str(e))
        raise


def load_claims(path) -> list[dict]:
    """Read a claims YAML file (a list of mappings), validate every claim, check ids are unique."""
    with open(path, encoding="utf-8") as fh:
        claims = yaml.safe_load(fh)
    if not isinstance(claims, list):
        raise ValueError(f"{path}: expected a list of claims")
    seen: set[str] = set()
    for c in claims:
        validate_claim(c)
        if c["id"] in seen:
            raise ValueError(f"claim {c['id']!r}: duplicate id")
        seen.add(c["id"])
    return [dict(c) for c in claims]


# ----------------------------------------------------------------- formatting
def _fmt(x: Any) -> str:
    """A number to 4 significant digits (no exponent between 1e-3 and 1e9)."""
    if not _is_num(x) or x == 0:
        return "0" if x == 0 and _is_num(x) else str(x)
    mag = math.floor(math.log10(abs(x)))
    return (f"{x:.4g}" if -3 <= mag < 4 else f"{round(x, 3 - mag):.0f}" if 4 <= mag < 9
            else f"{x:.3e}")


def _where_text(where: Mapping) -> str:
    return ", ".join(f"{k}={'|'.join(map(str, v)) if isinstance(v, list) else v}"
                     for k, v in where.items()) or "any"


def _quantity_text(c: Mapping) -> str:
    q = c.get("quantity")
    if not isinstance(q, Mapping):
        src = "paper's own numbers" if c["kind"] == "consistency" else "no reproduced counterpart"
        return f"{q} [{src}]" if q else src
    col = f"|{q['column']}|" if q.get("key") == "abs" else q["column"]
    parts = [f"{q['table']}.{col}" + (f" by {q['by']}" if "by" in q else "")]
    parts += [_where_text(q["where"])] if q.get("where") else []
    parts += [f"{q['reduce']} over rows"] if q.get("reduce") else []
    return f"{q.get('label', q['column'])} [{'; '.join(parts)}]"


def _sep(c: Mapping) -> str:
    return " < " if (c.get("rule") or {}).get("lower_is_better", True) else " > "


def _paper_text(c: Mapping) -> str:
    v, kind = c["value"], c["kind"]
    if "paper_text" in c:
        return str(c["paper_text"])
    if kind == "value":
        return _fmt(_paper_number(c))
    if kind == "ranking":
        return _sep(c).join(v) if isinstance(v, list) else ", ".join(f"{k} {x}" for k, x in v.items())
    return _paper_p(v, c["rule"]["alpha"])[1] if kind == "significance" else _fmt(v)


# ----------------------------------------------------------------- table look-up
def _matches(s: pd.Series, val: Any) -> pd.Series:
    out = pd.Series(False, index=s.index)
    for v in (val if isinstance(val, list) else [val]):
        num = _is_num(v) and pd.api.types.is_numeric_dtype(s)
        out |= (s == v) if num else (s.astype(str).str.strip() == str(v))
    return out


def _rows(tables: Mapping[str, pd.DataFrame], q: Mapping, one: bool = False):
    """Rows matching ``q['where']`` and the numeric values of ``q['column']`` (abs if key=abs);
    with ``one``, exactly one row must match. Anything missing raises _NotCheckable."""
    name, where = q["table"], q.get("where") or {}
    if (df := tables.get(name)) is None:
        raise _NotCheckable(f"table {name!r} not available")
    need = [q["column"], *where, *([q["by"]] if "by" in q else [])]
    if miss := [col for col in need if col not in df.columns]:
        raise _NotCheckable(f"column(s) {', '.join(miss)} missing from table {name!r}")
    mask = pd.Series(True, index=df.index)
    for col, val in where.items():
        mask &= _matches(df[col], val)
    if (sub := df[mask]).empty:
        raise _NotCheckable(f"no row of table {name!r} where {_where_text(where)}")
    if one and len(sub) != 1:
        raise _NotCheckable(f"{len(sub)} rows of table {name!r} match {_where_text(where)}; "
                            "expected exactly one")
    s = sub[q["column"]]
    vals = pd.to_numeric(s.astype(float) if s.dtype == bool else s, errors="coerce").astype(float)
    if vals.isna().any():
        raise _NotCheckable(f"{int(vals.isna().sum())} missing/non-numeric value(s) in "
                            f"{name}.{q['column']} where {_where_text(where)}")
    return sub, (vals.abs() if q.get("key") == "abs" else vals)


# ----------------------------------------------------------------- evaluators: (ours, verdict, note)
def _eval_value(c, tables):
    paper, ours = _paper_number(c), float(_rows(tables, c["quantity"], one=True)[1].iloc[0])
    rule, factor = c["rule"], c["rule"].get("partly_factor", 3)
    if "rel_tol" in rule:
        tol, d, what = rule["rel_tol"], abs(ours - paper) / abs(paper), "relative difference"
        shown = lambda x: f"{100 * x:.3g} %" if x >= 1e-7 else "0 %"  # noqa: E731
    else:
        tol, d, what, shown = rule["abs_tol"], abs(ours - paper), "absolute difference", _fmt
    if d <= tol + _EPS:
        verdict, note = "reproduced", f"{what} {shown(d)} <= tolerance {shown(tol)}"
    elif d <= factor * tol + _EPS:
        verdict, note = "partly", f"{what} {shown(d)} > tolerance {shown(tol)} but within {factor:g}x"
    else:
        verdict, note = "not reproduced", f"{what} {shown(d)} > {factor:g}x tolerance {shown(tol)}"
    if isinstance(c["value"], Mapping):
        ins = ", ".join(f"{k}={_fmt(x)}" for k, x in c["value"]["inputs"].items())
        note = f"paper value implied by {c['value']['expr']} with {ins}; {note}"
    return _fmt(ours), verdict, note


def _eval_bound(c, tables):
    q, rule, red = c["quantity"], c["rule"], c["quantity"].get("reduce")
    vals = _rows(tables, q, one=red is None)[1]
    n = len(vals)
    if red in ("all", "fraction_below"):
        hit = (vals != 0) if red == "all" else (vals < q["threshold"])
        k = int(hit.sum())
        ours = float(k == n) if red == "all" else k / n
        shown = f"{k} of {n} " + ("true" if red == "all" else f"below {_fmt(q['threshold'])}")
        how = "all rows true" if red == "all" else f"fraction below {_fmt(q['threshold'])}"
    else:
        ours = float(getattr(vals, red)() if red else vals.iloc[0])
        shown, how = _fmt(ours), f"{red} over {n} row(s)" if red else "value"
    holds = _OPS[rule["op"]](ours, rule["limit"])
    note = f"{how} = {_fmt(ours)}; {_fmt(ours)} {rule['op']} {_fmt(rule['limit'])} " + \
           ("holds" if holds else "does not hold")
    return shown, "reproduced" if holds else "not reproduced", note


def _eval_ranking(c, tables):
    q, expected, lower = c["quantity"], c["value"], c["rule"]["lower_is_better"]
    sub, vals = _rows(tables, q)
    by = sub[q["by"]].astype(str)
    if by.duplicated().any():
        raise _NotCheckable(f"several rows per {q['by']} in table {q['table']!r} "
                            f"where {_where_text(q.get('where') or {})}")
    order = vals.sort_values(ascending=lower, kind="stable")
    names = [by[i] for i in order.index]
    wanted = expected if isinstance(expected, list) else list(expected.values())
    if miss := [x for x in wanted if x not in names]:
        raise _NotCheckable(f"{', '.join(miss)} not in table {q['table']!r} column {q['by']}")
    note = f"{q['column']} ({'lower' if lower else 'higher'} is better): " + \
           ", ".join(f"{by[i]} {_fmt(float(order[i]))}" for i in order.index)
    note += " (ties present)" if order.duplicated().any() else ""
    if isinstance(expected, list):
        ours = [x for x in names if x in expected]
        verdict = ("reproduced" if ours == list(expected) else
                   "partly" if ours[0] == expected[0] else "not reproduced")
    else:
        hits = [k for k in expected if {"best": names[0], "worst": names[-1]}[k] == expected[k]]
        verdict = "reproduced" if len(hits) == len(expected) else "partly" if hits else "not reproduced"
    return _sep(c).join(names), verdict, note


def _eval_significance(c, tables):
    alpha = c["rule"]["alpha"]
    paper_sig, paper_txt, exact = _paper_p(c["value"], alpha)
    p = float(_rows(tables, c["quantity"], one=True)[1].iloc[0])
    ours_sig = bool(p < alpha)
    side = lambda s: "significant" if s else "not significant"  # noqa: E731
    note = (f"ours p = {p:.3g} {'<' if ours_sig else '>='} alpha = {alpha:g} ({side(ours_sig)}); "
            f"paper {paper_txt} ({side(paper_sig)})")
    if exact is not None and ours_sig == paper_sig:
        note += f"; same side of alpha, exact p: paper {exact:g}, ours {p:.3g}"
    return f"p = {p:.4g}", "reproduced" if ours_sig == paper_sig else "not reproduced", note


def _eval_consistency(c, tables):
    rule = c["rule"]
    got = safe_eval(rule["expr"], c["inputs"])
    d = abs(got - rule["expect"])
    ok = d <= rule["tol"] + _EPS
    ins = ", ".join(f"{k}={_fmt(x)}" for k, x in c["inputs"].items())
    note = (f"from the paper's own numbers ({ins}): {rule['expr']} = {_fmt(got)}; expected "
            f"{_fmt(rule['expect'])}, |difference| {_fmt(d)} {'<=' if ok else '>'} tolerance "
            f"{_fmt(rule['tol'])}: {'consistent' if ok else 'inconsistent'}")
    return _fmt(got), "reproduced" if ok else "inconsistent in paper", note


_EVAL = {"value": _eval_value, "bound": _eval_bound, "ranking": _eval_ranking,
         "significance": _eval_significance, "consistency": _eval_consistency,
         "not_checkable": lambda c, tables: ("", "not checkable", str(c["reason"]))}


# ----------------------------------------------------------------- audit
def run_audit(claims: Sequence[Mapping], tables: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """One row per claim (file order) with the contract columns :data:`COLUMNS`. A missing
    table, column or row makes that claim ``not checkable``; it never stops the audit."""
    rows = []
    for c in claims:
        validate_claim(c)
        try:
            ours, verdict, note = _EVAL[c["kind"]](c, tables)
        except _NotCheckable as e:
            ours, verdict, note = "", "not checkable", str(e)
        note += f"; caveat: {c['caveat']}" if c.get("caveat") else ""
        rows.append(dict(zip(COLUMNS, [c["id"], str(c["section"]), _quantity_text(c),
                                       _paper_text(c), ours, str(c["unit"]), verdict, note])))
    return pd.DataFrame(rows, columns=COLUMNS)


def verdict_counts(df: pd.DataFrame) -> dict[str, int]:
    """Number of claims per verdict (every verdict listed, zeros included)."""
    return {v: int((df["verdict"] == v).sum()) for v in VERDICTS}


def audit_markdown(df: pd.DataFrame) -> str:
    """A Markdown report: a counts line, then the audit table (``|`` in cells escaped)."""
    head = f"**{len(df)} claims**: " + ", ".join(f"{n} {v}" for v, n in verdict_counts(df).items())
    cell = lambda x: str(x).replace("|", "\\|").replace("\n", " ")  # noqa: E731
    lines = [head, "", "| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(cell(r[col]) for col in COLUMNS) + " |" for _, r in df.iterrows()]
    return "\n".join(lines) + "\n"
