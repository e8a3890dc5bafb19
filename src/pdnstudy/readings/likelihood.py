"""The likelihood of the paper's printed numbers under a reading (docs/reading_space.md, "The posterior").

A number the paper prints stands for an interval: ``p ± h``, ``h`` half a unit of its last printed digit
(read from the raw text of ``data/claims.yaml``, :func:`printed_intervals`, never from a formatted audit), or
the interval the paper states ("around 2.5": the claim's ``half_width``). Under a reading our estimate of the
same quantity is ``x``; the paper's unrounded value is modelled as ``y ~ N(x, sigma^2)`` with

``sigma^2 = (u_ours / z)^2 + (u_paper / z)^2 + (delta_type * |x|)^2 + q^2``:

* ``u_ours`` our 95 % half-width of ``x`` under that reading (its own bootstrap interval and the interval's
  Monte Carlo error; 0 for a deterministic number), ``z`` the 95 % normal quantile;
* ``u_paper`` the paper's (its own CI where it prints one, else a paper-sized draw's: ours);
* ``delta_type`` the declared model discrepancy of the quantity type (``data/likelihood.yaml``);
* ``q`` the rounding of a time to the sample grid, ``h_s / sqrt(12)``.

The likelihood of the printed interval is ``P(p - h <= y <= p + h) = Phi((p + h - x) / sigma) - Phi((p - h - x)
/ sigma)`` (:func:`interval_loglik`, in logs by ``scipy.special.log_ndtr``; with ``sigma = 0`` the indicator
of ``x`` in the interval). The members that enter it (:func:`member_loglik`): numbers printed by the paper
(``check: value``) of result families with roles ``primary`` or ``bound``, outside the stand-in families and
those the paper's own numbers contradict (:func:`excluded_families`); rankings, bounds and significances are
statements, not numbers, and enter only the probabilities of the verdicts. Pure functions;
:func:`printed_intervals` reads the claims' YAML text it is given; ``data/likelihood.yaml`` is read by
``pdnstudy_workflow.readings.load_likelihood``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import pandas as pd
import yaml
from scipy.special import log_ndtr
from scipy.stats import norm

from pdnstudy.audit.margins import TYPES, quantity_type
from pdnstudy.readings.fit import number, printed_number

#: The roles whose numbers enter the likelihood (twins restate a primary, implied values are computed from
#: other printed numbers, probes test a reading of a metric, a duplicate is another family's number).
LIKELIHOOD_ROLES = ("primary", "bound")
#: The 95 % normal quantile: a 95 % half-width over it is a standard error.
Z95 = float(norm.ppf(0.975))
MEMBER_COLUMNS = ["claim_id", "family", "paper", "half", "ours", "sigma0", "delta", "sigma", "loglik"]


def interval_loglik(paper, half, ours, sigma) -> np.ndarray:
    """``log(Phi((p + h - x) / s) - Phi((p - h - x) / s))``, elementwise: the log-probability that a value drawn
    from ``N(ours, sigma^2)`` prints as ``paper`` to ``± half``. ``sigma = 0``: 0 inside the interval, ``-inf``
    outside. Computed on the side of the interval nearer the mean (no cancellation far in a tail)."""
    p, h, x, s = np.broadcast_arrays(*(np.asarray(a, float) for a in (paper, half, ours, sigma)))
    out = np.full(p.shape, -np.inf)
    pos = s > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        a = (p - h - x) / s
        b = (p + h - x) / s
        # Phi(b) - Phi(a) = Phi(-a) - Phi(-b): use the side where both arguments are <= their mirror
        flip = (a + b) > 0
        lo, hi = np.where(flip, -b, a), np.where(flip, -a, b)
        lhi, llo = log_ndtr(hi), log_ndtr(lo)
        val = lhi + np.log1p(-np.exp(np.minimum(llo - lhi, 0.0)))
    out[pos] = val[pos]
    inside = ~pos & (np.abs(x - p) <= h)
    out[inside] = 0.0
    return out if out.ndim else out[()]


# ------------------------------------------------------------------ the paper's printed numbers
def _raw_scalars(text: str) -> dict[str, dict[str, str]]:
    """``{claim id: {field: raw text}}`` of every claim's scalar ``value`` and ``paper_text`` as written."""
    out: dict[str, dict[str, str]] = {}
    root = yaml.compose(text)
    for node in getattr(root, "value", []) or []:
        if not isinstance(node, yaml.MappingNode):
            continue
        fields = {k.value: v for k, v in node.value if isinstance(k, yaml.ScalarNode)}
        cid = fields.get("id")
        if cid is None:
            continue
        out[cid.value] = {f: fields[f].value for f in ("value", "paper_text")
                          if isinstance(fields.get(f), yaml.ScalarNode)}
    return out


def printed_intervals(claims_text: str, claims) -> dict[str, tuple[float, float]]:
    """``{claim id: (p, h)}`` of every value claim printing one number: ``p`` its value, ``h`` half a unit of
    its last printed digit as the raw text of ``claims_text`` (the YAML of ``claims``) writes it (``paper_text``
    where it is a number), or the claim's stated ``half_width``. Implied values (``{expr, inputs}``) and
    texts that are not numbers are left out."""
    raw = _raw_scalars(claims_text)
    out = {}
    for c in claims:
        if c.get("check") != "value" or isinstance(c.get("value"), Mapping):
            continue
        r = raw.get(c["id"], {})
        rule = c.get("rule") or {}
        if "half_width" in rule:
            out[c["id"]] = (float(c["value"]), float(rule["half_width"]))
            continue
        printed = printed_number(r.get("paper_text")) or printed_number(r.get("value"))
        if printed is not None:
            out[c["id"]] = printed
    return out


#: The declared causes (docs/verdict_rules.md, "Causes") whose families are outside the likelihood: a stand-in
#: input's numbers measure the stand-in, and a number the paper's own other numbers contradict no reading can give.
EXCLUDED_CAUSES = ("stand-in input", "inconsistent in paper")


def excluded_families(claims) -> set[str]:
    """The families outside the likelihood: a member declares ``stand_in``, or a cause of the kinds of
    :data:`EXCLUDED_CAUSES`."""
    fams = set()
    for c in claims:
        if c.get("kind") == "result" and (c.get("stand_in") or str(c.get("cause", "")).startswith(EXCLUDED_CAUSES)):
            fams.add(c.get("family", c["id"]))
    return fams


def parse_discrepancy(doc, source: str = "likelihood") -> dict[str, float]:
    """``{quantity type: delta}`` of ``data/likelihood.yaml``'s ``discrepancy`` (every type of
    ``margins.TYPES``, each ``{rel, reason}`` with ``0 <= rel < 1`` and a reason). Raises ``ValueError``
    naming ``source`` and the entry."""
    d = doc.get("discrepancy") if isinstance(doc, Mapping) else None
    if not isinstance(d, Mapping) or set(d) != set(TYPES):
        raise ValueError(f"{source}: discrepancy: expected one entry per quantity type {list(TYPES)}")
    out = {}
    for t in TYPES:
        e = d[t]
        if not isinstance(e, Mapping) or set(e) != {"rel", "reason"}:
            raise ValueError(f"{source}: discrepancy.{t}: expected the keys ['reason', 'rel']")
        rel = e["rel"]
        if not isinstance(rel, (int, float)) or isinstance(rel, bool) or not 0 <= rel < 1:
            raise ValueError(f"{source}: discrepancy.{t}.rel: {rel!r} is not a fraction in [0, 1)")
        if not isinstance(e["reason"], str) or not e["reason"].strip():
            raise ValueError(f"{source}: discrepancy.{t}.reason: empty")
        out[t] = float(rel)
    return out


def member_loglik(audit: pd.DataFrame, printed: Mapping[str, tuple[float, float]], columns: Mapping[str, str],
                  discrepancy: Mapping[str, float], excluded_families, sample_period_s: float) -> pd.DataFrame:
    """The members of one reading's audit that enter the likelihood, with their log-likelihood.

    ``printed``: :func:`printed_intervals`; ``columns``: each claim's quantity column (its quantity type,
    ``margins.quantity_type``); ``excluded_families``: :func:`excluded_families`. ``sigma0`` is ``sigma`` without the
discrepancy term ``delta * |x|`` (relative to our value, so ``sigma`` does not depend on the printed number and
the likelihood is a density in it). Our value at full precision is
    the audit's ``rel_diff`` from the centre of the paper's interval (its formatted ``reproduced_value`` has
    four digits); ``u_ours``, ``u_paper`` its uncertainty columns. A member whose number is missing, not finite
    (censored at the horizon) or not checkable under the reading has ``loglik`` ``-inf``: a reading that cannot
    produce the printed number is not likely. Columns :data:`MEMBER_COLUMNS`."""
    res = audit[(audit.get("kind", "result") == "result")] if "kind" in audit.columns else audit
    role = res["role"].fillna("primary") if "role" in res.columns else pd.Series("primary", index=res.index)
    res = res[role.isin(LIKELIHOOD_ROLES) & res["claim_id"].isin(list(printed))
              & ~res["family"].isin(list(excluded_families))]
    rows = []
    for r in res.itertuples(index=False):
        p, h = printed[r.claim_id]
        centre = p  # the paper's interval is centred on its printed number
        rel = number(r.rel_diff)
        if r.verdict == "not checkable":
            ours = math.nan          # the reading gives no number: it cannot produce the printed one
        else:
            ours = centre + rel * abs(centre) if math.isfinite(rel) and centre != 0 else math.nan
        qtype = quantity_type(columns.get(r.claim_id, ""))
        u_o, u_p = (number(getattr(r, k, 0.0)) for k in ("u_ours", "u_paper"))
        u_o, u_p = (0.0 if not math.isfinite(u) else u for u in (u_o, u_p))
        q = sample_period_s / math.sqrt(12) if qtype == "time" else 0.0
        sigma0 = math.sqrt((u_o / Z95) ** 2 + (u_p / Z95) ** 2 + q * q)
        sigma = math.hypot(sigma0, discrepancy[qtype] * ours) if math.isfinite(ours) else math.nan
        ll = float(interval_loglik(p, h, ours, sigma)) if math.isfinite(ours) else -math.inf
        rows.append({"claim_id": r.claim_id, "family": r.family, "paper": p, "half": h, "ours": ours,
                     "sigma0": sigma0, "delta": discrepancy[qtype], "sigma": sigma, "loglik": ll})
    return pd.DataFrame(rows, columns=MEMBER_COLUMNS)


def claim_columns_of(claims) -> dict[str, str]:
    """``{claim id: the column whose quantity type it has}`` of the value claims, as the audit's margins read it
    (``audit.evaluators.value_column``)."""
    from pdnstudy.audit.evaluators import value_column

    return {c["id"]: value_column(c) for c in claims if c.get("check") == "value"}


def family_terms(members: pd.DataFrame) -> pd.DataFrame:
    """One row per family of a reading's :func:`member_loglik`: ``family, experiment, term`` with ``term`` minus
    the family's log-likelihood (what the reading tables' axis influence and spreads read)."""
    from pdnstudy.plots.figures import experiment_of

    m = members.assign(experiment=members["claim_id"].map(experiment_of), term=-members["loglik"])
    return (m.groupby("family", sort=False).agg(experiment=("experiment", "first"), term=("term", "sum"))
            .reset_index())
