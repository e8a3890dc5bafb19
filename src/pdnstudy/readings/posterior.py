"""A factorised posterior over the readings of the paper, computed exhaustively on its grid
(docs/reading_space.md, "The posterior").

The experiments share only the calibration and the networks: an axis that a stage upstream of the experiments
reads (the workspace, the calibration, the networks) or that every experiment reads (the plant, the
simulation, the controllers, the metrics) is **shared**; every other axis belongs to the one experiment whose
stages (or audited definitions) read it, its **factor** (``regulation``, ``montecarlo``, ``disturbance``,
``tracking``). The likelihood of a reading then factorises:

``L(c, g_1, ..., g_E) = L_shared(c) * prod_e L_e(c, g_e)``

with ``c`` the shared axes' values (a **setting**) and ``g_e`` factor ``e``'s. The **grid**: at the default
setting, every factor's full product of its plausible values (:func:`factor_grid`); the other settings are
the shared axes' plausible values one at a time around the default (their product, thousands of calibrations,
is not run), each with every factor at its default. The prior is uniform over the settings and, given a
setting, over each factor's grid. The settings are compared with every factor at its default
(:func:`combine`): ``P(c) ∝ pi(c) L_shared(c) prod_e L_e(c, g0)``; within a factor and setting,
``P(g | c) ∝ pi(g | c) L_e(c, g)``, and a factor's marginals and claims are read at the default setting, the only
one where its grid is whole (summing the default's whole grids against the other settings' single cells would
favour the default by construction). A cell's likelihood is read from the audit of the reading that sets ``c``
and ``g_e`` with every other axis at its default: factor ``e``'s claims depend on nothing else (checked on the
one-at-a-time readings, :func:`factorisation_violations`).

A family's log-likelihood is the sum of its members' (``pdnstudy.readings.likelihood``). The probability that
a claim is reproduced (:func:`claim_probabilities`) is computed without its own family's likelihood (no
circularity). A value the text contradicts is never on the grid: its **Bayes factor** against the best
plausible value of its axis, each one at a time on the default, is reported (:func:`bayes_factors`).
Pure functions over audits, family log-likelihoods and the axis file.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
from scipy.special import logsumexp

from pdnstudy.readings.design import plausible_values
from pdnstudy.readings.space import DEFAULT_READING_ID, axis_ids, canonical_reading, full_reading, reading_id

#: The factor of the axes every experiment depends on (the calibration, networks, plant and simulation).
SHARED = "shared"
#: The experiment factors and the report categories of their claims (``pdnstudy.plots.figures.experiment_of``);
#: a result claim of another category (the calibration and networks) belongs to the shared factor.
FACTORS = {"regulation": "3 Regulation", "montecarlo": "4 Monte Carlo", "disturbance": "5 Disturbance",
           "tracking": "6 Tracking"}
#: The audited definitions (config ``definitions``) and the factor whose claims each changes.
DEFINITION_FACTOR = {"settling": "montecarlo", "e_final": "montecarlo", "ranking": "montecarlo",
                     "pooled": "montecarlo", "percent_of": "montecarlo", "torque_instant": "regulation",
                     "regulation_L2": "regulation", "tracking_L2": "tracking", "tracking_error": "tracking",
                     "energy": "tracking", "calibrated": SHARED}
CELL_COLUMNS = ["factor", "setting", "reading_id", "prior"]
#: The spawn-key entry of the synthetic papers' draws (``numpy.random.SeedSequence(seed, spawn_key=(5,))``).
POSTERIOR_STREAM = 5


def claim_factor(category: str) -> str:
    """The factor of a claim of report category ``category``."""
    return next((f for f, cat in FACTORS.items() if cat == category), SHARED)


# ------------------------------------------------------------------ the grid
def factor_grid(space: dict, factor_of: Mapping[str, str]) -> dict[str, list[dict]]:
    """``{factor: readings}``: per experiment factor, the product of its axes' plausible values, every other
    axis at its default (canonical readings, without duplicates, the default first)."""
    out: dict[str, list[dict]] = {}
    by_id = {a["id"]: a for a in space["axes"]}
    for factor in FACTORS:
        axes = [a for a in axis_ids(space) if factor_of.get(a) == factor]
        seen, readings = set(), []
        for combo in itertools.product(*(plausible_values(by_id[a]) for a in axes)):
            r = canonical_reading(space, dict(zip(axes, combo)))
            key = tuple(sorted(r.items()))
            if key not in seen:
                seen.add(key)
                readings.append(r)
        out[factor] = readings
    return out


def settings(space: dict, factor_of: Mapping[str, str]) -> list[dict]:
    """The shared axes' settings on the grid: the default, then each plausible non-default value of each shared
    axis one at a time."""
    out = [canonical_reading(space, {})]
    for a in space["axes"]:
        if factor_of.get(a["id"]) != SHARED:
            continue
        for v in plausible_values(a):
            if v:
                out.append(canonical_reading(space, {a["id"]: v}))
    return out


def grid_cells(space: dict, factor_of: Mapping[str, str], available: Sequence[str] | None = None) -> pd.DataFrame:
    """The grid as cells ``factor, setting, reading_id, prior`` (:data:`CELL_COLUMNS`): at the default setting
    one cell per reading of each factor's :func:`factor_grid`, each ``1 / n``; at every other setting one cell
    per factor, its own reading, prior 1. A reading not in ``available`` (its config cannot run) is left out,
    and the priors are over what remains."""
    ok = None if available is None else set(available)
    grid = factor_grid(space, factor_of)
    rows = []
    for s in settings(space, factor_of):
        sid = reading_id(space, s)
        if ok is not None and sid not in ok:
            continue
        for factor in FACTORS:
            ids = ([reading_id(space, r) for r in grid[factor]] if sid == DEFAULT_READING_ID else [sid])
            ids = [i for i in ids if ok is None or i in ok]
            rows += [{"factor": factor, "setting": sid, "reading_id": i, "prior": 1.0 / len(ids)} for i in ids]
    return pd.DataFrame(rows, columns=CELL_COLUMNS)


# ------------------------------------------------------------------ combining the factors
def family_loglik(members: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """``readings x families`` of the sum of each family's member log-likelihoods (``likelihood.member_loglik``
    per reading); a family without members in a reading is NaN there."""
    return pd.DataFrame({rid: m.groupby("family", sort=False)["loglik"].sum() for rid, m in members.items()}).T


def _ll(table: pd.DataFrame, ids, families) -> np.ndarray:
    """The summed log-likelihood of ``families`` under each reading of ``ids``; a family a reading's audit does not
    score (no member) is ``-inf`` there: the reading does not give that number."""
    cols = [f for f in families if f in table.columns]
    if not cols:
        return np.zeros(len(ids))
    sub = table.reindex(index=list(ids), columns=cols)
    return sub.fillna(-np.inf).to_numpy(float).sum(axis=1)


def informative(loglik: pd.DataFrame) -> pd.DataFrame:
    """The families of :func:`family_loglik` with a finite log-likelihood under at least one reading: a number no
    reading gives at all (censored or not checkable everywhere) says nothing about which reading is right."""
    finite = np.isfinite(loglik.to_numpy(float)).any(axis=0)
    return loglik.loc[:, finite]


def combine(cells: pd.DataFrame, loglik: pd.DataFrame, family_factor: Mapping[str, str],
            drop: Sequence[str] = ()) -> tuple[pd.Series, pd.Series]:
    """The posterior on the grid: ``(P(setting), P(cell | setting))``, the second aligned with ``cells`` (within
    each factor and setting its cells' posterior, summing to 1). ``loglik``: :func:`family_loglik`;
    ``family_factor``: each family's factor; ``drop``: families left out of the likelihood.

    The settings are compared with every factor at its default: ``P(c) ∝ pi(c) L_shared(c) prod_e L_e(c, g0)``,
    each read from the setting's own reading. Only the default setting holds each factor's whole grid;
    comparing its sums over those grids with the other settings' single cells would favour the default by
    construction (its best cells' fit is not available to the others). Within a factor and a setting,
    ``P(g | c) ∝ pi(g | c) L_e(c, g)``; a factor with likelihood 0 under every cell there has mass 0."""
    keep = {f: fac for f, fac in family_factor.items() if f not in set(drop)}
    setting_ids = list(dict.fromkeys(cells["setting"]))
    log_p = pd.Series(-math.log(len(setting_ids)), index=setting_ids)
    log_p += _ll(loglik, setting_ids, list(keep))      # every family at the setting's own reading
    total = logsumexp(log_p.to_numpy())
    if not math.isfinite(total):
        raise ValueError("the posterior is empty: every setting of the grid has likelihood 0 (a printed number "
                         "no reading can produce within its uncertainty)")
    p_setting = np.exp(log_p - total)
    cell_log = np.log(cells["prior"].to_numpy(float))
    for factor in FACTORS:
        fams = [f for f, fac in keep.items() if fac == factor]
        inside = (cells["factor"] == factor).to_numpy()
        cell_log[inside] += _ll(loglik, cells.loc[inside, "reading_id"], fams)
    cell_log = pd.Series(cell_log, index=cells.index)
    log_z = cell_log.groupby([cells["factor"], cells["setting"]]).transform(lambda x: logsumexp(x.to_numpy()))
    z = log_z.to_numpy()
    with np.errstate(invalid="ignore"):
        given = np.where(np.isfinite(z), np.exp(cell_log.to_numpy() - z), 0.0)
    return p_setting, pd.Series(given, index=cells.index)


def axis_masses(space: dict, factor_of: Mapping[str, str], cells: pd.DataFrame, p_setting: pd.Series,
                p_given: pd.Series, readings: Mapping[str, Mapping[str, int]]) -> dict[str, np.ndarray]:
    """``{axis: mass per value}`` of a distribution on the grid (:func:`combine`'s pair): a shared axis's over the
    settings; a factor's axis over that factor's cells **at the default setting** (``P(g | c0)``: the only
    setting where a factor's grid is whole; elsewhere its axes sit at their defaults by construction of the
    grid, not by evidence). ``readings``: each reading id's ``{axis: value index}``."""
    out = {}
    at_default = (cells["setting"] == DEFAULT_READING_ID).to_numpy()
    for a in space["axes"]:
        mass = np.zeros(len(a["values"]))
        fac = factor_of.get(a["id"], SHARED)
        if fac == SHARED:
            for sid, p in p_setting.items():
                mass[full_reading(space, readings[sid])[a["id"]]] += p
        else:
            inside = (cells["factor"] == fac).to_numpy() & at_default
            for rid, p in zip(cells.loc[inside, "reading_id"], np.asarray(p_given)[inside]):
                mass[full_reading(space, readings[rid])[a["id"]]] += p
        out[a["id"]] = mass
    return out


def credible_set(mass: np.ndarray, level: float) -> list[int]:
    """The fewest values whose mass reaches ``level`` (largest first; ties by value order)."""
    order = sorted(range(len(mass)), key=lambda i: (-mass[i], i))
    out, total = [], 0.0
    for i in order:
        out.append(i)
        total += mass[i]
        if total >= level - 1e-12:
            break
    return sorted(out)


def identified(prior: np.ndarray, post: np.ndarray, mass: float) -> bool:
    """An axis the paper's numbers identify: one value holds at least ``mass`` of the posterior, and the prior
    gave that value less (a posterior that only keeps the prior's own favourite identifies nothing)."""
    top = int(np.argmax(post))
    return bool(post[top] >= mass and prior[top] < mass)


# ------------------------------------------------------------------ verdicts as probabilities
def claim_probabilities(cells: pd.DataFrame, loglik: pd.DataFrame, family_factor: Mapping[str, str],
                        verdicts: pd.DataFrame, claims: pd.DataFrame) -> pd.Series:
    """``P(reproduced)`` of every result claim under the posterior without its own family's likelihood.

    ``verdicts``: readings x claims (``tables.verdict_matrix``); ``claims``: ``claim_id, family, factor``. A
    shared claim is read over the settings; a claim of factor ``e`` over ``e``'s cells at the default setting,
    where its marginals are read (:func:`axis_masses`)."""
    out = {}
    at_default = cells["setting"] == DEFAULT_READING_ID
    for fam, sub in claims.groupby("family", sort=False):
        p_setting, p_given = combine(cells, loglik, family_factor, drop=[fam])
        for r in sub.itertuples(index=False):
            if r.claim_id not in verdicts.columns:
                out[r.claim_id] = math.nan
                continue
            if r.factor == SHARED:
                ids, w = list(p_setting.index), p_setting.to_numpy()
            else:
                inside = (cells["factor"] == r.factor) & at_default
                ids, w = list(cells.loc[inside, "reading_id"]), p_given[inside].to_numpy()
            hit = verdicts.reindex(ids)[r.claim_id].eq("reproduced").to_numpy(float)
            out[r.claim_id] = float(np.sum(w * hit)) if w.sum() > 0 else math.nan
    return pd.Series(out, dtype=float)


def bayes_factors(space: dict, totals: Mapping[str, float], rows: Sequence[Mapping]) -> dict[tuple[str, int], float]:
    """``{(axis, value): log10 Bayes factor}`` of each contradicted value against the best plausible value of
    its axis, each read one at a time on the default (``totals``: each reading's total log-likelihood over
    every family in the likelihood; ``rows``: the design's rows, whose one-at-a-time and misreport readings
    are looked up). ``±inf`` where one side has likelihood 0; NaN where a reading has no audit or both are 0."""
    one = {}
    for r in rows:
        moved = [a for a, v in r["reading"].items() if v]
        if r["role"] in ("one_at_a_time", "misreport") and len(moved) == 1:
            one[(moved[0], int(r["reading"][moved[0]]))] = r["reading_id"]
    out = {}
    for a in space["axes"]:
        plaus = [totals.get(DEFAULT_READING_ID if v == 0 else one.get((a["id"], v)), math.nan)
                 for v in plausible_values(a)]
        best = max((x for x in plaus if math.isfinite(x)), default=math.nan)
        for v, val in enumerate(a["values"]):
            if val.get("text") != "contradicts":
                continue
            x = totals.get(one.get((a["id"], v)), math.nan)
            if math.isfinite(x) and math.isfinite(best):
                out[(a["id"], v)] = (x - best) / math.log(10)
            elif math.isfinite(x) and best == -math.inf:
                out[(a["id"], v)] = math.inf      # every plausible value is impossible, the contradicted one is not
            elif x == -math.inf and math.isfinite(best):
                out[(a["id"], v)] = -math.inf
            else:
                out[(a["id"], v)] = math.nan
    return out


def _same_number(x, y) -> bool:
    """Two full-precision values (``rel_diff``) equal, both missing included."""
    try:
        x, y = float(x), float(y)
    except (TypeError, ValueError):
        return str(x) == str(y)
    return (math.isnan(x) and math.isnan(y)) or x == y


def factorisation_violations(space: dict, factor_of: Mapping[str, str], rows: Sequence[Mapping],
                             audits: Mapping[str, pd.DataFrame], claim_factor_of: Mapping[str, str]) -> list[str]:
    """The one-at-a-time readings of a factor's axis that change a result claim outside that factor (its verdict,
    its reproduced value or its full-precision ``rel_diff`` against the default's; ``claim_factor_of``: the
    result claims' factors): each one a place where the factorisation would be wrong."""
    base = audits[DEFAULT_READING_ID].set_index("claim_id")
    out = []
    for r in rows:
        moved = [a for a, v in r["reading"].items() if v]
        if r["role"] not in ("one_at_a_time", "misreport") or len(moved) != 1 or r["reading_id"] not in audits:
            continue
        fac = factor_of.get(moved[0], SHARED)
        if fac == SHARED:
            continue
        a = audits[r["reading_id"]].set_index("claim_id")
        common = [c for c in a.index if c in base.index and c in claim_factor_of and claim_factor_of[c] != fac]
        changed = [c for c in common if str(a.at[c, "verdict"]) != str(base.at[c, "verdict"])
                   or str(a.at[c, "reproduced_value"]) != str(base.at[c, "reproduced_value"])
                   or not _same_number(a.at[c, "rel_diff"] if "rel_diff" in a.columns else math.nan,
                                       base.at[c, "rel_diff"] if "rel_diff" in base.columns else math.nan)]
        if changed:
            out.append(f"{r['reading_id']} ({moved[0]}, factor {fac}) changes {', '.join(changed[:5])}")
    return out


# ------------------------------------------------------------------ the published tables
def claim_scope(cells: pd.DataFrame, claims: pd.DataFrame) -> dict[str, list[str]]:
    """``{claim id: reading ids}``: the readings that can move a claim, its factor's cells and the settings
    (a shared claim: the settings)."""
    settings_ids = list(dict.fromkeys(cells["setting"]))
    by_factor = {f: list(dict.fromkeys(cells.loc[cells["factor"] == f, "reading_id"])) for f in FACTORS}
    return {r.claim_id: list(dict.fromkeys(by_factor.get(r.factor, []) + settings_ids))
            for r in claims.itertuples(index=False)}


def family_factors(claims: pd.DataFrame) -> dict[str, str]:
    """``{family: factor}`` (a family's members share their experiment)."""
    return dict(zip(claims["family"], claims["factor"]))


def axis_table(space: dict, prior: Mapping[str, np.ndarray], post: Mapping[str, np.ndarray],
               bf: Mapping[tuple[str, int], float], *, identified_mass: float) -> pd.DataFrame:
    """``posterior_axes.csv``: ``axis, value, text, prior, posterior, bayes_factor`` (log10, contradicted values
    only), ``identified`` (the axis's, on each of its rows)."""
    rows = []
    for a in space["axes"]:
        ident = identified(prior[a["id"]], post[a["id"]], identified_mass)
        for v, val in enumerate(a["values"]):
            rows.append({"axis": a["id"], "value": val["id"], "text": val.get("text", ""),
                         "prior": float(prior[a["id"]][v]), "posterior": float(post[a["id"]][v]),
                         "bayes_factor": bf.get((a["id"], v), math.nan), "identified": ident})
    return pd.DataFrame(rows, columns=["axis", "value", "text", "prior", "posterior", "bayes_factor", "identified"])


def synthetic_loglik(members: pd.DataFrame, paper: Mapping[str, float]) -> pd.DataFrame:
    """``readings x families`` of the log-likelihood of synthetic printed numbers ``paper`` (``{claim id: p}``):
    every reading's member rows (``members``: one long table with ``reading_id``) re-scored against them (their
    ``sigma`` does not depend on the printed number: ``likelihood.member_loglik``)."""
    from pdnstudy.readings.likelihood import interval_loglik

    m = members[members["claim_id"].isin(list(paper))]
    p = m["claim_id"].map(paper).to_numpy(float)
    ours = m["ours"].to_numpy(float)
    ll = interval_loglik(p, m["half"].to_numpy(float), ours, m["sigma"].to_numpy(float))
    ll = np.where(np.isfinite(ours), ll, -np.inf)
    return (m.assign(loglik=ll).groupby(["reading_id", "family"], sort=False)["loglik"].sum().unstack("family"))


def sbc(space: dict, factor_of: Mapping[str, str], cells: pd.DataFrame, members: pd.DataFrame,
        family_factor: Mapping[str, str], readings: Mapping[str, Mapping[str, int]], *, n_papers: int,
        level: float, rng: np.random.Generator) -> pd.DataFrame:
    """Simulation-based calibration on synthetic papers, one check per marginal :func:`axis_masses` reports.

    ``n_papers`` truths drawn from the prior over the settings (each factor's cell given it) check the shared
    axes; ``n_papers`` more drawn from the prior at the default setting check the factors' axes (their marginals
    are read there). Each truth's numbers are drawn as the likelihood models them (``y ~ N(ours, sigma)`` of the
    truth's reading, rounded to the paper's printed unit ``2 h``) and the posterior is recomputed on them. One
    row per truth and axis with more than one value on the grid: ``truth_id, axis, truth, map, covered`` (the
    truth in the ``level`` credible set, :func:`credible_set`)."""
    setting_ids = list(dict.fromkeys(cells["setting"]))
    by_id = {a["id"]: a for a in space["axes"]}
    on_grid = {a: sorted({full_reading(space, readings[r])[a] for r in cells["reading_id"]}) for a in by_id}
    first = members.drop_duplicates("claim_id").set_index("claim_id")
    by_key = members.set_index(["reading_id", "claim_id"])
    rows = []
    for k in range(2 * n_papers):
        shared_check = k < n_papers
        sid = setting_ids[int(rng.integers(len(setting_ids)))] if shared_check else DEFAULT_READING_ID
        truth = {SHARED: sid}
        for factor in FACTORS:
            sub = cells[(cells["factor"] == factor) & (cells["setting"] == sid)]
            if len(sub):
                truth[factor] = sub["reading_id"].iloc[int(rng.choice(len(sub), p=sub["prior"] / sub["prior"].sum()))]
        paper = {}
        for cid, fam in first["family"].items():
            rid = truth.get(family_factor.get(fam, SHARED), sid)
            if (rid, cid) not in by_key.index:
                continue
            r = by_key.loc[(rid, cid)]
            if not np.isfinite(r["ours"]):
                continue
            y = r["ours"] + rng.normal(0.0, r["sigma"]) if r["sigma"] > 0 else r["ours"]
            paper[cid] = float(np.round(y / (2 * r["half"])) * 2 * r["half"])
        ll = synthetic_loglik(members, paper)
        p_setting, p_given = combine(cells, informative(ll), family_factor)
        post = axis_masses(space, factor_of, cells, p_setting, p_given, readings)
        for a, values in on_grid.items():
            fac = factor_of.get(a, SHARED)
            if len(values) < 2 or (fac == SHARED) != shared_check:
                continue
            t = full_reading(space, readings[truth[fac]])[a]
            mass = post[a]
            rows.append({"truth_id": k, "axis": a, "truth": by_id[a]["values"][t]["id"],
                         "map": by_id[a]["values"][int(np.argmax(mass))]["id"],
                         "covered": t in credible_set(mass, level)})
    return pd.DataFrame(rows, columns=["truth_id", "axis", "truth", "map", "covered"])


MISFIT_COLUMNS = ["factor", "reading_id", "posterior", "claim_id", "paper", "half", "ours", "sigma", "z"]


def misfit(cells: pd.DataFrame, p_setting: pd.Series, p_given: pd.Series, members: Mapping[str, pd.DataFrame],
           family_factor: Mapping[str, str], top: int) -> pd.DataFrame:
    """``posterior_misfit.csv``: how well the most likely cell of each factor (at the default setting, where its
    marginals are read; the shared factor's most likely setting) fits the numbers it is scored on, its ``top``
    worst members: ``z`` the distance of our value from the printed interval in units of ``sigma`` (0 inside,
    ``inf`` where we give no number). A posterior can only rank the readings it has; a large ``z`` on its best
    cell says that no reading on the grid gives that number (a value can then be "identified" as merely the
    least bad). Columns :data:`MISFIT_COLUMNS`."""
    best = {SHARED: (str(p_setting.idxmax()), float(p_setting.max()))}
    at_default = cells["setting"] == DEFAULT_READING_ID
    for factor in FACTORS:
        inside = (cells["factor"] == factor) & at_default
        if inside.any():
            i = p_given[inside].idxmax()
            best[factor] = (str(cells.at[i, "reading_id"]), float(p_given[i]))
    rows = []
    for factor, (rid, p) in best.items():
        m = members.get(rid)
        if m is None:
            continue
        m = m[m["family"].map(lambda f: family_factor.get(f, SHARED)) == factor]
        ours = m["ours"].to_numpy(float)
        gap = np.abs(ours - m["paper"].to_numpy(float)) - m["half"].to_numpy(float)
        with np.errstate(divide="ignore", invalid="ignore"):
            z = np.where(gap > 0, gap / m["sigma"].to_numpy(float), 0.0)
        z = np.where(np.isfinite(ours) & ~np.isnan(z), z, np.inf)
        m = m.assign(z=z).sort_values("z", ascending=False, kind="stable").head(top)
        rows += [{"factor": factor, "reading_id": rid, "posterior": p, "claim_id": r.claim_id, "paper": r.paper,
                  "half": r.half, "ours": r.ours, "sigma": r.sigma, "z": r.z} for r in m.itertuples(index=False)]
    return pd.DataFrame(rows, columns=MISFIT_COLUMNS)


def posterior_tables(space: dict, factor_of: Mapping[str, str], rows: Sequence[Mapping],
                     audits: Mapping[str, pd.DataFrame], members: Mapping[str, pd.DataFrame], claims: pd.DataFrame,
                     settings: Mapping, rng: np.random.Generator) -> dict[str, pd.DataFrame]:
    """``posterior_axes``, ``posterior_claims`` (``claim_id, family, verdict_default, p_reproduced_loo``),
    ``posterior_misfit`` (:func:`misfit`) and ``sbc`` of the grid (``settings``: config ``readings.posterior``),
    with the grid's ``cells``, the posterior's ``p_setting`` / ``p_given`` and the ``uninformative`` families
    (no reading gives their number, :func:`informative`). ``claims``:
    ``claim_id, family, factor`` of the result claims."""
    from pdnstudy.readings.tables import verdict_matrix

    readings = {r["reading_id"]: r["reading"] for r in rows}
    cells = grid_cells(space, factor_of, available=[rid for rid in audits if rid in readings])
    on_grid = list(dict.fromkeys([*cells["reading_id"], *cells["setting"]]))
    scored = family_loglik({rid: members[rid] for rid in on_grid if rid in members})
    loglik = informative(scored)
    fam_factor = family_factors(claims)
    p_setting, p_given = combine(cells, loglik, fam_factor)
    prior_setting = pd.Series(1.0 / len(p_setting), index=p_setting.index)
    prior = axis_masses(space, factor_of, cells, prior_setting, cells["prior"], readings)
    post = axis_masses(space, factor_of, cells, p_setting, p_given, readings)
    totals = {rid: float(m["loglik"].sum()) for rid, m in members.items()}
    bf = bayes_factors(space, totals, rows)
    axes = axis_table(space, prior, post, bf, identified_mass=settings["identified_mass"])
    verdicts = verdict_matrix({rid: audits[rid] for rid in on_grid}).T
    p_loo = claim_probabilities(cells, loglik, fam_factor, verdicts, claims)
    default = audits[DEFAULT_READING_ID].set_index("claim_id")["verdict"]
    claims_table = pd.DataFrame({"claim_id": claims["claim_id"], "family": claims["family"],
                                 "verdict_default": claims["claim_id"].map(default),
                                 "p_reproduced_loo": claims["claim_id"].map(p_loo)})
    long = pd.concat([m.assign(reading_id=rid) for rid, m in members.items() if rid in set(on_grid)],
                     ignore_index=True)
    calib = sbc(space, factor_of, cells, long, fam_factor, readings, n_papers=int(settings["sbc_papers"]),
                level=float(settings["credible"]), rng=rng)
    worst = misfit(cells, p_setting, p_given, members, fam_factor, int(settings["misfit_top"]))
    return {"posterior_axes": axes, "posterior_claims": claims_table, "sbc": calib, "posterior_misfit": worst,
            "cells": cells, "p_setting": p_setting, "p_given": p_given,
            "uninformative": sorted(set(scored.columns) - set(loglik.columns))}
