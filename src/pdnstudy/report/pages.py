"""The reproduction report's pages (``PAGES``: the headline ``reports/README.md`` and its detail pages),
rendered from the pipeline's files.

Every number in them is read from a table the pipeline wrote; the prose around them is fixed text.
``render_pages`` takes already-loaded tables (no file I/O).
"""

from __future__ import annotations

import math
import re

import pandas as pd

from pdnstudy.audit import KIND_VERDICTS, KINDS, counts_line, family_counts, verdict_counts, why_markdown
from pdnstudy.audit import verdicts as V
from pdnstudy.io import markdown_table
from pdnstudy.plots.figures import FIGURE_CLAIMS, FIGURE_TITLES, FIGURES, SUMMARY_FIGURE_NAMES, experiment_of
from pdnstudy.readings.page import PAGE_TABLES
from pdnstudy.readings.page import headline_lines as reading_headline_lines
from pdnstudy.readings.page import page_lines as reading_page_lines
from pdnstudy.report.headline import GLOSSARY_PAGE, answer_sentences, glossary_lines, verdict_table

INTERPRETATIONS = [
    "Eq. (8) prints `diag{k_pi(q_d)} q̈`; we use `q̃ = q_d − q` (the text, eq. 5 and the proof say so).",
    "Eq. (18) prints `tanh(k_pi) q̃`; the Tanh controller is `τ = Kp tanh(q̃) − Kv tanh(q̇) + g(q)`.",
    "The arm starts hanging at rest, `q(0) = (0, 0)`, `q̇(0) = 0`; rule (6) then gives the paper's PD gains.",
    "Dynamics in radians; errors, metrics and the RBF widths σ in degrees; L2 of eq. (19) is the RMS of ‖q̃‖ in degrees.",
    "Inverse kinematics with atan2 (eq. 10 holds only below the shoulder); unreachable targets are errors.",
    "Table 1's C(q, q̇) is not a Christoffel factorization; only C(q, q̇)q̇ is used and compared.",
    "A physical parameter set reproduces Table 1 (docs/interpretations.md §7); it backs the Lagrangian check and the `physical` Monte Carlo mode.",
    "Settling time: last exit from a {band_pct:g} % band of |q̃_i(0)| (other bands as sensitivity variants).",
    "Monte Carlo: truncated Gaussian factors, sd {rel_sd_pct:g} % truncated at ±{rel_bound_pct:g} %, on {perturbed} ({mode} mode); controllers keep the nominal gravity model. The paper's boxplot 'L2' is ISE/T in deg²; both it and the RMS L2 are computed.",
    "The 100 workspace points and the owl are not published: both are generated deterministically from the config.",
    "Point-to-point tracking: the set-point steps through the {n_points} owl points, each held {duration_s:g} s / {n_points}; PDN re-evaluates its gains at each step.",
    "Energy is eq. (20), ∫ |τ1 q̇1 + τ2 q̇2| dt.",
]

# The headline findings: fixed sentences whose numbers are filled from the audit rows named in them.
# A leading "[see page.md]" names the detail page the finding links to (default: the audit page).
# "{id}" gives our value, "{id:paper}" the paper's, "{id:verdict}" the verdict. A leading
# "[when id=verdict; ...]" keeps the sentence only while the audit still says so, so a rerun with
# another config never prints a conclusion its own audit contradicts.
FINDINGS = [
    "[when mc1_ISE_L2_ratio=consistent; mc1_L2_Tanh_median=reproduced; mc1_L2_Tanh_median_rms=not reproduced] "
    "The paper's Monte Carlo \"L2\" is ISE/T over a {mc_horizon_s} s run, not the RMS of eq. (19) (its medians "
    "give ISE/L2 = {mc1_ISE_L2_ratio}, {mc1_ISE_L2_ratio:verdict}): read so, Tanh's median is "
    "{mc1_L2_Tanh_median} deg² at {setpoint} against the paper's {mc1_L2_Tanh_median:paper} "
    "({mc1_L2_Tanh_median:verdict}), while as an RMS in degrees ({mc1_L2_Tanh_median_rms}) the claim is "
    "{mc1_L2_Tanh_median_rms:verdict}.",
    "[when reg_tau1_final_vs_gravity=inconsistent in paper] "
    "The text's steady torque τ1 \"near {reg_tau1_final_PD_PDN:paper} N m\" for PD/PDN contradicts Table 1, "
    "whose gravity term at {setpoint} is {reg_tau1_final_vs_gravity} N m ({reg_tau1_final_vs_gravity:verdict}), "
    "where every simulated controller settles ({reg_tau1_final_PD_PDN}; Tanh {reg_tau1_final_Tanh} N m), so "
    "the result claim is {reg_tau1_final_PD_PDN:verdict}.",
    "[when mc1_Ts1_ranking=reproduced; mc1_q1_quickest_PD=not reproduced] "
    "Paired by plant (a trial's three controllers share one perturbed plant), PDN settles q1 faster than PD in "
    "our Monte Carlo ({mc1_Ts1_ranking}), so the paper's \"PD ... quickest convergence in the q1 error\" is "
    "{mc1_q1_quickest_PD:verdict}.",
    "[when mc1_Ts1_PDN_median=not reproduced] "
    "Some of the paper's Monte Carlo medians differ from ours by more than the relevance margin "
    "(`data/margins.yaml`) whatever the uncertainty of both (our {ci_pct} % bootstrap CI, a paper-sized draw's "
    "and the printed precision): PDN's Ts(q1) is {mc1_Ts1_PDN_median} s against the paper's "
    "{mc1_Ts1_PDN_median:paper} s ({mc1_Ts1_PDN_median:verdict}).",
    "[when mcp_all_settled=not reproduced] "
    "Not every perturbed plant settles within the {mc_horizon_s} s horizon: pooled over the {n_setpoints} "
    "set-points the worst controller settles in a fraction {mcp_all_settled} of the trials (unsettled trials "
    "are censored at the horizon and ranked last, never dropped).",
    "[when calib_speed=not reproduced] "
    "The Section 4.1 criteria do not all hold on our stand-in calibration points (`tables/calibration.csv`): "
    "{calib_speed} have a positive margin to both speed limits and {calib_overshoot} to the {overshoot_pct} % "
    "overshoot, where the paper says every gain meets every criterion.",
    "[see figures.md] "
    "[when trk_L2_PDN_pct=not reproduced] "
    "Owl tracking, where the paper claims PDN's advantage, is far from the paper's on our stand-in owl (the "
    "paper's owl points are not published, so these families are counted not checkable): L2 of PDN "
    "{trk_L2_PDN_pct} % of PD (paper {trk_L2_PDN_pct:paper} %), Tanh {trk_L2_Tanh_pct} % (paper "
    "{trk_L2_Tanh_pct:paper} %), energy of PDN {trk_energy_PDN_pct} % of Tanh (paper "
    "{trk_energy_PDN_pct:paper} %), with joint speeds peaking at {trk_speeds_near_limits_q1} and "
    "{trk_speeds_near_limits_q2} deg/s ({trk_speeds_near_limits_q1:verdict} against \"near the saturation "
    "limits\").",
    "[see figures.md] "
    "[when reg_tau2_peak_PDN=not reproduced] "
    "The Gaussian network does not preserve the calibration criteria between its centres: at {setpoint} the PDN "
    "gains drive τ2 to {reg_tau2_peak_PDN} N m (limit {tau2_max_Nm} N m, paper {reg_tau2_peak_PDN:paper} N m), "
    "with the held-out error of k_p1 large at σ1 = {sigma1_deg}° (Fig. 2, `tables/rbf_fit.csv`).",
    "[when mc1_e2_PD_median=not reproduced; mc1_e1_kw=not reproduced] "
    "Steady-state errors under perturbed gravity are larger than the paper's: the median e2(ts) of PD is "
    "{mc1_e2_PD_median}° (paper {mc1_e2_PD_median:paper}°), and e1(ts) differs between controllers (our paired "
    "Friedman test {mc1_e1_kw}, the paper's Kruskal–Wallis {mc1_e1_kw:paper}: {mc1_e1_kw:verdict}).",
    "[see sensitivity.md] "
    "The settling-time claims depend on the band: Tanh's median Ts(q2) of {mc1_Ts2_Tanh_median} s is "
    "{mc1_Ts2_Tanh_median:verdict} with the default band, and the sensitivity page gives the verdicts under the "
    "other bands.",
]



SEE = re.compile(r"^\[see ([\w.]+)\]\s*")

#: verdicts listed under "What could not be reproduced": every kind's failing verdict, and not checkable
NOT_HOLDING = (*(v for k in KINDS for v in KIND_VERDICTS[k][-1:]), "not checkable")


def _present(value) -> bool:
    """A reproduced value that is there (not empty, not NaN)."""
    return not (value is None or (isinstance(value, float) and value != value) or str(value).strip() in ("", "nan"))


def _claims_for(audit: pd.DataFrame, prefixes) -> pd.DataFrame:
    mask = audit["claim_id"].astype(str).str.startswith(tuple(prefixes))
    return audit.loc[mask, ["claim_id", "paper_value", "reproduced_value", "unit", "verdict"]]


FIGURE_LABELS = ("figure", "claim", "paper", "ours", "verdict", "its result claims")
NO_LABEL = "—"


def _with_unit(value, unit) -> str:
    """``value unit`` for a number (``12.3 deg``, ``< 0.5``); a value in words stays as it is."""
    text, unit = str(value), str(unit)
    try:
        float(text.lstrip("<>=~ "))
    except ValueError:
        return text
    return text if unit in ("-", "nan", "") else f"{text} {unit}"


def figure_labels(audit: pd.DataFrame | None, figure: str) -> dict[str, str]:
    """The labels of one figure in the Snakemake HTML report (rule ``figure``'s ``report()`` flag): its
    headline claim (the first paper number drawn on it, else the first result claim it shows), the
    paper's number and ours with the verdict, and the verdicts of every result claim it shows (the
    summary figures: every result claim). Read from the audit when the report is built; ``NO_LABEL``
    where there is nothing (no audit yet, a figure without claims)."""
    labels = dict.fromkeys(FIGURE_LABELS, NO_LABEL) | {"figure": figure}
    if audit is None:
        return labels
    spec = FIGURES[figure]
    results = audit[audit["kind"] == "result"]
    if spec.kind == "paper":
        shown = audit[audit["claim_id"].astype(str).str.startswith(spec.claims)] if spec.claims else audit.iloc[:0]
        results = shown[shown["kind"] == "result"]
        ids = [i for i in spec.paper_ids() if i in set(results["claim_id"])] or list(results["claim_id"])
        if ids:
            row = audit.set_index("claim_id").loc[ids[0]]
            labels.update(claim=ids[0], paper=_with_unit(row["paper_value"], row["unit"]),
                          ours=_with_unit(row["reproduced_value"], row["unit"]) if _present(row["reproduced_value"])
                          else NO_LABEL, verdict=str(row["verdict"]))
    counts = verdict_counts(results, "result")
    shown_counts = [f"{counts[v]} {v}" for v in KIND_VERDICTS["result"] if counts[v]]
    if shown_counts:
        labels["its result claims"] = " · ".join(shown_counts)
    return labels


def findings(audit: pd.DataFrame, templates=FINDINGS, settings=None) -> list[str]:
    """Fill the finding sentences from the audit; a sentence naming a missing claim, or whose
    ``[when ...]`` verdicts no longer hold, is left out. A placeholder that names a key of
    ``settings`` (``report_settings``: the config values the prose quotes) takes that value."""
    rows = audit.set_index("claim_id")
    settings = settings or {}
    field = {"": "reproduced_value", "paper": "paper_value", "verdict": "verdict"}

    def value(m: re.Match) -> str:
        if m.group(2) is None and m.group(1) in settings:
            return str(settings[m.group(1)])
        return str(rows.loc[m.group(1), field[m.group(2) or ""]])

    out = []
    for text in templates:
        text = SEE.sub("", text, count=1)
        when = re.match(r"\[when ([^\]]*)\]\s*", text)
        if when:
            text = text[when.end():]
            conditions = [c.split("=", 1) for c in when.group(1).split(";")]
            if any(c.strip() not in rows.index or rows.loc[c.strip(), "verdict"] != v.strip()
                   for c, v in conditions):
                continue
        try:
            filled = re.sub(r"\{(\w+)(?::(\w+))?\}", value, text)
        except KeyError:
            continue
        subject = next((m.group(1) for m in re.finditer(r"\{(\w+)(?::\w+)?\}", text)
                        if m.group(1) in rows.index and rows.loc[m.group(1), "kind"] == "result"), None)
        out.append(filled + (evidence_suffix(rows.loc[subject]) if subject and "family" in rows.columns else ""))
    return out


#: The evidence a finding ends with (:func:`evidence_suffix`); tests/science/report parse it back.
EVIDENCE_SUFFIX = re.compile(r" \(family `(?P<family>\w+)`: (?P<verdict>[a-z :-]+?)"
                             r"(?:, the same in (?P<same>\d+) of (?P<draws>\d+) draws)?"
                             r"(?:; ours (?P<rel>[+−]\d+(?:\.\d+)?) % from the paper)?\)$")


def evidence_suffix(row) -> str:
    """`` (family `f`: verdict, the same in k of R draws; ours +x % from the paper)``: the family's verdict as
    the headline counts it, its stability over the Monte Carlo draws and the subject claim's relative
    difference (each part where the audit has it)."""
    text = f" (family `{row['family']}`: {row['family_verdict']}"
    n = row.get("n_draws")
    if n is not None and pd.notna(n) and pd.notna(row.get("family_stability")):
        text += f", the same in {round(float(row['family_stability']) * float(n))} of {int(n)} draws"
    rel = row.get("rel_diff")
    if rel is not None and pd.notna(rel):
        text += f"; ours {100 * float(rel):+.1f} % from the paper".replace("-", "−")
    return text + ")"


def findings_with_pages(audit: pd.DataFrame, settings=None, templates=FINDINGS) -> list[tuple[str, str]]:
    """``(detail page, sentence)`` of every finding that ``findings`` keeps, in template order."""
    out = []
    for text in templates:
        see = SEE.match(text)
        out += [(see.group(1) if see else "audit.md", kept) for kept in findings(audit, [text], settings)]
    return out


PERTURBED = {"coefficients": "every Table 1 coefficient",
             "physical": "every physical link parameter (m, l_c, I of both links) and both friction coefficients"}


def setpoint_text(setpoint_deg) -> str:
    """``(−40°, 120°)``: a set-point as the report and the figure titles print it."""
    return "(" + ", ".join(f"{v:g}°".replace("-", "−") for v in setpoint_deg) + ")"


def report_settings(cfg: dict) -> dict:
    """The config values the interpretation lines, findings and figure titles quote."""
    mc, tr, ws = cfg["montecarlo"], cfg["tracking"], cfg["workspace"]
    return {"grid": tuple(ws["grid"]), "n_points_ws": ws["grid"][0] * ws["grid"][1],
            "band_pct": 100 * cfg["metrics"]["settling_band"], "rel_sd_pct": 100 * mc["rel_sd"],
            "rel_bound_pct": 100 * mc["rel_bound"], "mode": mc["mode"], "perturbed": PERTURBED[mc["mode"]],
            "n_points": tr["n_points"], "duration_s": tr["duration_s"],
            "setpoint": setpoint_text(cfg["regulation"]["setpoint_deg"]),
            "mc_horizon_s": f"{mc['horizon_s']:g}", "n_setpoints": len(mc["setpoints_deg"]), "trials": mc["trials"],
            "tau2_max_Nm": f"{cfg['plant']['tau_max_Nm'][1]:g}",
            "sigma1_deg": f"{cfg['rbf']['sigma_deg'][0]:g}",
            "overshoot_pct": f"{cfg['calibration']['limits']['overshoot_pct']:g}",
            "ci_pct": f"{100 * cfg['statistics']['ci_level']:g}"}


def _fill(template: str, settings: dict) -> str:
    try:
        return template.format(**settings)
    except KeyError:  # no settings given: keep the line with its placeholders visible
        return template


# The report's pages (file names under the reports folder): the headline first, then the details.
PAGES = {"README.md": "the headline", "audit.md": "every claim by experiment, and what could not be reproduced",
         "figures.md": "each of the paper's figures as we drew it (the paper's numbers marked where it prints "
                       "them), with the claims it shows",
         "sensitivity.md": "the verdicts under each alternative analysis choice",
         "readings.md": "the verdicts across the readings of what the paper leaves open",
         GLOSSARY_PAGE: "the terms these pages use"}
SUMMARY_FIGURES = set(SUMMARY_FIGURE_NAMES)  # on the headline, not on figures.md
HEADLINE_MAX_LINES = 150  # the headline is read in five minutes; the details live on the other pages
TITLE = "Reproduction report: PD control with RBF-network gains (PDN)"
DASHBOARD, FOREST, SPREAD = "dashboard_verdicts", "forest_montecarlo_medians", "verdict_spread"  # summary figures


def _nav(page: str) -> list[str]:
    """The line under a detail page's title: back to the headline, and the other pages."""
    links = [f"[{p.removesuffix('.md')}]({p})" for p in PAGES if p not in ("README.md", page)]
    return [f"[← headline](README.md) · {' · '.join(links)}", ""]


def what_ran(settings: dict) -> str:
    """The first sentence's body: the study as configured."""
    return ("The paper's whole study, from its equations and the config's values (`config/config.yaml`): gain "
            f"calibration on {settings.get('n_points_ws', '?')} workspace points, the RBF networks (eq. 9-12), "
            f"regulation at {settings.get('setpoint', '?')}, a Monte Carlo of {settings.get('trials', '?')} perturbed "
            f"plants at {settings.get('n_setpoints', '?')} set-points, a disturbance pulse and owl tracking, then "
            "Lilliefors, Kruskal–Wallis, Friedman/Wilcoxon and bootstrap statistics and an audit of every claim.")


def render_pages(*, audit: pd.DataFrame, sensitivity: pd.DataFrame, regulation: pd.DataFrame,
                 tracking: pd.DataFrame, rbf_fit: pd.DataFrame, run_info: dict, figures: list[str], tables=(),
                 settings=None, variants=None, readings: dict | None = None,
                 draw_counts: pd.DataFrame | None = None, margin_curve: pd.DataFrame | None = None) -> dict[str, str]:
    """The report's Markdown pages, ``{file name: text}`` for every page of ``PAGES``.

    ``README.md`` is the headline (what was run, the verdict dashboard, the counts, the findings and the
    pages behind them); the detail pages hold everything else. ``figures`` are the figure names the run
    drew (the dashboard figures among them are shown on the headline); ``settings`` fills the prose
    (``report_settings``); ``variants`` maps each sensitivity variant to its config override;
    ``readings`` (optional): the reading space's tables (``pdnstudy.readings.page.PAGE_TABLES``) with
    ``n_axes``, ``robust_fraction`` and ``pins`` (the axis values the paper's numbers pin);
    ``draw_counts`` and ``margin_curve`` (optional): the counts over the default's Monte Carlo draws and
    under scaled margins (``pdnstudy.audit.draws.count_range``, ``pdnstudy.audit.evaluate.margin_curve``).
    """
    settings = settings or {}
    pages = {"README.md": headline_page(audit=audit, sensitivity=sensitivity, run_info=run_info, figures=figures,
                                        settings=settings, readings=readings, draw_counts=draw_counts,
                                        margin_curve=margin_curve),
             "audit.md": audit_page(audit, settings),
             "figures.md": figures_page(audit=audit, regulation=regulation, tracking=tracking, rbf_fit=rbf_fit,
                                        figures=[f for f in figures if f not in SUMMARY_FIGURES],
                                        tables=tables, settings=settings),
             "sensitivity.md": sensitivity_page(sensitivity, variants or {}),
             "readings.md": readings_page(readings),
             GLOSSARY_PAGE: ["# Glossary", "", *_nav(GLOSSARY_PAGE), *glossary_lines(), ""]}
    return {name: "\n".join(lines) + "\n" for name, lines in pages.items()}


def verdict_spread_lines(audit: pd.DataFrame, draw_counts: pd.DataFrame | None,
                         margin_curve: pd.DataFrame | None) -> list[str]:
    """How much the counts rest on the Monte Carlo draw and on the margins' sizes: the family counts'
    range over the draws, the result claims whose verdict every draw gives, and the counts under every
    margin scaled by each factor of data/margins.yaml."""
    lines = []
    shown = (V.REPRODUCED, V.PARTLY, V.NOT)
    if draw_counts is not None and len(draw_counts):
        d = draw_counts.set_index("family_verdict")
        res = audit[audit["kind"] == "result"]
        n_draws = int(res["n_draws"].max()) if "n_draws" in res.columns else None
        stable = int((res["stability"] == 1).sum()) if "stability" in res.columns else None
        counted = family_counts(audit)
        rng = ", ".join(f"{v} {counted[v]} ({int(d.loc[v, 'min'])}–{int(d.loc[v, 'max'])})"
                        for v in shown if v in d.index)
        lines += [f"Over the default's independent Monte Carlo draws (config `draws`), the result families "
                  f"are {rng} (as counted above, and the range of each draw's own count; `tables/draw_counts.csv`)."
                  + (f" {stable} of {len(res)} result claims give the same verdict in every draw"
                     f"{f' of {n_draws}' if n_draws else ''} (`claims_audit.csv`, column `stability`); a claim "
                     "whose verdict moves is decided on the pooled evidence of the draws where it is one "
                     "Monte Carlo number (its note says so)."
                     if stable is not None else ""), ""]
    if margin_curve is not None and len(margin_curve):
        m = margin_curve.pivot(index="family_verdict", columns="factor", values="n_families")
        factors = sorted(m.columns)
        head = " / ".join(f"×{f:g}" for f in factors)
        parts = "; ".join(f"{v} " + " / ".join(str(int(m.loc[v, f])) for f in factors) for v in shown if v in m.index)
        lines += [f"With every relevance margin (`data/margins.yaml`) scaled {head}: {parts} result families "
                  "(draw 0, before the pooled decisions; `tables/margin_curve.csv`).", ""]
    return lines


def headline_page(*, audit, sensitivity, run_info, figures, settings, readings=None, draw_counts=None,
                  margin_curve=None) -> list[str]:
    """The headline: the answer in three sentences and the verdict table (the first screen), the dashboard, the
    counts and how much they rest on the draw and the margins, the findings, the reading space, the detail pages,
    and at the end what was run (versions and provenance)."""
    lines = [f"# {TITLE}", "",
             "Muñiz-Montero, Sánchez-Gaspariano, Lemus-López (2025), re-run end to end by `snakemake --cores 2`. "
             "Every number on these pages is read from a file the pipeline wrote; terms: "
             f"[glossary]({GLOSSARY_PAGE}).", ""]
    lines += [*(f"{t}  " for t in answer_sentences(audit, what_ran(settings))), ""]
    lines += ["Result families by experiment (each family counted once; its member claims, with the paper's number, "
              "ours and the difference, in [audit.md](audit.md)):", "", *verdict_table(audit), ""]
    if DASHBOARD in figures:
        lines += [f"![{FIGURE_TITLES[DASHBOARD]}](figures/{DASHBOARD}.png)", ""]
    lines += ["## Verdicts", "",
              "Result claims (decided by what the pipeline simulated; rules in `docs/verdict_rules.md`):", "",
              counts_line(audit, "result", bold=True), "",
              "Checked on their own line, not counted as results: the paper's numbers against each other "
              "(consistency) and values the study is configured with (setup).", "",
              *[f"- {counts_line(audit, k)}" for k in KINDS if k != "result"], ""]
    lines += verdict_spread_lines(audit, draw_counts, margin_curve)
    if SPREAD in figures:
        lines += [f"![{FIGURE_TITLES[SPREAD]}](figures/{SPREAD}.png)", ""]
    flips = sensitivity[sensitivity["flips"] > 0]
    lines += ["## Findings that matter", ""]
    lines += [f"{i}. {t} ([details]({page}))" for i, (page, t) in enumerate(findings_with_pages(audit, settings), 1)]
    lines += ["", f"{len(flips)} of {len(sensitivity)} claims change verdict under at least one alternative "
              "analysis choice ([sensitivity](sensitivity.md)).", ""]
    if readings is not None:
        lines += reading_headline_lines(readings)
    if FOREST in figures:
        lines += [f"## {FIGURE_TITLES[FOREST]}", "", f"![{FIGURE_TITLES[FOREST]}](figures/{FOREST}.png)", ""]
    lines += ["## Detail pages", ""]
    lines += [f"- [{p}]({p}): {what}." for p, what in PAGES.items() if p != "README.md"]
    lines += ["- `tables/`: every table as CSV and Markdown (listed in [figures.md](figures.md#tables)); "
              "`claims_audit.csv`: one row per claim.", ""]
    lines += ["## What was run", "", "| | |", "|---|---|", *[f"| {k} | `{v}` |" for k, v in run_info.items()], ""]
    return lines


SIZE_COLUMNS = ("claim", "paper", "ours", "unit", "Δ %", "margin %", "verdict", "cause")


def _pct(x) -> str:
    return "" if pd.isna(x) else f"{100 * float(x):+.3g}".replace("-", "−")


def size_rows(audit: pd.DataFrame) -> pd.DataFrame:
    """The audit rows as a reader sees them (:data:`SIZE_COLUMNS`): the paper's number and ours, our relative
    difference and the margin in per cent of the paper's number (empty where a claim has no number), the verdict
    and a result's family cause (its first clause)."""
    paper = pd.to_numeric(audit["paper_value"], errors="coerce").abs()
    margin = audit["margin"].astype(float) / paper.where(paper > 0) if "margin" in audit.columns else paper * math.nan
    cause = audit["cause"].fillna("").astype(str).str.split(":").str[0] if "cause" in audit.columns else ""
    return pd.DataFrame({"claim": audit["claim_id"], "paper": audit["paper_value"].fillna("").astype(str),
                         "ours": audit["reproduced_value"].fillna("").astype(str), "unit": audit["unit"].fillna(""),
                         "Δ %": audit["rel_diff"].map(_pct) if "rel_diff" in audit.columns else "",
                         "margin %": margin.map(lambda m: "" if pd.isna(m) else f"±{100 * m:.3g}"),
                         "verdict": audit["verdict"], "cause": cause}, columns=list(SIZE_COLUMNS))


def audit_page(audit: pd.DataFrame, settings: dict) -> list[str]:
    """Every claim, one table per experiment, the interpretations used, and what could not be reproduced."""
    lines = ["# Claims audit", "", *_nav("audit.md"),
             "One row per claim of `data/claims.yaml`, grouped by experiment; the note gives the reason "
             "(rules: `docs/verdict_rules.md`).", "", "## Interpretations of the paper used here", ""]
    lines += [f"{i}. {_fill(t, settings)}" for i, t in enumerate(INTERPRETATIONS, 1)] + [""]
    lines += ["Each table: the claim, the paper's number, ours, our relative difference from the paper's (Δ %), the "
              "relevance margin as a share of the paper's number, the verdict and, for a result, its family's cause; "
              "the quantity, the note, the quote and the uncertainties are columns of "
              "[`claims_audit.csv`](claims_audit.csv) ([glossary](glossary.md)).", ""]
    experiments = audit["claim_id"].map(experiment_of)
    for experiment in sorted(experiments.unique()):
        lines += [f"## {experiment}", "", markdown_table(size_rows(audit[experiments == experiment])), ""]
    lines += ["## What could not be reproduced, and why", ""]
    if "family_verdict" in audit.columns:  # families grouped by cause (docs/verdict_rules.md, "Causes")
        return lines + why_markdown(audit)
    bad = audit[audit["verdict"].isin(NOT_HOLDING)]
    lines += [f"- **{r.claim_id}** ({r.verdict}): paper {r.paper_value}, "
              + (f"ours {r.reproduced_value}" if _present(r.reproduced_value) else "no reproduced value")
              + f". {r.note}" for r in bad.itertuples()]
    return lines


def figures_page(*, audit, regulation, tracking, rbf_fit, figures, tables, settings) -> list[str]:
    """Each paper figure as we drew it, with the numbers and the claims beside it, then the tables."""
    lines = ["# Figures, as we drew them (the paper's numbers marked where it prints them)", "", *_nav("figures.md")]
    pdn = regulation.set_index("controller")
    for fig in figures:
        lines += [f"## {_fill(FIGURE_TITLES.get(fig, fig), settings)}", "", f"![{fig}](figures/{fig}.png)", ""]
        if fig == "fig01b_workspace":
            grid = settings.get("grid", ("?", "?"))
            lines += [f"The points are a {grid[0]} x {grid[1]} joint-space grid below the shoulder (a stand-in: the paper's are not "
                      "published), split as a checkerboard; the `workspace` stage stops the run unless every "
                      "regulation and Monte Carlo set-point lies inside the convex hull of the training points.", ""]
        if fig == "fig02_gains":
            lines += [f"PDN gains at the regulation set-point: k_p1 = {pdn.loc['PDN', 'kp1']:.4g}, "
                      f"k_p2 = {pdn.loc['PDN', 'kp2']:.4g} (PD: {pdn.loc['PD', 'kp1']:.4g}, {pdn.loc['PD', 'kp2']:.4g}). "
                      f"Held-out relative error of the networks (median / max): "
                      + "; ".join(f"joint {int(r.joint)}: {r.heldout_rel_err_median:.3g} / {r.heldout_rel_err_max:.3g}"
                                  for r in rbf_fit.itertuples())
                      + ". Smallest raw gain over the workspace grid: "
                      + "; ".join(f"k_p{int(r.joint)} {r.kp_min_workspace:.4g} (floor active on "
                                  f"{100 * r.floor_fraction:.1f} % of the grid)" for r in rbf_fit.itertuples())
                      + ".", ""]
        if fig == "fig08_tracking":
            t = tracking.set_index("controller")
            lines += ["Our owl: L2 " + ", ".join(f"{c} {t.loc[c, 'L2_pct_of_PD']:.2f} %" for c in t.index)
                      + " of PD; energy " + ", ".join(f"{c} {t.loc[c, 'energy_pct_of_Tanh']:.2f} %" for c in t.index)
                      + " of Tanh.", ""]
        rows = _claims_for(audit, FIGURE_CLAIMS.get(fig, ()))
        if len(rows):
            lines += [markdown_table(rows), ""]
    lines += ["## Tables", "", "Each as CSV and Markdown under `tables/`: "
              + ", ".join(f"[{t}](tables/{t}.md)" for t in tables) + ".", ""]
    return lines


def _override_text(override, prefix="") -> str:
    """A variant's config override in words: ``{"metrics": {"settling_band": 0.02}}`` -> ``metrics.settling_band = 0.02``."""
    if isinstance(override, dict):
        return "; ".join(_override_text(v, f"{prefix}{k}.") for k, v in override.items())
    return f"{prefix.rstrip('.')} = {override}"


def sensitivity_page(sensitivity: pd.DataFrame, variants: dict) -> list[str]:
    """The claims whose verdict flips under a variant (the others are counted, and listed in the CSV)."""
    lines = ["# Sensitivity", "", *_nav("sensitivity.md"),
             "Each variant changes one analysis choice and reruns only what depends on it:", "",
             *[f"- `{name}`: {_override_text(override)}" for name, override in variants.items()], ""]
    flips = sensitivity[sensitivity["flips"] > 0]
    verdict_cols = [c for c in sensitivity.columns if not c.endswith("_value") and c not in ("section", "quantity")]
    lines += [f"{len(flips)} of {len(sensitivity)} claims change verdict under at least one variant; the "
              f"{len(sensitivity) - len(flips)} others keep theirs under every variant "
              "(all in [`tables/sensitivity.csv`](tables/sensitivity.csv)).", ""]
    return lines + ([markdown_table(flips[verdict_cols]), ""] if len(flips) else [])


def readings_page(readings: dict | None) -> list[str]:
    lines = ["# Reading space", "", *_nav("readings.md")]
    if readings is None:
        return lines + ["Not run for this report (`readings.run: false`): every verdict rests on the default reading "
                        "of what the paper leaves open. The design of `data/readings.yaml` (method: "
                        "`docs/reading_space.md`) runs with `readings.run: true`, the default config.", ""]
    tables = {k: v for k, v in readings.items() if k in PAGE_TABLES}
    return lines + reading_page_lines(tables, n_axes=readings["n_axes"], robust_fraction=readings["robust_fraction"],
                                      pins=readings.get("pins", ()))
