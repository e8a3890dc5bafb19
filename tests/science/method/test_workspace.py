"""Tests for pdnstudy.method.workspace: the 100 desired positions of Fig. 1b (docs/interpretations.md §10),
the checkerboard split, reachability, and the convex-hull check of the set-points."""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.spatial import ConvexHull

from pdnstudy.dynamics.model import inverse_kinematics
from pdnstudy.method import workspace as W
from reference_method import in_hull

CONFIG = Path(__file__).resolve().parents[3] / "config" / "config.yaml"


@pytest.fixture(scope="module")
def cfg():
    with open(CONFIG) as fh:
        return yaml.safe_load(fh)


@pytest.fixture(scope="module")
def pts(cfg):
    ws = cfg["workspace"]
    return W.grid_points(ws["q1_range_deg"], ws["q2_range_deg"], ws["grid"], cfg["plant"]["l_m"])


def test_counts_and_split(pts):
    assert pts["q_des_deg"].shape == (100, 2) and pts["xy_m"].shape == (100, 2)
    np.testing.assert_array_equal(pts["point_id"], np.arange(100))
    assert pts["train"].dtype == bool
    assert pts["train"].sum() == 50 and (~pts["train"]).sum() == 50
    # distinct points
    assert len(np.unique(pts["q_des_deg"], axis=0)) == 100


def test_grid_spans_configured_ranges(cfg, pts):
    ws = cfg["workspace"]
    q = pts["q_des_deg"]
    np.testing.assert_allclose(np.unique(q[:, 0]), np.linspace(*ws["q1_range_deg"], ws["grid"][0]))
    np.testing.assert_allclose(np.unique(q[:, 1]), np.linspace(*ws["q2_range_deg"], ws["grid"][1]))


def test_points_reachable_and_below_shoulder(cfg, pts):
    l1, l2 = cfg["plant"]["l_m"]
    q = np.deg2rad(pts["q_des_deg"])
    # forward kinematics typed in independently (q1 from the downward vertical)
    x = l1 * np.sin(q[:, 0]) + l2 * np.sin(q[:, 0] + q[:, 1])
    y = -l1 * np.cos(q[:, 0]) - l2 * np.cos(q[:, 0] + q[:, 1])
    np.testing.assert_allclose(pts["xy_m"], np.column_stack([x, y]), atol=1e-14)
    assert np.all(pts["xy_m"][:, 1] < 0)
    back = np.rad2deg(inverse_kinematics(pts["xy_m"], l1, l2))
    np.testing.assert_allclose(back, pts["q_des_deg"], atol=1e-9)
    r = np.hypot(x, y)
    assert np.all(r <= l1 + l2) and np.all(r > abs(l1 - l2))


def test_setpoints_inside_training_hull(cfg, pts):
    train = pts["q_des_deg"][pts["train"]]
    sps = np.array(cfg["montecarlo"]["setpoints_deg"] + [cfg["regulation"]["setpoint_deg"],
                                                          cfg["disturbance"]["setpoint_deg"]], float)
    assert np.all(in_hull(sps, train))
    # independent oracle: the hull's facet inequalities A x + b <= 0
    hull = ConvexHull(train)
    assert np.all(sps @ hull.equations[:, :2].T + hull.equations[:, 2] <= 1e-12)
    far = np.array([[200.0, 200.0], [-70.0 - 1.0, 100.0], [0.0, 300.0]])
    assert not in_hull(far, train).any()


def test_in_hull_against_facet_inequalities():
    rng = np.random.default_rng(2)
    hull_pts = rng.normal(size=(25, 2))
    q = rng.uniform(-3, 3, (500, 2))
    eq = ConvexHull(hull_pts).equations
    inside = np.all(q @ eq[:, :2].T + eq[:, 2] <= 0, axis=1)
    np.testing.assert_array_equal(in_hull(q, hull_pts), inside)
    assert inside.any() and (~inside).any()


def test_checkerboard_alternates(cfg, pts):
    n1, n2 = cfg["workspace"]["grid"]
    t = pts["train"].reshape(n1, n2)   # row-major: q1 index, q2 index
    q = pts["q_des_deg"].reshape(n1, n2, 2)
    assert np.all(np.diff(q[:, :, 0], axis=0) > 0) and np.all(np.diff(q[:, :, 1], axis=1) > 0)
    # no two training points (and no two held-out points) are grid neighbours
    assert not np.any(t[1:, :] & t[:-1, :]) and not np.any(t[:, 1:] & t[:, :-1])
    assert not np.any(~t[1:, :] & ~t[:-1, :]) and not np.any(~t[:, 1:] & ~t[:, :-1])
    assert t[0, 0]  # the first corner is a training point


def test_range_reaching_above_shoulder_raises(cfg):
    # q = (100°, 50°): y = -0.45 cos 100° - 0.45 cos 150° > 0
    l1, l2 = cfg["plant"]["l_m"]
    assert -l1 * math.cos(math.radians(100)) - l2 * math.cos(math.radians(150)) > 0
    with pytest.raises(ValueError, match="not below the shoulder"):
        W.grid_points([-70.0, 100.0], [50.0, 150.0], [10, 10], cfg["plant"]["l_m"])
