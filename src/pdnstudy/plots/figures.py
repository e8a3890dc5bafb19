"""The registry of the paper's figures: what each one is, shows and needs, in one place.

The figure rule (``workflow/rules/report.smk``) takes its wildcard values,
report categories, config keys and inputs from here; the report
(``pdnstudy.report.pages``) its titles and the claim rows shown beside each figure;
``pdnstudy.plots.build`` the module that draws it. Pure data: no plotting, no
file paths (the rule maps each input name to its file).

Claim ids refer to ``data/claims.yaml``. ``FigureSpec.paper`` names the claims
whose printed values are drawn as markers beside ours; they are only drawn,
never computed with. Only numbers the paper prints are drawn; values it merely
implies (the ``*_implied`` claims) are not.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

# What each input of a figure holds, so the script knows how to read it:
# "table" a CSV, "network" a GainNetwork JSON, "series" a SimResult npz,
# "arrays" a plain npz of arrays, "claims" the validated claims YAML.
INPUT_KINDS = MappingProxyType({
    "points": "table",              # workspace points: x_m, y_m, q_des1_deg, q_des2_deg, split
    "network": "network",           # the fitted RBF gain network
    "regulation_series": "series",  # regulation time series, nominal plant
    "regulation_table": "table",    # regulation.csv (L2_pct_of_PDN, ...)
    "bands": "arrays",              # Monte Carlo bands: sp<i>_mean_deg, sp<i>_sd_deg, sp<i>_n
    "trials": "table",              # Monte Carlo trials (setpoint_index, controller, Ts1_s, ...)
    "disturbance_series": "series",  # disturbance time series
    "tracking_series": "series",    # owl-tracking time series
    "tracking_table": "table",      # tracking.csv (L2_pct_of_PD, energy_pct_of_Tanh)
    "owl": "table",                 # owl points: x_m, y_m, q_des1_deg, q_des2_deg
    "claims": "claims",             # data/claims.yaml
    "audit": "table",               # the default's claims audit (audit.csv: the family columns of audit v3)
    "montecarlo_summary": "table",  # statistics summary.csv (median, ci_low, ci_high per scenario x metric)
    "claim_robustness": "table",    # the reading space's claim_robustness.csv (when the reading space runs)
    "seed_replicates": "table",     # the reading space's seed_replicates.csv: the noise baseline (idem)
    "margin_curve": "table",        # the headline's counts under scaled margins (rule audit_draws)
    "draw_counts": "table",         # the headline's counts over the Monte Carlo draws (rule audit_draws)
})
#: Figure kinds: the paper's own figures, and the summaries of the audit shown first on the report's pages.
FIGURE_KINDS = ("paper", "summary")


@dataclass(frozen=True)
class FigureSpec:
    """One figure of the paper as the pipeline makes it.

    ``name`` is the file stem under ``reports/figures/``; ``title`` its heading
    in the report; ``category`` its report category (the pipeline stage);
    ``module`` the ``pdnstudy.plots`` module whose ``build_<name>`` draws it;
    ``inputs`` the names (``INPUT_KINDS``) of the files it reads; ``config``
    the config keys it reads (dotted paths, ``pdnstudy_workflow.keys.select``), so that no
    other change reruns it; ``claims`` the claim-id prefixes whose audit
    rows the report shows beside it; ``paper`` maps each marker to the claim id
    whose value it draws (nested by panel where a figure has several); ``optional``
    the inputs it draws without when the run has none (e.g. the reading space's tables);
    ``kind`` ``paper`` (a figure of the paper) or ``summary`` (the audit at a glance).
    """

    name: str
    title: str
    category: str
    module: str
    inputs: tuple[str, ...] = ()
    config: tuple[str, ...] = ()
    claims: tuple[str, ...] = ()
    paper: Mapping = field(default_factory=dict)
    optional: tuple[str, ...] = ()
    kind: str = "paper"

    def __post_init__(self):
        if self.kind not in FIGURE_KINDS:
            raise ValueError(f"figure {self.name}: kind {self.kind!r} is not one of {FIGURE_KINDS}")
        if not set(self.optional) <= set(self.inputs):
            raise ValueError(f"figure {self.name}: optional inputs {self.optional} are not among its inputs")
        unknown = [i for i in self.inputs if i not in INPUT_KINDS]
        if unknown:
            raise ValueError(f"figure {self.name}: unknown input(s) {unknown}; known: {sorted(INPUT_KINDS)}")
        if self.paper and "claims" not in self.inputs:
            raise ValueError(f"figure {self.name} draws paper values but does not read the claims")

    def paper_ids(self) -> tuple[str, ...]:
        """Every claim id drawn on the figure (``paper`` flattened)."""
        return tuple(_flatten(self.paper))


def _flatten(mapping):
    for ref in mapping.values():
        if isinstance(ref, Mapping):
            yield from _flatten(ref)
        else:
            yield ref


_SPECS = (
    FigureSpec("dashboard_verdicts", "The verdicts at a glance", "0 Verdicts", "summary",
               inputs=("audit", "claim_robustness", "seed_replicates"),
               optional=("claim_robustness", "seed_replicates"),
               config=("readings.run",),
               kind="summary"),
    FigureSpec("forest_montecarlo_medians", "The paper's Monte Carlo medians against ours", "0 Verdicts",
               "summary", inputs=("audit", "montecarlo_summary", "claims"),
               config=("montecarlo.setpoints_deg", "statistics.ci_level"), kind="summary"),
    FigureSpec("verdict_spread", "How much the verdicts rest on the margins and on the draw", "0 Verdicts",
               "summary", inputs=("margin_curve", "draw_counts"), config=("draws",), kind="summary"),
    FigureSpec("fig01a_arm", "Fig. 1a — the two-link arm at {setpoint}", "1 Model", "arm",
               config=("plant.l_m", "regulation.setpoint_deg")),
    FigureSpec("fig01b_workspace", "Fig. 1b — desired positions (training / held-out) and the owl",
               "2 Calibration and RBF", "arm", inputs=("points", "owl"),
               config=("plant.l_m", "montecarlo.setpoints_deg"),
               claims=("rbf_n_train", "fig1b_", "calib_")),
    FigureSpec("fig02_gains", "Fig. 2 — interpolated gains k_p1(q_d), k_p2(q_d)", "2 Calibration and RBF", "arm",
               inputs=("network",), config=("workspace.q1_range_deg", "workspace.q2_range_deg", "rbf.kp_floor"),
               claims=("rbf_sigma", "rbf_cond11", "rbf_kp", "pdn_rho")),
    FigureSpec("fig03_regulation", "Fig. 3 — regulation errors and L2 at {setpoint}", "3 Regulation",
               "regulation", inputs=("regulation_series", "regulation_table", "claims"),
               config=("regulation.setpoint_deg",),
               claims=("reg_L2",), paper={"PD": "reg_L2_PD_pct", "Tanh": "reg_L2_Tanh_pct"}),
    FigureSpec("fig04_torques_speeds", "Fig. 4 — torques and joint speeds", "3 Regulation", "regulation",
               inputs=("regulation_series", "claims"),
               config=("plant.tau_max_Nm", "calibration.limits.qdot_dps", "regulation.setpoint_deg"),
               claims=("reg_tau", "reg_qdot", "reg_Ts", "reg_overshoot", "reg_Tanh_", "stab_"),
               paper={"tau1": {"PD": "reg_tau1_peak_PD", "PDN": "reg_tau1_peak_PDN", "Tanh": "reg_tau1_initial_Tanh"},
                      "tau2": {"PD": "reg_tau2_peak_PD", "PDN": "reg_tau2_peak_PDN", "Tanh": "reg_tau2_initial_Tanh"}}),
    FigureSpec("fig05_montecarlo_bands", "Fig. 5 — Monte Carlo mean ± 1 sd of the errors", "4 Monte Carlo",
               "montecarlo", inputs=("regulation_series", "bands"),
               config=("regulation.setpoint_deg", "montecarlo.setpoints_deg", "montecarlo.horizon_s"),
               claims=("mc1_q1_", "mc1_q2_", "mc1_all_settled", "mcp_all_settled")),
    FigureSpec("fig06_boxplots", "Fig. 6 — Monte Carlo boxplots at {setpoint}", "4 Monte Carlo", "montecarlo",
               inputs=("trials", "claims"), config=("montecarlo.setpoints_deg", "montecarlo.rel_bound"),
               claims=("mc1_Ts", "mc1_e", "mc1_ISE", "mc1_L2", "mc1_normality"),
               paper={"Ts1_s": {"PDN": "mc1_Ts1_PDN_median"}, "Ts2_s": {"Tanh": "mc1_Ts2_Tanh_median"},
                      "e2_final_deg": {"PD": "mc1_e2_PD_median"}, "ISE_deg2s": {"Tanh": "mc1_ISE_Tanh_median"},
                      "ISE_over_T_deg2": {"Tanh": "mc1_L2_Tanh_median"}}),
    FigureSpec("fig07_disturbance", "Fig. 7 — rejection of a torque pulse on joint 2", "5 Disturbance",
               "disturbance", inputs=("disturbance_series", "claims"),
               config=tuple(f"disturbance.{k}"
                            for k in ("setpoint_deg", "joint", "torque_Nm", "start_s", "duration_s")),
               claims=("dist_",), paper={"q2_dip": "dist_q2_min_PD"}),
    FigureSpec("fig08_tracking", "Fig. 8 — point-to-point owl tracking", "6 Tracking", "tracking",
               inputs=("owl", "tracking_series", "tracking_table", "claims"),
               config=("plant.l_m", "calibration.limits.qdot_dps"),
               claims=("trk_",),
               paper={"L2": {"PD": "trk_L2_PD_pct", "PDN": "trk_L2_PDN_pct", "Tanh": "trk_L2_Tanh_pct"},
                      "energy": {"PD": "trk_energy_PD_pct", "PDN": "trk_energy_PDN_pct",
                                 "Tanh": "trk_energy_Tanh_pct"}}),
)

FIGURES: Mapping[str, FigureSpec] = MappingProxyType({s.name: s for s in _SPECS})
FIGURE_NAMES = tuple(FIGURES)
#: The reading space's figures (drawn by its own rule from every reading's audit, not by the figure rule).
READING_FIGURE_NAMES = ("figR1_readings_spec_curve", "figR2_readings_axis_effects")
PAPER_FIGURE_NAMES = tuple(n for n, s in FIGURES.items() if s.kind == "paper")
SUMMARY_FIGURE_NAMES = tuple(n for n, s in FIGURES.items() if s.kind == "summary")
FIGURE_TITLES = MappingProxyType({n: s.title for n, s in FIGURES.items()})
FIGURE_CLAIMS = MappingProxyType({n: s.claims for n, s in FIGURES.items() if s.claims})
FIGURE_STAGE = MappingProxyType({n: s.category for n, s in FIGURES.items()})

# The experiment of a claim, for the report's pages and the dashboard: the category of the first figure
# that shows it, else the category its id prefix names here (claims no figure shows).
_EXPERIMENT_PREFIXES = (("tune_", "1 Model"), ("cfg_", "1 Model"), ("mc1_", "4 Monte Carlo"),
                        ("mcp_", "4 Monte Carlo"))
OTHER_EXPERIMENT = "7 Other"


def experiment_of(claim_id: str) -> str:
    """The report category (``FigureSpec.category``) a claim belongs to."""
    for name, prefixes in FIGURE_CLAIMS.items():
        if str(claim_id).startswith(prefixes):
            return FIGURE_STAGE[name]
    return next((cat for prefix, cat in _EXPERIMENT_PREFIXES if str(claim_id).startswith(prefix)), OTHER_EXPERIMENT)


# --- the paper's values drawn on a figure ------------------------------------------------------

def _numeric_claims(claims_list) -> dict:
    """``{id: claim}`` of the claims whose ``value`` is a plain finite number."""
    out = {}
    for c in claims_list or []:
        if isinstance(c, dict) and "id" in c:
            v = c.get("value")
            if isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v):
                out[str(c["id"])] = c
    return out


def paper_values(claims_list, mapping) -> dict:
    """Replace each claim id in the (nested) ``mapping`` by the claim's numeric ``value``.

    Ids absent from ``claims_list`` (or whose value is not a number) are
    dropped; nested mappings are kept (possibly empty).
    """
    claims = _numeric_claims(claims_list)
    out = {}
    for key, ref in mapping.items():
        if isinstance(ref, Mapping):
            out[key] = paper_values(claims_list, ref)
        elif ref in claims:
            out[key] = float(claims[ref]["value"])
    return out


def paper_range(claims_list, claim_id) -> tuple[float, float] | None:
    """``(value − abs_tol, value + abs_tol)`` of a numeric claim (its stated range), or None."""
    c = _numeric_claims(claims_list).get(claim_id)
    if c is None:
        return None
    v, tol = float(c["value"]), float((c.get("rule") or {}).get("abs_tol", 0.0))
    return (v - tol, v + tol)
