"""Claims audit: hold each number the paper states against a table the pipeline made.

``load_claims`` reads and validates ``data/claims.yaml``; ``run_audit`` compares every claim with
the reproduced tables (``name -> DataFrame``, columns as in :data:`TABLE_COLUMNS`);
``verdict_counts`` and ``audit_markdown`` summarise; ``probe_tables`` moves the cells a result
claim reads across its decision boundaries (the test that every result claim can fail). Pure
functions, no file paths. The paper's numbers are only compared against, never used to compute a
reproduced value. The verdict rules themselves live in :mod:`pdnstudy.verdicts` and
docs/verdict_rules.md.

Every claim has a ``kind`` (what is being checked) and a ``check`` (how):

* kind ``result``: decided by what the pipeline simulated (``reproduced`` / ``partly`` /
  ``not reproduced``); ``consistency``: the paper's numbers against each other or physics
  (``consistent`` / ``inconsistent in paper``); ``setup``: a value the study is configured with
  (``as configured`` / ``differs``). Any kind may be ``not checkable``.
* check ``value``, ``bound``, ``ranking``, ``significance`` (read a table), ``formula`` (the
  paper's own numbers through the small safe evaluator :func:`safe_eval`), ``not_checkable``.

A result claim belongs to a ``family`` (one quantity or statement of the paper) with a ``role``;
:func:`family_table` derives one verdict per family (:func:`verdicts.family_verdict`), the headline
(:func:`counts_line`) counts families first, and :func:`why_markdown` groups the families not
reproduced by ``cause``. Rankings are decided by paired differences against equivalence margins,
significance by the paired Friedman test (docs/verdict_rules.md).
"""

from __future__ import annotations

import ast
import math
import operator
import re
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd
from scipy.stats import norm

from . import verdicts as V
from .config import load_yaml

__all__ = ["TABLE_COLUMNS", "CONTRACT_COLUMNS", "COLUMNS", "VERDICTS", "KINDS", "CHECKS", "safe_eval",
           "validate_claim", "load_claims", "run_audit", "verdict_counts", "counts_line", "FAMILY_COLUMNS",
           "family_table", "family_counts", "why_markdown",
           "audit_markdown", "probe_tables"]

#: Tables the audit may read, with their columns (the pipeline checks its outputs against this).
TABLE_COLUMNS: dict[str, tuple[str, ...]] = {name: tuple(cols.split()) for name, cols in {
    "regulation": "controller kp1 kp2 kv1 kv2 L2_deg L2_pct_of_PDN ISE_deg2s energy_J tau1_peak_Nm "
                  "tau2_peak_Nm tau1_final_Nm tau2_final_Nm Ts1_s Ts2_s overshoot1_pct "
                  "overshoot2_pct qdot1_max_dps qdot2_max_dps tau1_initial_Nm tau2_initial_Nm "
                  "tau1_settle_s sample_period_s",
    "montecarlo_summary": "scenario metric controller n median ci_low ci_high lilliefors_p kw_H kw_p "
                          "n_censored",
    "improvement": "scenario metric best worst best_median worst_median pct test p significant",
    "kruskal_wallis": "scenario metric H df p epsilon2 n p_holm",
    "lilliefors": "scenario metric controller n stat p p_text",
    "dunn": "scenario metric a b z p_unadj p_holm cliffs_delta",
    "paired": "scenario metric test a b stat df p p_holm n median_diff diff_ci_low diff_ci_high "
              "zero_fraction direction",
    "pairwise": "scenario metric a b median_a median_b pct pct_ci_low pct_ci_high median_diff "
                "diff_ci_low diff_ci_high test p p_holm direction dunn_p_holm n n_censored_a n_censored_b",
    "disturbance": "controller q2_min_deg recovery_s q1_max_abs_deg ISE_after_deg2s",
    "tracking": "controller L2_deg L2_pct_of_PD energy_J energy_pct_of_Tanh qdot1_max_dps "
                "qdot2_max_dps tau1_peak_Nm tau2_peak_Nm",
    "rbf_fit": "joint sigma_deg max_offdiag_activation condition11_holds condition_number "
               "kp_min_workspace floor_fraction heldout_rel_err_median heldout_rel_err_max "
               "n_train n_heldout",
    "tuning_rule": "joint tau_max_Nm kg_Nm initial_error_deg kp_rule kp_pd",
    "robustness": "scenario controller n_trials fraction_settled q1_band_sd_mean_deg "
                  "q2_band_sd_mean_deg n_censored_Ts1 n_censored_Ts2",
    "calibration": "point_id split q_des1_deg q_des2_deg kp1 kp2 overshoot1_pct overshoot2_pct Ts1_s Ts2_s "
                   "margin_overshoot1_pct margin_overshoot2_pct margin_settling1_s margin_settling2_s "
                   "margin_tau1_Nm margin_tau2_Nm margin_qdot1_dps margin_qdot2_dps feasible",
    "stability": "controller V0 max_V_increase_rel dVdt_max passes",
}.items()}
CONTRACT_COLUMNS = ["claim_id", "section", "quantity", "paper_value", "reproduced_value", "unit",
                    "verdict", "note"]
#: After the contract columns: the claim's kind, its family (one quantity or statement of the paper),
#: the paper's own words, the cause of a family not reproduced, the family's verdict and the member's role.
FAMILY_COLUMNS = ["family", "quote", "cause", "family_verdict", "role"]
COLUMNS = CONTRACT_COLUMNS + ["kind"] + FAMILY_COLUMNS
KINDS = ("result", "consistency", "setup")
KIND_VERDICTS = {"result": ("reproduced", "partly", "not reproduced"),
                 "consistency": ("consistent", "inconsistent in paper"),
                 "setup": ("as configured", "differs")}
VERDICTS = (*KIND_VERDICTS["result"], *KIND_VERDICTS["consistency"], *KIND_VERDICTS["setup"], "not checkable")
CHECKS = ("value", "bound", "ranking", "significance", "formula", "not_checkable")
_TABLE_CHECKS = CHECKS[:4]
_FIELDS = set("id section quote kind check unit value rule quantity inputs reason caveat paper_text "
              "family role stand_in cause".split())
_QFIELDS = set("table where column by reduce key threshold label ci per".split())
_OPS = {"<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge}
_REDUCE = ("min", "max", "all", "fraction_below", "fraction_above", "each")
_FAMILIES = ("mc", "mc_bound", "deterministic")
_EVIDENCE = ("paired", "numerical", "dispersion")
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


def _num(x: Any) -> float:
    """A number, or a number printed as a string (``"1.100"`` keeps its printed precision)."""
    if isinstance(x, str):
        return float(x.replace(",", ""))
    if not _is_num(x):
        raise ValueError(f"not a number: {x!r}")
    return float(x)


def _paper_number(c: Mapping) -> float:
    """A value claim's paper number: a literal, or ``{expr, inputs}`` (a value the paper implies)."""
    v = c["value"]
    if isinstance(v, Mapping):
        return safe_eval(v["expr"], {k: _num(x) for k, x in v["inputs"].items()})
    return _num(v)


def _paper_interval(c: Mapping) -> tuple[float, float]:
    """The true values the paper's number stands for (printed precision; see verdicts)."""
    v, rule = c["value"], c.get("rule") or {}
    if "half_width" in rule:  # the paper states an interval ("about -20 to -25")
        x = _paper_number(c)
        return x - rule["half_width"], x + rule["half_width"]
    if isinstance(v, Mapping):
        return V.printed_interval(None, expr=v["expr"], inputs=v["inputs"],
                                  evaluate=lambda e, n: safe_eval(e, n))
    printed = c["paper_text"] if _numeric_text(c.get("paper_text")) else v
    return V.printed_interval(_num(v), printed=printed)


def _numeric_text(x) -> bool:
    return isinstance(x, str) and re.fullmatch(r"\s*[-+]?[0-9.,]+\s*", x) is not None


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


def _columns(q: Mapping) -> list[str]:
    col = q["column"]
    return list(col) if isinstance(col, list) else [col]


def validate_claim(c: Any) -> None:
    """Raise ValueError naming the claim id and the problem if ``c`` is malformed."""
    if not isinstance(c, Mapping):
        raise ValueError(f"claim is not a mapping: {c!r}")
    cid, kind, check, rule = c.get("id", "<missing id>"), c.get("kind"), c.get("check"), c.get("rule") or {}

    def need(ok: Any, msg: str) -> None:
        if not ok:
            raise ValueError(f"claim {cid!r}: {msg}")

    fields = ["id", "section", "quote", "kind", "check", "unit", "value"]
    fields += ["reason"] if check == "not_checkable" else ["rule"]
    fields += ["quantity"] if check in _TABLE_CHECKS else ["inputs"] if check == "formula" else []
    need(not (miss := [f for f in fields if f not in c]), f"missing field(s) {', '.join(miss)}")
    need(not (bad := sorted(set(c) - _FIELDS)), f"unknown field(s) {', '.join(bad)}")
    need(isinstance(cid, str) and re.fullmatch(r"[A-Za-z0-9_]+", cid), "id must be a slug")
    need(kind in KINDS, f"unknown kind {kind!r} (known: {', '.join(KINDS)})")
    need(check in CHECKS, f"unknown check {check!r} (known: {', '.join(CHECKS)})")
    need(kind != "consistency" or check in ("formula", "not_checkable"),
         "a consistency claim reads the paper's own numbers (check formula)")
    need(kind == "consistency" or check != "formula", "check formula is for consistency claims")
    need(isinstance(rule, Mapping), "rule must be a mapping")
    need(isinstance(c.get("family", cid), str) and re.fullmatch(r"[A-Za-z0-9_]+", str(c.get("family", cid))),
         "family must be a slug")
    need(c.get("role", "primary") in V.ROLES, f"unknown role {c.get('role')!r} (known: {', '.join(V.ROLES)})")
    need(c.get("stand_in") in (None, *V.STAND_IN), f"unknown stand_in {c.get('stand_in')!r} "
         f"(known: {', '.join(V.STAND_IN)})")
    need(c.get("cause") is None or str(c["cause"]).startswith(V.CAUSES),
         f"cause must start with one of: {', '.join(V.CAUSES)}")
    need(kind == "result" or not any(k in c for k in ("family", "role", "stand_in", "cause")),
         "family, role, stand_in and cause are for result claims")
    if check in _TABLE_CHECKS:
        q = c["quantity"]
        need(isinstance(q, Mapping) and "table" in q and "column" in q,
             "quantity must be a mapping with table and column")
        need(not (bad := sorted(set(q) - _QFIELDS)), f"unknown quantity field(s) {', '.join(bad)}")
        need(q["table"] in TABLE_COLUMNS, f"unknown table {q['table']!r}")
        need(isinstance(q.get("where", {}), Mapping), "quantity.where must be a mapping")
        refs = [*_columns(q), *q.get("where", {}), *([q["by"]] if "by" in q else []),
                *q.get("ci", []), *([q["per"]] if "per" in q else [])]
        bad = [str(r) for r in refs if r not in TABLE_COLUMNS[q["table"]]]
        need(not bad, f"table {q['table']!r} has no column(s) {', '.join(bad)}")
        need(q.get("key") in (None, "abs"), f"unknown key {q.get('key')!r} (only 'abs')")
        need(q.get("reduce") in (None, *_REDUCE), f"unknown reduce {q.get('reduce')!r}")
    try:
        if check == "value":
            fam = rule.get("family", "deterministic")
            need(fam in _FAMILIES, f"unknown family {fam!r} (known: {', '.join(_FAMILIES)})")
            need(fam == "deterministic" or len(c["quantity"].get("ci", [])) == 2,
                 "a Monte Carlo value needs quantity.ci: [low column, high column]")
            need(fam != "mc" or (c["quantity"]["column"] == "pct" or
                                 c["quantity"].get("where", {}).get("metric") in V.MC_MARGINS),
                 "a Monte Carlo value needs a metric with a declared margin (verdicts.MC_MARGINS)")
            need(c["quantity"].get("reduce") in (None, "each", "min", "max"),
                 "a value claim reduces only with 'each', 'min' or 'max'")
            need(fam == "deterministic" or c["quantity"].get("reduce") in (None, "each"),
                 "a Monte Carlo value reduces only with 'each'")
            need(all(k in ("family", "paper_ci", "half_width", "reference") for k in rule),
                 f"unknown value rule field(s) in {sorted(rule)}")
            _paper_interval(c)
        elif check == "bound":
            need(rule.get("op") in _OPS and _is_num(rule.get("limit")),
                 f"bound rule needs op in {list(_OPS)} and a numeric limit")
            red = c["quantity"].get("reduce")
            need(red != "each", "reduce each is for value claims")
            need(red not in ("fraction_below", "fraction_above") or _is_num(c["quantity"].get("threshold")),
                 f"reduce {red} needs a numeric quantity.threshold")
        elif check == "ranking":
            v = c["value"]
            need((isinstance(v, list) and len(v) >= 2 and len(set(v)) == len(v))
                 or (isinstance(v, Mapping) and v and set(v) <= {"best", "worst"}),
                 "ranking value must be a list best->worst or a mapping {best, worst}")
            ev = rule.get("evidence")
            need(ev in _EVIDENCE, f"ranking needs rule.evidence in {list(_EVIDENCE)}")
            need(isinstance(rule.get("lower_is_better"), bool), "ranking needs rule.lower_is_better (bool)")
            need(ev == "paired" or "by" in c["quantity"], "a numerical ranking needs quantity.by")
            need(ev == "numerical" or (_is_num(rule.get("alpha")) and 0 < rule["alpha"] < 1),
                 "a paired / dispersion ranking needs alpha in (0, 1)")
            need(ev != "paired" or c["quantity"]["table"] == "pairwise", "paired evidence reads table pairwise")
        elif check == "significance":
            need(_is_num(rule.get("alpha")) and 0 < rule["alpha"] < 1, "alpha must be in (0, 1)")
            _paper_p(c["value"], rule["alpha"])
        elif check == "formula":
            need(isinstance(c["inputs"], Mapping) and all(map(_is_num, c["inputs"].values())),
                 "inputs must map names to numbers")
            need(all(k in rule for k in ("expr", "expect", "tol")) and _is_num(rule["expect"])
                 and _is_num(rule["tol"]) and rule["tol"] >= 0,
                 "formula rule needs expr, numeric expect and tol >= 0")
            safe_eval(rule["expr"], c["inputs"])
        elif check == "not_checkable":
            need(str(c["reason"]).strip(), "reason must not be empty")
    except (KeyError, TypeError) as e:
        need(False, f"malformed ({type(e).__name__}: {e})")
    except ValueError as e:
        need(str(e).startswith(f"claim {cid!r}"), str(e))
        raise


def load_claims(path) -> list[dict]:
    """Read a claims YAML file (a list of mappings), validate every claim, check ids are unique."""
    with open(path, encoding="utf-8") as fh:
        claims = load_yaml(fh)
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
    if isinstance(x, float) and math.isinf(x):
        return "inf" if x > 0 else "-inf"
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
        src = "paper's own numbers" if c["check"] == "formula" else "no reproduced counterpart"
        return f"{q} [{src}]" if q else src
    col = "min(" + ", ".join(_columns(q)) + ")" if isinstance(q["column"], list) else q["column"]
    col = f"{col}/{q['per']}" if "per" in q else col
    col = f"|{col}|" if q.get("key") == "abs" else col
    parts = [f"{q['table']}.{col}" + (f" by {q['by']}" if "by" in q else "")]
    parts += [_where_text(q["where"])] if q.get("where") else []
    parts += [f"{q['reduce']} over rows"] if q.get("reduce") else []
    return f"{q.get('label', q['column'])} [{'; '.join(parts)}]"


def _sep(c: Mapping) -> str:
    return " < " if (c.get("rule") or {}).get("lower_is_better", True) else " > "


def _paper_text(c: Mapping) -> str:
    v, check = c["value"], c["check"]
    if "paper_text" in c:
        return str(c["paper_text"])
    if check == "value":
        return _fmt(_paper_number(c))
    if check == "ranking":
        return _sep(c).join(v) if isinstance(v, list) else ", ".join(f"{k} {x}" for k, x in v.items())
    return _paper_p(v, c["rule"]["alpha"])[1] if check == "significance" else _fmt(v)


# ----------------------------------------------------------------- table look-up
def _matches(s: pd.Series, val: Any) -> pd.Series:
    out = pd.Series(False, index=s.index)
    for v in (val if isinstance(val, list) else [val]):
        num = _is_num(v) and pd.api.types.is_numeric_dtype(s)
        out |= (s == v) if num else (s.astype(str).str.strip() == str(v))
    return out


def _mask(tables: Mapping[str, pd.DataFrame], q: Mapping, extra=()) -> tuple[pd.DataFrame, pd.Series]:
    name, where = q["table"], q.get("where") or {}
    if (df := tables.get(name)) is None:
        raise _NotCheckable(f"table {name!r} not available")
    need = [*_columns(q), *where, *([q["by"]] if "by" in q else []), *q.get("ci", []),
            *([q["per"]] if "per" in q else []), *extra]
    if miss := [col for col in need if col not in df.columns]:
        raise _NotCheckable(f"column(s) {', '.join(miss)} missing from table {name!r}")
    mask = pd.Series(True, index=df.index)
    for col, val in where.items():
        mask &= _matches(df[col], val)
    if not mask.any():
        raise _NotCheckable(f"no row of table {name!r} where {_where_text(where)}")
    return df, mask


def _numeric(s: pd.Series, what: str) -> pd.Series:
    vals = pd.to_numeric(s.astype(float) if s.dtype == bool else s, errors="coerce").astype(float)
    if vals.isna().any():
        raise _NotCheckable(f"{int(vals.isna().sum())} missing/non-numeric value(s) in {what}")
    return vals


def _rows(tables: Mapping[str, pd.DataFrame], q: Mapping, one: bool = False):
    """Rows matching ``q['where']`` and the numeric values of ``q['column']`` (the row-wise minimum
    of a list of columns; divided by ``per``; abs if key=abs); with ``one``, exactly one row must
    match. Anything missing raises _NotCheckable."""
    df, mask = _mask(tables, q)
    sub = df[mask]
    if one and len(sub) != 1:
        raise _NotCheckable(f"{len(sub)} rows of table {q['table']!r} match {_where_text(q.get('where') or {})}; "
                            "expected exactly one")
    what = f"{q['table']}.{q['column']} where {_where_text(q.get('where') or {})}"
    vals = pd.concat([_numeric(sub[col], what) for col in _columns(q)], axis=1).min(axis=1)
    if "per" in q:
        vals = vals / _numeric(sub[q["per"]], what)
    return sub, (vals.abs() if q.get("key") == "abs" else vals)


def _sample_period(tables) -> float:
    reg = tables.get("regulation")
    if reg is None or "sample_period_s" not in reg.columns or reg["sample_period_s"].isna().all():
        raise _NotCheckable("the sample period (regulation.sample_period_s) is not available")
    return float(reg["sample_period_s"].iloc[0])


# ----------------------------------------------------------------- evaluators: (ours, verdict, note)
def _eval_value(c, tables):
    q, rule = c["quantity"], c["rule"]
    fam = rule.get("family", "deterministic")
    paper = _paper_interval(c)
    red = q.get("reduce")
    sub, vals = _rows(tables, q, one=red is None)
    if red in ("min", "max"):  # one value: the extreme row
        i = vals.idxmax() if red == "max" else vals.idxmin()
        sub, vals = sub.loc[[i]], vals.loc[[i]]
    results = []
    for i in vals.index:
        ours = float(vals[i])
        if fam == "deterministic":
            if not math.isfinite(ours):
                raise _NotCheckable(f"non-finite value {ours} in {q['table']}.{q['column']}")
            results.append((ours, *V.deterministic_verdict(paper, ours, reference=rule.get("reference"))))
            continue
        lo, hi = (float(sub.loc[i, col]) for col in q["ci"])
        key = "pct" if q["column"] == "pct" else q["where"]["metric"]
        margin, why = V.mc_margin(key, paper, _sample_period(tables) if V.MC_MARGINS[key][0] == "sample" else 0.0,
                                  tuple(rule["paper_ci"]) if "paper_ci" in rule else None)
        if math.isnan(lo) or math.isnan(hi):
            raise _NotCheckable(f"no CI in {q['table']}.{q['ci']} where {_where_text(q.get('where') or {})}")
        if fam == "mc":
            verdict, note = V.mc_verdict(paper, (lo, hi), margin, censored_median=math.isinf(ours))
            if "n_resamples" in sub.columns and not math.isinf(ours):
                grid = _sample_period(tables) if V.MC_MARGINS[key][0] == "sample" else 0.0
                err = V.bootstrap_error((lo, hi), int(sub.loc[i, "n_resamples"]), grid=grid)
                if math.isfinite(hi) and V.within_bootstrap_error(paper, (lo, hi), margin, err):
                    verdict = V.PARTLY
                    note += f"; {V.BOOTSTRAP_ERROR} ({_fmt(err)}: the verdict moves with the bootstrap seed)"
        elif math.isinf(ours):
            verdict, note = V.NOT, f"our {q['column']} is censored at the horizon (+inf)"
        else:
            w = 0.5 * (hi - lo)
            if not math.isfinite(w) and "median" in sub.columns and math.isfinite(float(sub.loc[i, "median"])):
                w = abs(ours - float(sub.loc[i, "median"]))  # the CI is open at the horizon: use our side
            verdict, note = V.mc_bound_verdict(paper, ours, w, margin)
            note = note.replace("our 95 % CI", f"our {q['column']} ± our CI half-width")
        note += f" (margin: {why})"
        if "n_censored" in sub.columns and "n" in sub.columns and sub.loc[i, "n_censored"] > 0:
            note += f"; {int(sub.loc[i, 'n_censored'])} of {int(sub.loc[i, 'n'])} trials censored at the horizon"
        if {"n_censored_a", "n_censored_b", "a", "b"} <= set(sub.columns) and \
                sub.loc[i, "n_censored_a"] + sub.loc[i, "n_censored_b"] > 0:
            note += (f"; censored at the horizon: {sub.loc[i, 'a']} {int(sub.loc[i, 'n_censored_a'])}, "
                     f"{sub.loc[i, 'b']} {int(sub.loc[i, 'n_censored_b'])} of {int(sub.loc[i, 'n'])} plants")
        results.append((ours, verdict, note))
    if isinstance(c["value"], Mapping):
        ins = ", ".join(f"{k}={x}" for k, x in c["value"]["inputs"].items())
        implied = f"paper value implied by {c['value']['expr']} with {ins}; "
    else:
        implied = ""
    if len(results) == 1:
        ours, verdict, note = results[0]
        return _fmt(ours), verdict, implied + note
    label = sub[q.get("by", "controller")].astype(str) if q.get("by", "controller") in sub.columns else vals.index
    shown = "; ".join(f"{label[i]} {_fmt(r[0])}" for i, r in zip(vals.index, results))
    return shown, V.worst(r[1] for r in results), implied + "; ".join(
        f"{label[i]}: {r[2]}" for i, r in zip(vals.index, results))


def _eval_bound(c, tables):
    q, rule, red = c["quantity"], c["rule"], c["quantity"].get("reduce")
    vals = _rows(tables, q, one=red is None)[1]
    n = len(vals)
    op = _OPS[rule["op"]]
    if red in ("all", "fraction_below", "fraction_above"):
        thr = q.get("threshold")
        hit = (vals != 0) if red == "all" else (vals < thr) if red == "fraction_below" else (vals > thr)
        k = int(hit.sum())
        ours = float(k == n) if red == "all" else k / n
        shown = f"{k} of {n} " + ("true" if red == "all" else
                                  f"{'below' if red == 'fraction_below' else 'above'} {_fmt(thr)}")
        holds = op(ours, rule["limit"])
        note = f"{shown}; {_fmt(ours)} {rule['op']} {_fmt(rule['limit'])} " + ("holds" if holds else "does not hold")
        return shown, "reproduced" if holds else "not reproduced", note
    ours = float(getattr(vals, red)() if red else vals.iloc[0])
    col = _columns(q)[0]
    err = V.numerical_error(col, rule["limit"], _sample_period(tables) if col.endswith("_s") else 0.0)
    verdict, note = V.limit_verdict(ours, op, rule["op"], rule["limit"], err)
    return _fmt(ours), verdict, (f"{red} over {n} row(s): " if red else "") + note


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
    from .controllers import CONTROLLERS  # the claims rank the study's controllers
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
    return (f"{a}-{b} {_fmt(d)} [{_fmt(lo)}, {_fmt(hi)}]{unit}, margin {_fmt(margin)}: {rel}")


def _paired_relations(df, mask, lower, h):
    """From the ``pairwise`` rows of one (scenario, metric): per ordered pair (a, b) the relation of
    "a better than b" (:func:`verdicts.pair_relation` on the paired bootstrap CI of the median of the
    paired differences), the oriented median difference, its CI and the margin; the marginal medians."""
    sub = df[mask]
    meds, rel = {}, {}
    for r in sub.itertuples():
        meds[r.a] = float(r.median_a)
        d, lo, hi = float(r.median_diff), float(r.diff_ci_low), float(r.diff_ci_high)
        if not lower:
            d, lo, hi = -d, -hi, -lo
        margin, why = V.ranking_margin(r.metric, float(r.median_a), float(r.median_b), h)
        rel[(r.a, r.b)] = (V.pair_relation(lo, hi, margin), d, lo, hi, margin, why,
                           float(r.p_holm), str(r.test), float(getattr(r, "dunn_p_holm", np.nan)))
    return meds, rel


def _eval_ranking(c, tables):
    q, rule = c["quantity"], c["rule"]
    lower, ev = rule["lower_is_better"], rule["evidence"]
    stated = _stated_pairs(c)
    extra_note = ""
    if ev == "paired":
        h = _sample_period(tables) if q["where"]["metric"].endswith("_s") else 0.0
        df, mask = _mask(tables, q, extra=("a", "b", "median_a", "median_b", "median_diff", "diff_ci_low",
                                           "diff_ci_high", "p_holm", "test"))
        vals, full = _paired_relations(df, mask, lower, h)
        if miss := sorted({x for p in stated for x in p} - set(vals)):
            raise _NotCheckable(f"{', '.join(miss)} not in table {q['table']!r}")
        relation = {k: v[0] for k, v in full.items()}
        # the deciding quantity: the median of the paired differences (Copeland score over the pairs)
        score = {n: sum(np.sign(full[(n, m)][1]) for m in vals if m != n) for n in vals}
        score = {n: (score[n], vals[n] if lower else -vals[n]) for n in vals}
        parts = []
        for a, b in stated:
            rel, d, lo, hi, margin, why, p, test, dunn = full[(a, b)]
            txt = _pair_note(a, b, lo, hi, d, margin, rel)
            dunn_txt = f"; the paper's Dunn p_holm {dunn:.3g}" if np.isfinite(dunn) else ""
            txt += f" ({test} p_holm {p:.3g}{dunn_txt})"
            parts.append(txt)
        why = full[stated[0]][5]
        how = (f"decided by the median of the paired differences and its paired bootstrap CI against the "
               f"equivalence margin ({why})")
        if q["where"].get("scenario") == "pooled":
            rev = []
            for sp in sorted({s for s in df["scenario"].astype(str) if re.fullmatch(r"sp\d+", s)}):
                qs = {**q, "where": {**q["where"], "scenario": sp}}
                try:
                    dfs, ms = _mask(tables, qs)
                except _NotCheckable:
                    continue
                _, f_sp = _paired_relations(dfs, ms, lower, h)
                for a, b in stated:
                    if (a, b) in f_sp and f_sp[(a, b)][0] == "reversed":
                        r_, d_, lo_, hi_, m_ = f_sp[(a, b)][:5]
                        pair = _pair_note(a, b, lo_, hi_, d_, m_, r_)
                        rev.append(f"{a}{_sep(c).strip()}{b} reversed at {sp} ({pair})")
            if rev:
                extra_note = "; the pooled order reverses at a single set-point: " + "; ".join(rev) + \
                    " (a pooled ranking that reverses at a set-point is at most partly)"
    else:
        sub, v = _rows(tables, q)
        by = sub[q["by"]].astype(str)
        if by.duplicated().any():
            raise _NotCheckable(f"several rows per {q['by']} in table {q['table']!r} "
                                f"where {_where_text(q.get('where') or {})}")
        vals = {by[i]: float(v[i]) for i in v.index}
        if miss := sorted({x for p in stated for x in p} - set(vals)):
            raise _NotCheckable(f"{', '.join(miss)} not in table {q['table']!r}")
        col = _columns(q)[0]
        h = _sample_period(tables) if col.endswith("_s") else 0.0
        if ev == "dispersion":
            n = int(sub["n_trials"].min()) if "n_trials" in sub.columns else 0
            if n < 2:
                raise _NotCheckable("dispersion ranking needs n_trials")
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
                    margin, why = V.ranking_margin(col, vals[a], vals[b], h)
                    margin = max(margin, V.numerical_error(col, max(abs(vals[a]), abs(vals[b])), h))
                    r = V.pair_relation(d, d, margin)
                full[(a, b)] = (r, d, d, d, margin, why)
        relation = {k: x[0] for k, x in full.items()}
        score = {n: vals[n] if lower else -vals[n] for n in vals}
        parts = [f"{a}-{b} {_fmt(full[(a, b)][1])}, margin {_fmt(full[(a, b)][4])}: {full[(a, b)][0]}"
                 for a, b in stated]
        if ev == "numerical":
            how += f" ({full[stated[0]][5]})"
    verdict = V.equivalence_ranking_verdict(relation[p] for p in stated)
    if extra_note and verdict == V.REPRODUCED:
        verdict = V.PARTLY
    ours = _order_text(list(vals), relation, score, lower)
    what = "marginal medians" if ev == "paired" else q["column"]
    note = (f"{how}; {what} ({'lower' if lower else 'higher'} is better): "
            + ", ".join(f"{k} {_fmt(x)}" for k, x in vals.items())
            + "; stated (difference oriented so that negative favours the statement): " + "; ".join(parts)
            + extra_note)
    return ours, verdict, note


def _friedman_row(tables, where):
    """The paired Friedman row (table ``paired``) of ``where``'s scenario and metric."""
    paired = tables.get("paired")
    if paired is None or not {"scenario", "metric", "test", "p"} <= set(paired.columns):
        raise _NotCheckable("the paired Friedman test (table 'paired') is not available: Kruskal-Wallis never decides")
    fr = paired[(paired["scenario"].astype(str) == str(where.get("scenario")))
                & (paired["metric"].astype(str) == str(where.get("metric"))) & (paired["test"] == "friedman")]
    if len(fr) != 1 or not np.isfinite(float(fr["p"].iloc[0])):
        raise _NotCheckable(f"no paired Friedman p for {_where_text(where)}")
    return fr.index[0], float(fr["p"].iloc[0])


def _eval_significance(c, tables):
    """Decided by the paired Friedman test (blocked by plant; for the pooled scenario every block is one
    plant at one set-point, so stratified by set-point); the paper's Kruskal-Wallis is shown beside it."""
    alpha = c["rule"]["alpha"]
    paper_sig, paper_txt, exact = _paper_p(c["value"], alpha)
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
        sub, vals = _rows(tables, c["quantity"], one=True)
        p = float(vals.iloc[0])
        note += f"; the paper's Kruskal-Wallis (independent samples, not deciding): p = {p:.3g}"
        if (p < alpha) != ours_sig:
            note += " (on the other side of alpha)"
        if "p_holm" in sub.columns and np.isfinite(sub["p_holm"].iloc[0]):
            note += f", Holm over the metric family p = {float(sub['p_holm'].iloc[0]):.3g}"
    except _NotCheckable:
        pass
    return f"p = {pf:.4g}", "reproduced" if ours_sig == paper_sig else "not reproduced", note


def _eval_formula(c, tables):
    rule = c["rule"]
    got = safe_eval(rule["expr"], c["inputs"])
    d = abs(got - rule["expect"])
    ok = d <= rule["tol"] + _EPS
    ins = ", ".join(f"{k}={_fmt(x)}" for k, x in c["inputs"].items())
    note = (f"from the paper's own numbers ({ins}): {rule['expr']} = {_fmt(got)}; expected "
            f"{_fmt(rule['expect'])}, |difference| {_fmt(d)} {'<=' if ok else '>'} tolerance "
            f"{_fmt(rule['tol'])}")
    return _fmt(got), "consistent" if ok else "inconsistent in paper", note


_EVAL = {"value": _eval_value, "bound": _eval_bound, "ranking": _eval_ranking,
         "significance": _eval_significance, "formula": _eval_formula,
         "not_checkable": lambda c, tables: ("", "not checkable", str(c["reason"]))}
_SETUP = {"reproduced": "as configured", "partly": "differs", "not reproduced": "differs"}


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
        ours = float(_rows(tables, q, one=True)[1].iloc[0])
    except _NotCheckable:
        return None
    med = summ[summ["metric"].astype(str) == str(where["metric"])].set_index(["scenario", "controller"])["median"]
    for sp in sorted({s for s in summ["scenario"].astype(str) if re.fullmatch(r"sp\d+", s)}):
        try:
            v = float(_rows(tables, {**q, "where": {**where, "scenario": sp}}, one=True)[1].iloc[0])
            same = all(med[("pooled", k)] == med[(sp, k)] for k in med.loc["pooled"].index)
        except (_NotCheckable, KeyError):
            continue
        if same and math.isfinite(ours) and math.isclose(v, ours, rel_tol=1e-12, abs_tol=1e-12):
            return sp
    return None


def audit_claim(c: Mapping, tables: Mapping[str, pd.DataFrame]) -> dict:
    """One audit row (:data:`COLUMNS`; ``cause`` and ``family_verdict`` are filled by :func:`run_audit`)."""
    validate_claim(c)
    try:
        ours, verdict, note = _EVAL[c["check"]](c, tables)
    except _NotCheckable as e:
        ours, verdict, note = "", "not checkable", str(e)
    if c["kind"] == "setup":
        verdict = _SETUP.get(verdict, verdict)
    role = c.get("role", "primary")
    if (sp := _pooled_duplicate(c, tables)) is not None:
        role = "duplicate"
        note += (f"; pooled value equals {sp}'s arithmetically (the set-points' ranges do not overlap): "
                 "not counted twice")
    if c.get("stand_in"):
        note += f"; rests on a stand-in input ({V.STAND_IN[c['stand_in']]}): this verdict is the stand-in's"
    note += f"; caveat: {c['caveat']}" if c.get("caveat") else ""
    return dict(zip(COLUMNS, [c["id"], str(c["section"]), _quantity_text(c), _paper_text(c), ours,
                              str(c["unit"]), verdict, note, c["kind"], c.get("family", c["id"]),
                              " ".join(str(c["quote"]).split()), "", "", role]))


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
        rows.append({"family": fam, "verdict": verdict, "cause": cause, "n_members": len(sub),
                     "members": "; ".join(f"{i} ({r}: {v})" for i, r, v in
                                          zip(sub["claim_id"], sub["role"], sub["verdict"]))})
    return pd.DataFrame(rows, columns=["family", "verdict", "cause", "n_members", "members"])


def run_audit(claims: Sequence[Mapping], tables: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """One row per claim (file order) with :data:`COLUMNS` (the contract columns, then ``kind``, then
    :data:`FAMILY_COLUMNS`). A missing table, column or row makes that claim ``not checkable``; it
    never stops the audit. A result claim's ``family_verdict`` and ``cause`` are its family's
    (:func:`family_table`); another kind's family is itself."""
    df = pd.DataFrame([audit_claim(c, tables) for c in claims], columns=COLUMNS)
    fams = family_table(df, claims).set_index("family")
    res = df["kind"] == "result"
    df.loc[res, "family_verdict"] = df.loc[res, "family"].map(fams["verdict"])
    df.loc[res, "cause"] = df.loc[res, "family"].map(fams["cause"])
    df.loc[~res, "family_verdict"] = df.loc[~res, "verdict"]
    return df


def family_counts(df: pd.DataFrame) -> dict[str, int]:
    """Number of result families per family verdict (:data:`verdicts.FAMILY_VERDICTS`, zeros included)."""
    res = df[df["kind"] == "result"].drop_duplicates("family")
    return {v: int((res["family_verdict"] == v).sum()) for v in V.FAMILY_VERDICTS}


def verdict_counts(df: pd.DataFrame, kind: str | None = None) -> dict[str, int]:
    """Number of claims per verdict of ``kind`` (every verdict of that kind listed, zeros
    included, then ``not checkable``); all verdicts when ``kind`` is None."""
    sub = df if kind is None or "kind" not in df.columns else df[df["kind"] == kind]
    names = VERDICTS if kind is None else (*KIND_VERDICTS[kind], "not checkable")
    return {v: int((sub["verdict"] == v).sum()) for v in names}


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
    fam = (f"**{fam}**" if bold else fam) + ": " + ", ".join(f"{k} {v}" for v, k in fc.items())
    fam += (f"; {dup} pooled famil{'y' if dup == 1 else 'ies'} arithmetically a single set-point's value, "
            "counted once (under the set-point)") if dup else ""
    return f"{fam}. Members: {line}"


def audit_markdown(df: pd.DataFrame) -> str:
    """A Markdown report: one counts line per kind (results first), then the audit table."""
    heads = [counts_line(df, k, bold=True) for k in KINDS]
    cell = lambda x: str(x).replace("|", "\\|").replace("\n", " ")  # noqa: E731
    cols = [c for c in COLUMNS if c in df.columns]
    lines = ["\n\n".join(heads), "", "| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(cell(r[col]) for col in cols) + " |" for _, r in df.iterrows()]
    return "\n".join(lines) + "\n"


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
            lines.append(f"- **{fam}** ({r0['family_verdict']}{'; ' + detail if detail else ''}): {members}.")
        lines.append("")
    other = df[(df["kind"] != "result") & df["verdict"].isin(["inconsistent in paper", "differs", "not checkable"])]
    if len(other):
        lines += ["### Consistency and setup rows that do not hold", ""]
        lines += [f"- **{r.claim_id}** ({r.verdict}): paper {r.paper_value}. {r.note}" for r in other.itertuples()]
        lines.append("")
    return lines


# ----------------------------------------------------------------- decision boundaries (tests)
def _set(tables, q, values: Mapping[str, Any], row_values=None):
    """A deep copy of ``tables`` with the cells of the rows ``q`` selects set to ``values``
    (column -> value) or, per row, to ``row_values`` (list of column -> value, in row order)."""
    out = {k: v.copy() for k, v in tables.items()}
    df, mask = _mask(out, q)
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
    cols = _columns(q) if q else []
    if check == "value":
        lo, hi = _paper_interval(c)
        fam = rule.get("family", "deterministic")
        if fam == "deterministic":
            centre = 0.5 * (lo + hi)
            num = V.NUMERICAL_REL_ERR * abs(centre)
            scale = abs(centre - rule["reference"]) if "reference" in rule else abs(centre)
            margin = V.MODEL_MARGIN_REL * scale
            eps = 1e-3 * min(num, margin) if num > 0 else 1e-9
            pts = [(hi + num - eps, "reproduced"), (hi + num + eps, "partly"),
                   (hi + margin - eps, "partly"), (hi + margin + eps, "not reproduced")]
            if "reference" in rule and margin <= num:
                pts = [(hi + num - eps, "reproduced"), (hi + num + eps, "not reproduced")]
            return [(_set(tables, q, {cols[0]: x}), v) for x, v in pts]
        key = "pct" if q["column"] == "pct" else q["where"]["metric"]
        margin, _ = V.mc_margin(key, (lo, hi), _sample_period(tables) if V.MC_MARGINS[key][0] == "sample" else 0.0,
                                tuple(rule["paper_ci"]) if "paper_ci" in rule else None)
        eps = 1e-3 * margin
        lo_c, hi_c = q["ci"]
        if fam == "mc":  # a degenerate CI at x; the rule's own boundaries (the bootstrap error is not probed)
            pts = [(hi - eps, "reproduced"), (hi + eps, "partly"), (hi + margin - eps, "partly"),
                   (hi + margin + eps, "not reproduced")]
            out = [_set(tables, q, {cols[0]: x, lo_c: x, hi_c: x}) for x, _ in pts]
            for t in out:
                t[q["table"]] = t[q["table"]].drop(columns=["n_resamples"], errors="ignore")
            return list(zip(out, [v for _, v in pts]))
        w = 1.0  # our bound x with a CI of width 2w around it: compatible while x - w <= hi
        pts = [(hi + w - eps, "reproduced"), (hi + w + eps, "partly"), (hi + w + margin - eps, "partly"),
               (hi + w + margin + eps, "not reproduced")]
        other = hi_c if cols[0] == lo_c else lo_c
        sign = 1 if other == hi_c else -1
        return [(_set(tables, q, {cols[0]: x, other: x + sign * 2 * w}), v) for x, v in pts]
    if check == "bound":
        red, op, limit = q.get("reduce"), rule["op"], rule["limit"]
        if red in ("all", "fraction_below", "fraction_above"):
            thr = q.get("threshold", 0)
            good = {"all": 1, "fraction_below": thr - 1, "fraction_above": thr + 1}[red]
            bad = {"all": 0, "fraction_below": thr + 1, "fraction_above": thr - 1}[red]
            n = int(_mask(tables, q)[1].sum())
            return [(_set(tables, q, {col: good for col in cols}), "reproduced"),
                    (_set(tables, q, {}, [{col: bad for col in cols}] + [{col: good for col in cols}] * (n - 1)),
                     "not reproduced")]
        col = cols[0]
        num = V.numerical_error(col, limit, _sample_period(tables) if col.endswith("_s") else 0.0)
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
                    df, mask = _mask(out, qs, extra=("a", "b"))
                    rows = []
                    for i in df.index[mask]:
                        a, b = df.loc[i, "a"], df.loc[i, "b"]
                        d = sign * float(rank[a] - rank[b])
                        w = 1e-4
                        if tie_pair is not None and frozenset((a, b)) == tie_pair:
                            d, w = 0.0, 1e-4
                        rows.append({"median_diff": d, "diff_ci_low": d - w, "diff_ci_high": d + w,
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
        df, mask = _mask(tables, q)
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
        paper_sig = _paper_p(c["value"], alpha)[0]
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
