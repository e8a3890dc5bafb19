"""Tests for pdnstudy.report.pages (findings, render) and pdnstudy.audit.sensitivity.sensitivity_table,
on small synthetic audit tables."""

import re

import pandas as pd
import pytest

from pdnstudy.audit.sensitivity import sensitivity_table
from pdnstudy.report import pages as RP

KIND_OF = {"inconsistent in paper": "consistency", "consistent": "consistency", "as configured": "setup",
           "differs": "setup"}


def make_audit(rows):
    """rows: (claim_id, paper_value, reproduced_value, verdict); the kind follows the verdict."""
    return pd.DataFrame([{"claim_id": c, "section": "4.1", "quantity": f"q of {c}", "paper_value": p,
                          "reproduced_value": r, "unit": "u", "verdict": v, "note": f"note on {c}",
                          "kind": "setup" if c == "fig1b_points" else KIND_OF.get(v, "result")}
                         for c, p, r, v in rows])


AUDIT = make_audit([
    ("reg_tau1_final_vs_gravity", -2.9, -22.9, "inconsistent in paper"),
    ("reg_tau1_final_PD_PDN", -2.9, "PD -22.92; PDN -22.92", "not reproduced"),
    ("reg_tau1_final_Tanh", -22.9, -22.91, "reproduced"),
    ("reg_L2_PD", 30.1, 36.6, "partly"),
    ("reg_tau2_peak_PDN", 14.0, 23.5, "not reproduced"),
    ("trk_L2_PDN_pct", 80.0, 101.0, "not reproduced"),
    ("mc1_ISE_Tanh_median", 3573.0, 3600.0, "reproduced"),
    ("fig1b_points", "n/a", "100", "not checkable"),
    ("cfg_PD_kp1", 157, 157, "as configured"),
])


# ------------------------------------------------------------------ findings
def test_findings_fills_placeholders():
    templates = ["ours {reg_L2_PD}, paper {reg_L2_PD:paper}, verdict {reg_L2_PD:verdict}.",
                 "no placeholder at all."]
    out = RP.findings(AUDIT, templates)
    assert out == ["ours 36.6, paper 30.1, verdict partly.", "no placeholder at all."]


def test_findings_drops_sentence_naming_missing_claim():
    templates = ["first {reg_L2_PD}.", "second {no_such_claim} and {reg_L2_PD}.",
                 "third {reg_tau2_peak_PDN:paper}."]
    assert RP.findings(AUDIT, templates) == ["first 36.6.", "third 14.0."]


def test_default_findings_keep_only_complete_sentences(paper_cfg):
    """With the default sentences, AUDIT completes only the τ1 sentence and the τ2-peak sentence."""
    settings = RP.report_settings(paper_cfg)
    out = RP.findings(AUDIT, settings=settings)
    assert len(out) == 2
    s1, s2 = out
    assert s1.startswith("The text's steady torque")
    assert "-22.9 N m (inconsistent in paper)" in s1
    assert "(PD -22.92; PDN -22.92; Tanh -22.91 N m)" in s1 and "is not reproduced." in s1
    assert s2.startswith("The Gaussian network") and "τ2 to 23.5 N m" in s2 and "paper 14.0 N m" in s2
    assert "at (−40°, 120°) the PDN" in s2 and "(limit 15 N m" in s2 and "σ1 = 7.8°" in s2
    assert not any("{" in s or "}" in s for s in out)
    # adding the missing claims of the tracking sentence brings it back, in template order
    owl = next(t for t in RP.FINDINGS if "Owl tracking" in t)
    missing = set(re.findall(r"\{(\w+)", owl)) - set(AUDIT["claim_id"])
    assert missing
    extra = make_audit([(c, 1.0, 2.0, "partly") for c in sorted(missing)])
    out2 = RP.findings(pd.concat([AUDIT, extra], ignore_index=True), settings=settings)
    assert len(out2) == 3 and out2[0] == s1 and out2[2] == s2
    assert out2[1].startswith("Owl tracking") and "PDN 101.0 % of PD (paper 80.0 %)" in out2[1]


def test_findings_and_titles_quote_the_config_not_the_paper(paper_cfg):
    """The set-point, limits and widths in the prose come from the config: change them, the text follows."""
    paper_cfg["regulation"]["setpoint_deg"] = [-30.0, 100.0]
    paper_cfg["plant"]["tau_max_Nm"] = [150.0, 12.5]
    paper_cfg["rbf"]["sigma_deg"] = [9.0, 13.8]
    paper_cfg["montecarlo"]["mode"] = "physical"
    settings = RP.report_settings(paper_cfg)
    s2 = next(t for t in RP.findings(AUDIT, settings=settings) if t.startswith("The Gaussian network"))
    assert "at (−30°, 100°) the PDN" in s2 and "(limit 12.5 N m" in s2 and "σ1 = 9°" in s2
    assert "Table 1 coefficient" not in settings["perturbed"]
    assert RP._fill(RP.FIGURE_TITLES["fig03_regulation"], settings).endswith("at (−30°, 100°)")
    assert RP.findings(AUDIT, ["at {setpoint}: {reg_L2_PD}"]) == []  # no settings: the sentence is dropped


# -------------------------------------------------------------- sensitivity
def sens_audits():
    base = AUDIT
    band = base.copy()
    band.loc[band["claim_id"] == "reg_L2_PD", "verdict"] = "reproduced"
    band.loc[band["claim_id"] == "trk_L2_PDN_pct", "verdict"] = "partly"
    band.loc[band["claim_id"] == "trk_L2_PDN_pct", "reproduced_value"] = 90.0
    sd = base.copy()
    sd.loc[sd["claim_id"] == "trk_L2_PDN_pct", "verdict"] = "reproduced"
    bca = base.copy()
    return {"default": base, "band_2pct": band, "sd_10pct": sd, "bca": bca}


def test_sensitivity_table_orders_and_counts_flips():
    t = sensitivity_table(sens_audits())
    assert list(t["claim_id"][:2]) == ["trk_L2_PDN_pct", "reg_L2_PD"]  # 2 flips, then 1 flip
    # the rest keep the audit's order
    rest = [c for c in AUDIT["claim_id"] if c not in ("trk_L2_PDN_pct", "reg_L2_PD")]
    assert list(t["claim_id"][2:]) == rest
    f = t.set_index("claim_id")
    assert f.loc["trk_L2_PDN_pct", "flips"] == 2
    assert f.loc["trk_L2_PDN_pct", "flipped_in"] == "band_2pct sd_10pct"
    assert f.loc["reg_L2_PD", "flips"] == 1 and f.loc["reg_L2_PD", "flipped_in"] == "band_2pct"
    assert (f.loc[rest, "flips"] == 0).all() and (f.loc[rest, "flipped_in"] == "").all()
    assert f.loc["trk_L2_PDN_pct", "band_2pct"] == "partly"
    assert f.loc["trk_L2_PDN_pct", "band_2pct_value"] == 90.0
    assert f.loc["trk_L2_PDN_pct", "default"] == "not reproduced"
    assert f.loc["trk_L2_PDN_pct", "default_value"] == 101.0
    for col in ["claim_id", "section", "quantity", "flips", "flipped_in", "default", "band_2pct", "sd_10pct",
                "bca", "default_value", "band_2pct_value"]:
        assert col in t.columns
    assert len(t) == len(AUDIT)


def test_sensitivity_table_variant_order_independent_of_row_order():
    a = sens_audits()
    a["sd_10pct"] = a["sd_10pct"].iloc[::-1].reset_index(drop=True)  # same claims, other row order
    t = sensitivity_table(a).set_index("claim_id")
    assert t.loc["trk_L2_PDN_pct", "flips"] == 2
    assert t["flips"].sum() == 3


# ------------------------------------------------------------------- render
def render_inputs():
    sens = sensitivity_table(sens_audits())
    regulation = pd.DataFrame({"controller": ["PD", "Tanh", "PDN"], "kp1": [157.0, 100.0, 171.3],
                               "kp2": [6.3, 6.3, 9.87]})
    tracking = pd.DataFrame({"controller": ["PD", "Tanh", "PDN"], "L2_pct_of_PD": [100.0, 97.5, 101.25],
                             "energy_pct_of_Tanh": [88.0, 100.0, 91.5]})
    rbf_fit = pd.DataFrame({"joint": [1, 2], "heldout_rel_err_median": [0.123, 0.0456],
                            "heldout_rel_err_max": [0.9, 0.3], "kp_min_workspace": [19.25, -0.75],
                            "floor_fraction": [0.0, 0.125]})
    figures = ["fig01b_workspace", "fig02_gains", "fig03_regulation", "fig08_tracking"]
    return dict(audit=AUDIT, sensitivity=sens, regulation=regulation, tracking=tracking, rbf_fit=rbf_fit,
                run_info={"config_hash": "abc123", "trials": 200}, figures=figures, settings=_settings())


def _settings():
    import yaml

    from helpers_pipeline import REPO

    return RP.report_settings(yaml.safe_load((REPO / "config" / "config.yaml").read_text()))


def render(**kw) -> str:
    """Every page of the report, headline first (for checks that do not care which page holds a line)."""
    return "\n".join(RP.render_pages(**kw).values())


def test_render_pages_puts_the_headline_first_and_the_details_behind_it():
    pages = RP.render_pages(**render_inputs())
    assert list(pages) == list(RP.PAGES)
    head = pages["README.md"]
    assert "**6 result claims**" in head and "1. The text's steady torque" in head
    assert "([details](audit.md))" in head
    for page in RP.PAGES:
        if page != "README.md":
            assert f"[{page}]({page})" in head
            assert pages[page].splitlines()[2].startswith("[← headline](README.md)")
    assert "| reg_L2_PD |" not in head and "| reg_L2_PD |" in pages["audit.md"]
    assert "![fig03_regulation](figures/fig03_regulation.png)" in pages["figures.md"]
    assert "## 3 Regulation" in pages["audit.md"]  # one table per experiment


def test_render_contains_figures_counts_and_claims():
    kw = render_inputs()
    md = render(**kw)
    for fig in kw["figures"]:
        assert f"![{fig}](figures/{fig}.png)" in md
        assert RP.FIGURE_TITLES[fig].format(**kw["settings"]) in md
    # the headline counts result claims only; the other kinds have their own lines
    assert "**6 result claims**: 2 reproduced, 1 partly, 3 not reproduced, 0 not checkable" in md
    assert "- 1 consistency claims: 0 consistent, 1 inconsistent in paper, 0 not checkable" in md
    assert "- 2 setup claims: 1 as configured, 0 differs, 1 not checkable" in md
    for cid in AUDIT["claim_id"]:
        assert cid in md
    assert "2 of 9 claims change verdict" in md
    assert "| config_hash | `abc123` |" in md
    # PDN gains and the tracking percentages are taken from the tables
    assert "k_p1 = 171.3" in md and "k_p2 = 9.87" in md
    assert "PDN 101.25 %" in md and "PDN 91.50 %" in md
    assert "joint 1: 0.123 / 0.9" in md
    assert "k_p2 -0.75 (floor active on 12.5 % of the grid)" in md
    # the τ1 finding is rendered
    assert "1. The text's steady torque" in md


def test_render_lists_what_was_not_reproduced():
    md = render(**render_inputs())
    tail = md.split("## What could not be reproduced, and why", 1)[1]
    bad = AUDIT[AUDIT["verdict"].isin(["not reproduced", "inconsistent in paper", "differs", "not checkable"])]
    for r in bad.itertuples():
        assert f"**{r.claim_id}** ({r.verdict})" in tail
        assert r.note in tail
    for cid in AUDIT.loc[AUDIT["verdict"].isin(["reproduced", "partly", "as configured"]), "claim_id"]:
        assert f"**{cid}**" not in tail
    assert set(RP.NOT_HOLDING) == {"not reproduced", "inconsistent in paper", "differs", "not checkable"}


def test_render_says_so_when_a_claim_has_no_reproduced_value():
    kw = render_inputs()
    kw["audit"] = AUDIT.astype({"reproduced_value": object})
    kw["audit"].loc[kw["audit"]["claim_id"] == "trk_L2_PDN_pct", "reproduced_value"] = float("nan")
    tail = render(**kw).split("## What could not be reproduced, and why", 1)[1]
    line = next(x for x in tail.splitlines() if "**trk_L2_PDN_pct**" in x)
    assert "no reproduced value" in line and "nan" not in line
    assert "ours -22.9" in tail  # a claim with a value still shows it


def test_render_figure_claims_beside_figures():
    kw = render_inputs()
    md = render(**kw)
    sec = md.split("## " + RP.FIGURE_TITLES["fig03_regulation"].format(**kw["settings"]), 1)[1].split("## ", 1)[0]
    assert "| reg_L2_PD |" in sec
    assert "trk_L2_PDN_pct" not in sec
    sec8 = md.split("## " + RP.FIGURE_TITLES["fig08_tracking"], 1)[1].split("## ", 1)[0]
    assert "| trk_L2_PDN_pct |" in sec8


@pytest.mark.parametrize("drop", ["reg_L2_PD"])
def test_render_counts_follow_the_audit(drop):
    kw = render_inputs()
    kw["audit"] = AUDIT[AUDIT["claim_id"] != drop].reset_index(drop=True)
    md = render(**kw)
    assert "**5 result claims**: 2 reproduced, 0 partly," in md
    assert f"| {drop} |" not in RP.render_pages(**kw)["audit.md"]


def test_findings_drop_a_conclusion_the_audit_no_longer_supports():
    templates = ["[when reg_L2_PD=partly] kept {reg_L2_PD}.", "[when reg_L2_PD=reproduced] dropped.",
                 "[when trk_L2_PDN_pct=not reproduced; reg_L2_PD=partly] both {trk_L2_PDN_pct}.",
                 "[when no_such_claim=reproduced] dropped too."]
    assert RP.findings(AUDIT, templates) == ["kept 36.6.", "both 101.0."]


# ------------------------------------------------------------------ the reading space page
def reading_tables():
    """A small reading space counted by hand below: axes x (x2 contradicted) and y; claims mc1_a (4 Monte
    Carlo), trk_b and trk_c (6 Tracking), each its own family, verdicts only; each reading's likelihood
    members give its log-likelihood (mc1_a's alone: -1 where trk_b is reproduced, else -2).

    ========  =============  =======  =======  =======
    reading   role           mc1_a    trk_b    trk_c
    ========  =============  =======  =======  =======
    default   default        REP      NOT      NOT
    x1        one_at_a_time  REP      REP      NOT
    x2        misreport      REP      REP      REP
    y1        grid           REP      NOT      NOT
    x1 y1     grid           REP      REP      NOT
    seed1     seed           REP      NOT      NOT
    seed2     seed           REP      NOT      PART     (trk_c flips between draws)
    ========  =============  =======  =======  =======

    The posterior's tables are given by hand: x1 identified at v1, trk_b overturned (P = 0.7), one latent,
    one predictive check inside, three of four synthetic cases covered.
    """
    import numpy as np

    from helpers_readings import NOT, PART, REP, SETTINGS, full_audit, grid_space
    from pdnstudy import readings as R
    from pdnstudy_workflow.readings import seed_rows

    space = grid_space([3, 3], contradicts={"x0": [2]})

    def row(role, reading):
        return {"reading_id": R.reading_id(space, reading), "role": role, "reading": reading}

    rows = [row("default", {}), row("one_at_a_time", {"x0": 1}), row("misreport", {"x0": 2}),
            row("grid", {"x1": 1}), row("grid", {"x0": 1, "x1": 1}), *seed_rows(2)]
    v = [(REP, NOT, NOT), (REP, REP, NOT), (REP, REP, REP), (REP, NOT, NOT), (REP, REP, NOT),
         (REP, NOT, NOT), (REP, NOT, PART)]
    audits = {r["reading_id"]: full_audit(dict(zip(["mc1_a", "trk_b", "trk_c"], vs))) for r, vs in zip(rows, v)}
    members = {r["reading_id"]: pd.DataFrame({"claim_id": ["mc1_a"], "family": ["mc1_a"],
                                              "loglik": [-1.0 if vs[1] == REP else -2.0]})
               for r, vs in zip(rows, v)}
    t = R.report_tables(space, rows, audits, settings=SETTINGS, members=members)
    t["posterior_axes"] = pd.DataFrame(
        [("x0", "v0", "allows", 0.5, 0.6, np.nan, False), ("x0", "v1", "allows", 0.5, 0.4, np.nan, False),
         ("x0", "v2", "contradicts", 0.0, 0.0, -1.5, False), ("x1", "v0", "allows", 1 / 3, 0.03, np.nan, True),
         ("x1", "v1", "allows", 1 / 3, 0.95, np.nan, True), ("x1", "v2", "allows", 1 / 3, 0.02, np.nan, True)],
        columns=["axis", "value", "text", "prior", "posterior", "bayes_factor", "identified"])
    t["posterior_latent"] = pd.DataFrame([{"latent": "torque_instant_ms", "unit": "ms", "map": 0.75, "lo90": 0.7,
                                           "hi90": 0.8, "prior_lo": 0.0, "prior_hi": 2.5, "pinned_by": "mc1_a"}])
    t["posterior_checks"] = pd.DataFrame([{"check": "trk_c", "predicted_lo": 1.0, "predicted_hi": 2.0, "paper": 1.5,
                                           "inside": True}])
    t["posterior_claims"] = pd.DataFrame({"claim_id": ["mc1_a", "trk_b", "trk_c"],
                                          "family": ["mc1_a", "trk_b", "trk_c"],
                                          "verdict_default": [REP, NOT, NOT], "p_reproduced_loo": [0.9, 0.7, 0.1],
                                          "verdict_under_pinned": ["", "", "reproduced"]})
    t["posterior_misfit"] = pd.DataFrame([
        ("montecarlo", rows[3]["reading_id"], 0.9, "mc1_a", 1.0, 0.05, 1.5, 0.1, 4.5),
        ("montecarlo", rows[3]["reading_id"], 0.9, "mc1_b", 2.0, 0.05, 2.0, 0.1, 0.0)],
        columns=["factor", "reading_id", "posterior", "claim_id", "paper", "half", "ours", "sigma", "z"])
    t["sbc"] = pd.DataFrame({"truth_id": [0, 0, 1, 1], "axis": ["x0", "x1"] * 2, "truth": ["v0", "v1", "v1", "v1"],
                             "map": ["v0", "v1", "v0", "v1"], "covered": [True, True, False, True]})
    return t, rows


def page(t, **kw) -> str:
    from pdnstudy.readings.page import PAGE_TABLES, page_lines

    return "\n".join(page_lines({k: t[k] for k in PAGE_TABLES}, n_axes=2, robust_fraction=0.9, **kw))


def test_reading_space_section_by_hand():
    t, rows = reading_tables()
    text = page(t)
    ids = [r["reading_id"] for r in rows]
    assert ("The audit ran under 1 the default, 1 one axis at a time, 1 misreport hypotheses, 2 the posterior's "
            "factor grid, and the default under 3 Monte Carlo draws") in text
    # the posterior leads: the identified axis, the Bayes factor, the latent, the check, the overturned claim
    assert text.index("## What the paper's numbers identify") < text.index("## Admissible readings")
    assert "| x1 | v1 | 0.3333 | 0.95 |" in text and "| x0 | v2 | -1.5 |" in text
    assert "| torque_instant_ms | ms | 0.75 | 0.7 | 0.8 |" in text and "| trk_c | 1 | 2 | 1.5 | True |" in text
    assert "Not reproduced by the default, P ≥ 0.5: `trk_b` (0.70)." in text
    assert "Reproduced by the default, P < 0.5: none." in text
    assert "cover the truth in 75% of 4 (axis, paper) cases" in text
    assert "## How well the most likely readings fit" in text and "| montecarlo | R1 | 0.9 | mc1_a |" in text
    assert "1 of 2 of these numbers lie more than 3 standard deviations outside" in text
    # x2 is contradicted, not refuted: 4 plausible readings, all admissible
    assert "4 of 4 plausible readings are admissible; 0 are refuted" in text and "precision): none." in text
    assert "2 draws" not in text and "Under 3 draws of the Monte Carlo" in text
    assert "1 of 3 result claims change verdict: `trk_c`." in text
    # one axis at a time: x0's values change trk_b (and trk_c, which the draws flip): x0 is not moot
    reach = t["axis_reach"].set_index("value")
    assert list(reach["n_changed"]) == [1, 2] and list(reach["n_beyond_noise"]) == [1, 1]
    assert not reach["axis_moot"].any() and reach.loc["v2", "text"] == "contradicts"
    assert "1 of 1 axes change some result verdict beyond the noise baseline" in text
    assert "No axis is moot at the default." in text
    assert "refuted by the paper's own numbers): none." in text
    assert "numbers pin, and whether" not in text    # no check implies an axis value here
    pinned = page(t, pins=[{"check_id": "chk", "axis": "x1", "value": "v1", "why": "a number pins it"}])
    # the most likely admissible reading: the first of largest log-likelihood (-1), x0=v1
    assert ("- `chk`: a number pins it; it pins `x1: v1`, and the default takes `v0`, the most likely reading "
            "takes `v0`; neither agrees.") in pinned
    # per family: trk_b first reproduced by x0=v1 (R2; R1 is the misfit table's y1) and in 2 of the 4 admissible
    # plausible readings (x0 moves
    # it); trk_c only by the misreport, which does not count
    assert "Share reproduced among the 4 admissible grid readings" in text
    assert "| 6 Tracking | trk_b | not reproduced | 0.5 | x0 | 1 | R2 |" in text
    assert "| 6 Tracking | trk_c | not reproduced | 0 | none | 0 | — |" in text
    # per claim: mc1_a and trk_c keep the default's verdict in the four plausible readings, trk_b in two
    assert "2 of 3 result claims keep the default's verdict in at least 90 % of their admissible grid" in text
    assert "1 depend on the reading." in text
    assert "## Misreport hypotheses" in text and "| R3 | x0=v2 | 3 | 0 | 0 | -1 |" in text
    assert "0 pairs of result claims" in text                                  # trk_b with mc1_a under x0=v1
    legend = text.split("## Legend of the readings named on this page", 1)[1]
    for alias, rid, label in (("D", "default", "default"), ("R1", ids[3], "x1=v1"), ("R2", ids[1], "x0=v1"),
                              ("R3", ids[2], "x0=v2")):
        assert f"| {alias} | {rid} | {label} |" in legend
    assert "![figR1_readings_spec_curve](figures/figR1_readings_spec_curve.png)" in text


def test_reading_space_section_lists_refuted_readings_by_check():
    t, rows = reading_tables()
    r = t["readings"]
    for rid, checks in ((rows[0]["reading_id"], "w1;w2"), (rows[1]["reading_id"], "w1"),
                        (rows[2]["reading_id"], "w2")):                       # the misreport is not plausible
        r.loc[r["reading_id"] == rid, ["refuted_by", "admissible"]] = [checks, False]
    text = page(t)
    assert ("2 of 4 plausible readings are admissible; 2 are refuted by the paper's own numbers") in text
    assert "`w1` 2, `w2` 1." in text


def test_render_places_the_reading_space_on_its_own_page():
    t, _ = reading_tables()
    pages = RP.render_pages(**render_inputs(), readings={**t, "n_axes": 2, "robust_fraction": 0.9})
    assert pages["readings.md"].startswith("# Reading space") and "## Admissible readings" in pages["readings.md"]
    assert "## Admissible readings" not in pages["README.md"]
    assert "Not run for this report" not in pages["readings.md"]
    assert "Not run for this report" in RP.render_pages(**render_inputs())["readings.md"]  # without the tables
    # the headline's lines: admissible readings, the identified axes, the latents, the checks, the overturned
    head = pages["README.md"]
    plausible = int((t["readings"]["role"] != "misreport").sum())
    phrase = f"4 of {plausible} plausible readings are admissible"
    assert phrase in head and phrase in pages["readings.md"]  # one denominator on both pages
    assert "identify 1 axes (`x1`)" in head and "torque_instant_ms 0.75 ms (90 % 0.7 to 0.8)" in head
    assert "`trk_c` 1 to 2 against 1.5 (inside)" in head
    assert "1 claims the default does not reproduce are more likely reproduced than not (`trk_b`)" in head
    assert "0 it reproduces are more likely not (none)" in head
    assert "Across the readings" not in RP.render_pages(**render_inputs())["README.md"]


def test_render_says_when_the_reading_space_was_not_run():
    section = RP.render_pages(**render_inputs())["readings.md"]
    assert "Not run for this report" in section and "readings.run: false" in section


# ------------------------------------------------------------------ the headline's numbers
def _literal_numbers(text: str) -> list[str]:
    """Numbers typed into a template: what is left after placeholders, code, references (eq. (19),
    Fig. 2, Table 1, Section 4.1, §7), the paper's year and identifiers with an index (τ1, k_p1, L2, sp1)."""
    for pattern in (r"\{[^}]*\}", r"\[(when|see) [^\]]*\]", r"`[^`]*`", r"\((?:19|20)\d\d\)",
                    r"\b(eq|Eq|Fig|Table|Section|Sections)\.? ?\(?\d+(\.\d+)?[a-z]?\)?", r"§\d+",
                    r"[A-Za-zτσκ_()/]+\d+[a-z]?"):
        text = re.sub(pattern, " ", text)
    return re.findall(r"\d+(?:\.\d+)?", text)


def _headline_literals() -> list[str]:
    """Every string literal of the headline's templates (FINDINGS) and of the code writing the headline."""
    import ast
    import inspect

    tree = ast.parse(inspect.getsource(RP.headline_page))
    parts = [n.value for n in ast.walk(tree) if isinstance(n, ast.Constant) and isinstance(n.value, str)]
    return parts + list(RP.FINDINGS)


def test_no_number_is_typed_into_the_headline():
    typed = {t: _literal_numbers(t) for t in _headline_literals()}
    assert not {t: n for t, n in typed.items() if n}


def test_the_typed_number_check_can_fail():
    assert _literal_numbers("settles within 3 s, near −2.9 N m") == ["3", "2.9"]
    assert _literal_numbers("τ1 at {setpoint} (eq. (19), Fig. 2, Section 4.1, §7, `tables/x.csv`, 2025)") == ["2025"]


def test_the_headline_page_is_short():
    """The headline stays one screen of reading: at most HEADLINE_MAX_LINES lines, whatever the audit."""
    t, _ = reading_tables()
    head = RP.render_pages(**render_inputs(), readings={**t, "n_axes": 2, "robust_fraction": 0.9})["README.md"]
    assert head.count("\n") <= RP.HEADLINE_MAX_LINES


def test_each_finding_is_one_sentence():
    """A finding is one sentence with its numbers (the details are a link away)."""
    for template in RP.FINDINGS:
        text = re.sub(r"\b(eq|Fig|Section)\. ", "", RP.SEE.sub("", template).split("] ", 1)[-1])
        assert len(re.split(r"(?<=[.!?])\s+(?=[A-Z])", text.strip())) == 1, template[:80]


# ------------------------------------------------------------------ the HTML report's figure labels
def test_figure_labels_quote_the_first_drawn_paper_number_and_ours():
    audit = make_audit([("mc1_Ts1_PDN_median", 0.773, 0.84, "not reproduced"),
                        ("mc1_Ts2_Tanh_median", 1.2, 1.2, "reproduced"),
                        ("mc1_e2_PD_median", 0.6, "", "partly")])
    labels = RP.figure_labels(audit, "fig06_boxplots")
    assert labels == {"figure": "fig06_boxplots", "claim": "mc1_Ts1_PDN_median", "paper": "0.773 u", "ours": "0.84 u",
                      "verdict": "not reproduced", "its result claims": "1 reproduced · 1 partly · 1 not reproduced"}
    flipped = audit.assign(verdict=["reproduced", "reproduced", "reproduced"])
    assert RP.figure_labels(flipped, "fig06_boxplots")["its result claims"] == "3 reproduced"


def test_figure_labels_without_an_audit_or_claims_say_so():
    assert set(RP.figure_labels(None, "fig06_boxplots").values()) == {"fig06_boxplots", RP.NO_LABEL}
    arm = RP.figure_labels(AUDIT, "fig01a_arm")  # a figure that shows no claim
    assert list(arm) == list(RP.FIGURE_LABELS) and arm["paper"] == arm["its result claims"] == RP.NO_LABEL
    # a figure without drawn paper numbers is labelled by its first result claim; words keep no unit
    words = make_audit([("calib_overshoot", "all 100 points", "98 of 100 above 0", "not reproduced")])
    labels = RP.figure_labels(words, "fig01b_workspace")
    assert (labels["claim"], labels["paper"], labels["ours"]) == ("calib_overshoot", "all 100 points",
                                                                   "98 of 100 above 0")


def test_a_finding_ends_with_its_familys_evidence():
    """The first result claim a finding names is its subject: the sentence ends with that claim's family
    verdict as counted, its stability over the draws and its relative difference, and parses back."""
    audit = AUDIT.assign(family=AUDIT["claim_id"], family_verdict=AUDIT["verdict"], n_draws=10,
                         family_stability=0.8, rel_diff=0.216)
    audit.loc[audit["claim_id"] == "reg_L2_PD", "family_verdict"] = "not reproduced"
    out = RP.findings(audit, ["ours {reg_L2_PD}, paper {reg_L2_PD:paper}."])
    assert out == ["ours 36.6, paper 30.1. (family `reg_L2_PD`: not reproduced, the same in 8 of 10 draws; "
                   "ours +21.6 % from the paper)"]
    m = RP.EVIDENCE_SUFFIX.search(out[0])
    assert m.group("family", "verdict", "same", "draws", "rel") == ("reg_L2_PD", "not reproduced", "8", "10", "+21.6")
    # a sentence naming only a setting or a consistency claim has no subject, and no suffix
    assert RP.findings(audit, ["{reg_tau1_final_vs_gravity}."]) == ["-22.9."]


# ------------------------------------------------------------------ the headline's first screen
def _family_audit():
    """AUDIT with families: two result claims share one family, one is a pooled duplicate."""
    a = AUDIT.copy()
    a["family"] = a["claim_id"].replace({"reg_tau1_final_Tanh": "reg_tau1_final_PD_PDN"})
    a["family_verdict"] = a["verdict"].where(a["family"] != "reg_tau1_final_PD_PDN", "partly")
    a["role"] = "primary"
    a["cause"] = a["claim_id"].map({"reg_tau2_peak_PDN": "stand-in input: our points", "trk_L2_PDN_pct": ""}).fillna("")
    extra = make_audit([("mcp_ISE_Tanh_median", 1.0, 1.0, "reproduced")]).assign(
        family="mcp_ISE", family_verdict="duplicate", role="duplicate", cause="")
    return pd.concat([a, extra], ignore_index=True)


def test_the_first_screen_answers_in_three_sentences_and_a_verdict_table():
    """The headline's first 40 lines hold the three sentences and the verdict table, every count computed from the
    audit's families (a duplicate family is not counted as one, its member is among the claims)."""
    audit = _family_audit()
    head = RP.render_pages(**{**render_inputs(), "audit": audit})["README.md"].splitlines()[:40]
    text = "\n".join(head)
    for start in ("**What was re-run.**", "**What holds.**", "**What does not, and why.**"):
        assert sum(line.startswith(start) for line in head) == 1, start
    # families: reg_tau1 (partly, 2 claims), reg_L2_PD (partly), reg_tau2_peak_PDN (not, stand-in input cause),
    # trk_L2_PDN_pct (not, unexplained), mc1_ISE (reproduced); mcp_ISE is a duplicate
    assert "Of the paper's 5 independent result findings (claim families), 1 are reproduced and 2 partly." in text
    assert "2 are not reproduced (by cause: 1 stand-in input, 1 unexplained)" in text
    table = [line for line in head if line.startswith("| ")]
    assert table[0] == "| experiment | families | reproduced | partly | not reproduced | stand-in input (not " \
                       "checkable) | claims |"
    assert table[-1] == "| **all** | 5 | 1 | 2 | 2 | 0 | 7 |"
    body = [r.split(" | ") for r in table[1:-1]]
    assert sum(int(r[1]) for r in body) == 5 and sum(int(r[-1].rstrip(" |")) for r in body) == 7


def test_the_landing_text_of_the_html_report_is_the_headline_s():
    from pdnstudy.report.headline import answer_sentences, landing_rst, verdict_rows

    audit = _family_audit()
    rst = landing_rst(audit, "the study.")
    for sentence in answer_sentences(audit, "the study."):
        assert sentence.replace("`", "``") in rst
    assert ".. list-table::" in rst and "   * - all\n     - 5\n" in rst
    assert len(verdict_rows(audit)) == 1 + audit.loc[audit["kind"] == "result", "claim_id"].map(
        RP.experiment_of).nunique() + 1


def test_every_page_links_the_glossary_and_the_glossary_defines_the_terms():
    pages = RP.render_pages(**{**render_inputs(), "audit": _family_audit()})
    for name, text in pages.items():
        if name != "glossary.md":
            assert "(glossary.md)" in text, name
    glossary = pages["glossary.md"]
    for term in ("family", "primary", "twin", "probe", "implied", "stand-in input", "reading", "plausible",
                 "admissible", "misreport", "moot", "sp1", "mc1_", "mcp_", "margin", "Δ %"):
        assert term in glossary, term


def test_the_audit_page_shows_sizes_beside_verdicts():
    """Each row of audit.md: the paper's number, ours, Δ % and the margin as a share of the paper's number."""
    audit = _family_audit().assign(rel_diff=float("nan"), margin=float("nan"))
    audit.loc[audit["claim_id"] == "reg_L2_PD", ["rel_diff", "margin"]] = [0.2159, 1.505]
    page = RP.render_pages(**{**render_inputs(), "audit": audit})["audit.md"]
    assert "| claim | paper | ours | unit | Δ % | margin % | verdict | cause |" in page
    assert "| reg_L2_PD | 30.1 | 36.6 | u | +21.6 | ±5 | partly |  |" in page
    assert "nan" not in page.split("## What could not be reproduced")[0]


def test_every_published_table_says_what_a_row_is():
    """The HTML report labels each table with what a row is (pdnstudy.report.table_rows): every table the reports
    publish has an entry, and no entry names a table that is not published."""
    from helpers_pipeline import REPO
    from pdnstudy.report.table_rows import TABLE_ROWS

    published = {p.stem for p in (REPO / "reports/tables").glob("*.csv")}
    assert published == set(TABLE_ROWS), (sorted(published - set(TABLE_ROWS)), sorted(set(TABLE_ROWS) - published))
    assert all(len(text) > 20 and text.startswith("one ") for text in TABLE_ROWS.values())
