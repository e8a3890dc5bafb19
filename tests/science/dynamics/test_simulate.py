"""Tests for pdnstudy.dynamics.simulate: RK4 vs a scipy oracle, the Lyapunov function of
eq. (13)-(17), steady state, batching, schedules, disturbances, saturation,
divergence and the streaming metrics."""

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from pdnstudy.dynamics import metrics as MT
from pdnstudy.dynamics import model as M
from pdnstudy.dynamics import simulate as S

H = 0.0025                                   # paper's sample period (Section 4.3)
Q_DES = np.deg2rad([-40.0, 120.0])              # regulation set-point
PD_KP = np.array([157.0, 6.3])
PD_KV = np.array([0.3, 0.45]) * PD_KP
TANH_KP = np.array([100.0, 6.3])
TANH_KV = 0.65 * TANH_KP
RAD2DEG = 180.0 / math.pi


# --------------------------------------------------------------- scipy oracle
def table1_rhs(tau1, tau2):
    """Eq. (1) with Table 1 typed in from the paper (independent of pdnstudy)."""
    def f(t, y):
        q1, q2, w1, w2 = y
        c2, s2 = math.cos(q2), math.sin(q2)
        m11, m12, m22 = 2.351 + 0.167 * c2, 0.102 + 0.083 * c2, 0.102
        cq1 = -0.167 * s2 * w2 * w1 - 0.083 * s2 * w2 * w2
        cq2 = 0.084 * s2 * w1 * w1
        s12 = math.sin(q1 + q2)
        g1 = 9.81 * (3.92 * math.sin(q1) + 0.186 * s12)
        g2 = 9.81 * 0.186 * s12
        r1 = tau1 - cq1 - g1 - 2.288 * w1
        r2 = tau2 - cq2 - g2 - 0.175 * w2
        det = m11 * m22 - m12 * m12
        return [w1, w2, (m22 * r1 - m12 * r2) / det, (m11 * r2 - m12 * r1) / det]
    return f


def table1_g(q1, q2):
    s12 = math.sin(q1 + q2)
    return 9.81 * (3.92 * math.sin(q1) + 0.186 * s12), 9.81 * 0.186 * s12


def oracle_run(law, kp, kv, q_des, t_end, h):
    """Sampled-data loop: torque from the oracle's own state at t_k, held over
    [t_k, t_{k+1}), plant integrated by DOP853 at tight tolerances."""
    y = np.zeros(4)
    out = [y]
    for k in range(int(round(t_end / h))):
        e1, e2 = q_des[0] - y[0], q_des[1] - y[1]
        g1, g2 = table1_g(y[0], y[1])
        if law == "tanh":
            e1, e2, v1, v2 = math.tanh(e1), math.tanh(e2), math.tanh(y[2]), math.tanh(y[3])
        elif law == "tanh_p":
            e1, e2, v1, v2 = math.tanh(e1), math.tanh(e2), y[2], y[3]
        else:
            v1, v2 = y[2], y[3]
        tau1 = kp[0] * e1 - kv[0] * v1 + g1
        tau2 = kp[1] * e2 - kv[1] * v2 + g2
        sol = solve_ivp(table1_rhs(tau1, tau2), (k * h, (k + 1) * h), y, method="DOP853", rtol=1e-10, atol=1e-12)
        assert sol.success
        y = sol.y[:, -1]
        out.append(y)
    return np.array(out)


@pytest.mark.parametrize("law, kp, kv", [("pd", PD_KP, PD_KV), ("tanh", TANH_KP, TANH_KV),
                                         ("tanh_p", TANH_KP, TANH_KV)])
def test_rk4_matches_dop853_oracle(law, kp, kv, table1):
    c = table1
    res = S.simulate(c, c, law, S.constant_schedule(Q_DES, kp, kv), t_end_s=5.0, sample_period_s=H, record=True)
    ref = oracle_run(law, kp, kv, Q_DES, 5.0, H)
    assert res.q_rad.shape == (2001, 1, 2)
    np.testing.assert_allclose(res.t_s, np.arange(2001) * H, rtol=0, atol=1e-12)
    assert np.max(np.abs(res.q_rad[:, 0] - ref[:, :2])) < 1e-6
    assert np.max(np.abs(res.qdot_rad_s[:, 0] - ref[:, 2:])) < 1e-5
    # the trajectory actually moves (guards against a trivially passing comparison)
    assert np.max(np.abs(ref[:, :2] - ref[0, :2])) > 1.0


# ------------------------------------------------------ Lyapunov, eq. (13)-(17)
def lyapunov_terms(c, res, kp, kv, q_des):
    """V of eq. (13) at the samples and the pieces of dV/dt on each interval."""
    q, w, tau = res.q_rad[:, 0], res.qdot_rad_s[:, 0], res.tau_Nm[:, 0]
    e = q_des - q
    Mq = M.mass_matrix(c, q)
    V = 0.5 * np.einsum("ki,kij,kj->k", w, Mq, w) + 0.5 * np.sum(kp * e * e, -1)
    s2 = np.sin(q[:, 1])
    # q̇ᵀ(Ṁ − 2C)q̇ with Table 1's layout of M and C, written out
    skew = (s2 * w[:, 0] ** 2 * w[:, 1] * (2 * c.c11 - c.m11_cos - 2 * c.c21)
            + s2 * w[:, 0] * w[:, 1] ** 2 * (2 * c.c12 - 2 * c.m12_cos))
    diss = -np.einsum("ki,i,ki->k", w, kv + np.array([c.b1, c.b2]), w)     # −q̇ᵀ(Kv + B)q̇
    # sampled-data effect at the right end of [t_k, t_{k+1}): q̇ᵀ(τ_k − τ_ideal(t_{k+1}))
    tau_ideal = kp * e - kv * w + M.gravity_torque(c, q)
    zoh = np.einsum("ki,ki->k", w[1:], tau[:-1] - tau_ideal[1:])
    return V, diss, skew, zoh


@pytest.mark.parametrize("which", ["table1", "physical"])
def test_lyapunov_nonincreasing_along_pd(which, table1, physical):
    c = table1 if which == "table1" else physical.coefficients()
    h = 0.0005
    res = S.simulate(c, c, "pd", S.constant_schedule(Q_DES, PD_KP, PD_KV), t_end_s=2.0,
                     sample_period_s=h, substeps=2, record=True)
    V, diss, skew, zoh = lyapunov_terms(c, res, PD_KP, PD_KV, Q_DES)
    dV = np.diff(V)
    # allowed increase on [t_k, t_{k+1}]: trapezoid of ½|q̇ᵀ(Ṁ − 2C)q̇| plus the ZOH term,
    # and float round-off of V (~1e-15 relative)
    allow_skew = 0.5 * h * 0.5 * (np.abs(skew[:-1]) + np.abs(skew[1:]))
    allow_zoh = 0.5 * h * np.abs(zoh)
    slack = 1e-13 * V[:-1] + 1e-15
    if which == "table1":
        assert np.max(np.abs(skew)) > 1e-4           # Table 1's rounding is visible ...
        assert np.all(dV <= allow_skew + allow_zoh + slack)
    else:
        assert np.max(np.abs(skew)) < 1e-12          # ... the Christoffel form has none
        assert np.all(dV <= allow_zoh + slack)
    # Here the dissipation dominates both allowances: V decreases at every sample.
    assert np.all(dV < 0)
    assert V[-1] < 1e-3 * V[0]


def test_lyapunov_derivative_matches_eq17(table1):
    """(V_{k+1} − V_k)/h equals the trapezoid of dV/dt = −q̇ᵀ(Kv+B)q̇ + ½q̇ᵀ(Ṁ−2C)q̇
    + q̇ᵀ(τ_k − τ(t)) (eq. 17 plus the Table 1 and ZOH corrections). The only error left
    is the trapezoid rule's, O(h²): halving h must cut it by ~4, and at h = 0.5 ms it is
    a few 1e-6 of max|dV/dt|. Dropping the ZOH term would leave an O(h) error instead."""
    c = table1
    errs, zoh_only = [], []
    for h in (0.001, 0.0005):
        res = S.simulate(c, c, "pd", S.constant_schedule(Q_DES, PD_KP, PD_KV), t_end_s=1.0,
                         sample_period_s=h, record=True)
        V, diss, skew, zoh = lyapunov_terms(c, res, PD_KP, PD_KV, Q_DES)
        cont = diss + 0.5 * skew
        pred = 0.5 * (cont[:-1] + cont[1:] + zoh)
        fd = np.diff(V) / h
        errs.append(np.max(np.abs(fd - pred)))
        zoh_only.append(np.max(np.abs(fd - 0.5 * (cont[:-1] + cont[1:]))))
        scale = np.max(np.abs(pred))
    assert scale > 100.0
    assert 3.5 < errs[0] / errs[1] < 4.5               # second order
    assert errs[1] < 1e-5 * scale
    assert 1.8 < zoh_only[0] / zoh_only[1] < 2.2       # the ZOH effect is first order ...
    assert zoh_only[1] > 100 * errs[1]                 # ... and much larger


@pytest.mark.parametrize("which", ["table1", "physical"])
def test_kinetic_energy_balance_free_motion(which, table1, physical):
    """No gravity, friction or control: dT/dt = ½q̇ᵀ(Ṁ − 2C)q̇ exactly. With the
    Christoffel-consistent coefficients T is conserved; with Table 1's it drifts by
    exactly the integral of −0.0005 sin q2 q̇1² q̇2 (docs/interpretations.md §6)."""
    base = table1 if which == "table1" else physical.coefficients()
    c = replace(base, gravity_mps2=0.0, b1=0.0, b2=0.0)
    h = 0.001
    res = S.simulate(c, c, "pd", S.constant_schedule([0, 0], [0, 0], [0, 0]), t_end_s=2.0,
                     sample_period_s=h, substeps=2, record=True, q0_rad=(0.3, 1.0), qdot0_rad_s=(2.0, -3.0))
    q, w = res.q_rad[:, 0], res.qdot_rad_s[:, 0]
    T = 0.5 * np.einsum("ki,kij,kj->k", w, M.mass_matrix(c, q), w)
    s2 = np.sin(q[:, 1])
    half_skew = 0.5 * -0.001 * s2 * w[:, 0] ** 2 * w[:, 1]     # from 0.167 − 2 × 0.084
    drift = np.concatenate([[0.0], np.cumsum(0.5 * h * (half_skew[1:] + half_skew[:-1]))])
    if which == "table1":
        assert np.max(np.abs(T - T[0])) > 1e-3
        np.testing.assert_allclose(T - T[0], drift, rtol=0, atol=1e-7)
    else:
        np.testing.assert_allclose(T, T[0], rtol=1e-12)


# ----------------------------------------------------------- steady state
def test_final_torque_equals_gravity_at_setpoint(table1):
    c = table1
    res = S.simulate(c, c, "pd", S.constant_schedule(Q_DES, PD_KP, PD_KV), t_end_s=5.0, sample_period_s=H)
    g1, g2 = table1_g(*Q_DES)
    assert round(g1, 1) == -22.9 and round(g2, 2) == 1.80
    # slowest closed-loop pole ~ −2.3 1/s (joint 2: 0.102 s² + 3.01 s + 6.3): after 5 s the
    # error is ~2e-5 rad, the torque off g(q_d) by ~1e-4 N m
    np.testing.assert_allclose(res.metrics["tau_final_Nm"][0], [g1, g2], rtol=0, atol=1e-3)
    assert np.all(res.metrics["e_final_deg"] < 0.01)


# ---------------------------------------------------------------- batching
def test_batch_equals_individual_runs(table1):
    rng = np.random.default_rng(2)
    n = 6
    kp = np.column_stack([rng.uniform(80, 200, n), rng.uniform(3, 10, n)])
    kv = kp * rng.uniform(0.2, 0.7, (n, 2))
    q_des = np.deg2rad(np.column_stack([rng.uniform(-60, 20, n), rng.uniform(40, 140, n)]))
    plant = M.perturbed(table1, rng.uniform(0.85, 1.15, (n, 12)))
    nominal = table1
    laws = ["pd", "tanh", "pd", "pd", "tanh", "tanh"]
    kw = dict(t_end_s=1.0, sample_period_s=H, record=True)
    batch = S.simulate(plant, nominal, laws, S.constant_schedule(q_des, kp, kv), **kw)
    stacked = plant.stacked()
    for i in range(n):
        one = S.simulate(M.Coefficients.from_stacked(stacked[i], nominal.gravity_mps2), nominal, laws[i],
                         S.constant_schedule(q_des[i], kp[i], kv[i]), **kw)
        for name in ("q_rad", "qdot_rad_s", "tau_Nm"):
            np.testing.assert_allclose(getattr(batch, name)[:, i], getattr(one, name)[:, 0], rtol=0, atol=1e-12)
        for key, val in batch.metrics.items():
            np.testing.assert_allclose(val[i], one.metrics[key][0], rtol=1e-12, atol=1e-12, err_msg=key)


def test_an_initial_state_per_trajectory_is_each_runs_own(table1):
    """``q0_rad`` / ``qdot0_rad_s`` with one value per trajectory: each trajectory is the run started alone
    from its state (a scalar per joint starts them all there)."""
    q0 = np.deg2rad(np.array([[0.0, 0.0], [-30.0, 100.0], [10.0, 45.0]]))
    w0 = np.array([[0.0, 0.0], [0.0, 0.0], [0.2, -0.1]])
    kp, kv = np.broadcast_to(PD_KP, (3, 2)), np.broadcast_to(PD_KV, (3, 2))
    sched = S.constant_schedule(np.broadcast_to(Q_DES, (3, 2)), kp, kv)
    kw = dict(t_end_s=0.5, sample_period_s=H, record=True)
    batch = S.simulate(table1, table1, "pd", sched, q0_rad=tuple(q0.T), qdot0_rad_s=tuple(w0.T), **kw)
    for i in range(3):
        one = S.simulate(table1, table1, "pd", S.constant_schedule(Q_DES, PD_KP, PD_KV), q0_rad=tuple(q0[i]),
                         qdot0_rad_s=tuple(w0[i]), **kw)
        np.testing.assert_array_equal(batch.q_rad[:, i], one.q_rad[:, 0])
        np.testing.assert_array_equal(batch.tau_Nm[:, i], one.tau_Nm[:, 0])
    np.testing.assert_array_equal(batch.q_rad[0], q0)
    assert not np.allclose(batch.tau_Nm[0, 0], batch.tau_Nm[0, 1])


# --------------------------------------------------------------- schedules
def test_a_batch_of_mixed_laws_equals_each_law_alone(table1):
    """Tanh, Tanh-P (velocity term linear) and PD in one batch: each trajectory is its law's own run,
    and Tanh-P differs from Tanh (the velocity input is not saturated)."""
    c = table1
    kp, kv = np.stack([TANH_KP, TANH_KP, PD_KP]), np.stack([TANH_KV, TANH_KV, PD_KV])
    sched = S.Schedule(np.array([0]), np.broadcast_to(Q_DES, (1, 3, 2)), kp[None], kv[None])
    laws = ["tanh", "tanh_p", "pd"]
    both = S.simulate(c, c, laws, sched, t_end_s=1.0, sample_period_s=H, record=True)
    for i, law in enumerate(laws):
        alone = S.simulate(c, c, law, S.constant_schedule(Q_DES, kp[i], kv[i]), t_end_s=1.0, sample_period_s=H,
                           record=True)
        np.testing.assert_array_equal(both.q_rad[:, i], alone.q_rad[:, 0])
        np.testing.assert_array_equal(both.tau_Nm[:, i], alone.tau_Nm[:, 0])
    assert np.max(np.abs(both.q_rad[:, 0] - both.q_rad[:, 1])) > 1e-3


def test_two_segment_schedule_switches_at_given_sample(table1):
    c = table1
    k_sw = 300
    q_des = np.deg2rad(np.array([[[-40.0, 120.0]], [[10.0, 60.0]]]))
    kp = np.array([[[157.0, 6.3]], [[90.0, 9.0]]])
    kv = np.array([[[47.1, 2.835]], [[30.0, 3.0]]])
    sched = S.Schedule(np.array([0, k_sw]), q_des, kp, kv)
    res = S.simulate(c, c, "pd", sched, t_end_s=1.5, sample_period_s=H, record=True)
    K = res.t_s.size
    seg = (np.arange(K) >= k_sw).astype(int)
    np.testing.assert_array_equal(res.q_des_rad[:, 0], q_des[seg, 0])
    # the torque at every sample is eq. (5) with that segment's gains and the recorded state
    q, w = res.q_rad[:, 0], res.qdot_rad_s[:, 0]
    g = np.array([table1_g(*qq) for qq in q])
    tau = kp[seg, 0] * (q_des[seg, 0] - q) - kv[seg, 0] * w + g
    np.testing.assert_allclose(res.tau_Nm[:, 0], tau, rtol=1e-12, atol=1e-10)
    # the state is continuous across the switch, the torque jumps
    assert abs(res.tau_Nm[k_sw, 0, 0] - res.tau_Nm[k_sw - 1, 0, 0]) > 10


def test_schedule_validation():
    z = np.zeros((2, 1, 2))
    with pytest.raises(ValueError):
        S.Schedule(np.array([5, 10]), z, z, z)
    with pytest.raises(ValueError):
        S.Schedule(np.array([0, 0]), z, z, z)
    with pytest.raises(ValueError):
        S.Schedule(np.array([0]), z, z, z)


def test_disturbance_pulse_samples_and_effect(table1):
    t_end = 3.5
    n = int(round(t_end / H))
    d = S.disturbance_samples([S.Pulse(joint=1, torque_Nm=6.0, start_s=3.0, duration_s=0.15)], n, H)
    assert d.shape == (n, 2)
    on = np.flatnonzero(d[:, 1])
    t_on = on * H
    assert on.size == 60
    assert np.all((t_on >= 3.0 - 1e-12) & (t_on < 3.15 - 1e-12))
    np.testing.assert_array_equal(on, np.arange(1200, 1260))
    assert np.all(d[on, 1] == 6.0)
    assert np.all(d[:, 0] == 0.0)

    c = table1
    sched = S.constant_schedule(Q_DES, PD_KP, PD_KV)
    free = S.simulate(c, c, "pd", sched, t_end_s=t_end, sample_period_s=H, record=True)
    hit = S.simulate(c, c, "pd", sched, t_end_s=t_end, sample_period_s=H, record=True, disturbance_Nm=d)
    np.testing.assert_array_equal(hit.q_rad[:1201], free.q_rad[:1201])
    np.testing.assert_array_equal(hit.qdot_rad_s[:1201], free.qdot_rad_s[:1201])
    # one sample after the onset: Δq̇ ≈ h M(q)⁻¹ [0, 6] (the plant feels the pulse on joint 2)
    dw = hit.qdot_rad_s[1201, 0] - free.qdot_rad_s[1201, 0]
    expect = H * np.linalg.solve(M.mass_matrix(c, free.q_rad[1200, 0]), [0.0, 6.0])
    np.testing.assert_allclose(dw, expect, rtol=0.05)
    # the recorded (controller) torque does not include the disturbance
    np.testing.assert_array_equal(hit.tau_Nm[:1201], free.tau_Nm[:1201])
    # q2 error dips negative under a positive pulse on joint 2 (Fig. 7)
    e2 = (Q_DES[1] - hit.q_rad[:, 0, 1]) * RAD2DEG
    assert e2[1200:1400].min() < -1.0


# --------------------------------------------------------------- saturation
@pytest.mark.parametrize("tau_max", [(30.0, 3.0), (150.0, 3.0), (30.0, 15.0)])
def test_torque_saturation(tau_max, table1):
    """(150, 3): only joint 2 clips; (30, 15): only joint 1 clips (PD peaks ~ −107, 12.7 N m)."""
    c = table1
    tau_max = np.array(tau_max)
    sched = S.constant_schedule(Q_DES, PD_KP, PD_KV)
    kw = dict(t_end_s=2.0, sample_period_s=H, record=True, tau_max_Nm=tau_max)
    sat = S.simulate(c, c, "pd", sched, saturate=True, **kw)
    assert np.all(np.abs(sat.tau_Nm[:, 0]) <= tau_max)
    assert sat.saturated_samples[0] > 0
    # the count is the number of samples at which eq. (5) exceeded a limit on either joint
    q, w = sat.q_rad[:, 0], sat.qdot_rad_s[:, 0]
    raw = PD_KP * (Q_DES - q) - PD_KV * w + np.array([table1_g(*qq) for qq in q])
    assert sat.saturated_samples[0] == np.sum(np.any(np.abs(raw) > tau_max, axis=1))
    clips = np.abs(raw) > tau_max
    assert clips[:, 0].any() == (tau_max[0] < 100) and clips[:, 1].any() == (tau_max[1] < 12)
    np.testing.assert_allclose(sat.tau_Nm[:, 0], np.clip(raw, -tau_max, tau_max), rtol=1e-12, atol=1e-10)
    free = S.simulate(c, c, "pd", sched, saturate=False, **kw)
    assert free.saturated_samples[0] == 0
    assert np.any(np.abs(free.tau_Nm[:, 0]) > tau_max)


# --------------------------------------------------------------- divergence
@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_divergence_raises_with_trajectory_and_time(table1):
    c = table1
    kp = np.array([[157.0, 6.3], [157.0, 6.3], [-1e6, -1e4]])
    kv = np.array([[47.1, 2.8], [47.1, 2.8], [-1e4, -1e3]])
    with np.errstate(all="ignore"), pytest.raises(S.SimulationDiverged) as exc:
        S.simulate(c, c, "pd", S.constant_schedule(Q_DES, kp, kv), t_end_s=3.0, sample_period_s=H)
    msg = str(exc.value)
    assert "trajectory 2" in msg
    assert "t = " in msg and " s" in msg
    t = float(msg.split("t = ")[1].split()[0])
    assert 0 < t < 3.0 and abs(t / H - round(t / H)) < 1e-6


# --------------------------------------------------------- streaming metrics
def small_perturbed_batch(table1, record, band_groups=None, n=6, t_end=2.0):
    rng = np.random.default_rng(4)
    plant = M.perturbed(table1, rng.uniform(0.85, 1.15, (n, 12)))
    laws = ["pd", "pd", "tanh", "tanh", "pd", "tanh"][:n]
    kp = np.where(np.array([x == "pd" for x in laws])[:, None], PD_KP, TANH_KP)
    kv = np.where(np.array([x == "pd" for x in laws])[:, None], PD_KV, TANH_KV)
    return S.simulate(plant, table1, laws, S.constant_schedule(Q_DES, kp, kv), t_end_s=t_end,
                      sample_period_s=H, record=record, band_groups=band_groups)


def test_streaming_metrics_equal_series_metrics(table1):
    res = small_perturbed_batch(table1, record=True)
    ref = MT.series_metrics(res.t_s, res.q_des_rad, res.q_rad, res.qdot_rad_s, res.tau_Nm, band=0.05)
    assert set(ref) == set(res.metrics)
    for key in ref:
        got = np.asarray(res.metrics[key])
        assert got.shape == np.shape(ref[key]), key
        if got.dtype == bool:
            np.testing.assert_array_equal(got, ref[key], err_msg=key)
        else:
            np.testing.assert_allclose(got, ref[key], rtol=1e-10, atol=1e-12, err_msg=key)
    # both paths are exercised: Tanh joint 1 is still outside the 5 % band at 2 s (NaN Ts)
    settled = res.metrics["settled"]
    assert settled.any() and not settled.all()
    np.testing.assert_array_equal(np.isnan(res.metrics["Ts_s"]), ~settled)
    np.testing.assert_allclose(res.metrics["e_initial_deg"], np.tile([-40.0, 120.0], (6, 1)), rtol=1e-14)
    # and independently of series_metrics: L2 is the RMS of ‖q̃‖ in degrees (eq. 19)
    err = (res.q_des_rad - res.q_rad) * RAD2DEG
    f = np.sum(err**2, -1)
    ise = H * (f.sum(0) - 0.5 * (f[0] + f[-1]))
    np.testing.assert_allclose(res.metrics["L2_deg"], np.sqrt(ise / 2.0), rtol=1e-10)


def test_band_groups_mean_sd(table1):
    res = small_perturbed_batch(table1, record=True, band_groups=2)
    err = (res.q_des_rad - res.q_rad) * RAD2DEG            # (K+1, 6, 2)
    groups = err.reshape(err.shape[0], 2, 3, 2)         # contiguous blocks of N / G trajectories
    assert res.err_mean_deg.shape == (err.shape[0], 2, 2)
    np.testing.assert_allclose(res.err_mean_deg, groups.mean(axis=2), rtol=1e-12, atol=1e-10)
    np.testing.assert_allclose(res.err_sd_deg, groups.std(axis=2, ddof=1), rtol=1e-9, atol=1e-10)
    assert np.max(res.err_sd_deg) > 0.1


def test_lyapunov_table_passes_on_nominal_pd_and_fails_when_tolerance_is_negative(table1):
    from pdnstudy.dynamics.stability import lyapunov_table

    c = table1
    kp, kv = np.array([157.0, 6.3]), np.array([47.1, 2.835])
    laws = ["pd", "tanh", "pd"]
    sched = S.constant_schedule(np.deg2rad([-40.0, 120.0]), np.tile(kp, (3, 1)), np.tile(kv, (3, 1)))
    res = S.simulate(c, c, laws, sched, t_end_s=1.0, sample_period_s=0.0025, record=True)
    gains = {"PD": (kp, kv), "Tanh": (kp, kv), "PDN": (kp, kv)}
    ok = lyapunov_table(c, res, gains, ("PD", "Tanh", "PDN"), 1e-6, min_step_deg=1.0)
    assert list(ok["controller"]) == ["PD", "PDN"] and ok["passes"].all()
    assert (ok["dVdt_max"] <= 0).all()
    assert not lyapunov_table(c, res, gains, ("PD", "Tanh", "PDN"), -1.0, min_step_deg=1.0)["passes"].any()


# --------------------------------------------------------------- the on-disk format
def _labelled_batch(table1):
    res = small_perturbed_batch(table1, record=True, band_groups=2, t_end=0.25)
    res.controllers = ("a", "b", "c", "d", "e", "f")
    res.saturated_samples = np.arange(6)  # distinct per trajectory, so a reordering shows
    return res


def test_simresult_save_load_round_trip(tmp_path, table1):
    res = _labelled_batch(table1)
    path = tmp_path / "sub" / "series.npz"
    res.save(path)
    back = S.SimResult.load(path)
    assert back.controllers == res.controllers
    for f in ("t_s", *S.SERIES_FIELDS, *S.BAND_FIELDS, "saturated_samples"):
        np.testing.assert_array_equal(getattr(back, f), getattr(res, f), err_msg=f)
    assert set(back.metrics) == set(res.metrics)
    for k, v in res.metrics.items():
        np.testing.assert_array_equal(back.metrics[k], v, err_msg=k)
    assert not list(tmp_path.rglob("*.tmp"))  # written atomically


def test_simresult_without_series_round_trips_and_has_no_error(tmp_path, table1):
    res = small_perturbed_batch(table1, record=False, t_end=0.1)
    res.save(tmp_path / "m.npz")
    back = S.SimResult.load(tmp_path / "m.npz")
    assert back.q_rad is None and back.controllers is None
    np.testing.assert_array_equal(back.metrics["L2_deg"], res.metrics["L2_deg"])
    with pytest.raises(ValueError, match="no series"):
        _ = back.err_deg


def test_simresult_err_deg_is_desired_minus_actual_in_degrees(table1):
    res = _labelled_batch(table1)
    np.testing.assert_allclose(res.err_deg[0], np.tile(np.rad2deg(Q_DES), (6, 1)), rtol=0, atol=1e-12)  # from rest at 0
    np.testing.assert_allclose(res.err_deg, np.rad2deg(res.q_des_rad - res.q_rad), rtol=1e-15, atol=0)


def test_simresult_select_reorders_every_trajectory_field(table1):
    res = _labelled_batch(table1)
    sub = res.select(["c", "a"])
    assert sub.controllers == ("c", "a")
    np.testing.assert_array_equal(sub.q_rad, res.q_rad[:, [2, 0]])
    np.testing.assert_array_equal(sub.tau_Nm[:, 1], res.tau_Nm[:, 0])
    np.testing.assert_array_equal(sub.saturated_samples, [2, 0])
    np.testing.assert_array_equal(sub.metrics["L2_deg"], res.metrics["L2_deg"][[2, 0]])
    np.testing.assert_array_equal(sub.t_s, res.t_s)
    with pytest.raises(ValueError, match="'z'"):
        res.select(["z"])


def test_simresult_load_names_a_truncated_file(tmp_path, table1):
    path = tmp_path / "timeseries.npz"
    _labelled_batch(table1).save(path)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(ValueError, match=r"timeseries\.npz: not a readable SimResult"):
        S.SimResult.load(path)


@pytest.mark.parametrize("drop, reshape, message", [
    ("q_rad", None, "partial series"),
    ("saturated_samples", None, "no saturated_samples"),
    (None, ("tau_Nm", lambda a: a[:-1]), r"tau_Nm has shape \(100, 6, 2\), expected \(101, 6, 2\)"),
    (None, ("metrics.L2_deg", lambda a: a[:3]), r"metrics\.L2_deg has shape \(3,\)"),
    (None, ("controllers", lambda a: a[:2]), "controllers has shape"),
])
def test_simresult_load_rejects_missing_or_misshaped_arrays(tmp_path, table1, drop, reshape, message):
    path = tmp_path / "whole.npz"
    _labelled_batch(table1).save(path)
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    if drop:
        del arrays[drop]
    if reshape:
        arrays[reshape[0]] = reshape[1](arrays[reshape[0]])
    bad = tmp_path / "broken.npz"
    np.savez(bad, **arrays)
    with pytest.raises(ValueError, match=r"broken\.npz: not a whole SimResult: " + message):
        S.SimResult.load(bad)


def test_nominal_gravity_compensation_is_the_models_gravity(table1):
    """Zero gains, the arm held still by the nominal g(q) alone: the first torque is model.gravity_torque."""
    c = table1
    q0 = np.deg2rad([-30.0, 70.0])
    res = S.simulate(c, c, "pd", S.constant_schedule(q0, [0.0, 0.0], [0.0, 0.0]), t_end_s=0.05,
                     sample_period_s=H, q0_rad=q0, record=True)
    np.testing.assert_array_equal(res.tau_Nm[0, 0], M.gravity_torque(c, q0))
    np.testing.assert_allclose(res.q_rad[-1, 0], q0, rtol=0, atol=1e-12)  # exact compensation: no motion


# ------------------------------------------- bit identity with the frozen reference
# tests/reference_simulate.py is the simulator as it was before the speed-up (frozen, never
# edited): the optimized loop must return the very same bits, array for array.
def _bit_identity_cases(table1):
    rng = np.random.default_rng(20261214)
    tau_max = [100.0, 10.0]    # below the first PD torques at (-40, 120) deg: clips
    kp_any = lambda n: np.exp(rng.uniform(np.log([20.0, 1.0]), np.log([400.0, 30.0]), (n, 2)))  # noqa: E731
    q_any = lambda n: np.deg2rad(rng.uniform([-70.0, 50.0], [10.0, 150.0], (n, 2)))  # noqa: E731
    plants = M.perturbed(table1, rng.uniform(0.85, 1.15, (9, 12)))
    blocks = ["pd"] * 3 + ["tanh"] * 3 + ["pd"] * 3
    mc_kp = np.repeat(np.stack([PD_KP, TANH_KP, [180.0, 7.1]]), 3, 0)
    mc_kv = np.repeat(np.stack([PD_KV, TANH_KV, [54.0, 3.2]]), 3, 0)
    kp8 = kp_any(8)
    seg_kp = np.stack([np.tile(PD_KP, (20, 1)), np.tile(TANH_KP, (20, 1)), kp_any(20)], 1)
    kp4 = kp_any(4)
    three = S.Schedule(np.array([0]), np.repeat(Q_DES[None, None], 3, 1), np.stack([PD_KP, TANH_KP, PD_KP])[None],
                       np.stack([PD_KV, TANH_KV, PD_KV])[None])
    return {
        "calibration":    # nominal plant, pd, per-trajectory set-points and gains
            dict(plant=table1, nominal=table1, law="pd", t_end_s=1.0,
                 schedule=S.Schedule(np.array([0]), q_any(8)[None], kp8[None], (kp8 * [0.3, 0.45])[None])),
        "montecarlo":     # per-trajectory plants, pd/tanh/pd blocks, band_groups
            dict(plant=plants, nominal=table1, law=blocks, t_end_s=1.0, band_groups=3,
                 schedule=S.Schedule(np.array([0]), Q_DES[None, None], mc_kp[None], mc_kv[None])),
        "plant_gravity":  # the plant's own g(q) as the model, interleaved laws, 4 substeps, groups of 1
            dict(plant=plants, nominal=plants, law=["pd", "tanh", "tanh"] * 3, t_end_s=0.5, substeps=4,
                 record=True, band_groups=9,
                 schedule=S.Schedule(np.array([0]), Q_DES[None, None], mc_kp[None], mc_kv[None])),
        "tracking":       # 20 segments, per-segment gains, a moving start, record
            dict(plant=table1, nominal=table1, law=["pd", "tanh", "pd"], t_end_s=1.0, record=True,
                 q0_rad=(-0.3, 1.2), qdot0_rad_s=(0.4, -0.7),
                 schedule=S.Schedule(np.arange(20) * 20, np.repeat(q_any(20)[:, None], 3, 1), seg_kp,
                                     seg_kp * [[0.3, 0.45], [0.65, 0.65], [0.3, 0.45]])),
        "saturation":     # tanh, tight limits, record
            dict(plant=table1, nominal=table1, law="tanh", t_end_s=0.5, record=True, saturate=True,
                 tau_max_Nm=[60.0, 4.0], schedule=S.constant_schedule(q_any(4), kp4 * 3, kp4)),
        "saturation_mc":  # per-trajectory plants, mixed laws, 4 substeps
            dict(plant=plants, nominal=table1, law=blocks, t_end_s=0.5, saturate=True, tau_max_Nm=tau_max,
                 substeps=4, schedule=S.Schedule(np.array([0]), Q_DES[None, None], mc_kp[None], mc_kv[None])),
        "disturbance":    # a torque pulse on joint 2, record
            dict(plant=table1, nominal=table1, law=["pd", "tanh", "pd"], t_end_s=1.0, record=True, schedule=three,
                 disturbance_Nm=S.disturbance_samples([S.Pulse(1, 6.0, 0.3, 0.15)], 400, H)),
        "broadcast":      # one set-point and gain pair broadcast to n_traj trajectories
            dict(plant=table1, nominal=table1, law="pd", t_end_s=0.5, n_traj=4, band_groups=2,
                 schedule=S.constant_schedule(Q_DES, PD_KP, PD_KV)),
    }


def assert_bit_identical(new: S.SimResult, old: S.SimResult):
    assert new.metrics.keys() == old.metrics.keys()
    pairs = [(f"metrics.{k}", new.metrics[k], old.metrics[k]) for k in old.metrics]
    pairs += [(f, getattr(new, f), getattr(old, f)) for f in ("saturated_samples", "t_s", *S.SERIES_FIELDS,
                                                               *S.BAND_FIELDS)]
    for name, a, b in pairs:
        assert (a is None) == (b is None), name
        if b is not None:
            assert a.dtype == b.dtype and a.shape == b.shape, name
            assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), f"{name} differs from the frozen reference"


BIT_IDENTITY_CASES = ("calibration", "montecarlo", "plant_gravity", "tracking", "saturation", "saturation_mc",
                      "disturbance", "broadcast")


@pytest.mark.parametrize("case", BIT_IDENTITY_CASES)
def test_simulate_is_bit_identical_to_the_frozen_reference(case, table1):
    from reference_simulate import reference_simulate

    kw = dict(_bit_identity_cases(table1)[case], sample_period_s=H)
    old = reference_simulate(**kw)
    assert_bit_identical(S.simulate(**kw), old)
    # the case exercises what it says (a comparison of idle or trivial runs would prove little)
    assert np.max(np.abs(old.metrics["e_initial_deg"] - old.metrics["e_final_deg"])) > 1.0
    if kw.get("saturate"):
        assert old.saturated_samples.any()
    if case == "montecarlo":   # unsettled joints: NaN settling times are compared too
        assert np.isnan(old.metrics["Ts_s"]).any() and not np.isnan(old.metrics["Ts_s"]).all()


def test_bit_identity_check_sees_a_one_ulp_change(table1):
    """The comparison above is exact: one ulp in one gain changes the result it compares."""
    from reference_simulate import reference_simulate

    kw = dict(plant=table1, nominal=table1, law="pd", t_end_s=0.25, sample_period_s=H)
    old = reference_simulate(schedule=S.constant_schedule(Q_DES, PD_KP, PD_KV), **kw)
    new = S.simulate(schedule=S.constant_schedule(Q_DES, np.nextafter(PD_KP, np.inf), PD_KV), **kw)
    with pytest.raises(AssertionError, match="differs from the frozen reference"):
        assert_bit_identical(new, old)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_divergence_message_is_the_frozen_references(table1):
    from reference_simulate import reference_simulate

    kp = np.array([[157.0, 6.3], [-1e6, -1e4], [157.0, 6.3]])
    kv = np.array([[47.1, 2.8], [-1e4, -1e3], [47.1, 2.8]])
    kw = dict(plant=table1, nominal=table1, law="pd", schedule=S.constant_schedule(Q_DES, kp, kv), t_end_s=1.0,
              sample_period_s=H)
    with np.errstate(all="ignore"):
        with pytest.raises(S.SimulationDiverged) as old:
            reference_simulate(**kw)
        with pytest.raises(S.SimulationDiverged) as new:
            S.simulate(**kw)
    assert str(new.value) == str(old.value) and "trajectory 1" in str(new.value)


@pytest.mark.parametrize("n, groups", [(12, 3), (12, 12), (7, 1), (600, 3)])
def test_group_bands_are_numpys_mean_and_std_bit_for_bit(n, groups):
    err = np.random.default_rng(n + groups).normal(0.0, 0.5, (3, 2, n))
    bands = S._GroupBands(2, groups, n)
    for k in range(3):
        bands.update(k, err[k])
        e = (err[k] * RAD2DEG).reshape(2, groups, -1)
        ddof = 1 if e.shape[2] > 1 else 0
        assert np.array_equal(bands.mean_deg[k], e.mean(axis=2).T)
        assert np.array_equal(bands.sd_deg[k], e.std(axis=2, ddof=ddof).T)
