"""Stage `figures`: the paper's Fig. 1-8 from the pipeline's results (pdnstudy.plots).

Relies on exactly these names (the rule must provide them):

input:
    points              results/workspace/points.csv            (x_m, y_m, qd1_deg, qd2_deg, split)
    network             results/rbf/network.json                (GainNetwork.from_json)
    regulation_series   results/default/regulation/timeseries.npz       (t_s, q_rad, qdot_rad_s, tau_Nm, qd_rad, controllers)
    regulation_table    results/default/regulation/regulation.csv       (controller, L2_pct_of_PDN, ...)
    bands               results/default/montecarlo/bands.npz    (sp0_mean_deg, sp0_sd_deg, sp0_n, ...)
    trials              results/default/montecarlo/trials.csv   (setpoint_index, controller, Ts1_s, ...)
    disturbance_series  results/disturbance/timeseries.npz      (t_s, q_rad, qd_rad, tau_Nm, controllers)
    tracking_series     results/default/tracking/timeseries.npz (t_s, q_rad, qdot_rad_s, tau_Nm, qd_rad, controllers)
    tracking_table      results/default/tracking/tracking.csv   (controller, L2_pct_of_PD, energy_pct_of_Tanh)
    owl                 results/default/tracking/owl.csv        (x_m, y_m, qd1_deg, qd2_deg)
    claims              data/claims.yaml                        (list of {id, value, ...}; paper values, markers only)
    style               workflow/report/pdnstudy.mplstyle
output (reports/figures/<name>.png and .pdf; each pair must share its stem):
    fig01a_arm_png, fig01a_arm_pdf                       Fig. 1a  arm diagram
    fig01b_workspace_png, fig01b_workspace_pdf           Fig. 1b  desired positions
    fig02_gains_png, fig02_gains_pdf                     Fig. 2   k_p1, k_p2 maps
    fig03_regulation_png, fig03_regulation_pdf           Fig. 3   errors and L2
    fig04_torques_speeds_png, fig04_torques_speeds_pdf   Fig. 4   torques and speeds
    fig05_montecarlo_bands_png, fig05_montecarlo_bands_pdf  Fig. 5  Monte Carlo bands
    fig06_boxplots_png, fig06_boxplots_pdf               Fig. 6   Monte Carlo boxplots
    fig07_disturbance_png, fig07_disturbance_pdf         Fig. 7   torque pulse
    fig08_tracking_png, fig08_tracking_pdf               Fig. 8   owl tracking
params:
    figures  the figure names (report.smk's FIGURES)
    cfg  the config sections (plant.l_m, plant.tau_max_Nm, calibration.limits.qdot_dps,
         workspace.q1_range_deg/q2_range_deg, regulation.setpoint_deg, montecarlo.setpoints_deg,
         montecarlo.horizon_s, montecarlo.rel_bound, rbf.kp_floor,
         disturbance.setpoint_deg/joint/torque_Nm/start_s/duration_s)
log:
    snakemake.log[0]

Paper values are only drawn as markers beside ours; they never enter a computation.
"""
from pathlib import Path

import matplotlib.style
import numpy as np
import pandas as pd

from pdnstudy import audit, plots
from pdnstudy.experiments import CONTROLLERS
from pdnstudy.io import get_logger
from pdnstudy.model import forward_kinematics
from pdnstudy.rbf import GainNetwork

# Figure marker -> claim id in data/claims.yaml (ids that are absent are skipped). Only numbers the
# paper prints are drawn; values it merely implies (the *_implied claims) are not.
PAPER_IDS = {
    "fig03": {"PD": "reg_L2_PD_pct", "Tanh": "reg_L2_Tanh_pct"},
    "fig04": {
        "tau1": {"PD": "reg_tau1_peak_PD", "PDN": "reg_tau1_peak_PDN", "Tanh": "reg_tau1_initial_Tanh"},
        "tau2": {"PD": "reg_tau2_peak_PD", "PDN": "reg_tau2_peak_PDN", "Tanh": "reg_tau2_initial_Tanh"},
    },
    "fig06": {
        "Ts1_s": {"PDN": "mc1_Ts1_PDN_median"},
        "Ts2_s": {"Tanh": "mc1_Ts2_Tanh_median"},
        "e2_final_deg": {"PD": "mc1_e2_PD_median"},
        "ISE_deg2s": {"Tanh": "mc1_ISE_Tanh_median"},
        "ISE_over_T_deg2": {"Tanh": "mc1_L2_Tanh_median"},
    },
    "fig07": {"q2_dip": "dist_q2_min_PD"},
    "fig08_L2": {"PD": "trk_L2_PD_pct", "PDN": "trk_L2_PDN_pct", "Tanh": "trk_L2_Tanh_pct"},
    "fig08_energy": {"PD": "trk_energy_PD_pct", "PDN": "trk_energy_PDN_pct", "Tanh": "trk_energy_Tanh_pct"},
}


def _numeric_claims(claims_list):
    """``{id: claim}`` of the claims whose ``value`` is a plain number."""
    out = {}
    for c in claims_list or []:
        if isinstance(c, dict) and "id" in c:
            v = c.get("value")
            if isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v):
                out[str(c["id"])] = c
    return out


def paper_values(claims_list, mapping):
    """Replace each claim id in the (nested) ``mapping`` by the claim's numeric ``value``.

    Ids not present in ``claims_list`` (or whose value is not a number) are
    silently dropped; nested dicts are kept (possibly empty).
    """
    claims = _numeric_claims(claims_list)
    out = {}
    for key, ref in mapping.items():
        if isinstance(ref, dict):
            out[key] = paper_values(claims_list, ref)
        elif ref in claims:
            out[key] = float(claims[ref]["value"])
    return out


def paper_range(claims_list, claim_id):
    """``(value - abs_tol, value + abs_tol)`` of a numeric claim (its stated range), or None."""
    c = _numeric_claims(claims_list).get(claim_id)
    if c is None:
        return None
    v, tol = float(c["value"]), float((c.get("rule") or {}).get("abs_tol", 0.0))
    return (v - tol, v + tol)


def load_claims(path):
    """The validated claims of data/claims.yaml (a bad file is an error, not missing markers)."""
    return audit.load_claims(path)


def load_series(path):
    """An npz series with the controller axis reordered to ``CONTROLLERS``."""
    with np.load(path) as z:
        data = {k: z[k] for k in z.files}
    names = [str(c) for c in data.pop("controllers", np.array(CONTROLLERS))]
    order = [names.index(c) for c in CONTROLLERS]
    return {k: (v[:, order] if v.ndim == 3 else v) for k, v in data.items()}


def error_deg(series):
    return np.rad2deg(series["qd_rad"] - series["q_rad"])


def main(sm):
    cfg = sm.params.cfg
    inp, out = sm.input, sm.output
    log = get_logger(sm.log[0])
    missing = [f"{f}_{ext}" for f in sm.params.figures for ext in ("png", "pdf") if not hasattr(out, f"{f}_{ext}")]
    if missing:
        raise ValueError(f"rule `figures` lacks the named outputs {missing}")
    claims = load_claims(getattr(inp, "claims", None))
    paper = paper_values(claims, PAPER_IDS)
    log.info("%d claims read; paper markers: %s", len(claims), paper)
    l_m = cfg["plant"]["l_m"]
    qdot_max = cfg["calibration"]["limits"]["qdot_dps"]
    mc = cfg["montecarlo"]
    reg_sp = cfg["regulation"]["setpoint_deg"]

    def emit(name, fig):
        png, pdf = Path(getattr(out, f"{name}_png")), Path(getattr(out, f"{name}_pdf"))
        if png.with_suffix("") != pdf.with_suffix(""):
            raise ValueError(f"{name}: png and pdf outputs must share a stem ({png}, {pdf})")
        plots.save(fig, png.with_suffix(""))
        log.info("wrote %s and %s", png, pdf)

    with matplotlib.style.context(str(inp.style)):
        points = pd.read_csv(inp.points)
        owl = pd.read_csv(inp.owl)
        owl_xy = owl[["x_m", "y_m"]].to_numpy(float)

        emit("fig01a_arm", plots.fig01a_arm(reg_sp, l_m))
        emit("fig01b_workspace", plots.fig01b_workspace(points, owl_xy, l_m, mc["setpoints_deg"]))

        net = GainNetwork.from_json(inp.network)
        ws = cfg["workspace"]
        emit("fig02_gains", plots.fig02_gains(net, ws["q1_range_deg"], ws["q2_range_deg"], net.centers_deg,
                                              cfg["rbf"]["kp_floor"]))

        reg = load_series(inp.regulation_series)
        t = reg["t_s"]
        reg_err = error_deg(reg)
        emit("fig03_regulation", plots.fig03_regulation(t, reg_err, pd.read_csv(inp.regulation_table),
                                                        paper.get("fig03", {}), setpoint_deg=reg_sp))
        emit("fig04_torques_speeds", plots.fig04_torques_speeds(t, reg["tau_Nm"], np.rad2deg(reg["qdot_rad_s"]),
                                                                cfg["plant"]["tau_max_Nm"], qdot_max,
                                                                setpoint_deg=reg_sp,
                                                                paper_peaks=paper.get("fig04", {})))

        # Fig. 5: set-point 0 of the Monte Carlo; the nominal response is the regulation series
        # restricted to the Monte Carlo horizon.
        sp0 = mc["setpoints_deg"][0]
        if not np.allclose(sp0, reg_sp):
            log.warning("Monte Carlo set-point 0 %s differs from the regulation set-point %s: Fig. 5's nominal "
                        "curve is not the same experiment", sp0, reg_sp)
        with np.load(inp.bands) as z:
            mean, sd, n = z["sp0_mean_deg"], z["sp0_sd_deg"], float(z["sp0_n"])
        k = int(np.sum(t <= mc["horizon_s"] + 1e-9))
        if k != len(mean):
            raise ValueError(f"regulation series has {k} samples within the Monte Carlo horizon "
                             f"{mc['horizon_s']} s, the bands have {len(mean)}")
        emit("fig05_montecarlo_bands", plots.fig05_montecarlo_bands(t[:k], reg_err[:k], mean, sd, n_trials=n,
                                                                    setpoint_deg=sp0))

        trials = pd.read_csv(inp.trials)
        single = trials[trials["setpoint_index"] == 0]
        n_per = single.groupby("controller").size()
        pct = 100 * mc["rel_bound"]
        emit("fig06_boxplots", plots.fig06_boxplots(
            single, paper.get("fig06", {}),
            title=f"Boxplots of robustness metrics, {plots.setpoint_text(sp0)}\n"
                  f"±{pct:g} % parametric uncertainty, {int(n_per.min())} Monte Carlo trials per controller"))

        d = cfg["disturbance"]
        dist = load_series(inp.disturbance_series)
        emit("fig07_disturbance", plots.fig07_disturbance(
            dist["t_s"], error_deg(dist), d["start_s"], d["start_s"] + d["duration_s"],
            pulse_label=f"{d['torque_Nm']:g} N m, {d['duration_s']:g} s pulse at joint {d['joint']}",
            title=f"Disturbance rejection, {plots.setpoint_text(d['setpoint_deg'])}",
            paper_q2_range_deg=paper_range(claims, PAPER_IDS["fig07"]["q2_dip"])))

        trk = load_series(inp.tracking_series)
        i_pdn, i_tanh = CONTROLLERS.index("PDN"), CONTROLLERS.index("Tanh")
        xy_pdn = forward_kinematics(trk["q_rad"][:, i_pdn], *l_m)
        qdot = np.rad2deg(trk["qdot_rad_s"])
        emit("fig08_tracking", plots.fig08_tracking(
            owl_xy, xy_pdn, trk["t_s"], qdot[:, i_tanh], qdot[:, i_pdn], qdot_max, pd.read_csv(inp.tracking_table),
            paper.get("fig08_L2", {}), paper.get("fig08_energy", {})))


main(snakemake)  # noqa: F821
