"""How far a reading's audit is from the paper, what the paper's own numbers refute, and the noise baseline.

* the **noise baseline**: the default reading under further Monte Carlo draws (the seed replicates,
  the config's ``draws`` − 1): :func:`seed_replicates` (one row per claim and draw) and :func:`seed_spread`
  (each claim's standard deviation over the draws, our Monte Carlo standard error);
* **refutations** (:func:`refutations`): a check of ``data/readings.yaml`` (a CI width, a ratio of two
  medians) against the paper's, in standard errors that combine the quantity's spread over the seed
  replicates (ours, and the paper's as a draw of the same kind) with the paper's printed precision,
  beyond Student's t critical value (the spread is estimated from a few draws);
* **admissibility** (:func:`admissible`): a reading is admissible when the text contradicts none of its
  values and no check refutes it;

Pure functions over audits (DataFrames with ``claim_id, kind, family, role, paper_value,
reproduced_value, verdict``). The method is in ``docs/reading_space.md``.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from pdnstudy.audit.verdicts import half_unit
from pdnstudy.readings.audits import result_claims

_NUMBER = re.compile(r"^\s*[-+]?(\d+(\.\d*)?|\.\d+)([eE][-+]?\d+)?\s*$")


# ------------------------------------------------------------------ numbers
def printed_number(text) -> tuple[float, float] | None:
    """``(value, half a unit of its last printed digit)`` of a number as the paper prints it (``"0.260"``
    -> ``(0.26, 0.0005)``, ``"3573"`` -> ``(3573.0, 0.5)``), or ``None`` for text that is not a plain
    number (``"< 0.5"``, ``"best PD"``)."""
    if isinstance(text, (int, float)) and not isinstance(text, bool):
        text = repr(text)
    if not isinstance(text, str) or not _NUMBER.match(text):
        return None
    return float(text), half_unit(text)


def number(x) -> float:
    """``x`` as a finite float, else NaN."""
    try:
        v = float(x)
    except (TypeError, ValueError):
        return float("nan")
    return v if math.isfinite(v) else float("nan")


# ------------------------------------------------------------------ the noise baseline
def seed_replicates(seed_audits: Mapping[int, pd.DataFrame]) -> pd.DataFrame:
    """``seed_replicates.csv``: ``claim_id, seed, verdict, reproduced_value`` of every result claim under
    every draw (``seed`` 0 is the study's own draw, the default reading)."""
    frames = []
    for seed, audit in seed_audits.items():
        r = result_claims(audit)
        frames.append(pd.DataFrame({"claim_id": r["claim_id"].to_numpy(), "seed": int(seed),
                                    "verdict": r["verdict"].to_numpy(),
                                    "reproduced_value": r["reproduced_value"].to_numpy()}))
    cols = ["claim_id", "seed", "verdict", "reproduced_value"]
    return pd.concat(frames, ignore_index=True)[cols] if frames else pd.DataFrame(columns=cols)


def seed_spread(replicates: pd.DataFrame) -> pd.Series:
    """Each claim's standard deviation (``ddof=1``) of its numeric reproduced value over the draws of
    :func:`seed_replicates` (NaN with fewer than two numbers): our Monte Carlo standard error of it."""
    values = replicates.assign(v=replicates["reproduced_value"].map(number))
    return values.groupby("claim_id", sort=False)["v"].std(ddof=1)


def seed_flips(replicates: pd.DataFrame) -> pd.DataFrame:
    """Per claim: ``n_seeds``, the most common verdict, ``stability`` (its share of the draws) and
    ``flips`` (whether any draw gives another verdict: a verdict that is noise, not reading)."""
    rows = []
    for cid, g in replicates.groupby("claim_id", sort=False):
        counts = g["verdict"].value_counts()
        counts = counts.sort_index().sort_values(ascending=False, kind="stable")   # ties: by verdict name
        rows.append({"claim_id": cid, "n_seeds": len(g), "verdict_mode": counts.index[0],
                     "stability": counts.iloc[0] / len(g), "flips": len(counts) > 1})
    return pd.DataFrame(rows, columns=["claim_id", "n_seeds", "verdict_mode", "stability", "flips"])


# ------------------------------------------------------------------ refutations
def _combine(kind: str, a: float, b: float) -> float:
    if kind == "width":
        return b - a
    return a / b if b else float("nan")


def _precision(kind: str, a: tuple[float, float], b: tuple[float, float]) -> float:
    """Half a printed unit propagated to the check's quantity (independent rounding errors)."""
    (va, ha), (vb, hb) = a, b
    if kind == "width":
        return math.hypot(ha, hb)
    return abs(va / vb) * math.hypot(ha / va, hb / vb) if va and vb else float("nan")


def check_value(check: Mapping, audit: pd.DataFrame, column: str = "reproduced_value") -> float:
    """The check's quantity (``width``: ``b - a``; ``ratio``: ``a / b``) of the audit's claims."""
    by_id = audit.set_index("claim_id")
    a, b = check["claims"]
    if a not in by_id.index or b not in by_id.index:
        return float("nan")
    return _combine(check["kind"], number(by_id.at[a, column]), number(by_id.at[b, column]))


def critical_value(level: float, n_draws: int) -> float:
    """The two-sided critical value of a check: Student's t at ``level`` with ``n_draws − 1`` degrees of
    freedom (the standard error is estimated from ``n_draws`` draws; NaN with fewer than two)."""
    from scipy.stats import t

    return float(t.ppf(0.5 + level / 2, n_draws - 1)) if n_draws >= 2 else float("nan")


def refutations(checks: Sequence[Mapping], audits: Mapping[str, pd.DataFrame],
                seed_audits: Mapping[int, pd.DataFrame], *, level: float) -> pd.DataFrame:
    """Each declared check on each reading: is a number the paper reports out of the reading's reach?

    For a check on claims ``(a, b)``: ``reproduced`` is the reading's quantity, ``paper`` the paper's (of
    the claims' ``paper_value``). Its standard error ``se = sqrt(2 s^2 + p^2)``: ``s`` the standard deviation
    of the quantity over the default's draws (``seed_audits``; a CI width has no other sampling
    distribution here, and the paper's own width is one such draw, hence the 2), ``p`` the paper's printed
    precision (half a unit of each printed number, propagated). ``z_score = (reproduced - paper) / se``;
    the reading is ``refuted`` when ``|z_score|`` exceeds ``critical`` (:func:`critical_value` at config
    ``readings.refute_level``: Student's t with one degree of freedom fewer than the draws of ``s``). A
    missing number or an undefined error gives NaN and ``refuted`` False. Columns ``reading_id,
    check_id, reproduced, paper, se, z_score, critical, refuted``.
    """
    first = next(iter(audits.values()), None)
    recs = []
    for c in checks:
        draws = np.array([check_value(c, a) for a in seed_audits.values()], float)
        draws = draws[np.isfinite(draws)]
        s = float(np.std(draws, ddof=1)) if draws.size >= 2 else float("nan")
        crit = critical_value(level, draws.size)
        printed = None
        if first is not None:
            by_id = first.set_index("claim_id")
            a, b = c["claims"]
            if a in by_id.index and b in by_id.index:
                pa, pb = printed_number(by_id.at[a, "paper_value"]), printed_number(by_id.at[b, "paper_value"])
                printed = (pa, pb) if pa and pb else None
        paper = _combine(c["kind"], printed[0][0], printed[1][0]) if printed else float("nan")
        prec = _precision(c["kind"], *printed) if printed else float("nan")
        se = math.sqrt(2 * s * s + prec * prec) if math.isfinite(s) and math.isfinite(prec) else float("nan")
        for rid, audit in audits.items():
            rep = check_value(c, audit)
            zs = (rep - paper) / se if se > 0 and math.isfinite(rep) and math.isfinite(paper) else float("nan")
            recs.append({"reading_id": rid, "check_id": c["id"], "reproduced": rep, "paper": paper, "se": se,
                         "z_score": zs, "critical": crit, "refuted": bool(math.isfinite(zs) and abs(zs) > crit)})
    return pd.DataFrame(recs, columns=["reading_id", "check_id", "reproduced", "paper", "se", "z_score", "critical",
                                       "refuted"])


def refuted_by(refutation_df: pd.DataFrame) -> dict[str, list[str]]:
    """``{reading_id: [check ids that refute it]}`` (readings no check refutes are left out)."""
    hit = refutation_df[refutation_df["refuted"].astype(bool)]
    return {rid: list(g["check_id"]) for rid, g in hit.groupby("reading_id", sort=False)}


def contradicted(space: dict, reading: Mapping[str, int]) -> list[str]:
    """The ``axis=value`` choices of the reading that the text contradicts (``text: contradicts``)."""
    return [f"{a['id']}={a['values'][reading.get(a['id'], 0)]['id']}" for a in space["axes"]
            if a["values"][reading.get(a["id"], 0)].get("text") == "contradicts"]


def admissible(space: dict, reading: Mapping[str, int], refuting: Sequence[str]) -> bool:
    """A reading is admissible when the text contradicts none of its values and no check refutes it."""
    return not contradicted(space, reading) and not refuting


def seed_audits_of(rows: Sequence[Mapping], audits: Mapping[str, pd.DataFrame],
                   default_id: str = "default") -> dict[int, pd.DataFrame]:
    """``{draw: audit}``: the default (draw 0) and the seed replicates among ``rows`` (role ``seed``,
    ``overrides.montecarlo.replicate``) that have an audit."""
    out = {0: audits[default_id]} if default_id in audits else {}
    for r in rows:
        if r.get("role") == "seed" and r["reading_id"] in audits:
            out[int(r["overrides"]["montecarlo"]["replicate"])] = audits[r["reading_id"]]
    return out
