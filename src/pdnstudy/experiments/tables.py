"""Result tables (pandas) built from simulation results: the output contract in docs/architecture.md."""

from __future__ import annotations

import numpy as np
import pandas as pd

from pdnstudy.dynamics.controllers import CONTROLLERS
from pdnstudy.dynamics.metrics import RAD2DEG, disturbance_metrics, energy_J, l2_rms_deg, per_joint_columns, signed_peak
from pdnstudy.dynamics.model import forward_kinematics, tuning_rule_kp

REGULATION_COLUMNS = [
    "controller", "kp1", "kp2", "kv1", "kv2", "L2_deg", "L2_pct_of_PDN", "ISE_deg2s", "energy_J",
    "tau1_peak_Nm", "tau2_peak_Nm", "tau1_final_Nm", "tau2_final_Nm", "Ts1_s", "Ts2_s",
    "overshoot1_pct", "overshoot2_pct", "qdot1_max_dps", "qdot2_max_dps",
]
TRACKING_COLUMNS = ["controller", "L2_deg", "L2_pct_of_PD", "energy_J", "energy_pct_of_Tanh"]


def torque_settling_s(t_s, tau_Nm, band: float) -> np.ndarray:
    """Per controller, the time after which ``tau`` stays within ``band`` x its largest excursion
    from its final value (docs/interpretations.md §8's settling rule applied to a torque); ``(n_samples, n)`` in."""
    final = tau_Nm[-1]
    dev = np.abs(tau_Nm - final)
    out = dev > band * dev.max(axis=0)
    last = np.where(out.any(axis=0), len(t_s) - 1 - np.argmax(out[::-1], axis=0), -1)
    return np.asarray(t_s)[np.minimum(last + 1, len(t_s) - 1)]


def regulation_table(res, gains: dict, settling_band: float | None = None, continuous=None) -> pd.DataFrame:
    """Fig. 3-4 numbers per controller; contract columns first, then the initial torques, the
    settling time of tau1 (when ``settling_band`` is given), the sample period, the torques after
    the first step (:func:`regulation_bank`) and, when given, the torques read in continuous time
    (``continuous``: ``experiments.runs.regulation_continuous``'s columns)."""
    df = pd.DataFrame(per_joint_columns(res.metrics))
    df.insert(0, "controller", list(CONTROLLERS))
    for i in (1, 2):
        df[f"kp{i}"] = [float(gains[c][0][i - 1]) for c in CONTROLLERS]
        df[f"kv{i}"] = [float(gains[c][1][i - 1]) for c in CONTROLLERS]
    df["L2_pct_of_PDN"] = 100 * df["L2_deg"] / float(df.loc[df.controller == "PDN", "L2_deg"].iloc[0])
    df["tau1_initial_Nm"], df["tau2_initial_Nm"] = res.tau_Nm[0, :, 0], res.tau_Nm[0, :, 1]
    extra = ["tau1_initial_Nm", "tau2_initial_Nm"]
    if settling_band is not None:
        df["tau1_settle_s"] = torque_settling_s(res.t_s, res.tau_Nm[:, :, 0], settling_band)
        extra.append("tau1_settle_s")
    df["sample_period_s"] = float(res.t_s[1] - res.t_s[0])
    bank = {**regulation_bank(res.tau_Nm), **regulation_l2_bank(res, df["L2_deg"].to_numpy()),
            **(continuous or {})}
    for name, values in bank.items():
        df[name] = values
    return df[REGULATION_COLUMNS + extra + ["sample_period_s", *bank]]


def regulation_bank(tau_Nm) -> dict[str, np.ndarray]:
    """The regulation's torques read after the first integration step (config ``definitions.torque_instant:
    after_first_step``, ``pdnstudy.dynamics.metric_bank``): ``tau{j}_initial_step_Nm``, the torque at the first
    sample after t = 0, and ``tau{j}_peak_step_Nm``, the signed peak over the samples after t = 0;
    ``tau_Nm`` is ``(K+1, N, 2)``."""
    tau = np.asarray(tau_Nm)
    out = {f"tau{j}_initial_step_Nm": tau[1, :, j - 1] for j in (1, 2)}
    out.update({f"tau{j}_peak_step_Nm": signed_peak(tau[1:, :, j - 1]) for j in (1, 2)})
    return out


def regulation_l2_bank(res, l2_deg) -> dict[str, np.ndarray]:
    """The regulation's other L2 definitions (config ``definitions.regulation_L2``, ``pdnstudy.dynamics.metric_bank``),
    each with its percentage of PDN's (Fig. 3b): ``L2ms_deg2``, the square of eq. (19)'s RMS ``l2_deg`` (the
    canonical ``L2_deg``; Fig. 6's caption writes "L2 – i.e., ‖e‖²"), and ``L2_q{j}_deg``, eq. (19) of joint
    ``j``'s error alone."""
    out = {"L2ms_deg2": np.asarray(l2_deg, float) ** 2}
    err_deg = (res.q_des_rad - res.q_rad) * RAD2DEG
    for j in (1, 2):
        out[f"L2_q{j}_deg"] = l2_rms_deg(res.t_s, err_deg[..., j - 1:j])
    return {k: v for name, value in out.items()
            for k, v in ((name, value), (name.rsplit("_", 1)[0] + "_pct_of_PDN", _pct_of(value, "PDN")))}


def _pct_of(values, controller: str) -> np.ndarray:
    """``values`` (one per controller, ``CONTROLLERS`` order) in % of ``controller``'s."""
    values = np.asarray(values, float)
    return 100 * values / values[CONTROLLERS.index(controller)]


def tracking_table(res, g_nom_Nm=None, path_q_des_rad=None, l_m=None) -> pd.DataFrame:
    """Fig. 8e-f: L2 with PD = 100 % and energy with Tanh = 100 %, as the paper normalizes.

    Contract columns first, then the peak joint speeds (Fig. 8c-d) and torques, then, with the
    controllers' gravity torques ``g_nom_Nm`` and the owl path ``path_q_des_rad`` (both ``(K+1, N, 2)``),
    the other definitions of L2 and energy (:func:`tracking_bank`; with the link lengths ``l_m``, the
    Cartesian L2 too).
    """
    m = res.metrics
    df = pd.DataFrame({"controller": list(CONTROLLERS), "L2_deg": m["L2_deg"], "energy_J": m["energy_J"]})
    df["L2_pct_of_PD"] = _pct_of(df["L2_deg"], "PD")
    df["energy_pct_of_Tanh"] = _pct_of(df["energy_J"], "Tanh")
    extra = pd.DataFrame({k: v for k, v in per_joint_columns(m).items()
                          if k.startswith(("qdot1_max", "qdot2_max", "tau1_peak", "tau2_peak"))})
    parts = [df[TRACKING_COLUMNS], extra]
    if g_nom_Nm is not None:
        parts.append(pd.DataFrame(tracking_bank(res, g_nom_Nm, path_q_des_rad, l_m)))
    return pd.concat(parts, axis=1)


def tracking_bank(res, g_nom_Nm, path_q_des_rad, l_m=None) -> dict[str, np.ndarray]:
    """The tracking's other definitions of its metrics, from the recorded series of ``res``
    (``pdnstudy.dynamics.metric_bank``, config ``definitions``), each with its percentage column:

    * L2 (``definitions.tracking_L2``, ``tracking_error``): ``L2{ms}{_path}``: ``ms`` the mean square (the square
      of eq. (19), deg²) instead of the RMS; ``_path`` the error against the owl path between the points
      (``path_q_des_rad``) instead of against the commanded point; in % of PD; with the link lengths ``l_m``,
      ``L2{ms}_cart``: eq. (19) of the end effector's distance to the owl path at the same instant
      (``model.forward_kinematics`` of the joint-space path and of the arm, mm, mm²);
    * energy (``definitions.energy``): ``energy_nograv_J``, eq. (20) with ``τ − g(q)`` (the
      controllers' gravity torques ``g_nom_Nm``), and ``energy_net_J``, ``∫ (τ1 q̇1 + τ2 q̇2) dt``
      without the absolute value; in % of Tanh.
    """
    t = res.t_s
    out = {}
    for ref, suffix in ((res.q_des_rad, ""), (path_q_des_rad, "_path")):
        err_deg = (np.asarray(ref) - res.q_rad) * RAD2DEG
        rms = l2_rms_deg(t, err_deg)
        for name, unit, value in ((f"L2{suffix}", "deg", rms), (f"L2ms{suffix}", "deg2", rms ** 2)):
            if name != "L2":                       # L2_deg itself is a contract column
                out[f"{name}_{unit}"] = value
                out[f"{name}_pct_of_PD"] = _pct_of(value, "PD")
    if l_m is not None:
        gap_mm = 1000.0 * np.linalg.norm(forward_kinematics(path_q_des_rad, *l_m) - forward_kinematics(res.q_rad, *l_m),
                                         axis=-1)
        rms = l2_rms_deg(t, gap_mm[..., None])          # eq. (19) of the distance, in mm
        for name, unit, value in (("L2_cart", "mm", rms), ("L2ms_cart", "mm2", rms ** 2)):
            out[f"{name}_{unit}"] = value
            out[f"{name}_pct_of_PD"] = _pct_of(value, "PD")
    net = np.sum(res.tau_Nm * res.qdot_rad_s, axis=-1)
    for name, value in (("energy_nograv", energy_J(t, res.tau_Nm - np.asarray(g_nom_Nm), res.qdot_rad_s)),
                        ("energy_net", np.trapezoid(net, t, axis=0))):
        out[f"{name}_J"] = value
        out[f"{name}_pct_of_Tanh"] = _pct_of(value, "Tanh")
    return out


def disturbance_table(res, start_s, end_s, band_deg) -> pd.DataFrame:
    err = res.err_deg
    rows = [{"controller": c, **disturbance_metrics(res.t_s, err[:, i], start_s, end_s, band_deg)}
            for i, c in enumerate(CONTROLLERS)]
    return pd.DataFrame(rows)


def tuning_rule_table(cfg: dict, setpoint_deg) -> pd.DataFrame:
    """Eq. (6) at a set-point from rest at the configured q(0)."""
    p = cfg["plant"]
    e0 = np.deg2rad(np.asarray(setpoint_deg, float) - np.asarray(cfg["simulation"]["initial_q_deg"], float))
    return pd.DataFrame({
        "joint": [1, 2], "tau_max_Nm": p["tau_max_Nm"], "kg_Nm": p["kg_Nm"],
        "initial_error_deg": np.rad2deg(e0), "kp_rule": tuning_rule_kp(p["tau_max_Nm"], p["kg_Nm"], e0),
        "kp_pd": cfg["controllers"]["pd"]["kp"],
    })

MONTECARLO_SUMMARY_COLUMNS = ["scenario", "metric", "controller", "n", "median", "ci_low", "ci_high",
                              "lilliefors_p", "kw_H", "kw_p", "n_censored"]
_COEFF_UNITS = {"m11_const": "kg m^2", "m11_cos": "kg m^2", "m12_const": "kg m^2", "m12_cos": "kg m^2",
                "m22": "kg m^2", "c11": "kg m^2", "c12": "kg m^2", "c21": "kg m^2", "g1": "kg m", "g2": "kg m",
                "b1": "N m s/rad", "b2": "N m s/rad"}


def table1(cfg: dict) -> pd.DataFrame:
    """Table 1 as the run used it (from the config), with the physical set of docs/interpretations.md §7."""
    p = cfg["plant"]
    rows = [("l1", p["l_m"][0], "m", "Table 1"), ("l2", p["l_m"][1], "m", "Table 1"),
            ("tau1_max", p["tau_max_Nm"][0], "N m", "Table 1"), ("tau2_max", p["tau_max_Nm"][1], "N m", "Table 1"),
            ("kg1", p["kg_Nm"][0], "N m", "Table 1"), ("kg2", p["kg_Nm"][1], "N m", "Table 1"),
            ("gravity", p["gravity_mps2"], "m/s^2", "Table 1")]
    rows += [(k, v, _COEFF_UNITS[k], "Table 1 (lumped)") for k, v in p["coefficients"].items()]
    rows += [(k, v, k.rsplit("_", 1)[-1], "docs/interpretations.md §7 (physical)") for k, v in p["physical"].items()]
    return pd.DataFrame(rows, columns=["parameter", "value", "unit", "source"])
