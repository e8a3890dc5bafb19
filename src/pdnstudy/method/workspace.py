"""The 100 desired positions of Fig. 1b (our stand-in: they are not published).

A ``grid[0] x grid[1]`` grid in joint space (degrees) mapped to the Cartesian
workspace; a checkerboard split gives 50 training and 50 held-out points
spread evenly over it. Every point must lie below the shoulder (y < 0), where
eq. (10) and the paper's workspace (Fig. 1b) apply.

Two readings of what Section 4.1 leaves open ("selecting 50 of the 100 desired
positions shown in Fig. 1b"; Fig. 1b looks scattered):

* ``layout="scatter"``: one point drawn uniformly inside each cell of the
  ``grid`` partition of the joint-range box (a seeded, stratified scatter that
  still covers the box);
* ``split="random"``: a seeded random half of the points is the training set.

Both draw from ``SeedSequence(seed, spawn_key=(3, k))`` (k = 0 layout, 1 split),
so the layout and the split are independent streams of the one config seed.
"""

from __future__ import annotations

import numpy as np

from pdnstudy.dynamics.model import forward_kinematics

WORKSPACE_STREAM = 3  # spawn-key entry reserved for the workspace layout and split
LAYOUTS = ("grid", "scatter")
SPLITS = ("checkerboard", "random")


def _rng(seed, k: int) -> np.random.Generator:
    if seed is None:
        raise ValueError("a seeded workspace layout or split needs the config seed "
                         "(pass the seed section to the stage)")
    return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(WORKSPACE_STREAM, k)))


def grid_points(q1_range_deg, q2_range_deg, grid, l_m, *, layout: str = "grid", split: str = "checkerboard",
                seed: int | None = None) -> dict:
    """Desired positions in joint space: grid nodes or a stratified scatter.

    ``layout="grid"``: the nodes of a ``grid`` joint-space grid spanning the
    ranges; ``"scatter"``: one uniform point in each cell of the ``grid``
    partition of the box. ``split="checkerboard"``: training points alternate
    over the grid (cell) indices; ``"random"``: a seeded random
    ``ceil(n/2)`` of the points. ``seed`` (the config seed) is needed by the
    seeded options. Returns a dict of arrays: ``point_id`` (n,), ``q_des_deg``
    (n, 2), ``xy_m`` (n, 2), ``train`` (n,) bool. Raises ``ValueError`` if a
    point is not below the shoulder.
    """
    if layout not in LAYOUTS or split not in SPLITS:
        raise ValueError(f"unknown workspace layout/split {layout!r}/{split!r}; expected {LAYOUTS} / {SPLITS}")
    n1, n2 = int(grid[0]), int(grid[1])
    i1, i2 = np.meshgrid(np.arange(n1), np.arange(n2), indexing="ij")
    if layout == "grid":
        q1 = np.linspace(q1_range_deg[0], q1_range_deg[1], n1)
        q2 = np.linspace(q2_range_deg[0], q2_range_deg[1], n2)
        g1, g2 = np.meshgrid(q1, q2, indexing="ij")
        q_des = np.stack([g1.ravel(), g2.ravel()], -1)
    else:
        lo = np.array([q1_range_deg[0], q2_range_deg[0]], float)
        width = (np.array([q1_range_deg[1], q2_range_deg[1]], float) - lo) / np.array([n1, n2])
        cell = np.stack([i1.ravel(), i2.ravel()], -1)
        q_des = lo + (cell + _rng(seed, 0).random(cell.shape)) * width
    if split == "checkerboard":
        train = ((i1 + i2) % 2 == 0).ravel()
    else:
        n = n1 * n2
        train = np.zeros(n, bool)
        train[_rng(seed, 1).permutation(n)[: (n + 1) // 2]] = True
    xy = forward_kinematics(np.deg2rad(q_des), l_m[0], l_m[1])
    above = xy[:, 1] >= 0
    if above.any():
        bad = q_des[np.flatnonzero(above)[0]]
        raise ValueError(
            f"workspace point q = ({bad[0]:.1f}, {bad[1]:.1f}) deg is not below the shoulder (y >= 0); "
            "narrow workspace.q1_range_deg / q2_range_deg")
    return {"point_id": np.arange(q_des.shape[0]), "q_des_deg": q_des, "xy_m": xy, "train": train}


def workspace_points(cfg: dict) -> dict:
    """:func:`grid_points` with every option from the config (``workspace``, ``plant.l_m``, ``seed``).

    ``seed`` is only needed (and only read) by the seeded layout and split, so a stage given
    just the ``workspace`` and ``plant`` sections still builds the default grid.
    """
    ws = cfg["workspace"]
    return grid_points(ws["q1_range_deg"], ws["q2_range_deg"], ws["grid"], cfg["plant"]["l_m"],
                       layout=ws["layout"], split=ws["split"], seed=cfg.get("seed"))
