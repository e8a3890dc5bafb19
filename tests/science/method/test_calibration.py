"""Tests for pdnstudy.method.calibration: the Section 4.1 grid search, checked against an
independent re-simulation of the PD law (eq. 5, k_v = ρ k_p, from rest at q = 0)."""

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml

import reference_method as REF
from pdnstudy.config import nominal_coefficients, sim_kwargs
from pdnstudy.dynamics.metrics import constraint_margins
from pdnstudy.dynamics.model import Coefficients
from pdnstudy.dynamics.simulate import constant_schedule, simulate
from pdnstudy.method import calibration as CAL

CONFIG = Path(__file__).resolve().parents[3] / "config" / "config.yaml"
POINTS = np.array([[-40.0, 120.0], [-20.0, 90.0]])
COARSE, REFINE, HORIZON = [4, 4], [3, 3], 3.0
MARGIN_KEYS = ("margin_overshoot_pct", "margin_settling_s", "margin_tau_Nm", "margin_qdot_dps")


@pytest.fixture(scope="module")
def cfg():
    with open(CONFIG) as fh:
        return yaml.safe_load(fh)


def sim_dict(cfg):
    nominal = nominal_coefficients(cfg)
    return {**sim_kwargs(cfg), "plant": nominal, "nominal": nominal, "horizon_s": HORIZON}


def run_calibrate(cfg, points=POINTS, limits=None):
    cal = cfg["calibration"]
    return REF.calibrate(points, rho=cfg["controllers"]["pdn"]["rho"], kp1_bounds=cal["kp1_bounds"],
                         kp2_bounds=cal["kp2_bounds"], coarse_grid=COARSE, refine_grid=REFINE,
                         limits=cal["limits"] if limits is None else limits, sim=sim_dict(cfg))


@pytest.fixture(scope="module")
def result(cfg):
    return run_calibrate(cfg)


def table1(cfg) -> Coefficients:
    """Table 1 built directly from the YAML (not through pdnstudy.config)."""
    p = cfg["plant"]
    return Coefficients(**{k: float(v) for k, v in p["coefficients"].items()}, gravity_mps2=p["gravity_mps2"])


def resimulate(cfg, q_des_deg, kp, min_step_deg=None):
    """PD regulation from rest at q = 0 with k_v = ρ k_p, one trajectory per row of ``kp``."""
    kp = np.atleast_2d(np.asarray(kp, float))
    rho = np.asarray(cfg["controllers"]["pdn"]["rho"], float)
    plant = table1(cfg)
    q_des = np.broadcast_to(np.deg2rad(np.asarray(q_des_deg, float)), kp.shape)
    extra = {} if min_step_deg is None else {"settling_min_step_deg": min_step_deg}
    res = simulate(plant, plant, "pd", constant_schedule(q_des, kp, rho * kp), t_end_s=HORIZON,
                   sample_period_s=cfg["simulation"]["sample_period_s"], substeps=cfg["simulation"]["rk4_substeps"],
                   q0_rad=(0.0, 0.0), qdot0_rad_s=(0.0, 0.0), settling_band=cfg["metrics"]["settling_band"],
                   **extra)
    return res.metrics


def test_gains_within_bounds_and_kv_from_rho(cfg, result):
    cal = cfg["calibration"]
    kp = result["kp"]
    assert kp.shape == (2, 2)
    lo = np.array([cal["kp1_bounds"][0], cal["kp2_bounds"][0]])
    hi = np.array([cal["kp1_bounds"][1], cal["kp2_bounds"][1]])
    assert np.all(kp >= lo * (1 - 1e-12)) and np.all(kp <= hi * (1 + 1e-12))
    np.testing.assert_allclose(result["kv"], kp * np.asarray(cfg["controllers"]["pdn"]["rho"]), rtol=1e-14)
    assert result["feasible"].shape == (2,)


def test_feasible_points_satisfy_constraints_on_resimulation(cfg, result):
    limits = cfg["calibration"]["limits"]
    assert result["feasible"].any(), "test set-up: at least one point should be feasible"
    for p in range(len(POINTS)):
        m = resimulate(cfg, POINTS[p], result["kp"][p])
        mar = constraint_margins(m, limits)
        assert bool(mar["feasible"][0]) == bool(result["feasible"][p])
        assert m["L2_deg"][0] == pytest.approx(result["L2_deg"][p], rel=1e-9)
        for key in MARGIN_KEYS:
            np.testing.assert_allclose(mar[key][0], result[key][p], rtol=1e-9, atol=1e-9, err_msg=key)
        if result["feasible"][p]:
            # every criterion of Section 4.1, checked directly on the metrics
            assert np.all(m["overshoot_pct"][0] < limits["overshoot_pct"])
            assert np.all(m["settled"][0]) and np.all(m["Ts_s"][0] < limits["settling_s"])
            assert np.all(np.abs(m["tau_peak_Nm"][0]) < np.asarray(limits["tau_Nm"]))
            assert np.all(m["qdot_max_dps"][0] < np.asarray(limits["qdot_dps"]))
            for key in MARGIN_KEYS:
                assert np.all(result[key][p] > 0), key


def _independent_search(cfg, q_des_deg):
    """The two-pass search re-done by direct simulation: returns the refine grid's candidates,
    their L2 and feasibility, and the best coarse feasible L2."""
    cal, limits = cfg["calibration"], cfg["calibration"]["limits"]
    a = np.geomspace(*cal["kp1_bounds"], COARSE[0])
    b = np.geomspace(*cal["kp2_bounds"], COARSE[1])
    coarse = np.array([[x, y] for x in a for y in b])
    m = resimulate(cfg, q_des_deg, coarse)
    feas = constraint_margins(m, limits)["feasible"]
    assert feas.any()
    i = int(np.argmin(np.where(feas, m["L2_deg"], np.inf)))
    i1, i2 = divmod(i, b.size)
    r1 = np.geomspace(a[max(i1 - 1, 0)], a[min(i1 + 1, a.size - 1)], REFINE[0])
    r2 = np.geomspace(b[max(i2 - 1, 0)], b[min(i2 + 1, b.size - 1)], REFINE[1])
    fine = np.array([[x, y] for x in r1 for y in r2])
    mf = resimulate(cfg, q_des_deg, fine)
    return fine, mf["L2_deg"], constraint_margins(mf, limits)["feasible"], float(m["L2_deg"][i])


def test_chosen_candidate_is_the_best_feasible_one(cfg, result):
    for p in range(len(POINTS)):
        if not result["feasible"][p]:
            continue
        fine, l2, feas, best_coarse = _independent_search(cfg, POINTS[p])
        chosen = result["L2_deg"][p]
        # the chosen gains are one of the refine candidates ...
        assert np.min(np.max(np.abs(fine - result["kp"][p]) / fine, axis=1)) < 1e-9
        # ... no feasible refine candidate has a smaller L2 ...
        assert chosen <= np.min(l2[feas]) * (1 + 1e-9)
        # ... and the refine pass never does worse than the coarse pass
        assert chosen <= best_coarse * (1 + 1e-9)


def test_infeasible_point_is_kept_and_flagged(cfg):
    limits = copy.deepcopy(cfg["calibration"]["limits"])
    limits["qdot_dps"] = [1.0, 1.0]  # nothing can move that slowly and settle in time
    res = run_calibrate(cfg, limits=limits)
    assert res["kp"].shape == (2, 2) and res["feasible"].shape == (2,)
    assert not res["feasible"].any()
    assert np.all(np.isfinite(res["kp"]))
    v = CAL.violation({k: res[k] for k in MARGIN_KEYS}, limits)
    assert np.all(v > 0)
    # the margins reported are those of the kept gains (re-simulated)
    for p in range(2):
        mar = constraint_margins(resimulate(cfg, POINTS[p], res["kp"][p]), limits)
        np.testing.assert_allclose(mar["margin_qdot_dps"][0], res["margin_qdot_dps"][p], rtol=1e-9)
        assert np.all(res["margin_qdot_dps"][p] < 0)


def test_infeasible_point_keeps_least_violation_candidate(cfg):
    """Where nothing is feasible, the kept candidate has the least total normalized violation
    over the refine grid (checked on a few candidates by direct simulation)."""
    limits = copy.deepcopy(cfg["calibration"]["limits"])
    limits["qdot_dps"] = [1.0, 1.0]
    pt = POINTS[:1]
    res = run_calibrate(cfg, points=pt, limits=limits)
    kept = CAL.violation({k: res[k] for k in MARGIN_KEYS}, limits)[0]
    cal = cfg["calibration"]
    corners = np.array([[cal["kp1_bounds"][i], cal["kp2_bounds"][j]] for i in (0, 1) for j in (0, 1)])
    m = resimulate(cfg, pt[0], corners)
    others = CAL.violation(constraint_margins(m, limits), limits)
    # the search visits these corners in its coarse pass; it must do at least as well
    assert kept <= others.min() * (1 + 1e-9)


def test_violation_hand_computed():
    limits = {"overshoot_pct": 1.0, "settling_s": 2.5, "tau_Nm": [150.0, 15.0], "qdot_dps": [135.0, 270.0]}
    feasible = {"margin_overshoot_pct": np.array([[0.5, 1.0]]), "margin_settling_s": np.array([[1.0, 0.1]]),
                "margin_tau_Nm": np.array([[10.0, 1.0]]), "margin_qdot_dps": np.array([[5.0, 5.0]])}
    np.testing.assert_array_equal(CAL.violation(feasible, limits), [0.0])
    bad = {"margin_overshoot_pct": np.array([[-0.5, 1.0], [0.2, 0.2]]),
           "margin_settling_s": np.array([[1.0, -np.inf], [0.3, 0.3]]),
           "margin_tau_Nm": np.array([[-30.0, 1.0], [1.0, -3.0]]),
           "margin_qdot_dps": np.array([[5.0, -27.0], [1.0, 1.0]])}
    # row 0: 0.5/1 + 10 (unsettled counts as 10 x the limit) + 30/150 + 27/270
    # row 1: 3/15
    expect = [0.5 + 10.0 + 30.0 / 150.0 + 27.0 / 270.0, 3.0 / 15.0]
    np.testing.assert_allclose(CAL.violation(bad, limits), expect, rtol=1e-14)


def test_log_grid_is_geometric():
    g = CAL.log_grid((20.0, 400.0), 5)
    assert g[0] == pytest.approx(20.0) and g[-1] == pytest.approx(400.0)
    np.testing.assert_allclose(g[1:] / g[:-1], (400.0 / 20.0) ** 0.25, rtol=1e-12)


def test_calibration_honours_settling_min_step(cfg):
    """At (0°, 90°) joint 1 is not commanded to move, so its settling band is
    settling_band × settling_min_step_deg: the config key must reach the calibration."""
    c = copy.deepcopy(cfg)
    c["metrics"]["settling_min_step_deg"] = 40.0
    pt = np.array([[0.0, 90.0]])
    cal = c["calibration"]
    res = REF.calibrate(pt, rho=c["controllers"]["pdn"]["rho"], kp1_bounds=cal["kp1_bounds"],
                        kp2_bounds=cal["kp2_bounds"], coarse_grid=COARSE, refine_grid=REFINE,
                        limits=cal["limits"], sim=sim_dict(c))
    m = resimulate(c, pt[0], res["kp"][0], min_step_deg=40.0)
    np.testing.assert_allclose(res["Ts_s"][0], m["Ts_s"][0], rtol=1e-12)
    np.testing.assert_allclose(res["overshoot_pct"][0], m["overshoot_pct"][0], rtol=1e-12)


def test_refine_pass_never_worse_than_coarse_with_even_refine_grid(cfg):
    cal = cfg["calibration"]
    pt = POINTS[:1]
    res = REF.calibrate(pt, rho=cfg["controllers"]["pdn"]["rho"], kp1_bounds=cal["kp1_bounds"],
                        kp2_bounds=cal["kp2_bounds"], coarse_grid=COARSE, refine_grid=[2, 2],
                        limits=cal["limits"], sim=sim_dict(cfg))
    best_coarse = _independent_search(cfg, pt[0])[3]
    assert res["feasible"][0]
    assert res["L2_deg"][0] <= best_coarse * (1 + 1e-9)


def test_chunking_the_points_changes_no_number(cfg):
    """`calibration.chunks` cuts the points into jobs: each point's gains are the same bits whether it is
    calibrated alone or beside others (the batch is elementwise)."""
    points = np.array([[-40.0, 120.0], [-20.0, 90.0], [0.0, 60.0], [-60.0, 140.0]])
    together = run_calibrate(cfg, points)
    apart = [run_calibrate(cfg, points[i:i + 1]) for i in range(len(points))]
    for name, values in together.items():
        assert np.array_equal(values, np.concatenate([a[name] for a in apart]), equal_nan=True), name
