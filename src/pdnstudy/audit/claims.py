"""The claims file's schema: the tables and columns the audit may read, the kinds, checks and verdicts,
the small safe evaluator of the paper's formulas, and ``load_claims`` (``data/claims.yaml``, validated)."""

from __future__ import annotations

import ast
import math
import operator
import re
from collections.abc import Mapping
from typing import Any

from pdnstudy.audit import verdicts as V
from pdnstudy.config import load_yaml

#: Tables the audit may read, with their columns (the pipeline checks its outputs against this).
TABLE_COLUMNS: dict[str, tuple[str, ...]] = {name: tuple(cols.split()) for name, cols in {
    "regulation": "controller kp1 kp2 kv1 kv2 L2_deg L2_pct_of_PDN ISE_deg2s energy_J tau1_peak_Nm "
                  "tau2_peak_Nm tau1_final_Nm tau2_final_Nm Ts1_s Ts2_s overshoot1_pct "
                  "overshoot2_pct qdot1_max_dps qdot2_max_dps tau1_initial_Nm tau2_initial_Nm "
                  "tau1_settle_s sample_period_s tau1_initial_step_Nm tau2_initial_step_Nm tau1_peak_step_Nm "
                  "tau2_peak_step_Nm",
    "montecarlo_summary": "scenario metric controller n median ci_low ci_high lilliefors_p kw_H kw_p "
                          "n_censored",
    "improvement": "scenario metric best worst best_median worst_median pct test p significant",
    "kruskal_wallis": "scenario metric H df p epsilon2 n p_holm",
    "lilliefors": "scenario metric controller n stat p p_text",
    "dunn": "scenario metric a b z p_unadj p_holm cliffs_delta",
    "paired": "scenario metric test a b stat df p p_holm n median_diff diff_ci_low diff_ci_high "
              "zero_fraction direction",
    "pairwise": "scenario metric a b median_a median_b pct pct_ci_low pct_ci_high median_diff "
                "diff_ci_low diff_ci_high hl_diff hl_ci_low hl_ci_high test p p_holm direction dunn_p_holm n "
                "n_censored_a n_censored_b",
    "disturbance": "controller q2_min_deg recovery_s q1_max_abs_deg ISE_after_deg2s",
    "tracking": "controller L2_deg L2_pct_of_PD energy_J energy_pct_of_Tanh qdot1_max_dps "
                "qdot2_max_dps tau1_peak_Nm tau2_peak_Nm L2ms_deg2 L2ms_pct_of_PD L2_path_deg L2_path_pct_of_PD "
                "L2ms_path_deg2 L2ms_path_pct_of_PD energy_nograv_J energy_nograv_pct_of_Tanh energy_net_J "
                "energy_net_pct_of_Tanh",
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
#: Then the evidence of the verdict: our value's relative difference from the paper's, the relevance margin
#: that decided it and where it comes from (data/margins.yaml), and what a family's cause rests on.
EVIDENCE_COLUMNS = ["rel_diff", "margin", "margin_source", "cause_evidence", "u_ours", "u_paper"]
COLUMNS = CONTRACT_COLUMNS + ["kind"] + FAMILY_COLUMNS + EVIDENCE_COLUMNS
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
COMPARISON_OPS = {"<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge}
_REDUCE = ("min", "max", "all", "fraction_below", "fraction_above", "each")
_FAMILIES = ("mc", "mc_bound", "deterministic")
_EVIDENCE = ("paired", "numerical", "dispersion")
EPS = 1e-12


class NotCheckable(Exception):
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
def is_number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def _num(x: Any) -> float:
    """A number, or a number printed as a string (``"1.100"`` keeps its printed precision)."""
    if isinstance(x, str):
        return float(x.replace(",", ""))
    if not is_number(x):
        raise ValueError(f"not a number: {x!r}")
    return float(x)


def paper_number(c: Mapping) -> float:
    """A value claim's paper number: a literal, or ``{expr, inputs}`` (a value the paper implies)."""
    v = c["value"]
    if isinstance(v, Mapping):
        return safe_eval(v["expr"], {k: _num(x) for k, x in v["inputs"].items()})
    return _num(v)


def paper_interval(c: Mapping) -> tuple[float, float]:
    """The true values the paper's number stands for (printed precision; see verdicts)."""
    v, rule = c["value"], c.get("rule") or {}
    if "half_width" in rule:  # the paper states an interval ("about -20 to -25")
        x = paper_number(c)
        return x - rule["half_width"], x + rule["half_width"]
    if isinstance(v, Mapping):
        return V.printed_interval(None, expr=v["expr"], inputs=v["inputs"],
                                  evaluate=lambda e, n: safe_eval(e, n))
    printed = c["paper_text"] if _numeric_text(c.get("paper_text")) else v
    return V.printed_interval(_num(v), printed=printed)


def _numeric_text(x) -> bool:
    return isinstance(x, str) and re.fullmatch(r"\s*[-+]?[0-9.,]+\s*", x) is not None


def paper_p(value: Any, alpha: float) -> tuple[bool, str, float | None]:
    """(paper says significant?, display text, exact p or None) for a significance claim."""
    if is_number(value):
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


def claim_columns(q: Mapping) -> list[str]:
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
        refs = [*claim_columns(q), *q.get("where", {}), *([q["by"]] if "by" in q else []),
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
            need(fam != "mc" or c["quantity"]["column"] == "pct" or bool(c["quantity"].get("where", {}).get("metric")),
                 "a Monte Carlo value needs quantity.where.metric (its margin is its quantity type's)")
            need(c["quantity"].get("reduce") in (None, "each", "min", "max"),
                 "a value claim reduces only with 'each', 'min' or 'max'")
            need(fam == "deterministic" or c["quantity"].get("reduce") in (None, "each"),
                 "a Monte Carlo value reduces only with 'each'")
            need(all(k in ("family", "paper_ci", "half_width", "reference") for k in rule),
                 f"unknown value rule field(s) in {sorted(rule)}")
            paper_interval(c)
        elif check == "bound":
            need(rule.get("op") in COMPARISON_OPS and is_number(rule.get("limit")),
                 f"bound rule needs op in {list(COMPARISON_OPS)} and a numeric limit")
            red = c["quantity"].get("reduce")
            need(red != "each", "reduce each is for value claims")
            need(red not in ("fraction_below", "fraction_above") or is_number(c["quantity"].get("threshold")),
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
            need(ev == "numerical" or (is_number(rule.get("alpha")) and 0 < rule["alpha"] < 1),
                 "a paired / dispersion ranking needs alpha in (0, 1)")
            need(ev != "paired" or c["quantity"]["table"] == "pairwise", "paired evidence reads table pairwise")
        elif check == "significance":
            need(is_number(rule.get("alpha")) and 0 < rule["alpha"] < 1, "alpha must be in (0, 1)")
            paper_p(c["value"], rule["alpha"])
        elif check == "formula":
            need(isinstance(c["inputs"], Mapping) and all(map(is_number, c["inputs"].values())),
                 "inputs must map names to numbers")
            need(all(k in rule for k in ("expr", "expect", "tol")) and is_number(rule["expect"])
                 and is_number(rule["tol"]) and rule["tol"] >= 0,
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
