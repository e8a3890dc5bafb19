"""FROZEN REFERENCE: the simulator loop as it was before the speed-up (commit bf4905d).

Not used by the library. ``tests/science/dynamics/test_simulate.py`` (bit-identity tests) and
``benchmarks/bench_simulator.py`` (old vs new timing) run it as the oracle that
``pdnstudy.dynamics.simulate.simulate`` must reproduce bit for bit. Everything its loop
computes with is copied here (the plant's right-hand side, the gravity
compensation, the torque laws and the streaming metrics), so a later change to
``pdnstudy.dynamics.model``, ``controllers`` or ``metrics`` cannot move the oracle; only the
argument checks' data types (``Schedule``, ``SimResult``) are shared. Do not edit
or "optimize" this file.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from pdnstudy.dynamics.simulate import Schedule, SimResult, SimulationDiverged

LAWS = ("pd", "tanh")
RAD2DEG = 180.0 / math.pi


def gravity_torque(c, q: np.ndarray) -> np.ndarray:
    q = np.asarray(q, float)
    g2 = c.gravity_mps2 * c.g2 * np.sin(q[..., 0] + q[..., 1])
    return np.stack([c.gravity_mps2 * c.g1 * np.sin(q[..., 0]) + g2, g2], -1)


def pd_torque(err_rad, qdot_rad_s, kp, kv, g_nom_Nm):
    return kp * err_rad - kv * qdot_rad_s + g_nom_Nm


def tanh_torque(err_rad, qdot_rad_s, kp, kv, g_nom_Nm):
    return kp * np.tanh(err_rad) - kv * np.tanh(qdot_rad_s) + g_nom_Nm


def saturate_torque(tau_Nm, tau_max_Nm):
    clipped = np.clip(tau_Nm, -tau_max_Nm, tau_max_Nm)
    return clipped, clipped != tau_Nm


class StreamingMetrics:
    def __init__(self, n: int, sample_period_s: float, settling_band: float, min_step_deg: float = 1.0):
        self.n, self.h, self.band = n, float(sample_period_s), float(settling_band)
        self.min_step_deg = float(min_step_deg)
        self.k_last = -1

    def update(self, k, err_rad, qdot_rad_s, tau_Nm):
        e = np.asarray(err_rad) * RAD2DEG          # (2, N)
        wd = np.abs(np.asarray(qdot_rad_s)) * RAD2DEG
        tau = np.asarray(tau_Nm)
        f = e[0] * e[0] + e[1] * e[1]
        p = np.abs(tau[0] * qdot_rad_s[0] + tau[1] * qdot_rad_s[1])
        if k == 0:
            self.e0 = e.copy()
            self.thresh = self.band * np.maximum(np.abs(e), self.min_step_deg)
            self.sign0 = np.sign(e)
            self.f0, self.sum_f = f, f.copy()
            self.p0, self.sum_p = p, p.copy()
            self.tau_peak = tau.copy()
            self.wmax = wd
            self.last_out = np.where(np.abs(e) > self.thresh, 0, -1)
            self.past = -e * self.sign0
        else:
            self.sum_f += f
            self.sum_p += p
            self.tau_peak = np.where(np.abs(tau) > np.abs(self.tau_peak), tau, self.tau_peak)
            np.maximum(self.wmax, wd, out=self.wmax)
            self.last_out = np.where(np.abs(e) > self.thresh, k, self.last_out)
            np.maximum(self.past, -e * self.sign0, out=self.past)
        self.f_last, self.p_last, self.e_last, self.tau_last = f, p, e, tau
        self.k_last = k

    def finalize(self) -> dict:
        if self.k_last < 1:
            raise ValueError("need at least two samples")
        T = self.k_last * self.h
        ise = self.h * (self.sum_f - 0.5 * (self.f0 + self.f_last))
        energy = self.h * (self.sum_p - 0.5 * (self.p0 + self.p_last))
        settled = self.last_out < self.k_last
        ts = np.where(settled, (self.last_out + 1) * self.h, np.nan)
        os_pct = np.maximum(self.past, 0.0) / np.maximum(np.abs(self.e0), self.min_step_deg) * 100.0
        return {
            "L2_deg": np.sqrt(ise / T),
            "ISE_deg2s": ise,
            "ISE_over_T_deg2": ise / T,
            "energy_J": energy,
            "tau_peak_Nm": self.tau_peak.T.copy(),
            "tau_final_Nm": self.tau_last.T.copy(),
            "qdot_max_dps": self.wmax.T.copy(),
            "Ts_s": ts.T.copy(),
            "settled": settled.T.copy(),
            "overshoot_pct": os_pct.T.copy(),
            "e_final_deg": np.abs(self.e_last).T.copy(),
            "e_initial_deg": self.e0.T.copy(),
        }


def _prepare(p) -> tuple:
    f = lambda x: np.asarray(x, float)  # noqa: E731
    return (f(p.m11_const), f(p.m11_cos), f(p.m12_const), f(p.m12_cos), f(p.m22), f(p.c11), f(p.c12),
            f(p.c21), p.gravity_mps2 * f(p.g1), p.gravity_mps2 * f(p.g2), f(p.b1), f(p.b2))


def _accel(k, q1, q2, w1, w2, tau1, tau2):
    m11c, m11k, m12c, m12k, m22, c11, c12, c21, gg1, gg2, b1, b2 = k
    s2, c2 = np.sin(q2), np.cos(q2)
    m11 = m11c + m11k * c2
    m12 = m12c + m12k * c2
    g2 = gg2 * np.sin(q1 + q2)
    r1 = tau1 + s2 * w2 * (c11 * w1 + c12 * w2) - gg1 * np.sin(q1) - g2 - b1 * w1
    r2 = tau2 - c21 * s2 * w1 * w1 - g2 - b2 * w2
    inv = 1.0 / (m11 * m22 - m12 * m12)
    return (m22 * r1 - m12 * r2) * inv, (m11 * r2 - m12 * r1) * inv


def _rk4(k, q1, q2, w1, w2, tau1, tau2, dt):
    a1, b1 = _accel(k, q1, q2, w1, w2, tau1, tau2)
    hd = 0.5 * dt
    k2q1, k2q2 = w1 + hd * a1, w2 + hd * b1
    a2, b2 = _accel(k, q1 + hd * w1, q2 + hd * w2, k2q1, k2q2, tau1, tau2)
    k3q1, k3q2 = w1 + hd * a2, w2 + hd * b2
    a3, b3 = _accel(k, q1 + hd * k2q1, q2 + hd * k2q2, k3q1, k3q2, tau1, tau2)
    k4q1, k4q2 = w1 + dt * a3, w2 + dt * b3
    a4, b4 = _accel(k, q1 + dt * k3q1, q2 + dt * k3q2, k4q1, k4q2, tau1, tau2)
    s = dt / 6.0
    return (
        q1 + s * (w1 + 2 * k2q1 + 2 * k3q1 + k4q1),
        q2 + s * (w2 + 2 * k2q2 + 2 * k3q2 + k4q2),
        w1 + s * (a1 + 2 * a2 + 2 * a3 + a4),
        w2 + s * (b1 + 2 * b2 + 2 * b3 + b4),
    )


def _check_finite(state, k, sample_period_s):
    total = sum(float(np.sum(x)) for x in state)
    if math.isfinite(total):
        return
    bad = ~np.isfinite(np.stack(state))
    if not bad.any():
        return  # the sum overflowed but every entry is finite
    traj = int(np.flatnonzero(bad.any(axis=(0, 1)) if bad.ndim == 3 else bad.any(axis=0))[0])
    raise SimulationDiverged(f"trajectory {traj} became non-finite at t = {k * sample_period_s:.4f} s")


def reference_simulate(
    plant,
    nominal,
    law: str | Sequence[str],
    schedule: Schedule,
    *,
    t_end_s: float,
    sample_period_s: float,
    n_traj: int | None = None,
    substeps: int = 1,
    q0_rad=(0.0, 0.0),
    qdot0_rad_s=(0.0, 0.0),
    disturbance_Nm: np.ndarray | None = None,
    tau_max_Nm=None,
    saturate: bool = False,
    record: bool = False,
    settling_band: float = 0.05,
    settling_min_step_deg: float = 1.0,
    band_groups: int | None = None,
) -> SimResult:
    """``pdnstudy.dynamics.simulate.simulate`` as of commit bf4905d (frozen)."""
    h = float(sample_period_s)
    n_samples = int(round(t_end_s / h))
    if n_samples < 1 or abs(n_samples * h - t_end_s) > 1e-9 * max(1.0, t_end_s):
        raise ValueError(f"t_end_s = {t_end_s} must be a positive whole number of samples of {h} s")
    if substeps < 1:
        raise ValueError("substeps must be >= 1")
    laws = [law] if isinstance(law, str) else list(law)
    if any(x not in LAWS for x in laws):
        raise ValueError(f"unknown control law in {sorted(set(laws))}; expected one of {LAWS}")
    sizes = {np.size(np.asarray(plant.m11_const)), schedule.q_des_rad.shape[1],
             schedule.kp.shape[1], schedule.kv.shape[1], len(laws), n_traj or 1}
    n = max(sizes)
    if sizes - {1, n}:
        raise ValueError(f"inconsistent batch sizes {sorted(sizes)}")
    tanh_mask = np.broadcast_to(np.array([x == "tanh" for x in laws]), (n,))
    all_tanh, any_tanh = bool(tanh_mask.all()), bool(tanh_mask.any())
    if saturate and tau_max_Nm is None:
        raise ValueError("saturate=True needs tau_max_Nm")
    tau_max = None if tau_max_Nm is None else np.asarray(tau_max_Nm, float).reshape(2, 1)
    if disturbance_Nm is not None and np.shape(disturbance_Nm) != (n_samples, 2):
        raise ValueError(f"disturbance_Nm must have shape ({n_samples}, 2)")
    if band_groups is not None and n % band_groups:
        raise ValueError(f"band_groups = {band_groups} must divide N = {n}")

    # joint-major state
    q = [np.full(n, float(q0_rad[0])), np.full(n, float(q0_rad[1]))]
    w = [np.full(n, float(qdot0_rad_s[0])), np.full(n, float(qdot0_rad_s[1]))]
    seg_starts = list(np.asarray(schedule.start_sample)) + [n_samples + 1]
    seg = -1

    def segment(s):
        pick = lambda a: np.ascontiguousarray(np.broadcast_to(a[s].T, (2, n)))  # noqa: E731
        return pick(schedule.q_des_rad), pick(schedule.kp), pick(schedule.kv)

    acc = StreamingMetrics(n, h, settling_band, settling_min_step_deg)
    saturated = np.zeros(n, dtype=np.int64)
    series = [] if record else None
    if band_groups:
        mean_b = np.empty((n_samples + 1, band_groups, 2))
        sd_b = np.empty_like(mean_b)
    dt = h / substeps
    plant_k = _prepare(plant)
    for k in range(n_samples + 1):
        if k == seg_starts[seg + 1]:
            seg += 1
            q_des, kp, kv = segment(seg)
        e = [q_des[0] - q[0], q_des[1] - q[1]]
        g_nom = gravity_torque(nominal, np.stack(q, -1))  # every law compensates with the nominal model
        tau = []
        for j in (0, 1):
            args = (e[j], w[j], kp[j], kv[j], g_nom[:, j])
            if all_tanh:
                tau.append(tanh_torque(*args))
            elif any_tanh:
                tau.append(np.where(tanh_mask, tanh_torque(*args), pd_torque(*args)))
            else:
                tau.append(pd_torque(*args))
        if saturate:
            (tau1, clip1), (tau2, clip2) = (saturate_torque(tau[j], tau_max[j]) for j in (0, 1))
            saturated += clip1 | clip2
            tau = [tau1, tau2]
        acc.update(k, e, w, tau)
        if record:
            series.append((q[0].copy(), q[1].copy(), w[0].copy(), w[1].copy(), tau[0], tau[1], q_des[0], q_des[1]))
        if band_groups:
            ed = np.stack(e).reshape(2, band_groups, -1) * RAD2DEG
            mean_b[k] = ed.mean(axis=2).T
            sd_b[k] = ed.std(axis=2, ddof=1 if ed.shape[2] > 1 else 0).T
        if k == n_samples:
            break
        t1, t2 = tau
        if disturbance_Nm is not None:
            t1, t2 = t1 + disturbance_Nm[k, 0], t2 + disturbance_Nm[k, 1]
        q1, q2, w1, w2 = q[0], q[1], w[0], w[1]
        for _ in range(substeps):
            q1, q2, w1, w2 = _rk4(plant_k, q1, q2, w1, w2, t1, t2, dt)
        q, w = [q1, q2], [w1, w2]
        _check_finite((q1, q2, w1, w2), k + 1, h)

    result = SimResult(metrics=acc.finalize(), saturated_samples=saturated)
    if record:
        arr = np.array(series)  # (K+1, 8, N)
        pair = lambda i: np.moveaxis(arr[:, i:i + 2, :], 1, 2)  # noqa: E731
        result.t_s = np.arange(n_samples + 1) * h
        result.q_rad, result.qdot_rad_s, result.tau_Nm, result.q_des_rad = pair(0), pair(2), pair(4), pair(6)
    if band_groups:
        result.err_mean_deg, result.err_sd_deg = mean_b, sd_b
    return result
