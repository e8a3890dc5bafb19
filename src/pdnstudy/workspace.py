"""The 100 desired positions of Fig. 1b (our stand-in: they are not published).

A ``grid[0] x grid[1]`` grid in joint space (degrees) mapped to the Cartesian
workspace; a checkerboard split gives 50 training and 50 held-out points
spread evenly over it. Every point must lie below the shoulder (y < 0), where
eq. (10) and the paper's workspace (Fig. 1b) apply.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import Delaunay

from .model import forward_kinematics


def grid_points(q1_range_deg, q2_range_deg, grid, l_m) -> dict:
    """Desired positions on a joint-space grid.

    Returns a dict of arrays: ``point_id`` (n,), ``qd_deg`` (n, 2), ``xy_m``
    (n, 2), ``train`` (n,) bool (checkerboard). Raises ``ValueError`` if a point
    is not below the shoulder.
    """
    n1, n2 = int(grid[0]), int(grid[1])
    q1 = np.linspace(q1_range_deg[0], q1_range_deg[1], n1)
    q2 = np.linspace(q2_range_deg[0], q2_range_deg[1], n2)
    g1, g2 = np.meshgrid(q1, q2, indexing="ij")
    qd = np.stack([g1.ravel(), g2.ravel()], -1)
    i1, i2 = np.meshgrid(np.arange(n1), np.arange(n2), indexing="ij")
    train = ((i1 + i2) % 2 == 0).ravel()
    xy = forward_kinematics(np.deg2rad(qd), l_m[0], l_m[1])
    above = xy[:, 1] >= 0
    if above.any():
        bad = qd[np.flatnonzero(above)[0]]
        raise ValueError(
            f"workspace point q = ({bad[0]:.1f}, {bad[1]:.1f}) deg is not below the shoulder (y >= 0); "
            "narrow workspace.q1_range_deg / q2_range_deg")
    return {"point_id": np.arange(qd.shape[0]), "qd_deg": qd, "xy_m": xy, "train": train}


def in_hull(points, hull_points) -> np.ndarray:
    """Whether each of ``points`` (k, 2) lies in the convex hull of ``hull_points`` (m, 2)."""
    return Delaunay(np.asarray(hull_points, float)).find_simplex(np.asarray(points, float)) >= 0
