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


def grid_pairs(a, b) -> np.ndarray:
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


def best_candidate(metrics, margins, limits, objective: str = "min_L2", kp=None) -> np.ndarray:
    """Index of the best candidate per point (P,): feasible with the least ``objective``, else least violation."""
    viol = violation(margins, limits)
    score = np.where(margins["feasible"], objective_score(objective, metrics, kp), np.inf)
    best_feasible = np.argmin(score, axis=1)
    best_violation = np.argmin(viol, axis=1)
    return np.where(np.isfinite(score.min(axis=1)), best_feasible, best_violation)


