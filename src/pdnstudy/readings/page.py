"""The reading space's report page (``reports/readings.md``) and its lines on the headline, as Markdown.

Every number is read from the reading space's tables (``report_tables`` and the search's row); readings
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
PAGE_TABLES = ("readings", "claim_robustness", "family_robustness", "joint_inconsistency", "readings_search",
               "reading_fit", "seed_replicates", "refutations", "axis_reach")
ROLE_NAMES = {"default": "the default", "one_at_a_time": "one axis at a time", "misreport": "misreport hypotheses",
              "sample": "the balanced sample", "search": "the search"}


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


def _ends(search, alias) -> str:
    """``start → end`` of each climb of the search (``readings_search.csv``'s ``start_ends``), by alias."""
    pairs = [p.split(" > ") for p in str(search.get("start_ends", "") or "").split(" ; ") if " > " in p]
    return ", ".join(f"{alias(a)} → {alias(b)}" for a, b in pairs)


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


def heldout_summary(fit: pd.DataFrame) -> dict:
    """Mean held-out distance of the fit against the default's on the same experiments (NaN without any)."""
    held = fit[fit["heldout_family"].fillna("").astype(str).str.len() > 0]
    return {"n": len(held), "fit": float(held["heldout_distance"].mean()) if len(held) else np.nan,
            "default": float(held["default_heldout_distance"].mean()) if len(held) else np.nan}


def headline_lines(tables: Mapping[str, pd.DataFrame]) -> list[str]:
    """The reading space on the headline: the admissible readings, the default's 'not reproduced' families
    an admissible reading reproduces, the best admissible fit and its held-out score."""
    r, fam, fit, search = (tables["readings"], tables["family_robustness"], tables["reading_fit"],
                           tables["readings_search"].iloc[0])
    c = design_counts(r)
    reached = not_reproduced_reached(fam)
    n_not = int((fam["verdict_default"] == "not reproduced").sum())
    held = heldout_summary(fit)
    in_sample = fit[fit["heldout_family"].fillna("").astype(str).str.len() == 0].set_index("reading_id")["distance"]
    fit_text = (f"The best admissible fit has distance {_num(search['best_distance'])} to the paper (the default "
                f"{_num(in_sample.get(DEFAULT_READING_ID))}); held out one experiment at a time it scores "
                f"{_num(held['fit'])} there, the default {_num(held['default'])}"
                if found(search) else "The search found no admissible reading to fit")
    return [f"Across the readings of what the paper leaves open, {c['admissible']} of {len(r)} readings are "
            f"admissible (the rest contradict the text or are refuted by the paper's own numbers); "
            f"{len(reached)} of the {n_not} families the default does not reproduce are reproduced by an "
            f"admissible reading ({', '.join(f'`{x}`' for x in reached['family']) or 'none'}). {fit_text} "
            "([readings](readings.md)).", ""]


def found(search: pd.Series) -> bool:
    """Whether the search ended at an admissible reading (an inadmissible one has no finite distance)."""
    try:
        return bool(np.isfinite(float(search["best_distance"])))
    except (TypeError, ValueError):
        return False


def pin_lines(pins, readings: pd.DataFrame, refutations: pd.DataFrame, best_id: str) -> list[str]:
    """Per pin (a check's ``implies`` in ``data/readings.yaml``: the axis value the paper's own number
    pins analytically), the paper's number and the default's, and whether the default and the best fit
    take the pinned value (``best_id`` None: there is no fit)."""
    r = readings.set_index("reading_id")
    out = []
    for pin in pins:
        on_default = refutations["reading_id"] == DEFAULT_READING_ID
        row = refutations[on_default & (refutations["check_id"] == pin["check_id"])]
        numbers = (f" (the paper {_num(row['paper'].iloc[0])}, the default {_num(row['reproduced'].iloc[0])})"
                   if len(row) else "")
        takes = {who: r.loc[rid, pin["axis"]] if rid in r.index else None
                 for who, rid in (("the default", DEFAULT_READING_ID), ("the best fit", best_id))}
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
    rob, fam, fit = tables["claim_robustness"], tables["family_robustness"], tables["reading_fit"]
    search, seeds, ref = tables["readings_search"].iloc[0], tables["seed_replicates"], tables["refutations"]
    alias = Aliases(r.set_index("reading_id")["label"].to_dict())
    alias(DEFAULT_READING_ID)
    c = design_counts(r)
    n_seeds = int(seeds["seed"].nunique()) if len(seeds) else 0
    lines = [f"The paper leaves open what {n_axes} axes of `data/readings.yaml` declare (method: "
             "`docs/reading_space.md`). Each value says whether the text states, allows or contradicts it. "
             "The audit ran under " + ", ".join(f"{c[k]} {ROLE_NAMES[k]}" for k in ROLE_NAMES)
             + f", and the default under {n_seeds} Monte Carlo draws (the noise baseline). The headline "
             "verdicts are the default reading's.", ""]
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
    # ---- the fit
    held = fit[fit["heldout_family"].fillna("").astype(str).str.len() > 0].copy()
    in_sample = fit[fit["heldout_family"].fillna("").astype(str).str.len() == 0].set_index("reading_id")
    best = search["best_id"]
    lines += ["## The best admissible fit", "",
              f"The {search['method']} search minimises the distance to the paper (one term per claim family, "
              f"`docs/reading_space.md`) over admissible readings only"
              + (f", climbing from each of the design's {int(search['n_starts'])} best plausible readings at once "
                 f"({_ends(search, alias)}); the best end is the fit"
                 if int(search.get("n_starts", 1) or 1) > 1 else "")
              + f". From {alias(search['start_id'])} "
              f"(distance {_num(search['start_distance'])}) it ran {int(search['rounds'])} round(s) (at most "
              f"{int(search['max_rounds'])}), scored {int(search['n_evaluated'])} readings and ended at "
              f"{alias(best)} (distance {_num(search['best_distance'])}; the default "
              f"{_num(in_sample['distance'].get(DEFAULT_READING_ID))}): "
              + ("no admissible reading: every candidate contradicts the text or is refuted, so there is no "
                 "fit." if not found(search) else
                 "a round without a move, a reading no single-axis change improves (not necessarily the global "
                 "best; every climb ended so)." if bool(search["converged"]) else
                 "the round limit, with a move in every round: a single-axis change may still improve it.")
              + " Held out one experiment at a time (fit on the others, scored on it):", ""]
    if len(held):
        held["reading"] = held["reading_id"].map(alias)
        lines += [markdown_table(held[["heldout_family", "reading", "distance", "heldout_distance",
                                       "default_heldout_distance"]]), ""]
    if pins:
        lines += ["What the paper's own numbers pin, and whether the fit agrees:", "",
                  *pin_lines(pins, r, ref, best if found(search) else None), ""]
    # ---- per family
    f = fam.copy()
    f["reached_by"] = f["reached_by"].map(lambda x: alias(x) if isinstance(x, str) and x else "—")
    lines += ["## Per claim family", "",
              f"Share reproduced among the {int(f['n_admissible'].max()) if len(f) else 0} admissible sampled "
              "readings, the axis whose values change that share most (and by how much), the first admissible "
              "reading that reproduces the family, and the variance of the family's distance over readings "
              "against over draws.", "",
              markdown_table(f[["experiment", "family", "verdict_default", "share_reproduced_admissible",
                                "flipping_axis", "flip_effect", "reached_by", "var_readings", "var_seeds"]]), ""]
    n_dep = int((rob["robustness"] == DEPENDS).sum())
    lines += [f"Per claim (`tables/claim_robustness.csv`): {len(rob) - n_dep} of {len(rob)} result claims keep the "
              f"default's verdict in at least {100 * robust_fraction:g} % of the admissible sampled readings "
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
                     + ", ".join(f"`{a}`" for a in moot) + "; they can still act together with other axes, in "
                     "the sample." if moot else "No axis is moot at the default."), ""]
        gone = reach[reach["value_refuted"].astype(bool)]
        lines += ["Refuted values (every plausible reading with the value is refuted by the paper's own numbers): "
                  + (", ".join(f"`{a}: {v}` ({int(n)})" for a, v, n in zip(gone["axis"], gone["value"],
                                                                             gone["n_plausible"])) or "none")
                  + ".", ""]
        pruned = reach[reach["sample_pruned"].astype(bool)]
        lines += ["Left out of the balanced sample (the design's second stage: values whose one-at-a-time reading "
                  "the paper's own numbers refute): "
                  + (", ".join(f"`{a}: {v}`" for a, v in zip(pruned["axis"], pruned["value"])) or "none") + ".", ""]
    # ---- misreports
    mis = r[r["role"] == "misreport"].copy()
    if len(mis):
        mis["reading"] = mis["reading_id"].map(alias)
        lines += ["## Misreport hypotheses", "",
                  "Values the text contradicts, each run alone on the default: what the paper would show had it "
                  "done this and written otherwise. Never counted as plausible readings.", "",
                  markdown_table(mis[["reading", "label", "n_reproduced", "n_partly", "n_not_reproduced", "distance",
                                      "refuted_by"]]), ""]
    lines += [f"{len(tables['joint_inconsistency'])} pairs of result claims are each reproduced by some admissible "
              "reading but never by the same one (`tables/joint_inconsistency.csv`).", ""]
    lines += [f"![{x}](figures/{x}.png)" for x in figures] + [""]
    return lines + alias.legend()
