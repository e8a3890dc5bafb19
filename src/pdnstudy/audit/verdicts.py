"""Verdict rules of the claims audit: the one place where a comparison becomes a verdict.

docs/verdict_rules.md states these rules in prose, with the reason for every margin; this module
is their implementation and the audit (``pdnstudy.audit``) only calls it. Pure functions over
numbers, no tables.

Families
--------
``mc``
    A Monte Carlo statistic (median, percentage) with our 95 % bootstrap CI. The paper's value,
    widened by half a unit of its last printed digit, is held against our CI: ``reproduced`` when
    they overlap, ``partly`` when they overlap only after widening our CI by the practical-
    equivalence margin of the quantity (:data:`MC_MARGINS`, or the paper's own CI half-width where
    it states one, whichever is larger), ``not reproduced`` otherwise, and ``not reproduced`` when
    half or more of the trials are censored (the median is then the horizon, not a settling time).
``mc_bound``
    One bound of the paper's CI against ours: our bound is uncertain by our CI's half-width.
``deterministic``
    A simulated quantity without sampling noise (regulation, disturbance, tracking): ``reproduced``
    within the paper's printed precision plus the simulator's numerical error, ``partly`` within
    the model margin :data:`MODEL_MARGIN_REL` of the family, ``not reproduced`` beyond.
``limit``
    "< 15 Nm" and the like: holds / fails, and ``partly`` when our value is within the simulator's
    numerical error of the limit (neither a clean pass nor a clean fail).

Rankings: a stated pair holds / ties / is undecided / is reversed by the CI of its (paired)
difference against the equivalence margin of its quantity type (:data:`RANKING_MARGINS`,
:func:`pair_relation`). Families: :func:`family_verdict` derives one verdict from a family's members.
"""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Mapping
from statistics import NormalDist

__all__ = ["REPRODUCED", "PARTLY", "NOT", "NUMERICAL_REL_ERR", "MODEL_MARGIN_REL", "MC_MARGINS",
           "half_unit", "printed_interval", "mc_margin", "mc_verdict", "mc_bound_verdict",
           "deterministic_verdict", "numerical_error", "limit_verdict", "ranking_verdict", "worst",
           "RANKING_MARGINS", "ranking_margin", "pair_relation", "equivalence_ranking_verdict", "RELATION_SIGN",
           "STAND_IN", "CAUSES", "bootstrap_error", "within_bootstrap_error",
           "ROLES", "DECIDING_ROLES", "family_verdict", "FAMILY_VERDICTS", "BOOTSTRAP_ERROR", "quantity_type",
           "STAND_IN_VERDICT"]

REPRODUCED, PARTLY, NOT = "reproduced", "partly", "not reproduced"
_ORDER = {REPRODUCED: 0, PARTLY: 1, NOT: 2}

#: Relative numerical error of the simulator: the regulation table with 1 and 8 RK4 substeps per
#: sample agrees to 1.3e-10 (relative) in every amplitude (torques, speeds, L2, ISE); 1e-6 is four
#: orders of magnitude above that. Times are quantized to the sample period instead.
NUMERICAL_REL_ERR = 1e-6

#: Model margin of deterministic claims: the paper leaves the integrator, the settling band, the
#: initial state and the workspace/owl points unstated, so an exact match is not expected; within
#: 5 % of the paper's number (or of its distance to a reference, for "% of" claims) is "partly".
MODEL_MARGIN_REL = 0.05

#: Practical-equivalence margin per Monte Carlo quantity: (kind, size, reason). ``sample`` = one
#: sample period (read from the regulation table), ``abs`` = absolute in the metric's unit,
#: ``rel`` = relative to the paper's value.
MC_MARGINS: dict[str, tuple[str, float, str]] = {
    "Ts1_s": ("sample", 1.0, "one sample period: settling times live on the sample grid"),
    "Ts2_s": ("sample", 1.0, "one sample period: settling times live on the sample grid"),
    "e1_final_deg": ("abs", 0.096, ("the paper's own CI half-width for a final error (e2 of PD, "
                                   "[0.068, 0.260] deg), the only dispersion it states for one")),
    "e2_final_deg": ("abs", 0.096, ("the paper's own CI half-width for a final error (e2 of PD, "
                                   "[0.068, 0.260] deg), the only dispersion it states for one")),
    "ISE_deg2s": ("rel", 0.01, ("1 % of an integral error: the paper states no CI for it, and the "
                               "controller differences it reports are 6-9 %")),
    "ISE_over_T_deg2": ("rel", 0.01, ("1 % of an integral error: the paper states no CI for it, and "
                                     "the controller differences it reports are 6-9 %")),
    "L2_deg": ("rel", 0.01, "1 % of an integral error (as ISE)"),
    "pct": ("abs", 1.0, ("one percentage point: the paper prints percentages to 0.1 pp and the "
                        "rounding of the medians behind them moves them by up to about 0.5 pp")),
}


def worst(verdicts) -> str:
    """The worst of several verdicts (not reproduced > partly > reproduced)."""
    return max(verdicts, key=_ORDER.__getitem__)


# ----------------------------------------------------------------- printed precision
def half_unit(printed) -> float:
    """Half a unit of the last printed digit: ``"0.773"`` -> 0.0005, ``"1.100"`` -> 0.0005,
    ``157`` -> 0.5, ``"10,000"`` -> 0.5. Numbers are read from their shortest repr."""
    s = (printed if isinstance(printed, str) else _shortest(printed)).strip().replace(",", "")
    m = re.fullmatch(r"[-+]?(\d*)(?:\.(\d*))?(?:[eE]([-+]?\d+))?", s)
    if not m:
        raise ValueError(f"not a printed number: {printed!r}")
    decimals = len(m.group(2) or "") - int(m.group(3) or 0)
    return 0.5 * 10.0 ** (-decimals)


def printed_interval(value: float, printed=None, expr=None, inputs: Mapping | None = None,
                     evaluate=None) -> tuple[float, float]:
    """The interval of true values a printed number stands for.

    A literal: ``value ± half_unit(printed or value)``. A value the paper implies
    (``expr`` of ``inputs``, evaluated by ``evaluate(expr, names)``): the range of the expression
    over the corners of its inputs' printed intervals.
    """
    if expr is None:
        h = half_unit(printed if printed is not None else _shortest(value))
        return value - h, value + h
    names = list(inputs)
    spans = [(float(inputs[k]) - half_unit(inputs[k]), float(inputs[k]) + half_unit(inputs[k])) for k in names]
    vals = [evaluate(expr, dict(zip(names, corner))) for corner in itertools.product(*spans)]
    return min(vals), max(vals)


def _shortest(x) -> str:
    """The shortest text of a number as YAML/Python print it (``157.0`` -> ``"157"``)."""
    x = float(x)
    return str(int(x)) if x.is_integer() and abs(x) < 1e15 else repr(x)


def _gap(lo1, hi1, lo2, hi2) -> float:
    """Distance between two intervals (0 if they overlap)."""
    return max(0.0, lo1 - hi2, lo2 - hi1)


# ----------------------------------------------------------------- Monte Carlo statistics
def mc_margin(quantity: str, paper: tuple[float, float], sample_period_s: float,
              paper_ci: tuple[float, float] | None = None) -> tuple[float, str]:
    """(margin, reason) for a Monte Carlo quantity; the paper's CI half-width if larger."""
    kind, size, reason = MC_MARGINS[quantity]
    centre = 0.5 * (paper[0] + paper[1])
    m = {"sample": size * sample_period_s, "abs": size, "rel": size * abs(centre)}[kind]
    if paper_ci is not None and 0.5 * (paper_ci[1] - paper_ci[0]) > m:
        return 0.5 * (paper_ci[1] - paper_ci[0]), "the paper's own CI half-width"
    return m, reason


def mc_verdict(paper: tuple[float, float], ci: tuple[float, float], margin: float, *,
               censored_median: bool = False) -> tuple[str, str]:
    """Paper interval vs our CI (see the module docstring). Returns (verdict, note)."""
    lo, hi = ci
    if censored_median:
        return NOT, "half or more of the trials are censored at the horizon: the median is not a settling time"
    if any(math.isnan(x) for x in (lo, hi)):
        raise ValueError("no CI")
    g = _gap(paper[0], paper[1], lo, hi)
    where = f"paper [{_f(paper[0])}, {_f(paper[1])}] vs our 95 % CI [{_f(lo)}, {_f(hi)}]"
    if g == 0:
        return REPRODUCED, f"{where} overlap"
    if g <= margin:
        return PARTLY, f"{where}: apart by {_f(g)} <= margin {_f(margin)}"
    return NOT, f"{where}: apart by {_f(g)} > margin {_f(margin)}"


def bootstrap_error(ci: tuple[float, float], n_resamples: int, level: float = 0.95, grid: float = 0.0) -> float:
    """Monte Carlo error of a percentile-bootstrap CI endpoint from ``n_resamples`` resamples: the
    standard error of the (1 − level)/2 quantile of a normal bootstrap distribution,
    ``sqrt(p (1 − p) / B) / φ(z_p) · σ`` with σ = CI width / (2 z_p) (for a median, whose bootstrap
    distribution sits on a few order statistics, about two measured standard deviations of the
    endpoint over seeds: tests/science/audit/test_verdicts.py); at least one ``grid`` step (a quantity on a grid,
    e.g. a settling time on the sample grid, moves its endpoints by a step)."""
    p = 0.5 * (1 - level)
    z = NormalDist().inv_cdf(1 - p)
    sigma = (ci[1] - ci[0]) / (2 * z)
    se = math.sqrt(p * (1 - p) / n_resamples) / NormalDist().pdf(z) * sigma
    return max(se, grid) if math.isfinite(se) else grid


def within_bootstrap_error(paper: tuple[float, float], ci: tuple[float, float], margin: float, err: float) -> bool:
    """Whether the mc rule's decision sits within ``err`` of a boundary: an endpoint of our CI within
    ``err`` of leaving the paper's interval behind (overlapping), or their gap, or the gap's distance
    to the margin, at most ``err``."""
    lo, hi = ci
    g = _gap(paper[0], paper[1], lo, hi)
    if g == 0:
        return min(paper[1] - lo, hi - paper[0]) <= err
    return g <= err or abs(g - margin) <= err


def mc_bound_verdict(paper: tuple[float, float], ours: float, half_width: float, margin: float):
    """A CI bound of the paper against ours, ours uncertain by ``half_width`` (our CI's)."""
    return mc_verdict(paper, (ours - half_width, ours + half_width), margin)


# ----------------------------------------------------------------- deterministic quantities
def deterministic_verdict(paper: tuple[float, float], ours: float, *, reference: float | None = None):
    """Printed precision + numerical error -> reproduced; model margin -> partly."""
    centre = 0.5 * (paper[0] + paper[1])
    num = NUMERICAL_REL_ERR * abs(centre)
    g = _gap(paper[0], paper[1], ours, ours)
    scale = abs(centre - reference) if reference is not None else abs(centre)
    margin = MODEL_MARGIN_REL * scale
    what = f"paper [{_f(paper[0])}, {_f(paper[1])}] vs ours {_f(ours)}"
    if g <= num:
        return REPRODUCED, f"{what}: within printed precision and numerical error"
    base = f" of |paper - {_f(reference)}|" if reference is not None else ""
    if g <= margin:
        return PARTLY, f"{what}: apart by {_f(g)} <= model margin {_f(margin)} ({MODEL_MARGIN_REL:.0%}{base})"
    return NOT, f"{what}: apart by {_f(g)} > model margin {_f(margin)} ({MODEL_MARGIN_REL:.0%}{base})"


def numerical_error(column: str, value: float, sample_period_s: float) -> float:
    """Numerical error of a simulated value: one sample period for a time (``*_s``), none for a
    count or fraction of trials/points (``fraction*``, ``n_*``, ``passes``), else relative."""
    if "fraction" in column or column.startswith("n_") or column == "passes":
        return 0.0
    return sample_period_s if column.endswith("_s") else NUMERICAL_REL_ERR * abs(value)


def limit_verdict(ours: float, op, op_text: str, limit: float, num_err: float) -> tuple[str, str]:
    """A limit claim: within ``num_err`` of the limit -> partly; else holds / fails."""
    margin = limit - ours
    note = f"{_f(ours)} {op_text} {_f(limit)}: margin {_f(margin)}"
    if num_err > 0 and abs(margin) <= num_err:
        return PARTLY, f"{note} is within the numerical error {_f(num_err)} of the limit"
    return (REPRODUCED, f"{note}, holds") if op(ours, limit) else (NOT, f"{note}, does not hold")


# ----------------------------------------------------------------- rankings
def ranking_verdict(stated: list[tuple[str, str]], relation: Mapping[tuple[str, str], int]) -> str:
    """``stated``: pairs (better, worse) the paper states; ``relation[(a, b)]``: -1 if a is
    significantly better, +1 if significantly worse, 0 if tied (not significant). Every stated order
    significant -> reproduced; any significantly reversed -> not reproduced; otherwise partly."""
    rel = [relation[p] for p in stated]
    if any(r > 0 for r in rel):
        return NOT
    return REPRODUCED if all(r < 0 for r in rel) else PARTLY


# ----------------------------------------------------------------- rankings with equivalence margins
#: Equivalence margin of a pairwise order, one per quantity type (every ranking family of that type
#: uses it): (kind, size, reason). ``sample`` = sample periods, ``abs`` = absolute in the unit,
#: ``rel`` = relative to the mean of the two marginal values. docs/verdict_rules.md, "Rankings".
RANKING_MARGINS: dict[str, tuple[str, float, str]] = {
    "time": ("sample", 1.0, "one sample period: times live on the 2.5 ms sample grid"),
    "final_error": ("abs", MC_MARGINS["e2_final_deg"][1], MC_MARGINS["e2_final_deg"][2]),
    "integral_error": ("rel", 0.01, "1 % of an integral error (ISE, ISE/T, L2), as for its medians"),
    "amplitude": ("rel", MODEL_MARGIN_REL, ("the model margin of deterministic amplitudes (torques, speeds, "
                                            "excursions, energy): what the paper leaves unstated moves "
                                            "them by up to 5 %")),
}


def quantity_type(column: str) -> str:
    """The quantity type of a table column or Monte Carlo metric (:data:`RANKING_MARGINS`)."""
    if column.endswith("_s"):
        return "time"
    if column.startswith(("e1_final", "e2_final")):
        return "final_error"
    if column.startswith(("ISE", "L2")):
        return "integral_error"
    return "amplitude"


def ranking_margin(column: str, a: float, b: float, sample_period_s: float) -> tuple[float, str]:
    """(margin, reason) of a pairwise order between marginal values ``a`` and ``b`` of ``column``."""
    kind, size, reason = RANKING_MARGINS[quantity_type(column)]
    ref = 0.5 * (abs(a) + abs(b)) if math.isfinite(a) and math.isfinite(b) else 0.0
    return {"sample": size * sample_period_s, "abs": size, "rel": size * ref}[kind], reason


#: A stated pair's relation: sign convention of :func:`ranking_verdict` (holds -1, reversed +1, else 0).
RELATION_SIGN = {"holds": -1, "tie": 0, "undecided": 0, "reversed": 1}


def pair_relation(lo: float, hi: float, margin: float) -> str:
    """A stated order "a better than b" from the CI ``[lo, hi]`` of the difference oriented so that a
    negative value favours the statement (a − b when lower is better): ``holds`` when the CI excludes 0
    and lies beyond ``-margin``; ``tie`` when it lies inside ``[-margin, margin]`` (two one-sided tests:
    equivalent within the margin); ``reversed`` when it lies beyond ``+margin``; ``undecided`` otherwise.
    A deterministic difference is the CI ``[d, d]``."""
    if any(math.isnan(x) for x in (lo, hi)):
        return "undecided"
    if hi < -margin and hi < 0:
        return "holds"
    if lo > margin and lo > 0:
        return "reversed"
    if -margin <= lo and hi <= margin:
        return "tie"
    return "undecided"


def equivalence_ranking_verdict(relations) -> str:
    """Every stated pair holds -> reproduced; one reversed beyond the margin -> not reproduced;
    otherwise (ties, undecided) -> partly."""
    rel = list(relations)
    if any(r == "reversed" for r in rel):
        return NOT
    return REPRODUCED if rel and all(r == "holds" for r in rel) else PARTLY


# ----------------------------------------------------------------- claim families
#: Inputs the paper does not publish; a claim whose outcome rests on one is not checkable in the headline.
STAND_IN = {"owl": "the 200 owl points of Fig. 8a (ours are generated from the config)",
            "points": "the 100 workspace points of Fig. 1b and their calibrated gains (ours are a grid)"}
STAND_IN_VERDICT = "not checkable: stand-in input"
#: Why a family is not reproduced: the fixed list (docs/verdict_rules.md, "Causes").
CAUSES = ("stand-in input", "interpretation", "inconsistent in paper", "model difference", "statistical",
          "unexplained")
#: Roles of a family's members. ``primary``: a number or statement the paper makes about the quantity;
#: ``bound``: a bound of the paper's CI of a primary; ``implied``: a value the paper implies from
#: primaries; ``twin``: the same table value under another name (ISE/T of ISE); ``probe``: an
#: alternative reading kept to show it fails; ``duplicate`` (set by the audit): a pooled value that is
#: arithmetically a single set-point's.
ROLES = ("primary", "bound", "implied", "twin", "probe")
DECIDING_ROLES = ("primary",)
FAMILY_VERDICTS = (REPRODUCED, PARTLY, NOT, STAND_IN_VERDICT, "duplicate", "not checkable")
#: Note of a verdict whose rule sits within the bootstrap error (docs/verdict_rules.md).
BOOTSTRAP_ERROR = "within bootstrap error"


def family_verdict(members, stand_in: bool = False) -> str:
    """One verdict per family from ``members``: ``[(role, verdict), ...]`` (roles :data:`ROLES`, or
    ``duplicate``). The deciding members are the primaries (a bound, an implied value, a twin or a
    probe re-tests a number already counted): all reproduced -> reproduced, all not reproduced -> not
    reproduced, otherwise partly. ``not checkable`` members do not decide; a family whose primaries are
    all pooled duplicates is ``duplicate`` (counted once, under the set-point); a family on a stand-in
    input is ``not checkable: stand-in input`` whatever its members give."""
    if stand_in:
        return STAND_IN_VERDICT
    deciding = [v for r, v in members if r in DECIDING_ROLES and v in _ORDER]
    if not deciding:
        return "duplicate" if any(r == "duplicate" for r, _ in members) else "not checkable"
    if all(v == REPRODUCED for v in deciding):
        return REPRODUCED
    if all(v == NOT for v in deciding):
        return NOT
    return PARTLY


def _f(x) -> str:
    if isinstance(x, float) and math.isinf(x):
        return "inf" if x > 0 else "-inf"
    if x == 0:
        return "0"
    mag = math.floor(math.log10(abs(x)))
    return f"{x:.4g}" if -3 <= mag < 4 else f"{x:.6g}" if mag < 9 else f"{x:.3e}"
