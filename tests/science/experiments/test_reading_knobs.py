"""Tests for the config knobs the reading space (data/readings.yaml) varies: Monte Carlo
distribution, perturbed set and controller gravity; calibration objective; workspace layout and
split; tracking initial state and reference; the exact disturbance window."""

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy import stats

import reference_method as REF
from pdnstudy.config import nominal_coefficients, sim_kwargs
from pdnstudy.dynamics.model import COEFFICIENT_NAMES
from pdnstudy.dynamics.simulate import Pulse, disturbance_samples, disturbance_samples_exact
from pdnstudy.experiments import montecarlo as MC
from pdnstudy.experiments import runs as E
from pdnstudy.method import calibration as CAL
from pdnstudy.method import workspace as W
from pdnstudy.method.owl import interpolated_setpoints
from pdnstudy.method.rbf import fit_network
from reference_method import in_hull

REPO = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def cfg():
    with open(REPO / "config" / "config.yaml") as fh:
        return yaml.safe_load(fh)


@pytest.fixture(scope="module")
def network(cfg):
    sps = np.asarray(cfg["montecarlo"]["setpoints_deg"], float)
    centers = np.vstack([sps, [[-60.0, 60.0], [5.0, 145.0]]])
    net, _ = fit_network(centers, np.tile([120.0, 5.0], (len(centers), 1)), [7.8, 13.8], [1.0, 0.1])
    return net


# ------------------------------------------------------------------ Monte Carlo
def test_uniform_factors_match_scipy_uniform_and_share_the_uniforms():
    b = 0.15
    f = MC.trial_factors(11, 0, np.arange(5000), 12, 0.05, b, "uniform")
    assert f.min() >= 1 - b and f.max() <= 1 + b
    assert f.min() < 1 - 0.99 * b and f.max() > 1 + 0.99 * b   # reaches the bounds, unlike sd 5 % truncnorm
    oracle = stats.uniform(loc=1 - b, scale=2 * b)
    assert stats.kstest(f.ravel(), oracle.cdf).pvalue > 1e-3
    assert abs(f.std() - oracle.std()) < 0.01 * oracle.std()
    g = MC.trial_factors(11, 0, np.arange(5000), 12, 0.05, b, "truncnorm")
    assert stats.kstest(g.ravel(), oracle.cdf).pvalue < 1e-6            # a different distribution ...
    for j in range(12):                                                   # ... of the same uniforms
        assert stats.spearmanr(f[:, j], g[:, j]).statistic > 0.999999
    with pytest.raises(ValueError, match="distribution"):
        MC.trial_factors(11, 0, [0], 12, 0.05, b, "laplace")


@pytest.mark.parametrize("mode, perturb, moved", [
    ("physical", "payload", {"m2_kg", "lc2_m"}),
    ("physical", "inertial", {"I1_kgm2", "I2_kgm2"}),
    ("coefficients", "inertial", {"m11_const", "m11_cos", "m12_const", "m12_cos", "m22", "c11", "c12", "c21"}),
    ("coefficients", "payload", set(COEFFICIENT_NAMES) - {"b1", "b2"}),
    ("coefficients", "all", set(COEFFICIENT_NAMES)),
])
def test_perturbed_set_moves_only_its_parameters(mode, perturb, moved):
    names = MC.parameter_names(mode)
    mask = MC.perturbed_mask(mode, perturb)
    assert {n for n, m in zip(names, mask) if m} == moved
    f = MC.trial_factors(3, 1, np.arange(50), len(names), 0.05, 0.15, mask=mask)
    full = MC.trial_factors(3, 1, np.arange(50), len(names), 0.05, 0.15)
    for j, n in enumerate(names):
        if n in moved:
            np.testing.assert_array_equal(f[:, j], full[:, j])   # same draws as the all-parameter reading
        else:
            assert np.all(f[:, j] == 1.0)


def test_run_chunk_perturbed_set_reaches_the_plant(cfg, network):
    t = copy.deepcopy(cfg)
    t["montecarlo"].update(trials=3, chunk_size=3, horizon_s=0.1, perturb="inertial")
    cols, _ = MC.run_chunk(t, network, 0, [0, 1, 2])
    for n in ("g1", "g2", "b1", "b2"):
        assert np.all(cols[f"factor_{n}"] == 1.0)
    assert np.all(cols["factor_m22"] != 1.0)


def test_plant_gravity_controllers_hold_the_setpoint_exactly(cfg, network):
    """Started at rest on the set-point, a PD-type law with the plant's own g(q) stays there;
    with the nominal model, the perturbed gravity pulls every trial off it."""
    t = copy.deepcopy(cfg)
    sp = t["montecarlo"]["setpoints_deg"][0]
    t["simulation"]["initial_q_deg"] = list(sp)
    t["montecarlo"].update(trials=4, chunk_size=4, horizon_s=1.0)
    t["montecarlo"]["controller_gravity"] = "plant"
    own, _ = MC.run_chunk(t, network, 0, np.arange(4))
    assert np.max(own["e1_final_deg"]) < 1e-9 and np.max(own["e2_final_deg"]) < 1e-9
    t["montecarlo"]["controller_gravity"] = "nominal"
    nom, _ = MC.run_chunk(t, network, 0, np.arange(4))
    assert np.min(nom["e1_final_deg"] + nom["e2_final_deg"]) > 1e-3
    t["montecarlo"]["controller_gravity"] = "oracle"
    with pytest.raises(ValueError, match="controller_gravity"):
        MC.run_chunk(t, network, 0, [0])


# ------------------------------------------------------------------ calibration
def test_objective_picks_the_hand_computed_candidate():
    # one point, four candidates; candidate 3 is infeasible
    kp = np.array([[[100.0, 5.0], [200.0, 8.0], [50.0, 2.0], [400.0, 30.0]]])
    metrics = {"L2_deg": np.array([[3.0, 2.0, 4.0, 0.5]]),
               "Ts_s": np.array([[[1.0, 1.2], [0.6, 2.0], [2.2, 0.3], [0.1, 0.1]]])}
    feasible = np.array([[True, True, True, False]])
    margins = {"feasible": feasible, "margin_overshoot_pct": np.ones((1, 4, 2)),
               "margin_settling_s": np.ones((1, 4, 2)), "margin_tau_Nm": np.ones((1, 4, 2)),
               "margin_qdot_dps": np.ones((1, 4, 2))}
    limits = {"overshoot_pct": 1.0, "settling_s": 2.5, "tau_Nm": [150.0, 15.0], "qdot_dps": [135.0, 270.0]}
    expect = {"min_L2": 1, "max_gain": 1, "min_gain": 2, "min_settling": 0}
    for objective, j in expect.items():
        assert CAL.best_candidate(metrics, margins, limits, objective, kp)[0] == j, objective
    with pytest.raises(ValueError, match="objective"):
        CAL.objective_score("max_margin", metrics, kp)


def test_calibrate_objectives_order_the_gains(cfg):
    nom = nominal_coefficients(cfg)
    sim = {**sim_kwargs(cfg), "plant": nom, "nominal": nom, "horizon_s": 3.0}
    cal = cfg["calibration"]
    out = {}
    for objective in ("max_gain", "min_gain", "min_L2"):
        out[objective] = REF.calibrate([[-40.0, 120.0]], rho=cfg["controllers"]["pdn"]["rho"],
                                       kp1_bounds=cal["kp1_bounds"], kp2_bounds=cal["kp2_bounds"],
                                       coarse_grid=[5, 5], refine_grid=[3, 3], limits=cal["limits"], sim=sim,
                                       objective=objective)
        assert out[objective]["feasible"][0], objective
    logsum = {k: np.log(v["kp"][0]).sum() for k, v in out.items()}
    # higher gains cut L2 until a limit binds, so min_L2 may coincide with max_gain, never exceed it
    assert logsum["max_gain"] >= logsum["min_L2"] >= logsum["min_gain"]
    assert logsum["max_gain"] > logsum["min_gain"] + 1.0


# -------------------------------------------------------------------- workspace
def test_scatter_layout_one_point_per_cell_and_seeded(cfg):
    ws = cfg["workspace"]
    args = (ws["q1_range_deg"], ws["q2_range_deg"], ws["grid"], cfg["plant"]["l_m"])
    grid = W.grid_points(*args)
    a = W.grid_points(*args, layout="scatter", seed=cfg["seed"])
    b = W.grid_points(*args, layout="scatter", seed=cfg["seed"])
    c = W.grid_points(*args, layout="scatter", seed=cfg["seed"] + 1)
    np.testing.assert_array_equal(a["q_des_deg"], b["q_des_deg"])
    assert np.all(a["q_des_deg"] != c["q_des_deg"])
    lo = np.array([ws["q1_range_deg"][0], ws["q2_range_deg"][0]])
    width = (np.array([ws["q1_range_deg"][1], ws["q2_range_deg"][1]]) - lo) / np.array(ws["grid"])
    cell = np.floor((a["q_des_deg"] - lo) / width).astype(int)
    assert len({tuple(x) for x in cell}) == 100 and cell.min() == 0 and cell.max() == 9
    np.testing.assert_array_equal(a["train"], grid["train"])     # the split does not depend on the layout
    assert not np.allclose(a["q_des_deg"], grid["q_des_deg"])
    with pytest.raises(ValueError, match="seed"):
        W.grid_points(*args, layout="scatter")


def test_random_split_is_a_seeded_half_independent_of_layout(cfg):
    ws = cfg["workspace"]
    args = (ws["q1_range_deg"], ws["q2_range_deg"], ws["grid"], cfg["plant"]["l_m"])
    r1 = W.grid_points(*args, split="random", seed=cfg["seed"])
    r2 = W.grid_points(*args, layout="scatter", split="random", seed=cfg["seed"])
    grid = W.grid_points(*args)
    assert r1["train"].sum() == 50
    np.testing.assert_array_equal(r1["train"], r2["train"])
    np.testing.assert_array_equal(r1["q_des_deg"], grid["q_des_deg"])
    assert np.any(r1["train"] != grid["train"])


@pytest.mark.parametrize("layout, split", [("scatter", "checkerboard"), ("grid", "random"), ("scatter", "random")])
def test_seeded_workspaces_keep_the_setpoints_inside_the_training_hull(cfg, layout, split):
    """The workspace stage refuses set-points outside the training hull; every seeded reading must pass."""
    c = copy.deepcopy(cfg)
    c["workspace"].update(layout=layout, split=split)
    pts = W.workspace_points(c)
    sps = np.array([cfg["regulation"]["setpoint_deg"], cfg["disturbance"]["setpoint_deg"],
                    *cfg["montecarlo"]["setpoints_deg"]], float)
    assert in_hull(sps, pts["q_des_deg"][pts["train"]]).all()


# ---------------------------------------------------------------- disturbance
def test_exact_window_integrates_to_torque_times_duration():
    h = 0.0025
    p = Pulse(joint=1, torque_Nm=6.0, start_s=3.0011, duration_s=0.1503)   # ends off the sample grid
    d = disturbance_samples_exact([p], 2000, h)
    assert d[:, 1].sum() * h == pytest.approx(6.0 * 0.1503, rel=1e-12)
    assert np.all(d[:, 0] == 0)
    k0 = int(3.0011 // h)
    assert d[k0, 1] == pytest.approx(6.0 * ((k0 + 1) * h - 3.0011) / h)      # partial first sample
    held = disturbance_samples([p], 2000, h)
    assert held[:, 1].sum() * h != pytest.approx(6.0 * 0.1503, rel=1e-6)      # rounding to the grid
    # on the grid the two readings coincide (the paper's 3 s and 0.15 s at h = 2.5 ms)
    q = Pulse(joint=1, torque_Nm=6.0, start_s=3.0, duration_s=0.15)
    np.testing.assert_allclose(disturbance_samples_exact([q], 2000, h), disturbance_samples([q], 2000, h),
                               atol=1e-12)


def test_disturbance_experiment_reads_the_window(cfg, network):
    c = copy.deepcopy(cfg)
    c["disturbance"].update(start_s=0.2011, duration_s=0.1503, horizon_s=0.5)
    c["disturbance"]["window"] = "held_sample"
    held, _ = E.disturbance(c, network)
    c["disturbance"]["window"] = "exact"
    exact, _ = E.disturbance(c, network)
    assert np.max(np.abs(held.q_rad - exact.q_rad)) > 1e-9


# ------------------------------------------------------------------- tracking
def test_interpolated_setpoints_by_hand():
    p = np.array([[0.0, 0.0], [4.0, 8.0], [0.0, 8.0]])
    s = interpolated_setpoints(p, 4)
    assert s.shape == (12, 2)
    np.testing.assert_allclose(s[[0, 2, 4, 6, 8, 10]], [[0, 0], [2, 4], [4, 8], [2, 8], [0, 8], [0, 4]])


@pytest.fixture(scope="module")
def short_owl(cfg):
    from pdnstudy.dynamics.model import inverse_kinematics
    from pdnstudy.method.owl import owl_outline
    xy = owl_outline(20, center_xy_m=tuple(cfg["tracking"]["owl_center_m"]), height_m=cfg["tracking"]["owl_height_m"])
    return np.rad2deg(inverse_kinematics(xy, *cfg["plant"]["l_m"]))


@pytest.mark.parametrize("initial_state, reference", [("first_point", "steps"), ("hanging", "steps"),
                                                      ("first_point", "interpolated")])
def test_tracking_initial_state_and_reference(cfg, network, short_owl, initial_state, reference):
    c = copy.deepcopy(cfg)
    c["tracking"].update(n_points=20, duration_s=0.5, initial_state=initial_state, reference=reference)
    res = E.tracking(c, network, short_owl)
    q0 = np.rad2deg(res.q_rad[0, 0])
    start = short_owl[0] if initial_state == "first_point" else np.array(cfg["simulation"]["initial_q_deg"])
    np.testing.assert_allclose(q0, start, atol=1e-12)
    q_des = np.rad2deg(res.q_des_rad[:, 0])                                      # (K+1, 2), first controller
    per = 10  # 0.5 s / 2.5 ms / 20 points
    if reference == "steps":
        first_target = short_owl[1] if initial_state == "first_point" else short_owl[0]
        np.testing.assert_allclose(q_des[0], first_target, atol=1e-12)
        np.testing.assert_allclose(q_des[per - 1], first_target, atol=1e-12)
    else:
        np.testing.assert_allclose(q_des[0], short_owl[0], atol=1e-12)
        np.testing.assert_allclose(q_des[per // 2], 0.5 * (short_owl[0] + short_owl[1]), atol=1e-9)
        assert len(np.unique(q_des[:per, 0])) == per                          # moves at every sample


def test_workspace_points_reads_the_seed_only_when_seeded(cfg):
    sections = {"workspace": cfg["workspace"], "plant": cfg["plant"]}            # what the stage gets today
    np.testing.assert_array_equal(W.workspace_points(sections)["q_des_deg"], W.workspace_points(cfg)["q_des_deg"])
    seeded = copy.deepcopy(sections)
    seeded["workspace"]["layout"] = "scatter"
    with pytest.raises(ValueError, match="seed"):
        W.workspace_points(seeded)
