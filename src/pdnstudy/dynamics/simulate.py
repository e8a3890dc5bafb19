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
contiguous rows; results are returned trajectory-major, ``(N, 2)``. The loop works
in preallocated buffers, one numpy call per elementwise operation of the formulas,
each in the formula's order: it returns bit for bit what the straightforward loop
kept in ``tests/reference_simulate.py`` returns (``tests/science/dynamics/test_simulate.py`` checks it).

Why one module of ~570 lines: the loop's buffers (``_Plant``, ``_RK4Buffer``, ``_Scratch``), its
kernels (``_accel_into``, ``_rk4``) and ``simulate`` are one unit, tuned together and held bit for bit
against the frozen reference; the data types it returns (``Schedule``, ``Pulse``, ``SimResult``) are the
rest. Splitting the kernels from the loop would spread that one contract over several files.
"""

from __future__ import annotations

import math
import zipfile
import zlib
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from pdnstudy.dynamics.controllers import LAWS, SATURATED_INPUTS, pd_torque, saturate_torque
from pdnstudy.dynamics.metrics import RAD2DEG, StreamingMetrics
from pdnstudy.dynamics.model import Coefficients
from pdnstudy.io import write_npz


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
#: Trajectory-steps (one trajectory advanced by one sample period) :func:`simulate` was asked for in this process
#: so far: a job's log line reads it before and after (``pdnstudy_workflow.job.run_job``), and
#: ``benchmarks/bench_study.py`` adds them up against the floor. A count, never an input of a result.
TRAJECTORY_STEPS = [0]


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


@dataclass(frozen=True)
class _Plant:
    """Plant constants of eq. (1) in the form the inner loop uses (see ``_prepare``).

    Scalars (one plant) or ``(N,)`` arrays (one plant per trajectory); ``coriolis``
    ``[c11, c12]`` and ``friction`` ``[b1, b2]`` are ``(2, N)`` rows that multiply q̇.
    """

    m11_const: np.ndarray
    m11_cos: np.ndarray
    m12_const: np.ndarray
    m12_cos: np.ndarray
    m22: np.ndarray
    coriolis: np.ndarray
    c21: np.ndarray
    gg1: np.ndarray          # gravity_mps2 * g1
    gg2: np.ndarray          # gravity_mps2 * g2
    friction: np.ndarray


def _prepare(p: Coefficients, n: int = 1) -> _Plant:
    """Plant constants in the form the inner loop uses (gravity folded in, pairs as ``(2, n)`` rows)."""
    f = lambda x: np.asarray(x, float)  # noqa: E731
    pair = lambda a, b: np.array(np.broadcast_arrays(f(a), f(b), np.empty(n))[:2])  # noqa: E731
    return _Plant(f(p.m11_const), f(p.m11_cos), f(p.m12_const), f(p.m12_cos), f(p.m22), pair(p.c11, p.c12),
                  f(p.c21), p.gravity_mps2 * f(p.g1), p.gravity_mps2 * f(p.g2), pair(p.b1, p.b2))


class _RK4Buffer:
    """The buffer of one Runge–Kutta stage (not a pipeline stage), ``(7, N)``, and named views of its rows.

    Rows: q1 + q2 (scratch for the sines), q1, q2, q̇1, q̇2, q̈1, q̈2. So ``state`` =
    rows 1-4 = (q, q̇) and ``deriv`` = rows 3-6 = (q̇, q̈), its time derivative: an RK4
    stage ``y + c k`` is one operation on ``(4, N)`` rows.
    """

    def __init__(self, n: int):
        z = self.z = np.zeros((7, n))
        self.state, self.deriv, self.trig_args = z[1:5], z[3:7], z[0:3]
        self.q12, self.q1, self.q2, self.w1, self.w2, self.a1, self.a2 = z
        self.q, self.w, self.a = z[1:3], z[3:5], z[5:7]


class _Scratch:
    """Preallocated scratch arrays of the inner loop (nothing is allocated per step)."""

    def __init__(self, plant: _Plant, n: int, dt: float = 0.0):
        self.y, self.a, self.b = _RK4Buffer(n), _RK4Buffer(n), _RK4Buffer(n)  # the state; stages a, b alternate
        self.sines = np.empty((3, n))      # sin(q1 + q2), sin q1, sin q2 of the stage being evaluated
        self.sines3 = tuple(self.sines)
        self.cos2 = np.empty(n)
        self.mass = np.empty((3, n))       # rows m22, m11, m12 (m22 does not depend on q)
        self.mass[0] = plant.m22
        self.m22_m11, (self.m22, self.m11, self.m12) = self.mass[0:2], self.mass
        self.r, self.pair = np.empty((2, n)), np.empty((2, n))
        (self.r1, self.r2), (self.pair1, self.pair2) = self.r, self.pair
        self.row, self.g2, self.inv = np.empty(n), np.empty(n), np.empty(n)
        self.sum_k, self.term = np.empty((4, n)), np.empty((4, n))
        # 0-d arrays: a ufunc takes them faster than Python floats (same values)
        self.one, self.two = np.asarray(1.0), np.asarray(2.0)
        self.dt, self.half_dt, self.sixth_dt = np.asarray(dt), np.asarray(0.5 * dt), np.asarray(dt / 6.0)


# The kernels below write every result into a preallocated buffer (the last, positional,
# argument of a ufunc is its output): at small N the cost of a step is the number of numpy
# calls, at large N the memory they touch. Each call keeps the operands of the formula in
# its comment in the formula's order, so the values are those of the formula, bit for bit.
_mul, _add, _sub = np.multiply, np.add, np.subtract


def _trig(st: _RK4Buffer, ws: _Scratch) -> None:
    """``ws.sines`` = sin(q1 + q2), sin q1, sin q2 and ``ws.cos2`` = cos q2 of the stage ``st``."""
    _add(st.q1, st.q2, st.q12)
    np.sin(st.trig_args, ws.sines)
    np.cos(st.q2, ws.cos2)


def _accel_into(p: _Plant, st: _RK4Buffer, tau, ws: _Scratch) -> None:
    """q̈ of eq. (1) at the state of stage ``st``, written to ``st.a``, with an explicit 2x2 inverse.

    ``M q̈ = r``, ``r = τ − C q̇ − g − B q̇`` with ``C q̇ = [-s2 w2 (c11 w1 + c12 w2), c21 s2 w1²]``
    (Table 1); needs ``_trig(st, ws)`` first. ``tau`` is ``(τ1, τ2)``.
    """
    mul, add, sub = _mul, _add, _sub
    s12, s1, s2 = ws.sines3
    w1, w2, c2 = st.w1, st.w2, ws.cos2
    m11, m12, r, r1, r2, pair, row, g2, inv = ws.m11, ws.m12, ws.r, ws.r1, ws.r2, ws.pair, ws.row, ws.g2, ws.inv
    tau1, tau2 = tau
    mul(p.m11_cos, c2, m11)
    add(p.m11_const, m11, m11)          # m11 = m11c + m11k cos q2
    mul(p.m12_cos, c2, m12)
    add(p.m12_const, m12, m12)          # m12 = m12c + m12k cos q2
    mul(p.gg2, s12, g2)                 # g2 = g g2 sin(q1 + q2)
    mul(p.coriolis, st.w, pair)         # [c11 w1, c12 w2]
    add(ws.pair1, ws.pair2, row)        # c11 w1 + c12 w2
    mul(s2, w2, r2)
    mul(r2, row, row)                   # s2 w2 (c11 w1 + c12 w2)
    add(tau1, row, r1)                  # r1 = τ1 + s2 w2 (c11 w1 + c12 w2)
    mul(p.gg1, s1, row)
    sub(r1, row, r1)                    #      − g g1 sin q1
    sub(r1, g2, r1)                     #      − g2
    mul(p.c21, s2, row)
    mul(row, w1, row)
    mul(row, w1, row)                   # c21 s2 w1 w1
    sub(tau2, row, r2)                  # r2 = τ2 − c21 s2 w1²
    sub(r2, g2, r2)                     #      − g2
    mul(p.friction, st.w, pair)
    sub(r, pair, r)                     # [r1, r2] −= [b1 w1, b2 w2]
    mul(m11, ws.m22, inv)
    mul(m12, m12, row)
    sub(inv, row, inv)
    np.divide(ws.one, inv, inv)         # inv = 1 / (m11 m22 − m12²)
    mul(ws.m22_m11, r, st.a)            # [m22 r1, m11 r2]
    mul(m12, r2, ws.pair1)
    mul(m12, r1, ws.pair2)              # [m12 r2, m12 r1]
    sub(st.a, pair, st.a)
    mul(st.a1, inv, st.a1)
    mul(st.a2, inv, st.a2)              # q̈ = [m22 r1 − m12 r2, m11 r2 − m12 r1] inv


def _accel(p: _Plant, q1, q2, w1, w2, tau1, tau2):
    """q̈ of eq. (1) for component arrays ``(N,)`` (``p = _prepare(plant)``): the loop's kernel, once."""
    n = np.broadcast(q1, q2, w1, w2, tau1, tau2).size
    ws = _Scratch(p, n)
    ws.y.state[:] = np.broadcast_arrays(q1, q2, w1, w2)
    _trig(ws.y, ws)
    _accel_into(p, ws.y, tuple(np.array(np.broadcast_arrays(tau1, tau2), float)), ws)
    return ws.y.a1.copy(), ws.y.a2.copy()


def _rk4(p: _Plant, tau, ws: _Scratch, trig_ready: bool = False) -> None:
    """One classical RK4 step ``dt = ws.dt`` of eq. (1) with the torque ``tau`` (2, N) held constant.

    The state ``y = ws.y.state`` = (q1, q2, q̇1, q̇2) is advanced in place: ``k_i`` is
    the derivative at stage ``i``, ``y_2 = y + dt/2 k1``, ``y_3 = y + dt/2 k2``,
    ``y_4 = y + dt k3`` and ``y ← y + dt/6 (k1 + 2 k2 + 2 k3 + k4)``, summed in that order.
    ``trig_ready``: ``_trig(ws.y, ws)`` was already done (for the control law).
    """
    y, total, term, tau = ws.y.state, ws.sum_k, ws.term, tuple(tau)

    def stage(st, coef, k_prev):                 # st = y + coef k_prev, then its derivative
        _mul(coef, k_prev, st.state)
        _add(y, st.state, st.state)
        _trig(st, ws)
        _accel_into(p, st, tau, ws)

    if not trig_ready:
        _trig(ws.y, ws)
    _accel_into(p, ws.y, tau, ws)                # k1 = ws.y.deriv
    stage(ws.a, ws.half_dt, ws.y.deriv)          # k2 = ws.a.deriv
    _mul(ws.two, ws.a.deriv, total)
    _add(ws.y.deriv, total, total)               # k1 + 2 k2
    stage(ws.b, ws.half_dt, ws.a.deriv)          # k3 = ws.b.deriv
    _mul(ws.two, ws.b.deriv, term)
    _add(total, term, total)                     # + 2 k3
    stage(ws.a, ws.dt, ws.b.deriv)               # k4 = ws.a.deriv
    _add(total, ws.a.deriv, total)               # + k4
    _mul(ws.sixth_dt, total, total)
    _add(y, total, y)                            # y + dt/6 (k1 + 2 k2 + 2 k3 + k4)


class _GroupBands:
    """Per-sample mean and standard deviation of q̃ (degrees) over ``groups`` contiguous blocks of trajectories.

    ``update`` computes ``e.mean(axis=2)`` and ``e.std(axis=2, ddof=1)`` (ddof 0 for blocks of
    one) of ``e = q̃ RAD2DEG`` reshaped ``(2, G, N / G)`` the way ``numpy`` computes them (the
    same sums, divisions and square root, in buffers), so the values are numpy's own.
    """

    def __init__(self, n_samples: int, groups: int, n: int):
        self.mean_deg = np.empty((n_samples + 1, groups, 2))
        self.sd_deg = np.empty_like(self.mean_deg)
        self.size = n // groups
        self.err_deg = np.empty((2, groups, self.size))
        self.dev = np.empty_like(self.err_deg)
        self.mean = np.empty((2, groups, 1))
        self.ss = np.empty((2, groups))
        self.count, self.dof = np.asarray(float(self.size)), np.asarray(float(max(self.size - 1, 1)))
        self.rad2deg = np.asarray(RAD2DEG)

    def update(self, k: int, err_rad) -> None:
        e = _mul(err_rad.reshape(self.err_deg.shape), self.rad2deg, self.err_deg)
        np.add.reduce(e, axis=2, keepdims=True, out=self.mean)
        np.true_divide(self.mean, self.count, self.mean)              # mean = Σ e / m
        _sub(e, self.mean, self.dev)
        np.square(self.dev, self.dev)
        np.add.reduce(self.dev, axis=2, out=self.ss)
        np.true_divide(self.ss, self.dof, self.ss)
        np.sqrt(self.ss, self.ss)                                       # sd = sqrt(Σ (e − mean)² / (m − ddof))
        self.mean_deg[k] = self.mean[..., 0].T
        self.sd_deg[k] = self.ss.T


def _check_finite(state, k, sample_period_s):
    """Raise ``SimulationDiverged`` naming the first trajectory whose state (4, N) is not finite."""
    if math.isfinite(state.sum()):
        return
    bad = ~np.isfinite(state)
    if not bad.any():
        return  # the sum overflowed but every entry is finite
    traj = int(np.flatnonzero(bad.any(axis=0))[0])
    raise SimulationDiverged(f"trajectory {traj} became non-finite at t = {k * sample_period_s:.4f} s")


class _SaturatedInput:
    """One input of the control law (q̃ or q̇) as the trajectories' laws see it: ``tanh`` of it on the
    rows of ``mask`` (``(N,)``), the input itself elsewhere; writes into ``out`` (``(2, N)``) when mixed."""

    def __init__(self, mask: np.ndarray, out: np.ndarray | None):
        self.all, self.any, self.out = bool(mask.all()), bool(mask.any()), out
        self.rows = np.ascontiguousarray(np.broadcast_to(mask, (2, mask.size)))
        self.linear_rows = ~self.rows

    def __call__(self, x: np.ndarray) -> np.ndarray:
        if self.all:
            return np.tanh(x, self.out)
        if not self.any:
            return x
        np.tanh(x, out=self.out, where=self.rows)
        np.putmask(self.out, self.linear_rows, x)
        return self.out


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

    ``law`` is ``"pd"`` (PD and PDN), ``"tanh"`` (eq. 18), ``"tanh_p"`` (eq. 18 with a linear velocity
    term), or one of those per trajectory (``controllers.LAWS``).
    ``N`` is inferred from the schedule, the plant and ``law`` (or given as
    ``n_traj``). ``q0_rad`` and ``qdot0_rad_s`` give the initial state per joint, each one number or
    one per trajectory (``(N,)``). ``disturbance_Nm`` is ``(K, 2)`` torque per sample (see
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
    # the laws' saturated inputs: Tanh saturates q̃ and q̇ (eq. 18), Tanh-P q̃ only (SATURATED_INPUTS)
    sat_e = np.broadcast_to(np.array([SATURATED_INPUTS[x][0] for x in laws]), (n,))
    sat_w = np.broadcast_to(np.array([SATURATED_INPUTS[x][1] for x in laws]), (n,))
    any_tanh = bool(sat_e.any() or sat_w.any())
    if saturate and tau_max_Nm is None:
        raise ValueError("saturate=True needs tau_max_Nm")
    tau_max = None if tau_max_Nm is None else np.asarray(tau_max_Nm, float).reshape(2, 1)
    if disturbance_Nm is not None and np.shape(disturbance_Nm) != (n_samples, 2):
        raise ValueError(f"disturbance_Nm must have shape ({n_samples}, 2)")
    if band_groups is not None and n % band_groups:
        raise ValueError(f"band_groups = {band_groups} must divide N = {n}")
    TRAJECTORY_STEPS[0] += n * n_samples

    plant_k, model = _prepare(plant, n), _prepare(nominal)
    ws = _Scratch(plant_k, n, h / substeps)
    y, q, w, (s12, s1, _) = ws.y.state, ws.y.q, ws.y.w, ws.sines   # the state, joint-major
    for row, value in ((q[0], q0_rad[0]), (q[1], q0_rad[1]), (w[0], qdot0_rad_s[0]), (w[1], qdot0_rad_s[1])):
        row[:] = np.broadcast_to(np.asarray(value, float), (n,))
    seg_starts = list(np.asarray(schedule.start_sample)) + [n_samples + 1]
    seg = -1

    def segment(s):
        pick = lambda a: np.ascontiguousarray(np.broadcast_to(a[s].T, (2, n)))  # noqa: E731
        return pick(schedule.q_des_rad), pick(schedule.kp), pick(schedule.kv)

    acc = StreamingMetrics(n, h, settling_band, settling_min_step_deg)
    saturated = np.zeros(n, dtype=np.int64)
    err, g_nom = np.empty((2, n)), np.empty((2, n))
    g_nom1, g_nom2 = g_nom
    law_in = np.empty((2, 2, n)) if any_tanh else None    # the law's inputs where it saturates them
    inputs = [_SaturatedInput(mask, law_in[i] if any_tanh else None) for i, mask in enumerate((sat_e, sat_w))]
    if disturbance_Nm is not None:
        dist, tau_plant = np.asarray(disturbance_Nm, float)[:, :, None], np.empty((2, n))  # (K, 2, 1)
    if record:
        series = np.empty((n_samples + 1, 8, n))          # q1 q2 q̇1 q̇2 τ1 τ2 qd1 qd2 per sample
    if band_groups:
        bands = _GroupBands(n_samples, band_groups, n)
    for k in range(n_samples + 1):
        if k == seg_starts[seg + 1]:
            seg += 1
            q_des, kp, kv = segment(seg)
        _sub(q_des, q, err)
        _trig(ws.y, ws)                   # sines of the state: for g_nom here and the first RK4 stage
        # every law compensates with the nominal model, g = [gg1 sin q1 + g2, g2], g2 = gg2 sin(q1 + q2)
        _mul(model.gg2, s12, g_nom2)
        _mul(model.gg1, s1, g_nom1)
        _add(g_nom1, g_nom2, g_nom1)
        # PD and PDN, eq. (5), (8) on q̃, q̇; Tanh, eq. (18), the PD law on tanh(q̃), tanh(q̇)
        tau = pd_torque(inputs[0](err), inputs[1](w), kp, kv, g_nom)
        if saturate:
            tau, clipped = saturate_torque(tau, tau_max)
            saturated += clipped[0] | clipped[1]
        acc.update(k, err, w, tau)
        if record:
            series[k, 0:4] = y
            series[k, 4:6] = tau
            series[k, 6:8] = q_des
        if band_groups:
            bands.update(k, err)
        if k == n_samples:
            break
        if disturbance_Nm is not None:
            tau = _add(tau, dist[k], tau_plant)
        for i in range(substeps):
            _rk4(plant_k, tau, ws, trig_ready=i == 0)
        _check_finite(y, k + 1, h)

    result = SimResult(metrics=acc.finalize(), saturated_samples=saturated)
    if record:
        pair = lambda i: np.moveaxis(series[:, i:i + 2, :], 1, 2)  # noqa: E731
        result.t_s = np.arange(n_samples + 1) * h
        result.q_rad, result.qdot_rad_s, result.tau_Nm, result.q_des_rad = pair(0), pair(2), pair(4), pair(6)
    if band_groups:
        result.err_mean_deg, result.err_sd_deg = bands.mean_deg, bands.sd_deg
    return result
