"""The reading space's report page (``reports/readings.md``) and its lines on the headline, as Markdown.

Every number is read from the reading space's tables (``report_tables`` and the posterior's); readings
are named by short aliases (``D`` the default, ``R1``, ``R2``, ... in order of first mention) with one
legend at the end of the page.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from pdnstudy.io import markdown_table
from pdnstudy.plots.figures import READING_FIGURE_NAMES
from pdnstudy.readings.fit import seed_flips
from pdnstudy.readings.space import DEFAULT_READING_ID, DEPENDS

#: The tables the page reads (``reports/tables/<name>.csv``).
PAGE_TABLES = ("readings", "claim_robustness", "family_robustness", "joint_inconsistency", "seed_replicates",
               "refutations", "axis_reach", "posterior_axes", "posterior_latent", "posterior_claims",
               "posterior_checks", "posterior_misfit", "sbc")
FMT4 = "{:.4g}"
ROLE_NAMES = {"default": "the default", "one_at_a_time": "one axis at a time", "misreport": "misreport hypotheses",
              "grid": "the posterior's factor grid"}


class Aliases:
    """Short names of readings in order of first mention: ``D`` for the default, then ``R1``, ``R2``, ..."""

    def __init__(self, labels: Mapping[str, str]):
        self.labels, self.names = dict(labels), {DEFAULT_READING_ID: "D"}

    def __call__(self, rid) -> str:
        if not isinstance(rid, str) or not rid:
            return "—"
        if rid not in self.names:
            self.names[rid] = f"R{len(self.names)}"
        return self.names[rid]

    def legend(self) -> list[str]:
        rows = pd.DataFrame([{"alias": a, "reading_id": rid, "label": self.labels.get(rid, "")}
                             for rid, a in self.names.items()])
        return ["## Legend of the readings named on this page", "", markdown_table(rows), ""]


def _num(x, fmt="{:.3g}") -> str:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return "—"
    return fmt.format(v) if np.isfinite(v) else "—"


def design_counts(readings: pd.DataFrame) -> dict[str, int]:
    """Readings per role, and ``admissible`` among the plausible ones (not misreport, not refuted)."""
    counts = {role: int((readings["role"] == role).sum()) for role in ROLE_NAMES}
    counts["admissible"] = int(readings["admissible"].astype(bool).sum())
    return counts


def not_reproduced_reached(family_robustness: pd.DataFrame) -> pd.DataFrame:
    """The families the default does not reproduce that some admissible reading reproduces."""
    f = family_robustness
    return f[(f["verdict_default"] == "not reproduced") & f["reached_by"].fillna("").astype(str).str.len().gt(0)]


def overturned(claims: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The claims whose probability of reproduction the posterior puts against the default's verdict: ``(up,
    down)``, ``p_reproduced_loo >= 0.5`` where the default says not reproduced, and ``< 0.5`` where it says
    reproduced."""
    p = claims["p_reproduced_loo"].astype(float)
    return (claims[(claims["verdict_default"] == "not reproduced") & (p >= 0.5)],
            claims[(claims["verdict_default"] == "reproduced") & (p < 0.5)])


def headline_lines(tables: Mapping[str, pd.DataFrame]) -> list[str]:
    """The reading space on the headline: the admissible readings, the axes the paper's numbers identify, the
    pinned latents and predictive checks, and the verdicts the posterior overturns."""
    r, axes, lat, chk = tables["readings"], tables["posterior_axes"], tables["posterior_latent"], \
        tables["posterior_checks"]
    c = design_counts(r)
    ident = sorted(set(axes.loc[axes["identified"].astype(bool), "axis"]))
    up, down = overturned(tables["posterior_claims"])
    pinned = "; ".join(f"{x.latent} {_num(x.map, FMT4)} {x.unit} (90 % {_num(x.lo90, FMT4)} to {_num(x.hi90, FMT4)})"
                       for x in lat.itertuples(index=False))
    checks = ", ".join(f"`{x.check}` {_num(x.predicted_lo, '{:.4g}')} to {_num(x.predicted_hi, '{:.4g}')} against "
                       f"{_num(x.paper, '{:.4g}')} ({'inside' if x.inside else 'outside'})"
                       for x in chk.itertuples(index=False))
    n_plausible = int((r["role"] != "misreport").sum())  # the denominator of readings.md's admissible count
    return [f"Across the readings of what the paper leaves open, {c['admissible']} of {n_plausible} plausible "
            f"readings are admissible. The paper's printed numbers identify {len(ident)} axes "
            f"({', '.join(f'`{a}`' for a in ident) or 'none'}); they pin {pinned}. With PDN's pinned gains instead "
            f"of the stand-in network the regulation predicts {checks or 'nothing'}. Under the posterior without "
            f"each claim's own family, {len(up)} claims the default does not reproduce are more likely reproduced "
            f"than not ({', '.join(f'`{x}`' for x in up['claim_id']) or 'none'}) and {len(down)} it reproduces are "
            f"more likely not ({', '.join(f'`{x}`' for x in down['claim_id']) or 'none'}) "
            "([readings](readings.md)).", ""]


def posterior_lines(tables: Mapping[str, pd.DataFrame], alias) -> list[str]:
    """The page's first sections: the identified axes, the latents, the predictive checks, how well the most
    likely readings fit, the overturned verdicts and the calibration on synthetic papers."""
    axes, lat, chk, claims, sbc = (tables[k] for k in ("posterior_axes", "posterior_latent", "posterior_checks",
                                                         "posterior_claims", "sbc"))
    top = axes.sort_values("posterior", ascending=False).drop_duplicates("axis").set_index("axis")
    ident = axes[axes["identified"].astype(bool)].drop_duplicates("axis")["axis"]
    lines = ["## What the paper's numbers identify", "",
             "The posterior over the factor grid (`docs/reading_space.md`, \"The posterior\"): the likelihood of every "
             "number the paper prints, to its last printed digit, under each reading; the shared axes' settings "
             "compared with every experiment at its default, each experiment's grid read at the default setting. "
             "An axis is identified when one value holds the stated share of the posterior and the prior gave it "
             "less.", ""]
    if len(ident):
        rows = pd.DataFrame([{"axis": a, "value": top.at[a, "value"], "prior": top.at[a, "prior"],
                              "posterior": top.at[a, "posterior"]} for a in ident])
        lines += [markdown_table(rows), ""]
    else:
        lines += ["No axis is identified.", ""]
    bf = axes[axes["bayes_factor"].notna()]
    if len(bf):
        lines += ["Values the text contradicts (misreport hypotheses), as log10 Bayes factors against the best "
                  "plausible value of their axis, one at a time on the default (negative: the paper's numbers "
                  "favour the plausible value):", "", markdown_table(bf[["axis", "value", "bayes_factor"]]), ""]
    lines += ["## Latents the paper's numbers pin", "",
              "Quantities on a continuum, each with the printed numbers that pin it (`tables/posterior_latent.csv`):",
              "", markdown_table(lat), "",
              "## Predictive checks", "",
              "The regulation with PDN's pinned gains (bypassing the network the stand-in workspace points feed) "
              "predicts PDN's other printed numbers (`tables/posterior_checks.csv`):", "", markdown_table(chk), ""]
    worst = tables["posterior_misfit"]
    if len(worst):
        w = worst.assign(reading=worst["reading_id"].map(alias))
        far = w[w["z"].astype(float) > 3]
        lines += ["## How well the most likely readings fit", "",
                  "Each factor's most likely cell and its worst-fitting numbers: `z` is the distance of ours from "
                  "the printed interval in standard deviations (0 inside). A posterior ranks only the readings it "
                  "has: where `z` stays large, no reading on the grid gives that number, and an axis "
                  "\"identified\" there is the least bad, not a fit (`tables/posterior_misfit.csv`).", "",
                  markdown_table(w[["factor", "reading", "posterior", "claim_id", "paper", "half", "ours", "sigma",
                                    "z"]]), "",
                  f"{len(far)} of {len(w)} of these numbers lie more than 3 standard deviations outside their "
                  "printed interval.", ""]
    up, down = overturned(claims)
    lines += ["## Verdicts the posterior overturns", "",
              "P(reproduced) of each result claim under the posterior computed without its own family "
              "(`tables/posterior_claims.csv`); the headline verdict stays the default's.", ""]
    for name, sub in (("Not reproduced by the default, P ≥ 0.5", up), ("Reproduced by the default, P < 0.5", down)):
        lines += [f"{name}: " + (", ".join(f"`{x.claim_id}` ({_num(x.p_reproduced_loo, '{:.2f}')})"
                                           for x in sub.itertuples(index=False)) or "none") + ".", ""]
    cov = float(sbc["covered"].mean()) if len(sbc) else float("nan")
    lines += ["## Calibration on synthetic papers", "",
              f"{int(sbc['truth_id'].nunique()) if len(sbc) else 0} synthetic papers drawn from the grid (our own "
              "numbers under a known reading, with a paper-sized draw's noise, rounded to the paper's printed "
              f"digits): the credible sets cover the truth in {_num(cov, '{:.0%}')} of {len(sbc)} (axis, paper) "
              "cases (`tables/sbc.csv`).", ""]
    return lines


def most_likely(readings: pd.DataFrame) -> str | None:
    """The admissible reading of largest log-likelihood (None without one)."""
    ok = readings[readings["admissible"].astype(bool) & readings["loglik"].notna()]
    return str(ok.loc[ok["loglik"].astype(float).idxmax(), "reading_id"]) if len(ok) else None


def pin_lines(pins, readings: pd.DataFrame, refutations: pd.DataFrame, best_id: str) -> list[str]:
    """Per pin (a check's ``implies`` in ``data/readings.yaml``: the axis value the paper's own number
    pins analytically), the paper's number and the default's, and whether the default and the most likely
    admissible reading take the pinned value (``best_id`` None: there is none)."""
    r = readings.set_index("reading_id")
    out = []
    for pin in pins:
        on_default = refutations["reading_id"] == DEFAULT_READING_ID
        row = refutations[on_default & (refutations["check_id"] == pin["check_id"])]
        numbers = (f" (the paper {_num(row['paper'].iloc[0])}, the default {_num(row['reproduced'].iloc[0])})"
                   if len(row) else "")
        takes = {who: r.loc[rid, pin["axis"]] if rid in r.index else None
                 for who, rid in (("the default", DEFAULT_READING_ID), ("the most likely reading", best_id))}
        agree = [w for w, v in takes.items() if v == pin["value"]]
        out.append(f"- `{pin['check_id']}`{numbers}: {pin['why']}; it pins `{pin['axis']}: {pin['value']}`, and "
                   + ", ".join(f"{w} takes `{v}`" for w, v in takes.items() if v is not None)
                   + ("; both agree." if len(agree) == 2 else f"; {' and '.join(agree) or 'neither'} agrees."))
    return out


def page_lines(tables: Mapping[str, pd.DataFrame], *, n_axes: int, robust_fraction: float,
               figures=READING_FIGURE_NAMES, pins=()) -> list[str]:
    """The body of ``reports/readings.md`` (method: ``docs/reading_space.md``); ``pins``: the checks'
    ``implies`` of ``data/readings.yaml`` (``check_id``, ``axis``, ``value``, ``why``)."""
    r = tables["readings"]
    rob, fam = tables["claim_robustness"], tables["family_robustness"]
    seeds, ref = tables["seed_replicates"], tables["refutations"]
    alias = Aliases(r.set_index("reading_id")["label"].to_dict())
    alias(DEFAULT_READING_ID)
    c = design_counts(r)
    n_seeds = int(seeds["seed"].nunique()) if len(seeds) else 0
    lines = [f"The paper leaves open what {n_axes} axes of `data/readings.yaml` declare (method: "
             "`docs/reading_space.md`). Each value says whether the text states, allows or contradicts it. "
             "The audit ran under " + ", ".join(f"{c[k]} {ROLE_NAMES[k]}" for k in ROLE_NAMES)
             + f", and the default under {n_seeds} Monte Carlo draws (the noise baseline). The headline "
             "verdicts are the default reading's.", ""]
    lines += posterior_lines(tables, alias)
    # ---- admissibility
    plausible = r[r["role"] != "misreport"]
    refuted = plausible[plausible["refuted_by"].fillna("").astype(str).str.len() > 0]
    by_check = pd.Series([x for v in refuted["refuted_by"] for x in str(v).split(";")], dtype=object).value_counts()
    lines += ["## Admissible readings", "",
              f"{c['admissible']} of {len(plausible)} plausible readings are admissible; {len(refuted)} are refuted "
              "by the paper's own numbers (a check beyond Student's t critical value in standard errors, the "
              "error from the spread over the seed replicates and the paper's printed precision): "
              + (", ".join(f"`{k}` {int(n)}" for k, n in by_check.items()) or "none") + ".", ""]
    checks = ref[ref["reading_id"] == DEFAULT_READING_ID][["check_id", "reproduced", "paper", "se", "z_score",
                                                            "critical", "refuted"]]
    lines += ["The checks on the default:", "", markdown_table(checks), ""]
    # ---- noise baseline
    flips = seed_flips(seeds).set_index("claim_id")["flips"]
    lines += ["## The noise baseline", "",
              f"Under {n_seeds} draws of the Monte Carlo (the default reading each time), {int(flips.sum())} of "
              f"{len(flips)} result claims change verdict: "
              + (", ".join(f"`{x}`" for x in flips[flips].index) or "none")
              + ". A verdict that flips between draws is noise, not reading (`tables/seed_replicates.csv`).", ""]
    if pins:
        lines += ["What the paper's own numbers pin, and whether the default and the most likely reading agree:", "",
                  *pin_lines(pins, r, ref, most_likely(r)), ""]
    # ---- per family
    f = fam.copy()
    f["reached_by"] = f["reached_by"].map(lambda x: alias(x) if isinstance(x, str) and x else "—")
    lines += ["## Per claim family", "",
              f"Share reproduced among the {int(f['n_admissible'].max()) if len(f) else 0} admissible grid "
              "readings, the axis whose values change that share most (and by how much), the first admissible "
              "reading that reproduces the family, and the variance of the family's minus log-likelihood over "
              "readings against over draws.", "",
              markdown_table(f[["experiment", "family", "verdict_default", "share_reproduced_admissible",
                                "flipping_axis", "flip_effect", "reached_by", "var_readings", "var_seeds"]]), ""]
    n_dep = int((rob["robustness"] == DEPENDS).sum())
    lines += [f"Per claim (`tables/claim_robustness.csv`): {len(rob) - n_dep} of {len(rob)} result claims keep the "
              f"default's verdict in at least {100 * robust_fraction:g} % of their admissible grid readings "
              f"or have none; {n_dep} depend on the reading.", ""]
    # ---- what each axis moves on its own
    reach = tables["axis_reach"]
    if len(reach):
        moot = list(dict.fromkeys(reach.loc[reach["axis_moot"].astype(bool), "axis"]))
        per_axis = reach.groupby("axis", sort=False)["n_beyond_noise"].max()
        lines += ["## What each axis moves on its own", "",
                  f"One axis at a time from the default, {int((per_axis > 0).sum())} of {len(per_axis)} axes change "
                  "some result verdict beyond the noise baseline (`tables/axis_reach.csv`: per value, the claims "
                  "changed and their families). "
                  + ("Moot at the default (no value changes a verdict beyond noise): "
                     + ", ".join(f"`{a}`" for a in moot) + "; they can still act together with other axes, on "
                     "the grid." if moot else "No axis is moot at the default."), ""]
        gone = reach[reach["value_refuted"].astype(bool)]
        lines += ["Refuted values (every plausible reading with the value is refuted by the paper's own numbers): "
                  + (", ".join(f"`{a}: {v}` ({int(n)})" for a, v, n in zip(gone["axis"], gone["value"],
                                                                             gone["n_plausible"])) or "none")
                  + ".", ""]
    # ---- misreports
    mis = r[r["role"] == "misreport"].copy()
    if len(mis):
        mis["reading"] = mis["reading_id"].map(alias)
        lines += ["## Misreport hypotheses", "",
                  "Values the text contradicts, each run alone on the default: what the paper would show had it "
                  "done this and written otherwise. Never counted as plausible readings.", "",
                  markdown_table(mis[["reading", "label", "n_reproduced", "n_partly", "n_not_reproduced", "loglik",
                                      "refuted_by"]]), ""]
    lines += [f"{len(tables['joint_inconsistency'])} pairs of result claims are each reproduced by some admissible "
              "reading but never by the same one (`tables/joint_inconsistency.csv`).", ""]
    lines += [f"![{x}](figures/{x}.png)" for x in figures] + [""]
    return lines + alias.legend()
