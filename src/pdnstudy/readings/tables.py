"""The report tables of the reading space: verdicts by reading, robustness per claim and per family, axis
influence, joint inconsistency, refutations and the noise baseline (the posterior's tables:
``pdnstudy.readings.posterior_tables``)."""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from pdnstudy.plots.figures import experiment_of
from pdnstudy.readings.audits import result_claims, result_counts
from pdnstudy.readings.design import design_table
from pdnstudy.readings.fit import (
    admissible,
    contradicted,
    refutations,
    refuted_by,
    seed_audits_of,
    seed_flips,
    seed_replicates,
)
from pdnstudy.readings.likelihood import family_terms
from pdnstudy.readings.space import (
    DEFAULT_READING_ID,
    DEPENDS,
    ROBUST,
    VERDICT_RANK,
    ReadingsError,
    axis_ids,
    full_reading,
)

#: The tables of :func:`report_tables`.
READING_TABLES = ("readings", "claim_robustness", "family_robustness", "axis_influence", "joint_inconsistency",
                  "refutations", "seed_replicates", "axis_reach")
#: The posterior's tables (``pdnstudy.readings.posterior_tables``).
POSTERIOR_TABLES = ("posterior_axes", "posterior_latent", "posterior_claims", "posterior_checks", "posterior_misfit",
                    "sbc")
#: The tables the reading space publishes (``reports/tables/<name>.csv``), in the order the rule writes them.
PUBLISHED_TABLES = READING_TABLES + POSTERIOR_TABLES


# ------------------------------------------------------------------ report tables
def verdict_matrix(audits: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Result verdicts, one row per claim, one column per reading (in the order of ``audits``).

    Claims are in the order of the first audit, then any new ones; a claim a reading did not
    audit is NaN there.
    """
    cols = {}
    for rid, audit in audits.items():
        r = result_claims(audit)
        cols[rid] = pd.Series(r["verdict"].to_numpy(), index=r["claim_id"].to_numpy())
    order = list(dict.fromkeys(itertools.chain.from_iterable(s.index for s in cols.values())))
    return pd.DataFrame(cols).reindex(order)


def readings_table(space: dict, rows: Sequence[dict], audits: Mapping[str, pd.DataFrame],
                   refuted: Mapping[str, Sequence[str]] | None = None,
                   logliks: Mapping[str, float] | None = None) -> pd.DataFrame:
    """``reports/tables/readings.csv``: ``reading_id``, one column per axis (value id), the result
    verdict counts (``n_result, n_reproduced, n_partly, n_not_reproduced, n_not_checkable``),
    then ``role``, ``label``, ``refuted_by`` (check ids, ``;``-joined), ``contradicts`` (its values the
    text contradicts), ``admissible`` (neither) and ``loglik`` (the log-likelihood of the paper's printed
numbers under it, ``likelihood.member_loglik`` summed).
    Readings without an audit are left out."""
    rows = [r for r in rows if r["reading_id"] in audits]
    base = design_table(space, rows)
    counts = pd.DataFrame([result_counts(audits[rid]) for rid in base["reading_id"]])
    refuted, logliks = refuted or {}, logliks or {}
    out = pd.concat([base[["reading_id", *axis_ids(space)]], counts, base[["role", "label"]]], axis=1)
    out["refuted_by"] = [";".join(refuted.get(rid, ())) for rid in out["reading_id"]]
    out["contradicts"] = [";".join(contradicted(space, full_reading(space, r["reading"]))) for r in rows]
    out["admissible"] = [admissible(space, full_reading(space, r["reading"]), refuted.get(r["reading_id"], ()))
                         for r in rows]
    out["loglik"] = [logliks.get(rid, np.nan) for rid in out["reading_id"]]
    return out


NOT_ASSESSED = "no admissible reading"


def axis_effects(reproduced: pd.Series, readings: pd.DataFrame, axes: Sequence[str]) -> tuple[str, dict[str, float]]:
    """How much each axis moves a share: ``reproduced`` (0/1 per reading id) averaged per value of the axis
    (``readings`` indexed by reading id, one column per axis), the effect the spread of those means.
    Returns the axis with the largest effect (``none`` when no axis changes the share) and every effect."""
    effects = {a: float(reproduced.groupby(readings.loc[reproduced.index, a]).mean().agg(np.ptp))
               if len(reproduced) else 0.0 for a in axes}
    top = max(effects, key=lambda a: effects[a]) if effects else None
    return (top if top is not None and effects[top] > 0 else "none"), effects


def claim_robustness(sample: Mapping[str, pd.DataFrame], default_audit: pd.DataFrame, *, threshold: float,
                     admissible_ids: Sequence[str], candidates: Mapping[str, pd.DataFrame],
                     fit: Mapping[str, float], readings: pd.DataFrame | None = None,
                     axes: Sequence[str] = (), scope: Mapping[str, Sequence[str]] | None = None) -> pd.DataFrame:
    """``reports/tables/claim_robustness.csv``, one row per result claim of the default's audit.

    ``n_readings, n_reproduced, fraction_reproduced``: over the grid (``sample``, plausible readings,
    admissible or not; with ``scope``, a claim's own readings among them: its factor's grid and the shared
    settings, ``posterior.claim_scope``); ``n_admissible, n_reproduced_admissible,
    fraction_reproduced_admissible``: over its admissible readings (``admissible_ids``), which alone
    decide ``robustness``: ``robust`` when at least ``threshold`` of them give the default's verdict
    (``fraction_same_as_default``), else ``depends on reading`` (``no admissible reading`` without any).
    ``best_reading_id``: among the admissible ``candidates`` (the design's), the one
    giving the claim its best verdict (reproduced > partly > not reproduced > not checkable), ties
    broken by ``fit`` (higher is better: the log-likelihood), then by order. ``influential_axis``: with
    ``readings`` (``readings_table``) and ``axes``, the axis whose values differ most in the share of
    admissible grid readings reproducing the claim (``none`` when no axis changes it).
    """
    ok = [rid for rid in sample if rid in set(admissible_ids)]
    m = verdict_matrix({"__default__": default_audit, **sample})
    vd_all = m.pop("__default__")
    cand = {rid: a for rid, a in candidates.items() if rid in set(admissible_ids)}
    cm = verdict_matrix(cand).reindex(m.index) if cand else pd.DataFrame(index=m.index)
    order = {rid: i for i, rid in enumerate(cand)}
    values = readings.set_index("reading_id") if readings is not None else None
    recs = []
    for cid in m.index:
        vd = vd_all.get(cid)
        own = [r for r in m.columns if scope is None or r in set(scope.get(cid, ()))]
        mine = [r for r in ok if r in set(own)]
        got, adm = m.loc[cid, own].dropna(), m.loc[cid, mine].dropna() if mine else pd.Series(dtype=object)
        c = cm.loc[cid].dropna() if len(cm.columns) else pd.Series(dtype=object)
        best = (max(c.index, key=lambda r: (VERDICT_RANK.get(c[r], -1), fit.get(r, -np.inf), -order[r]))
                if len(c) else None)
        same = float((adm == vd).mean()) if len(adm) and isinstance(vd, str) else float("nan")
        influential = "none"
        if values is not None and len(adm):
            influential, _ = axis_effects((adm == "reproduced").astype(float), values, axes)
        recs.append({"claim_id": cid, "verdict_default": vd, "n_readings": len(got),
                     "n_reproduced": int((got == "reproduced").sum()),
                     "fraction_reproduced": float((got == "reproduced").mean()) if len(got) else float("nan"),
                     "n_admissible": len(adm), "n_reproduced_admissible": int((adm == "reproduced").sum()),
                     "fraction_reproduced_admissible": (float((adm == "reproduced").mean()) if len(adm)
                                                        else float("nan")),
                     "best_reading_id": best, "verdict_best": c[best] if best is not None else None,
                     "robustness": NOT_ASSESSED if not len(adm) else ROBUST if same >= threshold else DEPENDS,
                     "fraction_same_as_default": same, "influential_axis": influential})
    return pd.DataFrame(recs, columns=CLAIM_ROBUSTNESS_COLUMNS)


CLAIM_ROBUSTNESS_COLUMNS = ["claim_id", "verdict_default", "n_readings", "n_reproduced", "fraction_reproduced",
                            "n_admissible", "n_reproduced_admissible", "fraction_reproduced_admissible",
                            "best_reading_id", "verdict_best", "robustness", "fraction_same_as_default",
                            "influential_axis"]


def family_table(default_audit: pd.DataFrame, audits: Mapping[str, pd.DataFrame], terms: Mapping[str, pd.DataFrame],
                 readings: pd.DataFrame, *, sample_ids: Sequence[str], admissible_ids: Sequence[str],
                 seed_ids: Sequence[str], axes: Sequence[str]) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The reading space per claim family: ``family_robustness.csv`` and ``axis_influence.csv``.

    ``family_robustness``: one row per result family of the default's audit: ``family, experiment,
    verdict_default`` (its family verdict), ``n_admissible`` and ``share_reproduced_admissible`` (the
    admissible grid readings whose family verdict is ``reproduced``), ``flipping_axis`` and
    ``flip_effect`` (the axis whose values differ most in that share, and the difference),
    ``reached_by`` (the first admissible reading of the design reproducing the family; empty when
    none does), ``var_readings`` and ``var_seeds`` (the variance of the family's term, minus its
    log-likelihood, over the admissible grid readings and over the seed replicates with the default: how much
    of the spread is reading and how much is draw).

    ``axis_influence``: ``family, axis, eta2``: the share of the variance of the family's term over
    the admissible grid readings that the axis's values explain (a one-way regression on the axis's
    indicators; each factor's grid is a full product, so each axis's share is read on its own).
    """
    res = result_claims(default_audit)
    fams = res.drop_duplicates("family")
    values = readings.set_index("reading_id")
    ok = [r for r in sample_ids if r in set(admissible_ids)]
    every_ok = [r for r in audits if r in set(admissible_ids)]
    fv = {rid: result_claims(a).drop_duplicates("family").set_index("family")["family_verdict"]
          for rid, a in audits.items()}
    tv = {rid: t.set_index("family")["term"] for rid, t in terms.items()}
    rows, infl = [], []
    for f in fams.itertuples(index=False):
        rep = pd.Series({r: float(fv[r].get(f.family) == "reproduced") for r in ok}, dtype=float)
        flipping, effects = axis_effects(rep, values, axes)
        reached = next((r for r in every_ok if fv[r].get(f.family) == "reproduced"), "")
        term = pd.Series({r: tv[r].get(f.family, np.nan) for r in ok}, dtype=float).dropna()
        seeds = pd.Series({r: tv[r].get(f.family, np.nan) for r in seed_ids if r in tv}, dtype=float).dropna()
        rows.append({"family": f.family, "experiment": experiment_of(f.claim_id),
                     "verdict_default": f.family_verdict, "n_admissible": len(rep),
                     "share_reproduced_admissible": float(rep.mean()) if len(rep) else np.nan,
                     "flipping_axis": flipping,
                     "flip_effect": max(effects.values()) if effects else np.nan, "reached_by": reached,
                     "var_readings": float(term.var(ddof=1)) if len(term) > 1 else np.nan,
                     "var_seeds": float(seeds.var(ddof=1)) if len(seeds) > 1 else np.nan})
        total = float(((term - term.mean()) ** 2).sum()) if len(term) > 1 else 0.0
        for a in axes:
            if total > 0:
                g = values.loc[term.index, a]
                between = float((term.groupby(g).transform("mean") - term.mean()).pow(2).sum())
                eta2 = between / total
            else:
                eta2 = np.nan
            infl.append({"family": f.family, "axis": a, "eta2": eta2})
    return (pd.DataFrame(rows, columns=FAMILY_COLUMNS), pd.DataFrame(infl, columns=["family", "axis", "eta2"]))


FAMILY_COLUMNS = ["family", "experiment", "verdict_default", "n_admissible", "share_reproduced_admissible",
                  "flipping_axis", "flip_effect", "reached_by", "var_readings", "var_seeds"]


def joint_inconsistency(audits: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """``reports/tables/joint_inconsistency.csv``: pairs of result claims that are each reproduced
    by some reading but never by the same reading (the workflow passes the admissible readings).

    Columns ``claim_a, claim_b, n_reproduced_a, n_reproduced_b, reading_a, reading_b`` (the first
    reading, in ``audits`` order, reproducing each). Pairs follow the claim order of
    :func:`verdict_matrix`, ``claim_a`` first.
    """
    m = verdict_matrix(audits)
    rep = (m == "reproduced").to_numpy()              # claims x readings
    both = rep.astype(int) @ rep.T.astype(int)        # readings reproducing both claims
    n = rep.sum(axis=1)
    claims, readings = list(m.index), list(m.columns)
    recs = []
    for i, j in itertools.combinations(range(len(claims)), 2):
        if n[i] and n[j] and not both[i, j]:
            recs.append({"claim_a": claims[i], "claim_b": claims[j], "n_reproduced_a": int(n[i]),
                         "n_reproduced_b": int(n[j]), "reading_a": readings[int(np.argmax(rep[i]))],
                         "reading_b": readings[int(np.argmax(rep[j]))]})
    return pd.DataFrame(recs, columns=["claim_a", "claim_b", "n_reproduced_a", "n_reproduced_b",
                                       "reading_a", "reading_b"])


AXIS_REACH_COLUMNS = ["axis", "value", "text", "reading_id", "n_changed", "n_beyond_noise", "families",
                      "n_plausible", "n_refuted", "value_refuted", "refuted_alone", "axis_moot"]


def _refuted(refuted_by) -> bool:
    """Whether a ``readings.csv`` row's ``refuted_by`` (``;``-joined check ids; empty or NaN: none) names a check."""
    return pd.notna(refuted_by) and len(str(refuted_by)) > 0


def axis_reach(space: dict, table: pd.DataFrame, audits: Mapping[str, pd.DataFrame], flips: pd.DataFrame,
               default_id: str = DEFAULT_READING_ID) -> pd.DataFrame:
    """``reports/tables/axis_reach.csv``: what each axis value moves on its own. One row per reading of
    ``table`` (``readings.csv``) that differs from the default on one axis (roles ``one_at_a_time`` and
    ``misreport``): ``n_changed``, the result claims whose verdict differs from the default's;
    ``n_beyond_noise``, those of them that no seed replicate flips (``fit.seed_flips``' ``flips``);
    ``families``, the claim families of the latter (``;``-joined); ``axis_moot``, whether no value of the
    axis moves a verdict beyond noise (the axis changes nothing at the default: moot there, though it
    may still act together with other axes, on the grid). ``n_plausible`` counts the plausible readings
    of ``table`` (all but the misreport hypotheses) that take the value, ``n_refuted`` those of them the
    paper's own numbers refute (``refuted_by``); ``value_refuted`` when every one is: a refuted value;
    ``refuted_alone`` when the value's own one-at-a-time reading is refuted."""
    base = result_claims(audits[default_id]).set_index("claim_id")
    noisy = set(flips.loc[flips["flips"].astype(bool), "claim_id"]) if len(flips) else set()
    family = base["family"] if "family" in base.columns else pd.Series(base.index, index=base.index)
    axes = axis_ids(space)
    plausible = table[table["role"] != "misreport"]
    default = table.set_index("reading_id").loc[default_id]
    recs = []
    for _, row in table[table["role"].isin(("one_at_a_time", "misreport"))].iterrows():
        moved = [a for a in axes if row[a] != default[a]]
        if len(moved) != 1 or row["reading_id"] not in audits:
            continue
        axis = next(a for a in space["axes"] if a["id"] == moved[0])
        value = next(v for v in axis["values"] if v["id"] == row[moved[0]])
        other = result_claims(audits[row["reading_id"]]).set_index("claim_id")["verdict"]
        common = base.index.intersection(other.index)
        changed = [c for c in common if other[c] != base.loc[c, "verdict"]]
        beyond = [c for c in changed if c not in noisy]
        carrying = plausible[plausible[axis["id"]] == value["id"]]
        n_refuted = sum(_refuted(x) for x in carrying["refuted_by"])
        recs.append({"axis": axis["id"], "value": value["id"], "text": value.get("text", ""),
                     "reading_id": row["reading_id"], "n_changed": len(changed), "n_beyond_noise": len(beyond),
                     "families": ";".join(dict.fromkeys(str(family[c]) for c in beyond)),
                     "n_plausible": len(carrying), "n_refuted": n_refuted,
                     "value_refuted": len(carrying) > 0 and n_refuted == len(carrying),
                     "refuted_alone": row["role"] == "one_at_a_time" and _refuted(row["refuted_by"])})
    out = pd.DataFrame(recs, columns=AXIS_REACH_COLUMNS[:-1])
    moot = out.groupby("axis", sort=False)["n_beyond_noise"].sum() == 0
    out["axis_moot"] = out["axis"].map(moot).astype(bool)
    return out


def report_tables(space: dict, rows: Sequence[dict], audits: Mapping[str, pd.DataFrame], *, settings: Mapping,
                  members: Mapping[str, pd.DataFrame], scope: Mapping[str, Sequence[str]] | None = None,
                  default_id: str = DEFAULT_READING_ID) -> dict[str, pd.DataFrame]:
    """Every table of :data:`READING_TABLES` from the audits of ``rows`` (roles ``default``,
    ``one_at_a_time``, ``misreport``, ``grid``, ``seed``); ``settings`` is config ``readings``, ``members`` each
    reading's ``likelihood.member_loglik`` and ``scope`` each claim's readings (``posterior.claim_scope``).
    Returns ``readings`` (every row but the seed replicates), ``claim_robustness`` and ``family_robustness`` /
    ``axis_influence`` (over the grid's admissible readings), ``joint_inconsistency`` (the admissible
    readings), ``refutations``, ``seed_replicates`` (the noise baseline) and ``axis_reach`` (what each axis
    value moves on its own)."""
    if default_id not in audits:
        raise ReadingsError(f"the default reading {default_id!r} has no audit")
    first = list({r["reading_id"]: r for r in reversed(rows) if r["reading_id"] in audits}.values())[::-1]
    order = list(dict.fromkeys(r["reading_id"] for r in rows if r["reading_id"] in audits))
    first = sorted(first, key=lambda r: order.index(r["reading_id"]))
    seed_audits = seed_audits_of(rows, audits, default_id)
    readings_rows = [r for r in first if r["role"] != "seed"]
    ordered = {r["reading_id"]: audits[r["reading_id"]] for r in readings_rows}
    replicates = seed_replicates(seed_audits)
    ref = refutations(space["checks"], ordered, seed_audits, level=settings["refute_level"])
    refuted = refuted_by(ref)
    terms = {rid: family_terms(members[rid]) for rid in audits if rid in members}
    loglik = {rid: float(members[rid]["loglik"].sum()) for rid in ordered if rid in members}
    table = readings_table(space, readings_rows, ordered, refuted, loglik)
    ok = list(table.loc[table["admissible"].astype(bool), "reading_id"])
    # the plausible readings of the design: the grid's cells (the default, the one-at-a-time readings, which are
    # cells or settings, and the factor grids' crossings); the misreport hypotheses are not on the grid
    grid = {r["reading_id"]: audits[r["reading_id"]] for r in readings_rows if r["role"] != "misreport"}
    axes = axis_ids(space)
    robustness = claim_robustness(grid, audits[default_id], threshold=settings["robust_fraction"],
                                  admissible_ids=ok, candidates=ordered, fit=loglik, readings=table, axes=axes,
                                  scope=scope)
    seed_ids = [default_id, *(r["reading_id"] for r in first if r["role"] == "seed")]
    families, influence = family_table(audits[default_id], ordered, terms, table, sample_ids=list(grid),
                                       admissible_ids=ok, seed_ids=seed_ids, axes=axes)
    return {"readings": table, "claim_robustness": robustness, "family_robustness": families,
            "axis_influence": influence,
            "joint_inconsistency": joint_inconsistency({rid: ordered[rid] for rid in ok}),
            "refutations": ref, "seed_replicates": replicates,
            "axis_reach": axis_reach(space, table, ordered, seed_flips(replicates), default_id)}
