"""Tests for pdnstudy.dynamics.metrics on signals with closed-form answers."""

import math

import numpy as np
import pytest
from scipy.special import lambertw

from pdnstudy.dynamics import metrics as MT

H = 0.0025
T_END = 3.0
K = int(round(T_END / H))
T = np.arange(K + 1) * H
RAD2DEG = 180.0 / math.pi

# joint 1: +30° e^(−t/0.3); joint 2: −50° e^(−t/0.5)  (degrees)
E0 = np.array([30.0, -50.0])
TAU_C = np.array([0.3, 0.5])


def expo_err_deg(t=T):
    return E0 * np.exp(-t[:, None] / TAU_C)          # (K+1, 2)


def as_series(err_deg, qdot=None, tau=None):
    """(K+1, 1, 2) series with q_d = 0, q = −q̃ (rad)."""
    err_deg = np.asarray(err_deg)[:, None, :]
    n = err_deg.shape[0]
    q_des = np.zeros_like(err_deg)
    q = -err_deg / RAD2DEG
    qdot = np.zeros_like(err_deg) if qdot is None else np.broadcast_to(qdot, err_deg.shape)
    tau = np.zeros_like(err_deg) if tau is None else np.broadcast_to(tau, err_deg.shape)
    assert q_des.shape == (n, 1, 2)
    return q_des, q, qdot, tau


def stream(q_des, q, qdot, tau, band, h=H):
    """Feed StreamingMetrics the samples of (K+1, N, 2) series."""
    acc = MT.StreamingMetrics(q.shape[1], h, band)
    for k in range(q.shape[0]):
        acc.update(k, (q_des[k] - q[k]).T, qdot[k].T, tau[k].T)
    return acc.finalize()


def ise_exact():
    return float(np.sum(E0**2 * TAU_C / 2 * (1 - np.exp(-2 * T_END / TAU_C))))


def ise_trapezoid_leading_error():
    """Euler–Maclaurin: trapezoid − integral = h²/12 (f'(T) − f'(0)) + O(h⁴), f = Σ e_i²."""
    fprime = lambda t: np.sum(-2 / TAU_C * E0**2 * np.exp(-2 * t / TAU_C))  # noqa: E731
    return H**2 / 12 * (fprime(T_END) - fprime(0.0))


# ------------------------------------------------------------- ISE and L2
def test_ise_and_l2_exponential_decay():
    err = expo_err_deg()
    exact, lead = ise_exact(), ise_trapezoid_leading_error()
    assert lead > 0          # f is convex: the trapezoid rule overestimates
    ise = float(MT.ise_deg2s(T, err))
    assert exact < ise <= exact + 1.001 * lead
    assert abs(ise - exact - lead) < 1e-3 * lead          # what remains is O(h⁴)
    l2 = float(MT.l2_rms_deg(T, err))
    assert l2 == pytest.approx(math.sqrt(exact / T_END), rel=lead / exact)
    np.testing.assert_allclose(l2, math.sqrt(ise / T_END), rtol=1e-14)


@pytest.mark.parametrize("band", [0.05, 0.02])
def test_all_metrics_exponential_decay_series_and_streaming(band):
    qdot = np.array([0.5, 1.5])
    tau = np.array([3.0, -2.0])
    q_des, q, qdot_s, tau_s = as_series(expo_err_deg(), qdot, tau)
    ser = MT.series_metrics(T, q_des, q, qdot_s, tau_s, band)
    stm = stream(q_des, q, qdot_s, tau_s, band)
    exact, lead = ise_exact(), ise_trapezoid_leading_error()
    for m in (ser, stm):
        assert m["ISE_deg2s"][0] == pytest.approx(exact, rel=1.01 * lead / exact)
        assert m["ISE_over_T_deg2"][0] == pytest.approx(exact / T_END, rel=1.01 * lead / exact)
        assert m["L2_deg"][0] == pytest.approx(math.sqrt(exact / T_END), rel=lead / exact)
        # settling: |e0| e^(−t/τc) ≤ b |e0| from t* = τc ln(1/b), detected within one sample
        t_star = TAU_C * math.log(1 / band)
        ts = m["Ts_s"][0]
        assert np.all(ts >= t_star - 1e-12) and np.all(ts < t_star + H + 1e-12), (ts, t_star)
        assert np.all(m["settled"][0])
        # τ·q̇ = 1.5 − 3 = −1.5 W throughout: E = |−1.5| T (not Σ|τ_i q̇_i| = 4.5 T)
        assert m["energy_J"][0] == pytest.approx(1.5 * T_END, rel=1e-12)
        np.testing.assert_allclose(m["overshoot_pct"][0], 0.0, atol=0)
        np.testing.assert_allclose(m["e_final_deg"][0], np.abs(E0) * np.exp(-T_END / TAU_C), rtol=1e-9)
        np.testing.assert_allclose(m["e_initial_deg"][0], E0, rtol=1e-12)
        np.testing.assert_allclose(m["qdot_max_dps"][0], np.abs(qdot) * RAD2DEG, rtol=1e-14)
        np.testing.assert_allclose(m["tau_peak_Nm"][0], tau, rtol=0)
        np.testing.assert_allclose(m["tau_final_Nm"][0], tau, rtol=0)
    assert set(ser) == set(stm)
    for key in ser:
        np.testing.assert_allclose(stm[key], ser[key], rtol=1e-12, atol=1e-12, err_msg=key)


def test_settling_never_settled_is_nan():
    err = np.column_stack([30.0 * np.exp(-T / 10.0), 20.0 * np.exp(-T / 0.1)])   # joint 1 too slow
    q_des, q, qdot, tau = as_series(err)
    for m in (MT.series_metrics(T, q_des, q, qdot, tau, 0.05), stream(q_des, q, qdot, tau, 0.05)):
        assert np.isnan(m["Ts_s"][0, 0]) and not m["settled"][0, 0]
        assert m["Ts_s"][0, 1] == pytest.approx(0.1 * math.log(20), abs=H)
    assert np.isnan(MT.settling_time_s(T, err, 0.05)[0])


def test_settling_min_step_for_unmoved_joint():
    """A joint with q̃(0) = 0 gets the band b · min_step_deg (1° by default). For the bump
    e(t) = A (t/τ) e^(1 − t/τ), e ≤ b·1° after t* = τ x with x e^(1−x) = b/A,
    x = −W₋₁(−(b/A)/e)."""
    A, tau_b, band = 0.5, 0.2, 0.05
    bump = A * (T / tau_b) * np.exp(1 - T / tau_b)
    err = np.column_stack([30.0 * np.exp(-T / 0.3), bump])
    x = float(np.real(-lambertw(-(band * 1.0 / A) / math.e, -1)))
    t_star = tau_b * x
    ts = MT.settling_time_s(T, err, band)
    assert t_star <= ts[1] < t_star + H
    q_des, q, qdot, tau = as_series(err)
    stm = stream(q_des, q, qdot, tau, band)
    assert stm["Ts_s"][0, 1] == ts[1]
    assert stm["overshoot_pct"][0, 1] == 0.0


# ---------------------------------------------------------------- overshoot
@pytest.mark.parametrize("zeta, wn, e0", [(0.3, 6.0, 30.0), (0.5, 4.0, -50.0), (0.15, 10.0, 12.0)])
def test_overshoot_underdamped_second_order(zeta, wn, e0):
    """Error of an underdamped 2nd-order step response,
    e = e0 e^(−ζωn t)(cos ωd t + ζ/√(1−ζ²) sin ωd t); first (largest) excursion past
    the set-point at t = π/ωd: −e0 exp(−ζπ/√(1−ζ²)). Sampling misses the peak by at
    most h/2, a relative error ≤ (ωn h/2)²/2 < 1e-4."""
    wd = wn * math.sqrt(1 - zeta**2)
    e = e0 * np.exp(-zeta * wn * T) * (np.cos(wd * T) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * T))
    expect = 100 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2))
    err = np.column_stack([e, 40.0 * np.exp(-T / 0.2)])
    os_ = MT.overshoot_pct(err)
    assert os_[0] == pytest.approx(expect, rel=1e-4)
    assert os_[1] == 0.0
    q_des, q, qdot, tau = as_series(err)
    stm = stream(q_des, q, qdot, tau, 0.05)
    assert stm["overshoot_pct"][0, 0] == pytest.approx(expect, rel=1e-4)


# -------------------------------------------------------------- signed peak
def test_signed_peak_negative_largest_magnitude():
    t = np.linspace(0, 2 * np.pi, 20001)
    x = np.sin(t) - 0.3                       # max +0.7, min −1.3
    assert MT.signed_peak(x) == pytest.approx(-1.3, abs=1e-9)
    X = np.stack([np.column_stack([x, -x]), np.column_stack([2 * x, np.cos(t)])], axis=1)   # (K, 2, 2)
    np.testing.assert_allclose(MT.signed_peak(X), [[-1.3, 1.3], [-2.6, 1.0]], atol=1e-8)
    np.testing.assert_array_equal(MT.signed_peak(np.array([[1.0, -4.0, 3.0]]), axis=1), [-4.0])
    # the torque peaks in the streaming accumulator keep the sign as well
    tau = np.column_stack([x, -x])[:, None, :]
    q_des = q = np.zeros_like(tau)
    m = stream(q_des, q, np.zeros_like(tau), tau, 0.05, h=t[1])
    np.testing.assert_allclose(m["tau_peak_Nm"][0], [-1.3, 1.3], atol=1e-8)


# ------------------------------------------------------------------- energy
def test_energy_constant_and_sign_changing_power():
    tau = np.tile([3.0, -2.0], (K + 1, 1))
    qdot = np.tile([0.5, 1.5], (K + 1, 1))
    assert MT.energy_J(T, tau, qdot) == pytest.approx(1.5 * T_END, rel=1e-12)
    # τ·q̇ = sin t on [0, 2π]: ∫|sin t| dt = 4 (trapezoid error O(h²) ~ 1e-7 here)
    t = np.linspace(0, 2 * np.pi, 20001)
    tau2 = np.column_stack([np.sin(t), np.zeros_like(t)])
    qdot2 = np.column_stack([np.ones_like(t), 7.0 * np.ones_like(t)])
    assert MT.energy_J(t, tau2, qdot2) == pytest.approx(4.0, abs=1e-6)


# ------------------------------------------------------- constraint margins
def test_constraint_margins_flip_when_tightened():
    wd = 6.0 * math.sqrt(1 - 0.3**2)
    e = 30.0 * np.exp(-1.8 * T) * (np.cos(wd * T) + 0.3 / math.sqrt(1 - 0.09) * np.sin(wd * T))
    err = np.column_stack([e, -50.0 * np.exp(-T / 0.5)])
    qdot = np.array([1.0, 2.0])                 # 57.3 and 114.6 deg/s
    tau = np.array([-100.0, 12.0])
    q_des, q, qdot_s, tau_s = as_series(err, qdot, tau)
    m = MT.series_metrics(T, q_des, q, qdot_s, tau_s, 0.05)
    os1, ts, qmax = m["overshoot_pct"][0, 0], m["Ts_s"][0], m["qdot_max_dps"][0]
    assert os1 > 30 and np.all(np.isfinite(ts))
    ok = dict(overshoot_pct=os1 + 1.0, settling_s=float(ts.max()) + 0.1, tau_Nm=[150.0, 15.0], qdot_dps=[135.0, 270.0])
    base = MT.constraint_margins(m, ok)
    assert base["feasible"].tolist() == [True]
    np.testing.assert_allclose(base["margin_tau_Nm"][0], [50.0, 3.0], rtol=1e-12)
    np.testing.assert_allclose(base["margin_qdot_dps"][0], [135.0, 270.0] - qmax, rtol=1e-12)
    np.testing.assert_allclose(base["margin_settling_s"][0], ok["settling_s"] - ts, rtol=1e-12)
    np.testing.assert_allclose(base["margin_overshoot_pct"][0], ok["overshoot_pct"] - m["overshoot_pct"][0])
    tight = [
        dict(ok, overshoot_pct=os1 - 1.0),
        dict(ok, settling_s=float(ts.max()) - H),
        dict(ok, tau_Nm=[99.0, 15.0]),                 # |−100| > 99: the sign is ignored
        dict(ok, tau_Nm=[150.0, 11.9]),
        dict(ok, qdot_dps=[57.0, 270.0]),
        dict(ok, qdot_dps=[135.0, 114.0]),
    ]
    for lim in tight:
        assert MT.constraint_margins(m, lim)["feasible"].tolist() == [False], lim
    # unsettled joints: margin −inf, infeasible whatever the limit
    m2 = dict(m, Ts_s=np.array([[np.nan, ts[1]]]))
    out = MT.constraint_margins(m2, dict(ok, settling_s=1e9))
    assert out["margin_settling_s"][0, 0] == -np.inf and out["feasible"].tolist() == [False]


def test_streaming_metrics_bit_identical_to_the_frozen_reference():
    """The buffered StreamingMetrics equals the pre-speed-up one (tests/reference_simulate.py) bit for bit,
    on rough inputs: ties in |τ|, zero errors, NaN and infinite velocities, torques that change sign."""
    from reference_simulate import StreamingMetrics as Frozen

    rng = np.random.default_rng(7)
    k_, n = 60, 5
    err = rng.normal(0.0, 0.3, (k_, 2, n))
    err[:, 0, 1] = 0.0                                   # a joint with no error at all (sign0 = 0)
    qdot = rng.normal(0.0, 2.0, (k_, 2, n))
    qdot[30:, 1, 2] = np.nan                             # NaN from sample 30 on
    qdot[40, 0, 3] = np.inf
    tau = rng.choice([-3.0, -1.5, 1.5, 3.0], (k_, 2, n))   # many |τ| ties, both signs
    new, old = MT.StreamingMetrics(n, H, 0.05), Frozen(n, H, 0.05)
    for k in range(k_):
        new.update(k, err[k], qdot[k], tau[k])
        old.update(k, list(err[k]), list(qdot[k]), list(tau[k]))
    a, b = new.finalize(), old.finalize()
    assert a.keys() == b.keys()
    for key in b:
        assert a[key].dtype == b[key].dtype and np.array_equal(a[key], b[key], equal_nan=True), key
    assert np.isnan(a["qdot_max_dps"][2, 1]) and np.isinf(a["qdot_max_dps"][3, 0])
