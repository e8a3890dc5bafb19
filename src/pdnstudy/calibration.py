"""Gain calibration at the workspace points (Section 3.1, third step; Section 4.1).

For each desired position, the PD law (5) with fixed ρ (``k_vi = ρ_i k_pi``)
is started from rest at ``q(0)`` and the proportional gains ``(k_p1, k_p2)``
are chosen to

    minimize   L2 (eq. 19, RMS of ‖q̃‖ in degrees over the calibration horizon)
    subject to overshoot < 1 %, settling time (band of docs/interpretations.md §8) < 2.5 s,
               |τ1| < 150 N m, |τ2| < 15 N m, |q̇1| < 135 deg/s, |q̇2| < 270 deg/s

(the paper's criteria, all from config). The search is a grid search in two
passes, each one batched simulator call over all candidates of all points of
a chunk: a log-spaced ``coarse_grid`` between the configured gain bounds, then a
``refine_grid`` spanning the coarse neighbours of the best candidate (which is
kept among the refined candidates). The best
candidate is the feasible one with the least L2; where no candidate is
feasible, the one with the least total normalized violation is kept and the
point is flagged ``feasible = False`` (never dropped).

"The tuning process aimed to optimize the 100 gains to meet the following
criteria" (Section 4.1) does not say what is optimized. ``objective`` picks
the feasible candidate by one of :data:`OBJECTIVES`:

* ``min_L2`` (default): the least L2, eq. (19);
* ``max_gain``: the largest gains (greatest ``log k_p1 + log k_p2``) that still
  meet every criterion, i.e. the gains pushed to the torque limits that rule
  (6) bounds;
* ``min_gain``: the smallest gains that meet every criterion (settling in time
  with the least effort);
* ``min_settling``: the shortest settling time (the slower joint's).

Where each run starts (config ``calibration.initial_state``, :func:`initial_states`): at rest at
``simulation.initial_q_deg`` (hanging, docs/interpretations.md §3), or at rest on the previous point of
the workspace list, as Section 1 describes a sequence of set-points ("the previous point serves as the
initial condition"), the first point from hanging.
"""

from __future__ import annotations

import numpy as np

from .controllers import pd_gains
from .metrics import constraint_margins
from .simulate import Schedule, simulate

OBJECTIVES = ("min_L2", "max_gain", "min_gain", "min_settling")
INITIAL_STATES = ("hanging", "previous_point")   # config calibration.initial_state


def initial_states(q_des_deg, initial_state: str, initial_q_deg) -> np.ndarray | None:
    """The calibration runs' initial positions at the workspace points ``q_des_deg`` (P, 2), in the
    points' order: None for ``hanging`` (every run starts at ``simulation.initial_q_deg``, as every
    other experiment), else (P, 2) degrees, point ``i`` starting at rest on point ``i − 1`` and the
    first at ``initial_q_deg`` (at rest too: :func:`started` sets every run's velocity to 0)."""
    if initial_state not in INITIAL_STATES:
        raise ValueError(f"unknown calibration.initial_state {initial_state!r}; expected one of {INITIAL_STATES}")
    if initial_state == "hanging":
        return None
    q = np.atleast_2d(np.asarray(q_des_deg, float))
    return np.vstack([np.asarray(initial_q_deg, float)[None], q[:-1]])


def started(kwargs: dict, q0_deg) -> dict:
    """``simulate``'s keyword arguments ``kwargs`` with the runs starting at rest at ``q0_deg`` (N, 2)
    degrees, one row per trajectory (None: ``kwargs`` as they are)."""
    if q0_deg is None:
        return kwargs
    q0 = np.deg2rad(np.asarray(q0_deg, float))
    return {**kwargs, "q0_rad": (q0[:, 0], q0[:, 1]), "qdot0_rad_s": (0.0, 0.0)}


def log_grid(lo_hi, n) -> np.ndarray:
    return np.geomspace(float(lo_hi[0]), float(lo_hi[1]), int(n))


def _pairs(a, b) -> np.ndarray:
    g1, g2 = np.meshgrid(a, b, indexing="ij")
    return np.stack([g1.ravel(), g2.ravel()], -1)


def violation(margins: dict, limits: dict) -> np.ndarray:
    """Total normalized constraint violation (0 when feasible), shape (N,)."""
    scale = {"margin_overshoot_pct": limits["overshoot_pct"], "margin_settling_s": limits["settling_s"],
             "margin_tau_Nm": np.asarray(limits["tau_Nm"], float),
             "margin_qdot_dps": np.asarray(limits["qdot_dps"], float)}
    total = 0.0
    for key, s in scale.items():
        m = np.where(np.isinf(margins[key]), -10.0 * np.asarray(s), margins[key])
        total = total + np.sum(np.maximum(-m, 0.0) / s, axis=-1)
    return total


def evaluate(q_des_deg, kp, rho, sim: dict, limits: dict, q0_deg=None) -> tuple[dict, dict]:
    """Simulate PD regulation for candidate gains.

    ``q_des_deg`` (P, 2) and ``kp`` (P, M, 2): M candidates per point. ``sim``
    holds ``plant``, ``nominal``, ``horizon_s`` and keyword arguments of
    ``simulate`` (``config.sim_kwargs``); ``q0_deg`` (P, 2), the points' initial positions
    (:func:`initial_states`; None: ``sim``'s). Returns the metrics and margins with
    arrays of shape (P, M, ...).
    """
    p_, m_ = kp.shape[:2]
    q_des = np.repeat(np.deg2rad(np.asarray(q_des_deg, float)), m_, axis=0)
    kp_flat = kp.reshape(-1, 2)
    sched = Schedule(np.array([0]), q_des[None], kp_flat[None], pd_gains(kp_flat, rho)[None])
    kwargs = {k: v for k, v in sim.items() if k not in ("plant", "nominal", "horizon_s")}
    kwargs = started(kwargs, None if q0_deg is None else np.repeat(np.asarray(q0_deg, float), m_, axis=0))
    res = simulate(sim["plant"], sim["nominal"], "pd", sched, t_end_s=sim["horizon_s"], **kwargs)
    margins = constraint_margins(res.metrics, limits)
    shape = lambda d: {k: v.reshape((p_, m_) + v.shape[1:]) for k, v in d.items()}  # noqa: E731
    return shape(res.metrics), shape(margins)


def objective_score(objective: str, metrics: dict, kp) -> np.ndarray:
    """The quantity ``objective`` minimizes, shape (P, M) for metrics (P, M, ...) and ``kp`` (P, M, 2)."""
    if objective == "min_L2":
        return metrics["L2_deg"]
    if objective == "max_gain":
        return -np.log(np.asarray(kp, float)).sum(axis=-1)
    if objective == "min_gain":
        return np.log(np.asarray(kp, float)).sum(axis=-1)
    if objective == "min_settling":
        return np.max(np.where(np.isnan(metrics["Ts_s"]), np.inf, metrics["Ts_s"]), axis=-1)
    raise ValueError(f"unknown calibration objective {objective!r}; expected one of {OBJECTIVES}")


def _best(metrics, margins, limits, objective: str = "min_L2", kp=None) -> np.ndarray:
    """Index of the best candidate per point (P,): feasible with the least ``objective``, else least violation."""
    viol = violation(margins, limits)
    score = np.where(margins["feasible"], objective_score(objective, metrics, kp), np.inf)
    best_feasible = np.argmin(score, axis=1)
    best_violation = np.argmin(viol, axis=1)
    return np.where(np.isfinite(score.min(axis=1)), best_feasible, best_violation)


def calibrate(q_des_deg, *, rho, kp1_bounds, kp2_bounds, coarse_grid, refine_grid, limits, sim,
              objective: str = "min_L2", q0_deg=None) -> dict:
    """Calibrate ``(k_p1, k_p2)`` at each of the points ``q_des_deg`` (P, 2), degrees.

    ``objective`` (config ``calibration.objective``) chooses among the feasible
    candidates, see :data:`OBJECTIVES`; ``q0_deg`` (P, 2) where each point's runs start
    (:func:`initial_states`; None: ``sim``'s initial state).

    Returns a dict of ``(P, ...)`` arrays: ``kp``, ``kv``, the metrics and the
    margins of the chosen gains, and ``feasible``.
    """
    q_des_deg = np.atleast_2d(np.asarray(q_des_deg, float))
    a, b = log_grid(kp1_bounds, coarse_grid[0]), log_grid(kp2_bounds, coarse_grid[1])
    coarse = np.broadcast_to(_pairs(a, b), (q_des_deg.shape[0], a.size * b.size, 2))
    met, mar = evaluate(q_des_deg, coarse, rho, sim, limits, q0_deg)
    if objective not in OBJECTIVES:
        raise ValueError(f"unknown calibration objective {objective!r}; expected one of {OBJECTIVES}")
    i = _best(met, mar, limits, objective, coarse)
    i1, i2 = np.unravel_index(i, (a.size, b.size))
    # second pass: a finer log grid between the coarse neighbours of the best candidate, plus that
    # candidate itself (so the refined choice is never worse than the coarse one, whatever the grid)
    fine = np.empty((q_des_deg.shape[0], refine_grid[0] * refine_grid[1] + 1, 2))
    for p in range(q_des_deg.shape[0]):
        lo1, hi1 = a[max(i1[p] - 1, 0)], a[min(i1[p] + 1, a.size - 1)]
        lo2, hi2 = b[max(i2[p] - 1, 0)], b[min(i2[p] + 1, b.size - 1)]
        fine[p, :-1] = _pairs(log_grid((lo1, hi1), refine_grid[0]), log_grid((lo2, hi2), refine_grid[1]))
        fine[p, -1] = (a[i1[p]], b[i2[p]])
    met, mar = evaluate(q_des_deg, fine, rho, sim, limits, q0_deg)
    j = _best(met, mar, limits, objective, fine)
    take = lambda d: {k: v[np.arange(v.shape[0]), j] for k, v in d.items()}  # noqa: E731
    kp = fine[np.arange(fine.shape[0]), j]
    return {"kp": kp, "kv": pd_gains(kp, rho), **take(met), **take(mar)}
