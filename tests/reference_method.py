"""Test oracles of the paper's method (pdnstudy.method), kept out of the library because no stage uses them:

* ``calibrate``: the one-pass calibration (simulate every candidate at every point, then choose), which the
  pipeline's two-stage sweep and selection (``pdnstudy.method.calibration_sweep``) must equal bit for bit;
* ``in_hull``: whether points lie in a convex hull, by Delaunay triangulation (the oracle of the config check
  that set-points lie inside the training points' hull).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import Delaunay

from pdnstudy.dynamics.controllers import pd_gains
from pdnstudy.dynamics.metrics import constraint_margins
from pdnstudy.dynamics.simulate import Schedule, simulate
from pdnstudy.method.calibration import OBJECTIVES, best_candidate, grid_pairs, log_grid, started


def in_hull(points, hull_points) -> np.ndarray:
    """Whether each of ``points`` (k, 2) lies in the convex hull of ``hull_points`` (m, 2)."""
    return Delaunay(np.asarray(hull_points, float)).find_simplex(np.asarray(points, float)) >= 0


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
    coarse = np.broadcast_to(grid_pairs(a, b), (q_des_deg.shape[0], a.size * b.size, 2))
    met, mar = evaluate(q_des_deg, coarse, rho, sim, limits, q0_deg)
    if objective not in OBJECTIVES:
        raise ValueError(f"unknown calibration objective {objective!r}; expected one of {OBJECTIVES}")
    i = best_candidate(met, mar, limits, objective, coarse)
    i1, i2 = np.unravel_index(i, (a.size, b.size))
    # second pass: a finer log grid between the coarse neighbours of the best candidate, plus that
    # candidate itself (so the refined choice is never worse than the coarse one, whatever the grid)
    fine = np.empty((q_des_deg.shape[0], refine_grid[0] * refine_grid[1] + 1, 2))
    for p in range(q_des_deg.shape[0]):
        lo1, hi1 = a[max(i1[p] - 1, 0)], a[min(i1[p] + 1, a.size - 1)]
        lo2, hi2 = b[max(i2[p] - 1, 0)], b[min(i2[p] + 1, b.size - 1)]
        fine[p, :-1] = grid_pairs(log_grid((lo1, hi1), refine_grid[0]), log_grid((lo2, hi2), refine_grid[1]))
        fine[p, -1] = (a[i1[p]], b[i2[p]])
    met, mar = evaluate(q_des_deg, fine, rho, sim, limits, q0_deg)
    j = best_candidate(met, mar, limits, objective, fine)
    take = lambda d: {k: v[np.arange(v.shape[0]), j] for k, v in d.items()}  # noqa: E731
    kp = fine[np.arange(fine.shape[0]), j]
    return {"kp": kp, "kv": pd_gains(kp, rho), **take(met), **take(mar)}
