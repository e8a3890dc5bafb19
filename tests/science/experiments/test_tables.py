"""The experiments' metric bank (pdnstudy.experiments.tables: regulation_bank, tracking_bank) and how the audit reads
it (pdnstudy.audit.definitions): each bank column equals its definition computed separately, and each
definition axis moves the claims it names."""

import copy
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.integrate import solve_ivp

from pdnstudy.audit import definitions as AD
from pdnstudy.config import deep_merge, nominal_coefficients
from pdnstudy.dynamics import metric_bank as MB
from pdnstudy.dynamics.controllers import pd_torque, tanh_p_torque
from pdnstudy.dynamics.metrics import RAD2DEG, energy_J, l2_rms_deg
from pdnstudy.dynamics.model import forward_dynamics, gravity_torque
from pdnstudy.experiments.runs import disturbance, owl_path_rad, regulation, regulation_continuous, tracking
from pdnstudy.experiments.tables import regulation_table, tracking_table

KP = np.array([150.0, 7.0])


def kp_map(q_des_deg):
    """A constant gain map (any callable serves PDN)."""
    return np.broadcast_to(KP, np.shape(q_des_deg)).copy()


@pytest.fixture(scope="module")
def cfg(_default_cfg):
    return copy.deepcopy(_default_cfg)


@pytest.fixture(scope="module")
def owl_q_deg():
    t = np.linspace(0, 2 * np.pi, 20, endpoint=False)
    return np.stack([-40 + 10 * np.cos(t), 110 + 10 * np.sin(t)], -1)


def _small_tracking(cfg, **tracking_cfg):
    return deep_merge(cfg, {"tracking": {"n_points": 20, "duration_s": 2.5, **tracking_cfg}})


def test_torques_after_the_first_step_are_the_law_at_the_state_of_sample_one(cfg):
    res, gains = regulation(cfg, kp_map)
    table = regulation_table(res, gains, settling_band=0.05).set_index("controller")
    g1 = gravity_torque(nominal_coefficients(cfg), res.q_rad[1, 0])
    err1 = res.q_des_rad[1, 0] - res.q_rad[1, 0]
    kp, kv = gains["PD"]
    expected = pd_torque(err1, res.qdot_rad_s[1, 0], kp, kv, g1)
    for j in (1, 2):
        assert table.loc["PD", f"tau{j}_initial_step_Nm"] == pytest.approx(expected[j - 1], rel=1e-12)
        # the initial torque moves with the instant: |tau(h)| < |tau(0)| from rest
        assert abs(table.loc["PD", f"tau{j}_initial_step_Nm"]) < abs(table.loc["PD", f"tau{j}_initial_Nm"])
        for c in table.index:
            tau = res.tau_Nm[1:, list(table.index).index(c), j - 1]
            assert table.loc[c, f"tau{j}_peak_step_Nm"] == tau[np.argmax(np.abs(tau))]


def test_regulation_l2_bank_is_eq19_squared_and_per_joint(cfg):
    res, gains = regulation(cfg, kp_map)
    table = regulation_table(res, gains, settling_band=0.05).set_index("controller")
    err = (res.q_des_rad - res.q_rad) * RAD2DEG
    np.testing.assert_allclose(table["L2ms_deg2"], table["L2_deg"] ** 2, rtol=1e-15)
    for j in (1, 2):
        e = err[:, :, j - 1]
        rms = np.sqrt(np.trapezoid(e ** 2, res.t_s, axis=0) / (res.t_s[-1] - res.t_s[0]))
        np.testing.assert_allclose(table[f"L2_q{j}_deg"], rms, rtol=1e-12)
        np.testing.assert_allclose(table[f"L2_q{j}_pct_of_PDN"], 100 * rms / rms[2], rtol=1e-12)
    # the joints' mean squares add up to the whole error's
    np.testing.assert_allclose(table["L2_q1_deg"] ** 2 + table["L2_q2_deg"] ** 2, table["L2ms_deg2"], rtol=1e-9)
    assert table.loc["PDN", "L2ms_pct_of_PDN"] == 100.0


def test_torques_in_continuous_time_are_a_variable_step_solvers(cfg):
    """``continuous_step``: the law integrated without the sampler by solve_ivp (an independent right-hand
    side here), read at the solver's first step; from rest the continuous torque's peak over the first
    sample period is t = 0's, the first sample's (why that is no reading of its own)."""
    res, gains = regulation(cfg, kp_map)
    ct = regulation_continuous(cfg, gains)
    c, ctc = nominal_coefficients(cfg), cfg["regulation"]["continuous"]
    q_des = np.deg2rad(cfg["regulation"]["setpoint_deg"])
    kp, kv = gains["PD"]

    def rhs(_t, y):
        tau = kp * (q_des - y[:2]) - kv * y[2:] + gravity_torque(c, y[:2])
        return np.concatenate([y[2:], forward_dynamics(c, y[:2], y[2:], tau)])
    sol = solve_ivp(rhs, (0.0, cfg["regulation"]["horizon_s"]), np.zeros(4), method=ctc["method"],
                    rtol=ctc["rtol"], atol=ctc["atol"], dense_output=True)
    y1 = sol.y[:, 1]
    tau1 = kp * (q_des - y1[:2]) - kv * y1[2:] + gravity_torque(c, y1[:2])
    assert ct["first_step_ct_s"][0] == pytest.approx(sol.t[1], rel=1e-12)
    h = cfg["simulation"]["sample_period_s"]
    assert 0 < ct["first_step_ct_s"][0] < h                 # the solver's first step is inside the first period
    for j in (1, 2):
        assert ct[f"tau{j}_initial_ct_Nm"][0] == pytest.approx(tau1[j - 1], rel=1e-9)
        # from rest the torque falls off from t = 0: the first step's lies between t = 0's and one sample's
        lo, hi = sorted((res.tau_Nm[0, 0, j - 1], res.tau_Nm[1, 0, j - 1]))
        assert lo < ct[f"tau{j}_initial_ct_Nm"][0] < hi
        period = [kp[j - 1] * (q_des[j - 1] - y[j - 1]) - kv[j - 1] * y[1 + j] + gravity_torque(c, y[:2])[j - 1]
                  for y in sol.sol(np.linspace(0.0, h, 26)).T]
        assert np.argmax(np.abs(period)) == 0
    table = regulation_table(res, gains, settling_band=0.05, continuous=ct)
    assert {"tau1_initial_ct_Nm", "tau2_peak_ct_Nm"} <= set(table.columns)


def test_tanh_velocity_linear_is_the_saturated_proportional_law(cfg):
    lin = deep_merge(cfg, {"controllers": {"tanh": {"velocity": "linear"}}})
    res, gains = regulation(lin, kp_map, horizon_s=0.5)
    i = res.controllers.index("Tanh")
    kp, kv = gains["Tanh"]
    g = gravity_torque(nominal_coefficients(cfg), res.q_rad[:, i])
    expected = tanh_p_torque(res.q_des_rad[:, i] - res.q_rad[:, i], res.qdot_rad_s[:, i], kp, kv, g)
    np.testing.assert_allclose(res.tau_Nm[:, i], expected, rtol=1e-12, atol=1e-12)
    sat, _ = regulation(cfg, kp_map, horizon_s=0.5)
    assert np.max(np.abs(sat.tau_Nm[:, i] - res.tau_Nm[:, i])) > 0.1


def test_disturbance_from_the_setpoint_starts_at_rest_there(cfg):
    at = deep_merge(cfg, {"disturbance": {"initial_state": "setpoint"}})
    res, _ = disturbance(at, kp_map)
    np.testing.assert_allclose(res.q_rad[0], np.broadcast_to(np.deg2rad(at["disturbance"]["setpoint_deg"]), (3, 2)))
    hanging, _ = disturbance(cfg, kp_map)
    np.testing.assert_allclose(hanging.q_rad[0], 0.0)
    with pytest.raises(ValueError, match="disturbance.initial_state"):
        disturbance(deep_merge(cfg, {"disturbance": {"initial_state": "upside_down"}}), kp_map)


def test_owl_path_runs_through_the_points_and_closes(cfg, owl_q_deg):
    per, n = 7, len(owl_q_deg) * 7 + 3
    path = np.rad2deg(owl_path_rad(cfg, owl_q_deg, n))
    assert path.shape == (n, 1, 2)
    np.testing.assert_allclose(path[::per][: len(owl_q_deg), 0], owl_q_deg)
    np.testing.assert_allclose(path[per // 2 + per, 0], owl_q_deg[1] + (per // 2) / per * (owl_q_deg[2] - owl_q_deg[1]))
    np.testing.assert_allclose(path[-3:, 0], np.repeat(owl_q_deg[:1], 3, 0))
    # from hanging the held steps command point 1 first: the path holds it, then runs one hold behind
    hanging = np.rad2deg(owl_path_rad(deep_merge(cfg, {"tracking": {"initial_state": "hanging"}}), owl_q_deg, n))
    np.testing.assert_allclose(hanging[:per, 0], np.repeat(owl_q_deg[:1], per, 0))
    np.testing.assert_allclose(hanging[per:-3, 0], path[: n - 3 - per, 0])
    interpolated = deep_merge(cfg, {"tracking": {"initial_state": "hanging", "reference": "interpolated"}})
    np.testing.assert_allclose(np.rad2deg(owl_path_rad(interpolated, owl_q_deg, n)), path)


@pytest.mark.parametrize("initial_state", ["first_point", "hanging"])
def test_the_path_moves_towards_the_point_the_steps_command(cfg, owl_q_deg, initial_state):
    """In every hold, the path ends on the point the held steps command then (the same error at its end)."""
    c = _small_tracking(cfg, initial_state=initial_state)
    res = tracking(c, kp_map, owl_q_deg)
    path = owl_path_rad(c, owl_q_deg, len(res.t_s))[:, 0]
    per = (len(res.t_s) - 1) // len(owl_q_deg)
    ends = np.arange(per, len(res.t_s) - 1, per)         # the first sample of each next hold
    np.testing.assert_allclose(path[ends], res.q_des_rad[ends - 1, 0], atol=1e-12)


@pytest.mark.parametrize("reference", ["steps", "interpolated"])
def test_tracking_bank_equals_each_definition_computed_alone(cfg, owl_q_deg, reference):
    c = _small_tracking(cfg, reference=reference)
    res = tracking(c, kp_map, owl_q_deg)
    g = gravity_torque(nominal_coefficients(c), res.q_rad)
    path = owl_path_rad(c, owl_q_deg, len(res.t_s))
    l_m = c["plant"]["l_m"]
    t = tracking_table(res, g, path, l_m).set_index("controller")
    rms_path = l2_rms_deg(res.t_s, (path - res.q_rad) * RAD2DEG)
    # the Cartesian distance, the end effector's position written out from Fig. 1a's geometry
    def xy(q):
        return np.stack([l_m[0] * np.sin(q[..., 0]) + l_m[1] * np.sin(q[..., 0] + q[..., 1]),
                         -l_m[0] * np.cos(q[..., 0]) - l_m[1] * np.cos(q[..., 0] + q[..., 1])], -1)
    d_mm = 1000 * np.hypot(*np.moveaxis(xy(path) - xy(res.q_rad), -1, 0))
    rms_cart = np.sqrt(np.trapezoid(d_mm ** 2, res.t_s, axis=0) / (res.t_s[-1] - res.t_s[0]))
    np.testing.assert_allclose(t["L2_cart_mm"], rms_cart, rtol=1e-12)
    np.testing.assert_allclose(t["L2ms_cart_pct_of_PD"], 100 * rms_cart ** 2 / rms_cart[0] ** 2, rtol=1e-12)
    assert not np.allclose(t["L2_cart_pct_of_PD"], t["L2_path_pct_of_PD"], rtol=1e-3)   # not the joint error again
    np.testing.assert_allclose(t["L2_path_deg"], rms_path, rtol=1e-12)
    np.testing.assert_allclose(t["L2ms_deg2"], t["L2_deg"] ** 2, rtol=1e-9)   # L2_deg streamed, the bank from series
    np.testing.assert_allclose(t["L2ms_path_deg2"], rms_path ** 2, rtol=1e-12)
    np.testing.assert_allclose(t["energy_nograv_J"], energy_J(res.t_s, res.tau_Nm - g, res.qdot_rad_s), rtol=1e-12)
    # tau - g is the PD law's feedback part, Kp q~ - Kv q_dot, on the (nominal) plant the tracking runs
    i = res.controllers.index("PD")
    kp, kv = (np.asarray(c["controllers"]["pd"]["kp"]), np.asarray(c["controllers"]["pd"]["kp"]) *
              np.asarray(c["controllers"]["pd"]["rho"]))
    feedback = kp * (res.q_des_rad[:, i] - res.q_rad[:, i]) - kv * res.qdot_rad_s[:, i]
    np.testing.assert_allclose(res.tau_Nm[:, i] - g[:, i], feedback, rtol=1e-9, atol=1e-9)
    net = np.trapezoid(np.sum(res.tau_Nm * res.qdot_rad_s, -1), res.t_s, axis=0)
    np.testing.assert_allclose(t["energy_net_J"], net, rtol=1e-12)
    assert (t["energy_net_J"] <= t["energy_J"] * (1 + 1e-9)).all()
    for col, ref in (("L2ms_pct_of_PD", "PD"), ("L2_path_pct_of_PD", "PD"), ("energy_nograv_pct_of_Tanh", "Tanh")):
        assert t.loc[ref, col] == pytest.approx(100.0)
    if reference == "interpolated":
        # the commanded set-point is the path but at the last sample (held one sample short of closing):
        # the errors agree to that half sample's share of the integral
        np.testing.assert_allclose(t["L2_path_deg"], t["L2_deg"], rtol=1e-4)
    else:
        assert (abs(t["L2_path_deg"] - t["L2_deg"]) > 1e-3).all()


def test_energy_without_gravity_is_eq20_when_there_is_no_gravity(cfg, owl_q_deg):
    c = deep_merge(_small_tracking(cfg), {"plant": {"gravity_mps2": 0.0}})
    res = tracking(c, kp_map, owl_q_deg)
    g = gravity_torque(nominal_coefficients(c), res.q_rad)
    assert np.all(g == 0)
    t = tracking_table(res, g, owl_path_rad(c, owl_q_deg, len(res.t_s)))
    np.testing.assert_allclose(t["energy_nograv_J"], t["energy_J"], rtol=1e-9)


def _wide_tables():
    reg = pd.DataFrame({"controller": ["PD", "Tanh", "PDN"], "tau1_peak_Nm": [-110.0, -60.0, -103.0],
                        "tau1_peak_step_Nm": [-107.0, -58.0, -101.0], "L2_deg": [1.0, 2.0, 3.0],
                        "L2_pct_of_PDN": [33.0, 67.0, 100.0]})
    for name, unit in (("L2ms", "deg2"), ("L2_q1", "deg"), ("L2_q2", "deg")):
        reg[f"{name}_{unit}"] = reg["L2_deg"] + len(name)
        reg[f"{name}_pct_of_PDN"] = reg["L2_pct_of_PDN"] - len(name)
    for j, w in ((2, "peak"), (1, "initial"), (2, "initial")):
        reg[f"tau{j}_{w}_Nm"] = [1.0, 2.0, 3.0]
        reg[f"tau{j}_{w}_step_Nm"] = [0.5, 1.5, 2.5]
    for j in (1, 2):
        reg[f"tau{j}_initial_ct_Nm"], reg[f"tau{j}_peak_ct_Nm"] = [0.7, 1.7, 2.7], [0.8, 1.8, 2.8]
    trk = pd.DataFrame({"controller": ["PD", "Tanh", "PDN"], "L2_deg": [4.0, 5.0, 3.0],
                        "L2_pct_of_PD": [100.0, 125.0, 75.0], "energy_J": [40.0, 30.0, 39.0],
                        "energy_pct_of_Tanh": [133.0, 100.0, 130.0]})
    for name, unit in (("L2ms", "deg2"), ("L2_path", "deg"), ("L2ms_path", "deg2"), ("L2_cart", "mm"),
                       ("L2ms_cart", "mm2")):
        trk[f"{name}_{unit}"] = trk["L2_deg"] + len(name)
        trk[f"{name}_pct_of_PD"] = trk["L2_pct_of_PD"] + len(name)
    for name in ("energy_nograv", "energy_net"):
        trk[f"{name}_J"] = trk["energy_J"] / len(name)
        trk[f"{name}_pct_of_Tanh"] = trk["energy_pct_of_Tanh"] / len(name)
    return {"regulation": reg, "tracking": trk}


DEFAULTS = {"torque_instant": "first_sample", "regulation_L2": "rms", "tracking_L2": "rms",
            "tracking_error": "held_step", "energy": "eq20", "ranking": "paired", "pooled": "concatenated",
            "percent_of": "worse", "calibrated": "all_points"}


@pytest.mark.parametrize("definitions, table, canonical, bank", [
    ({"torque_instant": "after_first_step"}, "regulation", "tau1_peak_Nm", "tau1_peak_step_Nm"),
    ({"torque_instant": "after_first_step"}, "regulation", "tau2_initial_Nm", "tau2_initial_step_Nm"),
    ({"torque_instant": "continuous_step"}, "regulation", "tau1_initial_Nm", "tau1_initial_ct_Nm"),
    ({"torque_instant": "continuous_step"}, "regulation", "tau2_peak_Nm", "tau2_peak_ct_Nm"),
    ({"regulation_L2": "mean_square"}, "regulation", "L2_pct_of_PDN", "L2ms_pct_of_PDN"),
    ({"regulation_L2": "joint2"}, "regulation", "L2_deg", "L2_q2_deg"),
    ({"tracking_L2": "mean_square"}, "tracking", "L2_pct_of_PD", "L2ms_pct_of_PD"),
    ({"tracking_error": "path"}, "tracking", "L2_deg", "L2_path_deg"),
    ({"tracking_L2": "mean_square", "tracking_error": "path"}, "tracking", "L2_pct_of_PD", "L2ms_path_pct_of_PD"),
    ({"tracking_error": "cartesian"}, "tracking", "L2_deg", "L2_cart_mm"),
    ({"tracking_L2": "mean_square", "tracking_error": "cartesian"}, "tracking", "L2_pct_of_PD", "L2ms_cart_pct_of_PD"),
    ({"energy": "no_gravity"}, "tracking", "energy_pct_of_Tanh", "energy_nograv_pct_of_Tanh"),
    ({"energy": "net_work"}, "tracking", "energy_J", "energy_net_J"),
])
def test_a_table_definition_puts_its_bank_column_under_the_canonical_name(definitions, table, canonical, bank):
    tables = _wide_tables()
    own = AD.apply_definitions(tables, DEFAULTS)
    for name in tables:
        pd.testing.assert_frame_equal(own[name], tables[name])
    got = AD.apply_definitions(tables, {**DEFAULTS, **definitions})
    pd.testing.assert_series_equal(got[table][canonical], tables[table][bank], check_names=False)
    assert not got[table][canonical].equals(tables[table][canonical])
    other = "tracking" if table == "regulation" else "regulation"
    pd.testing.assert_frame_equal(got[other], tables[other])


def test_the_hundred_gains_as_fifty_points_keep_the_training_rows_of_the_calibration():
    cal = pd.DataFrame({"point_id": range(6), "split": ["train", "heldout"] * 3,
                        "margin_tau1_Nm": [1.0, -1.0, 2.0, -2.0, 3.0, -3.0]})
    tables = {"calibration": cal, **_wide_tables()}
    assert AD.apply_definitions(tables, DEFAULTS)["calibration"].equals(cal)
    got = AD.apply_definitions(tables, {**DEFAULTS, "calibrated": "training_points"})
    assert got["calibration"]["point_id"].tolist() == [0, 2, 4]
    assert (got["calibration"]["margin_tau1_Nm"] > 0).all()          # a fraction over these rows is 1, over all 0.5
    pd.testing.assert_frame_equal(got["regulation"], tables["regulation"])
    with pytest.raises(ValueError, match="table 'calibration' has no column 'split'"):
        AD.apply_definitions({"calibration": cal.drop(columns="split")}, {**DEFAULTS, "calibrated": "training_points"})


def test_a_table_without_its_bank_columns_is_named():
    tables = _wide_tables()
    tables["tracking"] = tables["tracking"].drop(columns=["energy_net_J"])
    with pytest.raises(ValueError, match="table 'tracking' has no column.*energy_net_J"):
        AD.apply_definitions(tables, {**DEFAULTS, "energy": "net_work"})


def test_an_unknown_definition_is_refused_and_the_defaults_substitute_nothing():
    with pytest.raises(ValueError, match="definitions.energy"):
        AD.check_definitions({"energy": "calories"})
    with pytest.raises(ValueError, match="definitions.colour"):
        AD.check_definitions({"colour": "red"})
    assert MB.table_substitutions(DEFAULTS) == {}


def _pairwise(median_a, median_b, diff, lo, hi):
    return pd.DataFrame({"scenario": ["sp1"], "metric": ["Ts1_s"], "a": ["PD"], "b": ["PDN"],
                         "median_a": [median_a], "median_b": [median_b], "median_diff": [diff],
                         "diff_ci_low": [lo], "diff_ci_high": [hi]})


def test_ranking_by_medians_decides_on_the_marginal_medians():
    """Paired differences favour PD (median of a - b < 0 with its CI below zero) while the marginal
    medians favour PDN: the two ranking rules give opposite differences."""
    tables = {"pairwise": _pairwise(1.30, 1.20, -0.05, -0.08, -0.02)}
    paired = AD.apply_definitions(tables, DEFAULTS)["pairwise"]
    medians = AD.apply_definitions(tables, {**DEFAULTS, "ranking": "medians"})["pairwise"]
    assert paired["median_diff"].iloc[0] < 0 and "decided_by" not in paired
    assert medians["median_diff"].iloc[0] == pytest.approx(0.10)
    assert medians["diff_ci_low"].iloc[0] == medians["diff_ci_high"].iloc[0] == medians["median_diff"].iloc[0]
    assert medians["decided_by"].iloc[0] == "medians"


def test_percent_of_the_better_median_rereads_the_implied_worse_medians():
    """Every implied paper value built from a percentage has a formula the comparator rewrites; under
    ``percent_of: better`` the implied worse median is best (1 + x/100), otherwise best / (1 - x/100)."""
    from pdnstudy.audit import load_claims
    from pdnstudy.audit.claims import safe_eval

    claims = load_claims(Path(__file__).resolve().parents[3] / "data" / "claims.yaml")
    with_pct = [c for c in claims if isinstance(c.get("value"), dict) and "pct" in c["value"].get("inputs", {})]
    assert len(with_pct) >= 9
    assert all(c["value"]["expr"] in AD.IMPLIED[("percent_of", "better")] for c in with_pct)
    assert AD.claims_under(claims, DEFAULTS) == claims
    better = {c["id"]: c for c in AD.claims_under(claims, {**DEFAULTS, "percent_of": "better"})}
    for c in with_pct:
        ins = {k: float(str(x)) for k, x in c["value"]["inputs"].items()}   # a printed "1.100" is a number
        assert safe_eval(better[c["id"]]["value"]["expr"], ins) == pytest.approx(ins["best"] * (1 + ins["pct"] / 100))
        assert safe_eval(c["value"]["expr"], ins) == pytest.approx(ins["best"] / (1 - ins["pct"] / 100))
