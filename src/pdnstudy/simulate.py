"""Batched sampled-data simulation of the arm under PD-type control.

One call simulates ``N`` trajectories at once (``N`` from 1 to 10^5):

* sampled-data control: the torque is computed at each sample ``t_k = k h`` and
  held (zero-order hold) until ``t_{k+1}``; the plant, eq. (1), is integrated
  over each sample with ``substeps`` fixed steps of classical RK4;
* piecewise-constant set-point schedules: segment ``s`` starts at sample
  ``Schedule.start_sample[s]`` and carries its own set-point and gains, so
  point-to-point tracking (and PDN gains re-evaluated at every set-point) is a
  schedule with many segments;
* additive torque disturbances acting on the plant, held over each sample;
* per-trajectory plant parameters (a ``Coefficients`` with ``(N,)`` fields);
* streaming metrics (``metrics.StreamingMetrics``, O(N) memory whatever the
  horizon) and, on request, the full time series and the per-sample mean and
  standard deviation of the error over groups of trajectories (Fig. 5).

State is kept as ``(2, N)`` arrays (joint-major) so the inner loop works on
contiguous rows; results are returned trajectory-major, ``(N, 2)``.
"""

from __future__ import annotations

import math
import zipfile
import zlib
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from .controllers import LAWS, pd_torque, saturate_torque, tanh_torque
from .io import write_npz
from .metrics import RAD2DEG, StreamingMetrics
from .model import Coefficients, gravity_torque


class SimulationDiverged(RuntimeError):
    """A state became non-finite."""


@dataclass(frozen=True)
class Schedule:
    """Piecewise-constant set-points and gains.

    ``q_des_rad``, ``kp``, ``kv`` have shape ``(S, N, 2)`` or ``(S, 1, 2)``;
    ``start_sample`` is ``(S,)`` increasing integers starting at 0.
    """

    start_sample: np.ndarray
    q_des_rad: np.ndarray
    kp: np.ndarray
    kv: np.ndarray

    def __post_init__(self):
        starts = np.asarray(self.start_sample)
        if starts.ndim != 1 or starts[0] != 0 or np.any(np.diff(starts) <= 0):
            raise ValueError("start_sample must be strictly increasing integers starting at 0")
        for name in ("q_des_rad", "kp", "kv"):
            arr = getattr(self, name)
            if arr.ndim != 3 or arr.shape[0] != starts.size or arr.shape[2] != 2:
                raise ValueError(f"{name} must have shape (S, N or 1, 2) with S = {starts.size}")


def constant_schedule(q_des_rad, kp, kv) -> Schedule:
    """A single set-point; each argument ``(2,)`` or ``(N, 2)``."""
    as3 = lambda a: np.atleast_2d(np.asarray(a, float))[None]  # noqa: E731
    return Schedule(np.array([0]), as3(q_des_rad), as3(kp), as3(kv))


@dataclass(frozen=True)
class Pulse:
    """A torque pulse on the plant: ``torque_Nm`` on ``joint`` (0 or 1) over [start, start + duration)."""

    joint: int
    torque_Nm: float
    start_s: float
    duration_s: float


def disturbance_samples(pulses: Sequence[Pulse], n_samples: int, sample_period_s: float) -> np.ndarray:
    """Disturbance torque held over each sample, shape ``(n_samples, 2)``.

    A pulse covers the samples ``k`` with ``start ≤ k h < start + duration``;
    the boundaries are rounded to the sample grid.
    """
    d = np.zeros((n_samples, 2))
    for p in pulses:
        k0 = int(round(p.start_s / sample_period_s))
        k1 = int(round((p.start_s + p.duration_s) / sample_period_s))
        d[max(k0, 0):max(min(k1, n_samples), 0), p.joint] += p.torque_Nm
    return d


def disturbance_samples_exact(pulses: Sequence[Pulse], n_samples: int, sample_period_s: float) -> np.ndarray:
    """Disturbance torque per sample, shape ``(n_samples, 2)``, with each pulse's window taken exactly.

    Sample ``k`` carries ``torque × |[k h, (k+1) h) ∩ [start, start + duration)| / h``, the
    sample average of the pulse, so the held torque integrates to ``torque × duration``
    whether or not the window's ends fall on the sample grid (``disturbance.window: exact``;
    :func:`disturbance_samples` rounds the ends to the grid instead).
    """
    d = np.zeros((n_samples, 2))
    t0 = np.arange(n_samples) * sample_period_s
    for p in pulses:
        overlap = np.minimum(t0 + sample_period_s, p.start_s + p.duration_s) - np.maximum(t0, p.start_s)
        d[:, p.joint] += p.torque_Nm * np.clip(overlap, 0.0, None) / sample_period_s
    return d


SERIES_FIELDS = ("q_rad", "qdot_rad_s", "tau_Nm", "q_des_rad")
BAND_FIELDS = ("err_mean_deg", "err_sd_deg")
_METRIC_KEY = "metrics."


@dataclass
class SimResult:
    """What a simulation returns. Arrays are trajectory-major.

    ``metrics``: dict of ``(N, 2)`` / ``(N,)`` arrays (see ``StreamingMetrics``).
    ``t_s`` ``(K+1,)`` and ``q_rad``, ``qdot_rad_s``, ``tau_Nm``, ``q_des_rad``
    (``SERIES_FIELDS``, the desired position is ``q_des_rad``): full series
    ``(K+1, N, 2)`` when ``record=True``, else None.
    ``err_mean_deg``, ``err_sd_deg``: ``(K+1, G, 2)`` when ``band_groups=G``.
    ``saturated_samples``: ``(N,)`` count of samples where any torque was clipped.
    ``controllers``: optional name of each trajectory's controller (``(N,)``).

    ``save``/``load`` are the one on-disk format of a simulation (npz).
    """

    metrics: dict
    saturated_samples: np.ndarray
    t_s: np.ndarray | None = None
    q_rad: np.ndarray | None = None
    qdot_rad_s: np.ndarray | None = None
    tau_Nm: np.ndarray | None = None
    q_des_rad: np.ndarray | None = None
    err_mean_deg: np.ndarray | None = None
    err_sd_deg: np.ndarray | None = None
    controllers: tuple[str, ...] | None = None

    @property
    def err_deg(self) -> np.ndarray:
        """Position error ``q̃ = q_d − q`` in degrees, ``(K+1, N, 2)`` (eq. 5, errors in degrees)."""
        if self.q_rad is None or self.q_des_rad is None:
            raise ValueError("this SimResult has no series (simulate with record=True)")
        return (self.q_des_rad - self.q_rad) * RAD2DEG

    def select(self, controllers: Sequence[str]) -> SimResult:
        """The trajectories of the named ``controllers``, in that order (needs ``self.controllers``).

        Group bands (``err_mean_deg``, ``err_sd_deg``) are not per trajectory and are kept as they are.
        """
        if self.controllers is None:
            raise ValueError("this SimResult has no controller names to select by")
        missing = [c for c in controllers if c not in self.controllers]
        if missing:
            raise ValueError(f"controllers {missing} not in this SimResult ({list(self.controllers)})")
        idx = [list(self.controllers).index(c) for c in controllers]
        pick = lambda a, axis: None if a is None else np.take(a, idx, axis=axis)  # noqa: E731
        return replace(self, metrics={k: pick(v, 0) for k, v in self.metrics.items()},
                       saturated_samples=pick(self.saturated_samples, 0),
                       **{f: pick(getattr(self, f), 1) for f in SERIES_FIELDS}, controllers=tuple(controllers))

    def save(self, path) -> None:
        """Write every field to ``path`` (compressed npz, atomically); ``load`` reads it back."""
        arrays = {"saturated_samples": np.asarray(self.saturated_samples)}
        for f in ("t_s", *SERIES_FIELDS, *BAND_FIELDS):
            if getattr(self, f) is not None:
                arrays[f] = np.asarray(getattr(self, f))
        if self.controllers is not None:
            arrays["controllers"] = np.array(self.controllers, dtype=str)
        arrays.update({_METRIC_KEY + k: np.asarray(v) for k, v in self.metrics.items()})
        write_npz(path, **arrays)

    @classmethod
    def load(cls, path) -> SimResult:
        """Read a ``save``d SimResult; a truncated or malformed file raises ``ValueError`` naming it."""
        try:
            with np.load(path, allow_pickle=False) as z:
                data = {k: z[k] for k in z.files}
        except FileNotFoundError:
            raise
        except (OSError, EOFError, ValueError, KeyError, zipfile.BadZipFile, zlib.error) as exc:  # truncated, corrupt
            raise ValueError(f"{path}: not a readable SimResult npz ({type(exc).__name__}: {exc})") from None
        problem = _layout_problem(data)
        if problem:
            raise ValueError(f"{path}: not a whole SimResult: {problem}")
        names = data.pop("controllers", None)
        metrics = {k[len(_METRIC_KEY):]: data.pop(k) for k in list(data) if k.startswith(_METRIC_KEY)}
        return cls(metrics=metrics, controllers=None if names is None else tuple(str(c) for c in names), **data)


def _layout_problem(data: dict) -> str | None:
    """What is missing or mis-shaped in the arrays of a saved SimResult (None if whole)."""
    known = {"saturated_samples", "t_s", "controllers", *SERIES_FIELDS, *BAND_FIELDS}
    unknown = sorted(k for k in data if k not in known and not k.startswith(_METRIC_KEY))
    if unknown:
        return f"unknown arrays {unknown}"
    if "saturated_samples" not in data:
        return "no saturated_samples"
    n = data["saturated_samples"].shape[0] if data["saturated_samples"].ndim == 1 else None
    if n is None:
        return f"saturated_samples has shape {data['saturated_samples'].shape}, expected (N,)"
    if "controllers" in data and data["controllers"].shape != (n,):
        return f"controllers has shape {data['controllers'].shape}, expected ({n},)"
    for k, v in data.items():
        if k.startswith(_METRIC_KEY) and (v.ndim == 0 or v.shape[0] != n):
            return f"{k} has shape {v.shape}, expected ({n}, ...)"
    series = [f for f in SERIES_FIELDS if f in data]
    if series and (len(series) < len(SERIES_FIELDS) or "t_s" not in data):
        return f"partial series: has {series}, needs t_s and all of {list(SERIES_FIELDS)}"
    if "t_s" in data:
        n_t = data["t_s"].shape[0] if data["t_s"].ndim == 1 else -1
        if n_t < 2:
            return f"t_s has shape {data['t_s'].shape}, expected (K+1,) with K >= 1"
        for f in series:
            if data[f].shape != (n_t, n, 2):
                return f"{f} has shape {data[f].shape}, expected ({n_t}, {n}, 2)"
        for f in BAND_FIELDS:
            if f in data and (data[f].ndim != 3 or data[f].shape[0] != n_t or data[f].shape[2] != 2):
                return f"{f} has shape {data[f].shape}, expected ({n_t}, G, 2)"
    return None


def _prepare(p: Coefficients) -> tuple:
    """Plant constants in the form the inner loop uses (gravity folded in)."""
    f = lambda x: np.asarray(x, float)  # noqa: E731
    return (f(p.m11_const), f(p.m11_cos), f(p.m12_const), f(p.m12_cos), f(p.m22), f(p.c11), f(p.c12),
            f(p.c21), p.gravity_mps2 * f(p.g1), p.gravity_mps2 * f(p.g2), f(p.b1), f(p.b2))


def _accel(k, q1, q2, w1, w2, tau1, tau2):
    """q̈ of eq. (1) for component arrays, with an explicit 2x2 inverse.

    ``k`` is ``_prepare(plant)``. ``C q̇ = [-s2 w2 (c11 w1 + c12 w2), c21 s2 w1²]`` (Table 1).
    """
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
    """One classical RK4 step of eq. (1) with the torque held constant (``k = _prepare(plant)``)."""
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


def simulate(
    plant: Coefficients,
    nominal: Coefficients,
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
    """Simulate ``N`` closed loops for ``t_end_s`` seconds.

    ``law`` is ``"pd"`` (PD and PDN), ``"tanh"``, or one of those per trajectory.
    ``N`` is inferred from the schedule, the plant and ``law`` (or given as
    ``n_traj``). ``disturbance_Nm`` is ``(K, 2)`` torque per sample (see
    ``disturbance_samples``). ``tau_max_Nm`` is needed with ``saturate=True``.
    """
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
