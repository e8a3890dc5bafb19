"""Verdict rules of the claims audit: the one place where a comparison becomes a verdict.

docs/verdict_rules.md states these rules in prose, with the reason for every margin; this module
is their implementation and the audit (``pdnstudy.audit``) only calls it. Pure functions over
numbers, no tables.

Rules
-----
``value`` (:func:`value_verdict`)
    Every number the paper states, Monte Carlo or deterministic: the difference from the paper's
    value, with its combined uncertainty (ours, the paper's sampling error, its printed precision, the
    simulator's numerical error), against the relevance margin of the quantity type
    (``data/margins.yaml``, :mod:`pdnstudy.audit.margins`): an equivalence test with three outcomes.
    A median censored at the horizon (half the trials or more never settle) is ``not reproduced``.
``limit``
    "< 15 Nm" and the like: holds / fails, and ``partly`` when our value is within the simulator's
    numerical error of the limit (neither a clean pass nor a clean fail).

Rankings: a stated pair holds / ties / is undecided / is reversed by the CI of its (paired)
difference against the relevance margin of its quantity type (:func:`pair_relation`). Families:
:func:`family_verdict` derives one verdict from a family's members.
"""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Mapping
from statistics import NormalDist

__all__ = ["REPRODUCED", "PARTLY", "NOT", "NUMERICAL_REL_ERR", "half_unit", "printed_interval", "value_verdict",
           "rel_diff", "numerical_error", "limit_verdict", "ranking_verdict", "worst", "pair_relation",
           "equivalence_ranking_verdict", "RELATION_SIGN", "STAND_IN", "CAUSES", "bootstrap_error",
           "ROLES", "DECIDING_ROLES", "family_verdict", "FAMILY_VERDICTS", "STAND_IN_VERDICT"]

REPRODUCED, PARTLY, NOT = "reproduced", "partly", "not reproduced"
_ORDER = {REPRODUCED: 0, PARTLY: 1, NOT: 2}

#: Relative numerical error of the simulator: the regulation table with 1 and 8 RK4 substeps per
#: sample agrees to 1.3e-10 (relative) in every amplitude (torques, speeds, L2, ISE); 1e-6 is four
#: orders of magnitude above that. Times are quantized to the sample period instead.
NUMERICAL_REL_ERR = 1e-6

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


# ----------------------------------------------------------------- the one rule of value claims
def value_verdict(paper: tuple[float, float], ours: float, margin: float, *, u_ours: float = 0.0,
                  u_paper: float = 0.0, num_err: float = 0.0) -> tuple[str, str]:
    """The equivalence rule of every value claim, Monte Carlo or deterministic (docs/verdict_rules.md).

    The difference ``d = ours − c`` (``c`` the centre of the paper's printed interval ``paper``) is
    uncertain by ``u = hypot(u_ours, u_paper) + h + num_err``: our 95 % half-width (bootstrap, plus its
    own Monte Carlo error), the paper's (the spread of a paper-sized estimate), half the printed
    interval ``h`` and the simulator's numerical error. ``|d| + u <= margin``: reproduced (the
    difference is within the margin whatever the uncertainty); ``|d| − u > margin``: not reproduced;
    otherwise partly (undecided). A deterministic claim has ``u_ours = u_paper = 0``; it is also reproduced
    when our value lies within the paper's printed interval and the numerical error (it matches the
    number to its last digit, however coarse the printed interval is against the margin)."""
    if not math.isfinite(ours):
        raise ValueError(f"no finite value: {ours}")
    c, h = 0.5 * (paper[0] + paper[1]), 0.5 * (paper[1] - paper[0])
    d = ours - c
    u = math.hypot(u_ours, u_paper) + h + num_err
    what = f"ours {_f(ours)} vs paper {_f(c)}: difference {_f(d)} ± {_f(u)}"
    if u_ours == 0 and u_paper == 0 and abs(d) <= h + num_err:
        return REPRODUCED, f"{what}: within the printed precision and numerical error"
    if abs(d) + u <= margin:
        return REPRODUCED, f"{what} within the margin {_f(margin)}"
    if abs(d) - u > margin:
        return NOT, f"{what} beyond the margin {_f(margin)}"
    return PARTLY, f"{what} straddles the margin {_f(margin)} (undecided)"


def rel_diff(paper: tuple[float, float], ours: float) -> float:
    """Our value's relative difference from the centre of the paper's interval (NaN at a zero centre)."""
    c = 0.5 * (paper[0] + paper[1])
    return (ours - c) / abs(c) if c != 0 and math.isfinite(ours) else math.nan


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
