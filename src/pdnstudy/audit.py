"""Claims audit: hold each number the paper states against a table the pipeline made.

``load_claims`` reads and validates ``data/claims.yaml``; ``run_audit`` compares every claim with
the reproduced tables (a mapping ``name -> DataFrame``, columns as in :data:`TABLE_COLUMNS`);
``verdict_counts`` and ``audit_markdown`` summarise. Pure functions, no file paths.

The paper's numbers are only ever *compared against*; they never enter a reproduced value.
The ``consistency`` kind (statcheck-style) recomputes what the paper states from what the paper
states, with a small safe arithmetic evaluator (:func:`safe_eval`), and uses no table at all.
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
TABLE_COLUMNS: dict[str, tuple[str, ...]] = {
    "regulation": ("controller", "kp1", "kp2", "kv1", "kv2", "L2_deg", "L2_pct_of_PDN", "ISE_deg2s",
                   "energy_J", "tau1_peak_Nm", "tau2_peak_Nm", "tau1_final_Nm", "tau2_final_Nm",
                   "Ts1_s", "Ts2_s", "overshoot1_pct", "overshoot2_pct", "qdot1_max_dps",
                   "qdot2_max_dps", "tau1_initial_Nm", "tau2_initial_Nm"),
    "montecarlo_summary": ("scenario", "metric", "controller", "n", "median", "ci_low", "ci_high",
                           "lilliefors_p", "kw_H", "kw_p"),
    "improvement": ("scenario", "metric", "best", "worst", "best_median", "worst_median", "pct",
                    "test", "p", "significant"),
    "kruskal_wallis": ("scenario", "metric", "H", "df", "p", "epsilon2", "n"),
    "lilliefors": ("scenario", "metric", "controller", "n", "stat", "p", "p_text"),
    "dunn": ("scenario", "metric", "a", "b", "z", "p_unadj", "p_holm", "cliffs_delta"),
    "paired": ("scenario", "metric", "test", "a", "b", "stat", "df", "p", "p_holm"),
    "disturbance": ("controller", "q2_min_deg", "recovery_s", "q1_max_abs_deg", "ISE_after_deg2s"),
    "tracking": ("controller", "L2_deg", "L2_pct_of_PD", "energy_J", "energy_pct_of_Tanh"),
    "rbf_fit": ("joint", "sigma_deg", "max_offdiag_activation", "condition11_holds",
                "condition_number", "kp_min_workspace", "floor_fraction", "heldout_rel_err_median",
                "heldout_rel_err_max", "n_train", "n_heldout"),
    "tuning_rule": ("joint", "tau_max_Nm", "kg_Nm", "initial_error_deg", "kp_rule", "kp_pd"),
    "robustness": ("scenario", "controller", "n_trials", "fraction_settled",
                   "q1_band_sd_mean_deg", "q2_band_sd_mean_deg"),
    "stability": ("controller", "V0", "max_V_increase_rel", "dVdt_max", "passes"),
}
COLUMNS = ["claim_id", "section", "quantity", "paper_value", "reproduced_value", "unit", "verdict",
           "note"]
VERDICTS = ("reproduced", "partly", "not reproduced", "inconsistent in paper", "not checkable")
KINDS = ("value", "bound", "ranking", "significance", "consistency", "not_checkable")
_TABLE_KINDS = ("value", "bound", "ranking", "significance")
_FIELDS = {"id", "section", "quote", "kind", "unit", "value", "rule", "quantity", "inputs",
           "reason", "caveat", "paper_text"}
_QFIELDS = {"table", "where", "column", "by", "reduce", "key", "threshold", "label"}
_OPS = {"<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge,
        "==": operator.eq}
_REDUCE = ("min", "max", "all", "fraction_below")
_EPS = 1e-12


class _NotCheckable(Exception):
    """The claim cannot be compared (a table, column or row is missing)."""


# ----------------------------------------------------------------- safe arithmetic
_BIN = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
        ast.Div: operator.truediv, ast.Pow: operator.pow}
_FUNCS = {"min": min, "max": max, "abs": abs, "sqrt": math.sqrt, "sin": math.sin,
          "cos": math.cos, "radians": math.radians}
_CONSTS = {"pi": math.pi}


def safe_eval(expr: str, names: Mapping[str, float] | None = None) -> float:
    """Evaluate a small arithmetic expression: numbers, ``names``, ``pi``, ``+ - * / **``,
    parentheses and ``min max abs sqrt sin cos radians``. Anything else raises ValueError."""
    names = dict(names or {})

    def ev(node: ast.AST) -> float:
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant) and type(node.value) in (int, float):
            return float(node.value)
        if isinstance(node, ast.Name):
            if node.id in names:
                return float(names[node.id])
            if node.id in _CONSTS:
                return _CONSTS[node.id]
            raise ValueError(f"unknown name {node.id!r} in {expr!r}")
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            v = ev(node.operand)
            return -v if isinstance(node.op, ast.USub) else v
        if isinstance(node, ast.BinOp) and type(node.op) in _BIN:
            a, b = ev(node.left), ev(node.right)
            if isinstance(node.op, ast.Pow) and abs(b) > 64:
                raise ValueError(f"exponent too large in {expr!r}")
            return _BIN[type(node.op)](a, b)
        if isinstance(node, ast.Call):
            fname = node.func.id if isinstance(node.func, ast.Name) else None
            if fname not in _FUNCS or node.keywords or any(
                    isinstance(a, ast.Starred) for a in node.args) or not node.args:
                raise ValueError(f"call not allowed in {expr!r}: {ast.unparse(node)[:40]}")
            return float(_FUNCS[fname](*[ev(a) for a in node.args]))
        raise ValueError(f"{type(node).__name__} not allowed in {expr!r}")

    try:
        out = ev(ast.parse(str(expr), mode="eval"))
        return float(out)  # a complex result (negative ** fractional) raises TypeError here
    except SyntaxError as e:
        raise ValueError(f"cannot parse {expr!r}: {e.msg}") from None
    except (ArithmeticError, TypeError) as e:
        raise ValueError(f"cannot evaluate {expr!r}: {e}") from None


# ----------------------------------------------------------------- validation
def _is_num(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def _paper_number(c: Mapping) -> float:
    """The paper's number for a value claim: a literal, or ``{expr, inputs}`` (implied value)."""
    v = c["value"]
    if isinstance(v, Mapping):
        return safe_eval(v["expr"], v["inputs"])
    return float(v)


_P_RE = re.compile(r"^\s*p\s*(<=|>=|<|>|=)\s*([0-9.eE+-]+)\s*$")


def _paper_p(value: Any, alpha: float) -> tuple[bool, str, float | None]:
    """(paper says significant?, display text, exact p or None) for a significance claim."""
    if _is_num(value):
        return value < alpha, f"p = {value:g}", float(value)
    m = _P_RE.match(str(value).replace("≥", ">=").replace("≤", "<="))
    if not m:
        raise ValueError(f"cannot read significance {value!r} (use 'p < 0.05', 'p >= 0.05' or a number)")
    op, thr = m.group(1), float(m.group(2))
    if op == "=":
        return thr < alpha, f"p = {thr:g}", thr
    if (op in ("<", "<=") and thr > alpha) or (op in (">", ">=") and thr < alpha):
        raise ValueError(f"{value!r} does not say on which side of alpha = {alpha:g} p lies")
    return op in ("<", "<="), f"p {op} {thr:g}", None


def validate_claim(c: Any) -> None:
    """Raise ValueError naming the claim id and the problem if ``c`` is malformed."""
    if not isinstance(c, Mapping):
        raise ValueError(f"claim is not a mapping: {c!r}")
    cid = c.get("id", "<missing id>")

    def fail(msg: str):
        raise ValueError(f"claim {cid!r}: {msg}")

    kind = c.get("kind")
    need = ["id", "section", "quote", "kind", "unit", "value"]
    need += ["reason"] if kind == "not_checkable" else ["rule"]
    need += ["quantity"] if kind in _TABLE_KINDS else []
    need += ["inputs"] if kind == "consistency" else []
    if missing := [f for f in need if f not in c]:
        fail(f"missing field(s) {', '.join(missing)}")
    if unknown := sorted(set(c) - _FIELDS):
        fail(f"unknown field(s) {', '.join(unknown)}")
    if not isinstance(cid, str) or not re.fullmatch(r"[a-z0-9_]+", cid):
        fail("id must be a lower-case slug")
    if kind not in KINDS:
        fail(f"unknown kind {kind!r} (known: {', '.join(KINDS)})")
    rule = c.get("rule") or {}
    if kind != "not_checkable" and not isinstance(rule, Mapping):
        fail("rule must be a mapping")
    if kind in _TABLE_KINDS:
        q = c["quantity"]
        if not isinstance(q, Mapping) or "table" not in q or "column" not in q:
            fail("quantity must be a mapping with table and column")
        if bad := sorted(set(q) - _QFIELDS):
            fail(f"unknown quantity field(s) {', '.join(bad)}")
        if q["table"] not in TABLE_COLUMNS:
            fail(f"unknown table {q['table']!r}")
        if not isinstance(q.get("where", {}), Mapping):
            fail("quantity.where must be a mapping")
        refs = [q["column"], *q.get("where", {}), *([q["by"]] if "by" in q else [])]
        if bad := [r for r in refs if r not in TABLE_COLUMNS[q["table"]]]:
            fail(f"table {q['table']!r} has no column(s) {', '.join(map(str, bad))}")
        if q.get("key") not in (None, "abs"):
            fail(f"unknown key {q['key']!r} (only 'abs')")
    try:
        if kind == "value":
            tols = [k for k in ("rel_tol", "abs_tol") if k in rule]
            if len(tols) != 1 or not _is_num(rule[tols[0]]) or rule[tols[0]] < 0:
                fail("value rule needs exactly one non-negative rel_tol or abs_tol")
            if not _is_num(rule.get("partly_factor", 3)) or rule.get("partly_factor", 3) < 1:
                fail("partly_factor must be a number >= 1")
            if tols == ["rel_tol"] and _paper_number(c) == 0:
                fail("rel_tol against a paper value of 0; use abs_tol")
        elif kind == "bound":
            if rule.get("op") not in _OPS or not _is_num(rule.get("limit")):
                fail(f"bound rule needs op in {list(_OPS)} and a numeric limit")
            red = c["quantity"].get("reduce")
            if red not in (None, *_REDUCE):
                fail(f"unknown reduce {red!r}")
            if red == "fraction_below" and not _is_num(c["quantity"].get("threshold")):
                fail("reduce fraction_below needs a numeric quantity.threshold")
        elif kind == "ranking":
            v = c["value"]
            ok_list = isinstance(v, list) and len(v) >= 2 and len(set(v)) == len(v)
            ok_map = isinstance(v, Mapping) and v and set(v) <= {"best", "worst"}
            if not (ok_list or ok_map):
                fail("ranking value must be a list best->worst or a mapping {best, worst}")
            if "by" not in c["quantity"] or not isinstance(rule.get("lower_is_better"), bool):
                fail("ranking needs quantity.by and rule.lower_is_better (bool)")
        elif kind == "significance":
            if not _is_num(rule.get("alpha")) or not 0 < rule["alpha"] < 1:
                fail("significance rule needs alpha in (0, 1)")
            _paper_p(c["value"], rule["alpha"])
        elif kind == "consistency":
            if not isinstance(c["inputs"], Mapping) or not all(_is_num(x) for x in c["inputs"].values()):
                fail("inputs must map names to numbers")
            if not all(k in rule for k in ("expr", "expect", "tol")) or not _is_num(rule["expect"]) \
                    or not _is_num(rule["tol"]) or rule["tol"] < 0:
                fail("consistency rule needs expr, numeric expect and tol >= 0")
            safe_eval(rule["expr"], c["inputs"])
        elif kind == "not_checkable" and not str(c["reason"]).strip():
            fail("reason must not be empty")
    except (ValueError, KeyError, TypeError) as e:
        if str(e).startswith(f"claim {cid!r}"):
            raise
        fail(str(e))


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
    """A number to 4 significant digits, without exponent between 1e-3 and 1e9."""
    if isinstance(x, bool) or not _is_num(x):
        return str(x)
    if x == 0:
        return "0"
    mag = math.floor(math.log10(abs(x)))
    if -3 <= mag < 4:
        return f"{x:.4g}"
    if 4 <= mag < 9:
        return f"{round(x, 3 - mag):.0f}"
    return f"{x:.3e}"


def _where_text(where: Mapping) -> str:
    return ", ".join(f"{k}={'|'.join(map(str, v)) if isinstance(v, list) else v}"
                     for k, v in where.items())


def _quantity_text(c: Mapping) -> str:
    q = c.get("quantity")
    if not isinstance(q, Mapping):
        expr = (c.get("rule") or {}).get("expr")
        return f"{q or 'paper arithmetic'}" + (f": {expr}" if expr else "")
    col = f"|{q['column']}|" if q.get("key") == "abs" else q["column"]
    parts = [f"{q['table']}.{col}" + (f" by {q['by']}" if "by" in q else "")]
    parts += [_where_text(q["where"])] if q.get("where") else []
    parts += [f"{q['reduce']} over rows"] if q.get("reduce") else []
    return f"{q.get('label', q['column'])} [{'; '.join(parts)}]"


def _sep(c: Mapping) -> str:
    return " < " if (c.get("rule") or {}).get("lower_is_better", True) else " > "


def _paper_text(c: Mapping) -> str:
    if "paper_text" in c:
        return str(c["paper_text"])
    v, kind = c["value"], c["kind"]
    if kind == "value":
        return _fmt(_paper_number(c))
    if kind == "ranking":
        return _sep(c).join(v) if isinstance(v, list) else ", ".join(f"{k} {x}" for k, x in v.items())
    if kind == "significance":
        return _paper_p(v, c["rule"]["alpha"])[1]
    return _fmt(v)


# ----------------------------------------------------------------- table look-up
def _matches(s: pd.Series, val: Any) -> pd.Series:
    out = pd.Series(False, index=s.index)
    for v in (val if isinstance(val, list) else [val]):
        if _is_num(v) and pd.api.types.is_numeric_dtype(s):
            out |= s == v
        else:
            out |= s.astype(str).str.strip() == str(v)
    return out


def _rows(tables: Mapping[str, pd.DataFrame], q: Mapping) -> tuple[pd.DataFrame, pd.Series]:
    """Rows matching ``q['where']`` and the numeric values of ``q['column']`` (abs if key=abs)."""
    name, where = q["table"], q.get("where") or {}
    df = tables.get(name)
    if df is None:
        raise _NotCheckable(f"table {name!r} not available")
    need = [q["column"], *where, *([q["by"]] if "by" in q else [])]
    if miss := [col for col in need if col not in df.columns]:
        raise _NotCheckable(f"column(s) {', '.join(miss)} missing from table {name!r}")
    mask = pd.Series(True, index=df.index)
    for col, val in where.items():
        mask &= _matches(df[col], val)
    sub = df[mask]
    if sub.empty:
        raise _NotCheckable(f"no row of table {name!r} where {_where_text(where) or 'any'}")
    s = sub[q["column"]]
    vals = pd.to_numeric(s.astype(float) if s.dtype == bool else s, errors="coerce").astype(float)
    if vals.isna().any():
        raise _NotCheckable(f"{int(vals.isna().sum())} missing/non-numeric value(s) in "
                            f"{name}.{q['column']} where {_where_text(where) or 'any'}")
    return sub, (vals.abs() if q.get("key") == "abs" else vals)


def _single(vals: pd.Series, q: Mapping) -> float:
    if len(vals) != 1:
        raise _NotCheckable(f"{len(vals)} rows of table {q['table']!r} match "
                            f"{_where_text(q.get('where') or {}) or 'any'}; expected exactly one")
    return float(vals.iloc[0])


# ----------------------------------------------------------------- evaluators
def _eval_value(c, tables):
    paper = _paper_number(c)
    ours = _single(_rows(tables, c["quantity"])[1], c["quantity"])
    rule, factor = c["rule"], c["rule"].get("partly_factor", 3)
    if "rel_tol" in rule:
        tol, d = rule["rel_tol"], abs(ours - paper) / abs(paper)
        what, shown = "relative difference", lambda x: f"{100 * x:.3g} %"
    else:
        tol, d = rule["abs_tol"], abs(ours - paper)
        what, shown = "absolute difference", _fmt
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
    q, rule = c["quantity"], c["rule"]
    vals = _rows(tables, q)[1]
    red, n = q.get("reduce"), len(vals)
    if red is None:
        ours = _single(vals, q)
        shown, how = _fmt(ours), "value"
    elif red == "all":
        k = int((vals != 0).sum())
        ours, shown, how = float(k == n), f"{k} of {n} true", "all rows true"
    elif red == "fraction_below":
        k = int((vals < q["threshold"]).sum())
        ours, shown = k / n, f"{k} of {n} below {_fmt(q['threshold'])}"
        how = f"fraction below {_fmt(q['threshold'])}"
    else:
        ours = float(getattr(vals, red)())
        shown, how = _fmt(ours), f"{red} over {n} row(s)"
    holds = _OPS[rule["op"]](ours, rule["limit"])
    note = f"{how} = {_fmt(ours)}; {_fmt(ours)} {rule['op']} {_fmt(rule['limit'])} " + \
           ("holds" if holds else "does not hold")
    return shown, "reproduced" if holds else "not reproduced", note


def _eval_ranking(c, tables):
    q, expected = c["quantity"], c["value"]
    sub, vals = _rows(tables, q)
    by = sub[q["by"]].astype(str)
    if by.duplicated().any():
        raise _NotCheckable(f"several rows per {q['by']} in table {q['table']!r} "
                            f"where {_where_text(q.get('where') or {}) or 'any'}")
    lower = c["rule"]["lower_is_better"]
    order = vals.sort_values(ascending=lower, kind="stable")
    names = [by[i] for i in order.index]
    wanted = expected if isinstance(expected, list) else list(expected.values())
    if miss := [x for x in wanted if x not in names]:
        raise _NotCheckable(f"{', '.join(miss)} not in table {q['table']!r} column {q['by']}")
    listing = ", ".join(f"{by[i]} {_fmt(float(order[i]))}" for i in order.index)
    note = f"{q['column']} ({'lower' if lower else 'higher'} is better): {listing}"
    if order.duplicated().any():
        note += " (ties present)"
    if isinstance(expected, list):
        ours = [x for x in names if x in expected]
        verdict = ("reproduced" if ours == list(expected) else
                   "partly" if ours[0] == expected[0] else "not reproduced")
    else:
        got = {"best": names[0], "worst": names[-1]}
        hits = [k for k in expected if got[k] == expected[k]]
        verdict = ("reproduced" if len(hits) == len(expected) else "partly" if hits
                   else "not reproduced")
    return _sep(c).join(names), verdict, note


def _eval_significance(c, tables):
    alpha = c["rule"]["alpha"]
    paper_sig, paper_txt, exact = _paper_p(c["value"], alpha)
    p = _single(_rows(tables, c["quantity"])[1], c["quantity"])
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


def _eval_not_checkable(c, tables):
    return "", "not checkable", str(c["reason"])


_EVAL = {"value": _eval_value, "bound": _eval_bound, "ranking": _eval_ranking,
         "significance": _eval_significance, "consistency": _eval_consistency,
         "not_checkable": _eval_not_checkable}


# ----------------------------------------------------------------- audit
def run_audit(claims: Sequence[Mapping], tables: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """One row per claim (file order) with the contract columns :data:`COLUMNS`."""
    rows = []
    for c in claims:
        validate_claim(c)
        try:
            ours, verdict, note = _EVAL[c["kind"]](c, tables)
        except _NotCheckable as e:
            ours, verdict, note = "", "not checkable", str(e)
        if c.get("caveat"):
            note += f"; caveat: {c['caveat']}"
        rows.append({"claim_id": c["id"], "section": str(c["section"]),
                     "quantity": _quantity_text(c), "paper_value": _paper_text(c),
                     "reproduced_value": ours, "unit": str(c["unit"]), "verdict": verdict,
                     "note": note})
    return pd.DataFrame(rows, columns=COLUMNS)


def verdict_counts(df: pd.DataFrame) -> dict[str, int]:
    """Number of claims per verdict (every verdict listed, zeros included)."""
    return {v: int((df["verdict"] == v).sum()) for v in VERDICTS}


def audit_markdown(df: pd.DataFrame) -> str:
    """A Markdown report: a counts line, then the audit table."""
    counts = verdict_counts(df)
    head = f"**{len(df)} claims**: " + ", ".join(f"{n} {v}" for v, n in counts.items())
    cell = lambda x: str(x).replace("|", "\\|").replace("\n", " ")  # noqa: E731
    lines = [head, "", "| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(cell(r[col]) for col in COLUMNS) + " |" for _, r in df.iterrows()]
    return "\n".join(lines) + "\n"
