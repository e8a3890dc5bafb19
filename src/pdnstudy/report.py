"""The reproduction report, ``reports/README.md``, rendered from the pipeline's files.

Every number in it is read from a table the pipeline wrote; the prose around
them is fixed text. ``render`` takes already-loaded tables (no file I/O).
"""

from __future__ import annotations

import pandas as pd

from .io import markdown_table

INTERPRETATIONS = [
    "Eq. (8) prints `diag{k_pi(q_d)} q̈`; we use `q̃ = q_d − q` (the text, eq. 5 and the proof say so).",
    "Eq. (18) prints `tanh(k_pi) q̃`; the Tanh controller is `τ = Kp tanh(q̃) − Kv tanh(q̇) + g(q)`.",
    "The arm starts hanging at rest, `q(0) = (0, 0)`, `q̇(0) = 0`; rule (6) then gives the paper's PD gains.",
    "Dynamics in radians; errors, metrics and the RBF widths σ in degrees; L2 of eq. (19) is the RMS of ‖q̃‖ in degrees.",
    "Inverse kinematics with atan2 (eq. 10 holds only below the shoulder); unreachable targets are errors.",
    "Table 1's C(q, q̇) is not a Christoffel factorization; only C(q, q̇)q̇ is used and compared.",
    "A physical parameter set reproduces Table 1 (DESIGN §7); it backs the Lagrangian check and the `physical` Monte Carlo mode.",
    "Settling time: last exit from a 5 % band of |q̃_i(0)| (2 % as a sensitivity variant).",
    "Monte Carlo: truncated Gaussian factors, sd 5 % truncated at ±15 %, on every Table 1 coefficient; controllers keep the nominal gravity model. The paper's boxplot 'L2' is ISE/T in deg²; both it and the RMS L2 are computed.",
    "The 100 workspace points and the owl are not published: both are generated deterministically from the config.",
    "Point-to-point tracking: the set-point steps through the 200 owl points, each held 25 s / 200; PDN re-evaluates its gains at each step.",
    "Energy is eq. (20), ∫ |τ1 q̇1 + τ2 q̇2| dt.",
]

FIGURE_CLAIMS = {  # figure -> claim-id prefixes whose rows are shown beside it
    "fig01b_workspace": ("rbf_", "cal_"),
    "fig02_gains": ("rbf_",),
    "fig03_regulation": ("reg_L2",),
    "fig04_torques_speeds": ("reg_tau", "reg_qdot", "reg_speed", "reg_settl", "reg_Ts"),
    "fig05_montecarlo_bands": ("mc_single_dispersion", "mc_q1_dispersion", "mc_disp"),
    "fig06_boxplots": ("mc_single",),
    "fig07_disturbance": ("dist",),
    "fig08_tracking": ("track",),
}
FIGURE_TITLES = {
    "fig01a_arm": "Fig. 1a — the two-link arm at (−40°, 120°)",
    "fig01b_workspace": "Fig. 1b — desired positions (training / held-out) and the owl",
    "fig02_gains": "Fig. 2 — interpolated gains k_p1(q_d), k_p2(q_d)",
    "fig03_regulation": "Fig. 3 — regulation errors and L2 at (−40°, 120°)",
    "fig04_torques_speeds": "Fig. 4 — torques and joint speeds",
    "fig05_montecarlo_bands": "Fig. 5 — Monte Carlo mean ± 1 sd of the errors",
    "fig06_boxplots": "Fig. 6 — Monte Carlo boxplots at (−40°, 120°)",
    "fig07_disturbance": "Fig. 7 — rejection of a torque pulse on joint 2",
    "fig08_tracking": "Fig. 8 — point-to-point owl tracking",
}
AUDIT_COLUMNS = ["claim_id", "section", "quantity", "paper_value", "reproduced_value", "unit", "verdict", "note"]


def _claims_for(audit: pd.DataFrame, prefixes) -> pd.DataFrame:
    mask = audit["claim_id"].astype(str).str.startswith(tuple(prefixes))
    return audit.loc[mask, ["claim_id", "paper_value", "reproduced_value", "unit", "verdict"]]


def render(*, audit: pd.DataFrame, sensitivity: pd.DataFrame, regulation: pd.DataFrame, tracking: pd.DataFrame,
           rbf_fit: pd.DataFrame, run_info: dict, figures: list[str]) -> str:
    """The Markdown report."""
    counts = audit["verdict"].value_counts()
    lines = ["# Reproduction report: PD control with RBF-network gains (PDN)", "",
             "Muñiz-Montero, Sánchez-Gaspariano, Lemus-López (2025), re-run end to end by `snakemake --cores 2`. "
             "Every number below is read from a file the pipeline wrote.", "",
             "## What was run", ""]
    lines += [f"- {k}: `{v}`" for k, v in run_info.items()]
    lines += ["", "## Verdicts", "",
              ", ".join(f"**{counts.get(v, 0)}** {v}" for v in
                        ("reproduced", "partly", "not reproduced", "inconsistent in paper", "not checkable")), ""]
    flips = sensitivity[sensitivity["flips"] > 0]
    lines += [f"{len(flips)} of {len(sensitivity)} claims change verdict under at least one alternative analysis "
              "choice (see *Sensitivity*).", "",
              "## Interpretations of the paper used here", ""]
    lines += [f"{i}. {t}" for i, t in enumerate(INTERPRETATIONS, 1)]
    lines += ["", "## Figures, with our numbers beside the paper's", ""]
    pdn = regulation.set_index("controller")
    for fig in figures:
        lines += [f"### {FIGURE_TITLES.get(fig, fig)}", "", f"![{fig}](figures/{fig}.png)", ""]
        if fig == "fig02_gains":
            lines += [f"PDN gains at the regulation set-point: k_p1 = {pdn.loc['PDN', 'kp1']:.4g}, "
                      f"k_p2 = {pdn.loc['PDN', 'kp2']:.4g} (PD: {pdn.loc['PD', 'kp1']:.4g}, {pdn.loc['PD', 'kp2']:.4g}). "
                      f"Held-out relative error of the networks (median / max): "
                      + "; ".join(f"joint {int(r.joint)}: {r.heldout_rel_err_median:.3g} / {r.heldout_rel_err_max:.3g}"
                                  for r in rbf_fit.itertuples()) + ".", ""]
        if fig == "fig08_tracking":
            t = tracking.set_index("controller")
            lines += ["Our owl: L2 " + ", ".join(f"{c} {t.loc[c, 'L2_pct_of_PD']:.2f} %" for c in t.index)
                      + " of PD; energy " + ", ".join(f"{c} {t.loc[c, 'energy_pct_of_Tanh']:.2f} %" for c in t.index)
                      + " of Tanh.", ""]
        rows = _claims_for(audit, FIGURE_CLAIMS.get(fig, ()))
        if len(rows):
            lines += [markdown_table(rows), ""]
    lines += ["## Claims audit", "", "One row per claim in `data/claims.yaml`; the note gives the reason.", "",
              markdown_table(audit[AUDIT_COLUMNS]), "",
              "## Sensitivity", "",
              "Each variant changes one analysis choice and reruns only what depends on it "
              "(settling band 2 %, perturbation sd 10 %, physical-parameter Monte Carlo, 5 s horizon, "
              "paired Friedman test). Claims whose verdict flips come first.", ""]
    verdict_cols = [c for c in sensitivity.columns if not c.endswith("_value") and c not in ("section", "quantity")]
    lines += [markdown_table(sensitivity[verdict_cols]), "",
              "## What could not be reproduced, and why", ""]
    bad = audit[audit["verdict"].isin(["not reproduced", "inconsistent in paper", "not checkable"])]
    lines += [f"- **{r.claim_id}** ({r.verdict}): paper {r.paper_value}, ours {r.reproduced_value}. {r.note}"
              for r in bad.itertuples()]
    return "\n".join(lines) + "\n"
