"""The metric bank: every plausible definition of a Monte Carlo metric, measured in one simulation pass.

The paper names its Monte Carlo metrics (Section 4.2: settling time ``T_s(q_i)``, "steady-state error at
final time, ``e_i(t_s)``") without defining them. The Monte Carlo stage computes the study's own
definitions (``pdnstudy.dynamics.metrics``: the last exit from a band of the initial error, ``|q̃_i(T)|``) and,
from the same recorded trajectories, the alternatives below, as extra columns of the trials table.
Which one the audit reads is config ``definitions`` (:data:`DEFINITIONS`;
``pdnstudy.audit.definitions.apply_definitions``), so a metric-definition reading costs an audit, not a
simulation (docs/reading_space.md).

Settling time (:func:`stepinfo_settling_s`), as MATLAB's ``stepinfo`` computes it from response data
``(y, t)`` with the last sample as the final value:

* ``stepinfo``: the error ``|y(t) − y_final|`` stays below ``threshold × |y_final − y_init|`` (its
  documentation since R2021a; ``y_init`` the initial value of the joint);
* ``stepinfo_peak``: below ``threshold × max_t |y(t) − y_final|`` (the earlier documentation);

with ``threshold`` 2 % (``montecarlo.stepinfo_threshold``), on the sample grid (the time of the first
sample after the last one outside; MATLAB interpolates between samples).

Final error (``e_i(t_s)``): ``signed_at_T`` is ``q̃_i(T)`` with its sign; ``final_window`` the mean of
``|q̃_i|`` over the last ``montecarlo.final_window_s`` seconds; ``at_settling`` reads ``t_s`` as the settling
time: ``|q̃_i|`` at the joint's settling time (the study's, ``T_s(q_i)``), at ``T`` where it never settles.

The regulation and tracking stages likewise write their other definitions as extra columns of their
tables (:data:`TABLE_DEFINITIONS`, :func:`table_substitutions`): when the peak and initial torques of
Fig. 4 are read (at t = 0, one sample later, or in continuous time: ``pdnstudy.dynamics.continuous``), the
regulation's L2 of Fig. 3b (eq. (19)'s RMS, its square, or one joint's), the tracking's L2 (eq. (19)'s
RMS or its square, against the held point or the owl path) and its energy (eq. (20), without the
gravity torque, or without the absolute value). The statistics stage writes, beside the paper's
Kruskal–Wallis test on the concatenated set-points, the test stratified by set-point and the one on
per-set-point normalised values (what "we pooled the Monte Carlo data across the three set-points"
may mean; only the test's ``H``, ``df`` and ``p`` are substituted, which is all the claims read), and
each "a is x % better than b" also in % of ``a``'s median (``pct_of_a``). How a ranking is
decided (:data:`RANKING_DEFINITIONS`) is read from the pairwise table the statistics stage writes.
"""

from __future__ import annotations

import numpy as np

from pdnstudy.dynamics.metrics import RAD2DEG

#: For each definition axis, its values and, per value, the bank column that stands in for the
#: canonical metric (``{j}``: the joint); the first value is the study's own (no substitution).
DEFINITIONS: dict[str, dict[str, str | None]] = {
    "settling": {"last_exit": None, "stepinfo": "Ts{j}_stepinfo_s", "stepinfo_peak": "Ts{j}_stepinfo_peak_s"},
    "e_final": {"abs_at_T": None, "signed_at_T": "e{j}_final_signed_deg", "final_window": "e{j}_window_deg",
                "at_settling": "e{j}_at_settling_deg"},
}
#: The canonical metric each definition axis replaces.
CANONICAL = {"settling": "Ts{j}_s", "e_final": "e{j}_final_deg"}
#: The definitions carried as extra columns of a table, per axis its values, the study's own first: the
#: experiments' own tables (one row per controller; ``pdnstudy.experiments.tables``'s ``regulation_bank`` and
#: ``tracking_bank``) and the statistics stage's (``pdnstudy.stats.analysis``): how the three set-points are
#: pooled for the Kruskal–Wallis test (``kruskal_wallis``' ``*_stratified``, ``*_normalised``) and of
#: whose median a "% better than" is (``pairwise``' ``pct_of_a*``).
TABLE_DEFINITIONS = {
    "torque_instant": ("first_sample", "after_first_step", "continuous_step"),
    "regulation_L2": ("rms", "mean_square", "joint1", "joint2"),
    "tracking_L2": ("rms", "mean_square"),
    "tracking_error": ("held_step", "path", "cartesian"),
    "energy": ("eq20", "no_gravity", "net_work"),
    "pooled": ("concatenated", "stratified", "normalised"),
    "percent_of": ("worse", "better"),
    "calibrated": ("all_points", "training_points"),
}
#: How a ranking by paired evidence is decided (``pdnstudy.audit.definitions``): the median of the paired
#: differences with its CI, or the marginal medians (the paper's "attains the smallest median").
RANKING_DEFINITIONS = ("paired", "medians")
_ENERGY = {"eq20": "energy", "no_gravity": "energy_nograv", "net_work": "energy_net"}


def row_filters(definitions) -> dict[str, tuple[str, str]]:
    """``{table: (column, value)}``: the rows of a table the audit keeps under config ``definitions``.
    ``calibrated: training_points`` reads "the 100 gains" (Section 4.1) as 50 points × 2 joints: the
    calibration's claims are about the 50 training points only (``split == "train"``), the others being
    never calibrated; the networks, fitted to those 50, and every experiment are the same either way."""
    if definitions.get("calibrated", "all_points") == "training_points":
        return {"calibration": ("split", "train")}
    return {}


def table_substitutions(definitions) -> dict[str, dict[str, str]]:
    """``{table: {canonical column: bank column}}`` that config ``definitions`` ask of the regulation,
    tracking and statistics tables (:data:`TABLE_DEFINITIONS`): the torques after the first step or read
    in continuous time; the regulation's L2 as a mean square or per joint; the tracking's L2 as a mean
    square and/or against the owl path, in joint or Cartesian space; its energy without gravity or
    without the absolute value; the pooled Kruskal–Wallis test stratified or on normalised values; the
    percentages in % of the better controller's median. Empty for the study's own definitions."""
    out: dict[str, dict[str, str]] = {}
    instant = definitions.get("torque_instant", "first_sample")
    if instant != "first_sample":
        suffix = {"after_first_step": "step", "continuous_step": "ct"}[instant]
        out["regulation"] = {f"tau{j}_{w}_Nm": f"tau{j}_{w}_{suffix}_Nm" for j in (1, 2) for w in ("initial", "peak")}
    reg_l2 = definitions.get("regulation_L2", "rms")
    if reg_l2 != "rms":
        name, unit = {"mean_square": ("L2ms", "deg2"), "joint1": ("L2_q1", "deg"), "joint2": ("L2_q2", "deg")}[reg_l2]
        out.setdefault("regulation", {}).update({"L2_deg": f"{name}_{unit}", "L2_pct_of_PDN": f"{name}_pct_of_PDN"})
    ms = definitions.get("tracking_L2", "rms") == "mean_square"
    error = definitions.get("tracking_error", "held_step")
    trk = {}
    if ms or error != "held_step":
        name = "L2" + ("ms" if ms else "") + {"held_step": "", "path": "_path", "cartesian": "_cart"}[error]
        unit = ("mm" if error == "cartesian" else "deg") + ("2" if ms else "")
        trk.update({"L2_deg": f"{name}_{unit}", "L2_pct_of_PD": f"{name}_pct_of_PD"})
    energy = _ENERGY[definitions.get("energy", "eq20")]
    if energy != "energy":
        trk.update({"energy_J": f"{energy}_J", "energy_pct_of_Tanh": f"{energy}_pct_of_Tanh"})
    if trk:
        out["tracking"] = trk
    pooled = definitions.get("pooled", "concatenated")
    if pooled != "concatenated":
        out["kruskal_wallis"] = {k: f"{k}_{pooled}" for k in ("H", "df", "p")}
    if definitions.get("percent_of", "worse") == "better":
        out["pairwise"] = {k: k.replace("pct", "pct_of_a") for k in ("pct", "pct_ci_low", "pct_ci_high")}
    return out
#: Every bank column, per joint, in a fixed order (the columns the Monte Carlo adds and the statistics
#: stage summarises).
BANK_METRICS = tuple(col.format(j=j) for axis in DEFINITIONS.values() for col in axis.values() if col
                     for j in (1, 2))


def stepinfo_settling_s(t_s, y, threshold: float, reference: str = "span"):
    """Settling time of responses ``y`` (shape ``(K+1, ...)``, time first) as MATLAB's ``stepinfo``.

    ``reference="span"``: the band is ``threshold × |y_final − y_init|`` around ``y_final = y[-1]``
    (``y_init = y[0]``); ``"peak"``: ``threshold × max_t |y(t) − y_final|``. Returns the time of the first
    sample after the last one outside the band (0 when none is outside; never NaN: the last sample is
    the final value, so every response settles by the end).
    """
    y = np.asarray(y, float)
    t_s = np.asarray(t_s, float)
    dev = np.abs(y - y[-1])
    if reference == "span":
        ref = np.abs(y[-1] - y[0])
    elif reference == "peak":
        ref = dev.max(axis=0)
    else:
        raise ValueError(f"unknown stepinfo reference {reference!r}; expected 'span' or 'peak'")
    outside = dev > threshold * ref
    n = y.shape[0]
    last = np.where(outside.any(axis=0), n - 1 - np.argmax(outside[::-1], axis=0), -1)
    return np.where(last < 0, t_s[0], t_s[np.minimum(last + 1, n - 1)])


def bank_columns(t_s, q_rad, q_des_rad, *, threshold: float, final_window_s: float,
                 settling_s) -> dict[str, np.ndarray]:
    """The bank's columns (:data:`BANK_METRICS`) of trajectories ``q_rad``, ``q_des_rad`` of shape
    ``(K+1, N, 2)`` (``pdnstudy.dynamics.simulate`` with ``record=True``) whose settling times are ``settling_s``
    ``(N, 2)`` (NaN: never settled), one ``(N,)`` array per column."""
    t_s = np.asarray(t_s, float)
    q_deg = np.asarray(q_rad) * RAD2DEG
    err = np.asarray(q_des_rad) * RAD2DEG - q_deg
    window = t_s >= t_s[-1] - final_window_s - 1e-12
    settling_s = np.asarray(settling_s, float)
    # the sample of each settling time (the sample grid t_s[k] = t_s[0] + k h), the last where never settled
    at = np.where(np.isnan(settling_s), len(t_s) - 1,
                  np.rint((np.nan_to_num(settling_s) - t_s[0]) / (t_s[1] - t_s[0]))).astype(np.int64)
    cols = np.arange(err.shape[1])
    out = {}
    for j in (1, 2):
        y, e = q_deg[..., j - 1], err[..., j - 1]
        out[f"e{j}_at_settling_deg"] = np.abs(e[at[:, j - 1], cols])
        out[f"Ts{j}_stepinfo_s"] = stepinfo_settling_s(t_s, y, threshold, "span")
        out[f"Ts{j}_stepinfo_peak_s"] = stepinfo_settling_s(t_s, y, threshold, "peak")
        out[f"e{j}_final_signed_deg"] = e[-1].copy()
        out[f"e{j}_window_deg"] = np.abs(e[window]).mean(axis=0)
    return {k: out[k] for k in BANK_METRICS}
