"""Performance metrics of the paper, on time series and streaming.

All integrals use the trapezoid rule on the sample grid ``t_k = k h``:

* ``L2_deg``: eq. (19), ``sqrt((1/T) ∫ ‖q̃‖² dt)``, the RMS of ‖q̃‖ in degrees;
* ``ISE_deg2s``: ``∫ ‖q̃‖² dt`` (deg² s) and ``ISE_over_T_deg2 = ISE / T`` (deg²),
  which is what the paper's Monte Carlo boxplots call "L2" (docs/interpretations.md §9);
* ``energy_J``: eq. (20), ``∫ |τ1 q̇1 + τ2 q̇2| dt`` with q̇ in rad/s;
* ``Ts_s``: settling time per joint, the first sample after the last one at
  which ``|q̃_i| > band max(|q̃_i(0)|, min_step_deg)`` (docs/interpretations.md §8; NaN if still
  outside at T). ``min_step_deg`` gives a joint that is not commanded to move
  (``q̃_i(0) = 0``, e.g. q1 at the set-point (0°, 90°)) a band of its own;
* ``overshoot_pct``: largest excursion past the set-point, in % of
  ``max(|q̃_i(0)|, min_step_deg)`` (a joint with q̃_i(0) = 0 has no overshoot);
* ``e_final_deg``: ``|q̃_i(T)|``; ``tau_peak_Nm``: the signed sample of largest
  magnitude; ``qdot_max_dps``: the largest ``|q̇_i|``.

``StreamingMetrics`` keeps O(N) memory; the functions below compute the same
quantities from full ``(K+1, N, 2)`` series (for plots and as a cross-check).
"""

from __future__ import annotations

import math

import numpy as np

RAD2DEG = 180.0 / math.pi


# --- on full time series (axis 0 is time) -------------------------------------

def ise_deg2s(t_s, err_deg):
    """``∫ ‖q̃‖² dt`` by the trapezoid rule; ``err_deg`` shape ``(K+1, ..., 2)``."""
    return np.trapezoid(np.sum(np.asarray(err_deg) ** 2, axis=-1), t_s, axis=0)


def l2_rms_deg(t_s, err_deg):
    """Eq. (19): RMS of ‖q̃‖ over [0, T], degrees."""
    return np.sqrt(ise_deg2s(t_s, err_deg) / (t_s[-1] - t_s[0]))


def energy_J(t_s, tau_Nm, qdot_rad_s):
    """Eq. (20): ``∫ |τ · q̇| dt``."""
    return np.trapezoid(np.abs(np.sum(np.asarray(tau_Nm) * np.asarray(qdot_rad_s), axis=-1)), t_s, axis=0)


def signed_peak(x, axis=0):
    """The sample of largest magnitude along ``axis``, with its sign."""
    x = np.asarray(x)
    idx = np.expand_dims(np.argmax(np.abs(x), axis=axis), axis)
    return np.take_along_axis(x, idx, axis=axis).squeeze(axis)


def settling_time_s(t_s, err_deg, band, min_step_deg=1.0):
    """docs/interpretations.md §8: first sample after the last one outside ``band max(|q̃(0)|, min_step)``;
    NaN if never settled."""
    err = np.abs(np.asarray(err_deg))
    outside = err > band * np.maximum(err[0], min_step_deg)
    n = err.shape[0]
    last_out = n - 1 - np.argmax(outside[::-1], axis=0)
    last_out = np.where(outside.any(axis=0), last_out, -1)
    ts = np.asarray(t_s)[np.minimum(last_out + 1, n - 1)]
    return np.where(last_out >= n - 1, np.nan, ts)


def overshoot_pct(err_deg, min_step_deg=1.0):
    """Largest excursion past the set-point in % of ``max(|q̃(0)|, min_step_deg)`` (0 if none)."""
    err = np.asarray(err_deg)
    sign0 = np.sign(err[0])
    past = np.max(-err * sign0, axis=0)
    return np.maximum(past, 0.0) / np.maximum(np.abs(err[0]), min_step_deg) * 100.0


def series_metrics(t_s, q_des_rad, q_rad, qdot_rad_s, tau_Nm, band, min_step_deg=1.0):
    """All metrics from full series ``(K+1, N, 2)``; same keys as ``StreamingMetrics.finalize``."""
    err = (np.asarray(q_des_rad) - np.asarray(q_rad)) * RAD2DEG
    ise = ise_deg2s(t_s, err)
    ts = settling_time_s(t_s, err, band, min_step_deg)
    return {
        "L2_deg": np.sqrt(ise / (t_s[-1] - t_s[0])),
        "ISE_deg2s": ise,
        "ISE_over_T_deg2": ise / (t_s[-1] - t_s[0]),
        "energy_J": energy_J(t_s, tau_Nm, qdot_rad_s),
        "tau_peak_Nm": signed_peak(tau_Nm),
        "tau_final_Nm": np.asarray(tau_Nm)[-1],
        "qdot_max_dps": np.max(np.abs(qdot_rad_s), axis=0) * RAD2DEG,
        "Ts_s": ts,
        "settled": ~np.isnan(ts),
        "overshoot_pct": overshoot_pct(err, min_step_deg),
        "e_final_deg": np.abs(err[-1]),
        "e_initial_deg": err[0],
    }


# --- streaming ----------------------------------------------------------------

class StreamingMetrics:
    """Accumulates the metrics sample by sample in O(N) memory.

    ``update(k, err_rad, qdot_rad_s, tau_Nm)`` takes per-joint lists/arrays of
    shape ``(2, N)`` for sample ``k`` (called for k = 0, 1, ..., K in order).
    It keeps ``tau_Nm`` of the last sample as given (the caller must not change it
    afterwards) and copies the rest into arrays of its own: after sample 0 it allocates
    nothing (the caller may reuse its error and velocity buffers).
    """

    def __init__(self, n: int, sample_period_s: float, settling_band: float, min_step_deg: float = 1.0):
        self.n, self.h, self.band = n, float(sample_period_s), float(settling_band)
        self.min_step_deg = float(min_step_deg)
        self.k_last = -1
        rows = lambda dtype=float: np.empty((2, n), dtype)  # noqa: E731
        self.e_last, self.f_last, self.p_last = rows(), np.empty(n), np.empty(n)
        self._abs_e, self._abs_w, self._abs_tau, self._tmp, self._mask = rows(), rows(), rows(), rows(), rows(bool)
        self._rad2deg = np.asarray(RAD2DEG)     # a 0-d array: faster in a ufunc than a float, same value

    def update(self, k, err_rad, qdot_rad_s, tau_Nm):
        # one numpy call per line, results in the arrays kept here (the last positional argument)
        mul, add, absolute, tmp, mask = np.multiply, np.add, np.abs, self._tmp, self._mask
        tmp1, tmp2 = tmp
        e = mul(err_rad, self._rad2deg, self.e_last)         # (2, N), degrees
        tau = self.tau_last = np.asarray(tau_Nm)
        mul(e, e, tmp)
        f = add(tmp1, tmp2, self.f_last)                     # ‖q̃‖² = e1 e1 + e2 e2
        mul(tau, qdot_rad_s, tmp)
        p = absolute(add(tmp1, tmp2, self.p_last), self.p_last)   # |τ1 q̇1 + τ2 q̇2|
        abs_e = absolute(e, self._abs_e)
        abs_w = absolute(qdot_rad_s, self._abs_w)
        abs_tau = absolute(tau, self._abs_tau)
        if k == 0:
            self.e0 = e.copy()
            self.thresh = self.band * np.maximum(abs_e, self.min_step_deg)
            self.sign0 = np.sign(e)
            self.f0, self.sum_f = f.copy(), f.copy()
            self.p0, self.sum_p = p.copy(), p.copy()
            self.tau_peak, self.abs_tau_peak = tau.copy(), abs_tau.copy()
            self.abs_w_max = abs_w.copy()
            self.last_out = np.where(abs_e > self.thresh, 0, -1)
            self.past = -e * self.sign0
            self.neg_sign0 = -self.sign0    # (-e) sign0 == e (-sign0) exactly: the sign of a product is exact
        else:
            add(self.sum_f, f, self.sum_f)
            add(self.sum_p, p, self.sum_p)
            np.greater(abs_tau, self.abs_tau_peak, mask)      # a larger |τ|: keep the signed sample
            np.putmask(self.tau_peak, mask, tau)
            np.putmask(self.abs_tau_peak, mask, abs_tau)
            np.maximum(self.abs_w_max, abs_w, out=self.abs_w_max)
            np.greater(abs_e, self.thresh, mask)              # outside the band: last_out = k
            np.putmask(self.last_out, mask, k)
            np.maximum(self.past, mul(e, self.neg_sign0, tmp), out=self.past)
        self.k_last = k

    def finalize(self) -> dict:
        """Metric arrays, trajectory-major: ``(N,)`` for scalars, ``(N, 2)`` per joint."""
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
            # max |q̇| then degrees: x -> x * RAD2DEG is monotone, so this is max(|q̇| * RAD2DEG) exactly
            "qdot_max_dps": (self.abs_w_max * RAD2DEG).T.copy(),
            "Ts_s": ts.T.copy(),
            "settled": settled.T.copy(),
            "overshoot_pct": os_pct.T.copy(),
            "e_final_deg": np.abs(self.e_last).T.copy(),
            "e_initial_deg": self.e0.T.copy(),
        }


def constraint_margins(metrics: dict, limits: dict) -> dict:
    """Margins to the calibration criteria of Section 4.1 (positive = satisfied).

    ``limits`` keys: ``overshoot_pct`` (scalar), ``settling_s`` (scalar),
    ``tau_Nm`` (2,), ``qdot_dps`` (2,). Unsettled joints get margin ``-inf``.
    Returns ``(N, 2)`` arrays keyed ``margin_overshoot_pct``, ``margin_settling_s``,
    ``margin_tau_Nm``, ``margin_qdot_dps`` and ``feasible`` ``(N,)``.
    """
    ts = np.where(np.isnan(metrics["Ts_s"]), np.inf, metrics["Ts_s"])
    out = {
        "margin_overshoot_pct": limits["overshoot_pct"] - metrics["overshoot_pct"],
        "margin_settling_s": limits["settling_s"] - ts,
        "margin_tau_Nm": np.asarray(limits["tau_Nm"], float) - np.abs(metrics["tau_peak_Nm"]),
        "margin_qdot_dps": np.asarray(limits["qdot_dps"], float) - metrics["qdot_max_dps"],
    }
    out["feasible"] = np.all(np.stack([np.all(v > 0, axis=-1) for v in out.values()]), axis=0)
    return out


def joint_column(name: str, joint: int) -> str:
    """Per-joint column name: ``Ts_s`` -> ``Ts1_s``, ``margin_tau_Nm`` -> ``margin_tau1_Nm``."""
    if name.startswith("margin_"):
        return "margin_" + joint_column(name[len("margin_"):], joint)
    head, sep, rest = name.partition("_")
    return f"{head}{joint}{sep}{rest}"


def per_joint_columns(metrics: dict) -> dict:
    """Flatten ``(N, 2)`` metric arrays into per-joint 1-D columns (``(N,)`` ones kept)."""
    out = {}
    for k, v in metrics.items():
        v = np.asarray(v)
        if v.ndim == 2:
            out[joint_column(k, 1)], out[joint_column(k, 2)] = v[:, 0], v[:, 1]
        else:
            out[k] = v
    return out


def disturbance_metrics(t_s, err_deg, start_s, end_s, band_deg) -> dict:
    """Fig. 7 metrics for one trajectory, ``err_deg`` of shape ``(K+1, 2)``.

    ``q2_min_deg``: the most negative q̃2 from the pulse start on;
    ``recovery_s``: time from the pulse end until |q̃2| stays within
    ``band_deg`` (NaN if it never does); ``q1_max_abs_deg``: the largest |q̃1|
    from the pulse start on; ``ISE_after_deg2s``: ``∫ ‖q̃‖² dt`` from the pulse
    start to the end.
    """
    t = np.asarray(t_s)
    err = np.asarray(err_deg)
    after = t >= start_s - 1e-12
    outside = (np.abs(err[:, 1]) > band_deg) & after
    last_out = np.flatnonzero(outside)
    if last_out.size == 0:
        recovery = 0.0
    elif last_out[-1] == t.size - 1:
        recovery = np.nan
    else:
        recovery = max(t[last_out[-1] + 1] - end_s, 0.0)
    return {
        "q2_min_deg": float(err[after, 1].min()),
        "recovery_s": float(recovery),
        "q1_max_abs_deg": float(np.abs(err[after, 0]).max()),
        "ISE_after_deg2s": float(ise_deg2s(t[after], err[after])),
    }
