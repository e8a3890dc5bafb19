"""Tests for pdnstudy.dynamics.stability: the scale of the Lyapunov check (eq. 13) when V(0) = 0."""

import numpy as np
import pytest

from pdnstudy.config import sim_kwargs
from pdnstudy.dynamics import simulate as S
from pdnstudy.dynamics.controllers import pd_gains
from pdnstudy.dynamics.stability import lyapunov_check, lyapunov_V, v_reference


def pd_run(cfg, plant, q_des_deg, pulses=(), t_end_s=1.0):
    kp = np.asarray(cfg["controllers"]["pd"]["kp"], float)
    kv = pd_gains(kp, cfg["controllers"]["pd"]["rho"])
    kw = sim_kwargs(cfg)
    n = round(t_end_s / kw["sample_period_s"])
    dist = S.disturbance_samples(pulses, n, kw["sample_period_s"]) if pulses else None
    res = S.simulate(plant, plant, "pd", S.constant_schedule(np.deg2rad(q_des_deg), kp, kv), t_end_s=t_end_s,
                     record=True, disturbance_Nm=dist, **kw)
    return res, kp, kv


def check(res, plant, kp, kv, min_step_deg):
    return lyapunov_check(plant, res.t_s, res.q_rad[:, 0], res.qdot_rad_s[:, 0], res.q_des_rad[:, 0], kp, kv,
                          min_step_deg=min_step_deg)


def test_v_reference_is_V_at_rest_with_min_step_error(table1):
    kp = np.array([157.0, 6.3])
    e = np.deg2rad([1.5, 1.5])
    v = lyapunov_V(table1, np.zeros(2), np.zeros(2), e, kp)
    assert v_reference(kp, 1.5) == pytest.approx(float(v), rel=1e-14)


def test_setpoint_at_initial_position_gives_finite_zero_increase(paper_cfg, table1):
    """q_d = q(0) = 0 from rest: V(0) = 0 and V stays 0; the old V(0) scale gave 0/0 = NaN."""
    q0 = paper_cfg["simulation"]["initial_q_deg"]
    res, kp, kv = pd_run(paper_cfg, table1, q0)
    step = paper_cfg["metrics"]["settling_min_step_deg"]
    chk = check(res, table1, kp, kv, step)
    assert chk["V0"] == 0.0
    assert np.isfinite(chk["max_V_increase_rel"]) and chk["max_V_increase_rel"] == 0.0


def test_increase_from_zero_V_is_measured_against_the_floor(paper_cfg, table1):
    """A torque pulse on an arm resting at its set-point raises V from 0: the check reports a
    finite increase, relative to V_ref, far above the tolerance (so the check can fail)."""
    step = paper_cfg["metrics"]["settling_min_step_deg"]
    pulse = S.Pulse(joint=1, torque_Nm=paper_cfg["disturbance"]["torque_Nm"], start_s=0.1,
                    duration_s=paper_cfg["disturbance"]["duration_s"])
    res, kp, kv = pd_run(paper_cfg, table1, paper_cfg["simulation"]["initial_q_deg"], pulses=[pulse])
    chk = check(res, table1, kp, kv, step)
    v = lyapunov_V(table1, res.q_rad[:, 0], res.qdot_rad_s[:, 0], res.q_des_rad[:, 0], kp)
    assert chk["V0"] == 0.0
    assert chk["max_V_increase_rel"] == pytest.approx(np.diff(v).max() / v_reference(kp, step), rel=1e-12)
    assert chk["max_V_increase_rel"] > paper_cfg["regulation"]["lyapunov_tolerance_rel"]


def test_large_V0_keeps_the_V0_scale(paper_cfg, table1):
    """At the paper's set-point V(0) ≫ V_ref: the result is the increase over V(0), as before."""
    res, kp, kv = pd_run(paper_cfg, table1, paper_cfg["regulation"]["setpoint_deg"])
    step = paper_cfg["metrics"]["settling_min_step_deg"]
    v = lyapunov_V(table1, res.q_rad[:, 0], res.qdot_rad_s[:, 0], res.q_des_rad[:, 0], kp)
    assert v[0] > 1e3 * v_reference(kp, step)
    chk = check(res, table1, kp, kv, step)
    assert chk["max_V_increase_rel"] == max(np.diff(v).max(), 0.0) / v[0]
