"""Tests for pdnstudy.method.owl: the deterministic stand-in for the Fig. 8a owl."""

import numpy as np
import pytest

from pdnstudy.dynamics.model import forward_kinematics, inverse_kinematics
from pdnstudy.method import owl

L1 = L2 = 0.45
CENTER, HEIGHT = (0.20, -0.51), 0.25  # the documented defaults


def _steps(p):
    """Lengths of all n steps of the closed path, the closing step last."""
    return np.hypot(*np.diff(np.vstack([p, p[:1]]), axis=0).T)


def _winding(p, c):
    """Winding number of the closed polygon ``p`` around the point ``c``."""
    a = np.arctan2(p[:, 1] - c[1], p[:, 0] - c[0])
    da = np.diff(np.r_[a, a[0]])
    return int(round(np.sum((da + np.pi) % (2 * np.pi) - np.pi) / (2 * np.pi)))


def _dist_to_closed_polyline(pts, poly):
    """Distance of each point in ``pts`` to the closed polyline ``poly``."""
    a, b = poly, np.roll(poly, -1, axis=0)
    ab = b - a
    t = np.einsum("pij,ij->pi", pts[:, None, :] - a[None], ab) / np.maximum(np.sum(ab**2, 1), 1e-300)
    proj = a[None] + np.clip(t, 0, 1)[..., None] * ab[None]
    return np.min(np.linalg.norm(pts[:, None, :] - proj, axis=-1), axis=1)


@pytest.mark.parametrize("n", [200, 120])
def test_count_closure_and_even_spacing(n):
    p = owl.owl_outline(n)
    assert p.shape == (n, 2)
    assert np.all(np.isfinite(p))
    steps = _steps(p)
    med = np.median(steps)
    assert not np.allclose(p[0], p[-1])          # first point not repeated
    assert steps[-1] <= 3 * med                  # closing step is an ordinary step
    assert steps.max() < 3 * med                 # no big jumps anywhere
    assert steps.min() > 0.2 * med               # no near-duplicate points
    # retraced spokes/ridge may revisit a point, but only a few, never consecutively
    assert len(np.unique(np.round(p, 12), axis=0)) > 0.8 * n


def test_deterministic():
    np.testing.assert_array_equal(owl.owl_outline(), owl.owl_outline())
    np.testing.assert_array_equal(owl.owl_joint_path(200), owl.owl_joint_path(200))


def test_defaults_frame_and_size():
    p = owl.owl_outline()
    np.testing.assert_array_equal(p, owl.owl_outline(200, center_xy_m=CENTER, height_m=HEIGHT))
    np.testing.assert_allclose(0.5 * (p.min(0) + p.max(0)), CENTER, atol=1e-9)
    assert np.ptp(p[:, 1]) == pytest.approx(HEIGHT, rel=1e-9)
    assert np.ptp(p[:, 1]) >= 0.15
    assert 0.6 * HEIGHT < np.ptp(p[:, 0]) < 1.2 * HEIGHT


@pytest.mark.parametrize("n", [200, 120])
def test_region_reachable_below_shoulder_inside_training_box(n):
    p = owl.owl_outline(n)
    assert np.all(p[:, 1] < 0)
    r = np.hypot(p[:, 0], p[:, 1])
    assert np.all((r > abs(L1 - L2)) & (r < L1 + L2))
    q = np.degrees(owl.owl_joint_path(n, center_xy_m=CENTER, height_m=HEIGHT, l1_m=L1, l2_m=L2))
    margin = 5.0
    assert np.all((q[:, 0] >= -60 + margin) & (q[:, 0] <= 0 - margin)), (q[:, 0].min(), q[:, 0].max())
    assert np.all((q[:, 1] >= 60 + margin) & (q[:, 1] <= 140 - margin)), (q[:, 1].min(), q[:, 1].max())


def test_joint_path_round_trips_through_kinematics():
    p = owl.owl_outline(200)
    q = owl.owl_joint_path(200, center_xy_m=CENTER, height_m=HEIGHT, l1_m=L1, l2_m=L2)
    np.testing.assert_allclose(forward_kinematics(q, L1, L2), p, atol=1e-12)
    np.testing.assert_allclose(q, inverse_kinematics(p, L1, L2))
    assert np.all((q[:, 1] > 0) & (q[:, 1] < np.pi))  # elbow-up branch


@pytest.mark.parametrize("n", [200, 120])
def test_left_right_symmetric(n):
    p = owl.owl_outline(n)
    mirrored = p * [-1, 1] + [2 * CENTER[0], 0]
    d = _dist_to_closed_polyline(mirrored, p)
    assert d.max() < 0.02 * HEIGHT, d.max()


@pytest.mark.parametrize("n", [200, 120])
def test_two_eye_loops(n):
    p = owl.owl_outline(n)
    eyes = owl.owl_eye_centers()
    assert eyes[0, 0] < CENTER[0] < eyes[1, 0]
    np.testing.assert_allclose(eyes[0, 1], eyes[1, 1])
    belly = np.array([CENTER[0], CENTER[1] - 0.2 * HEIGHT])
    assert _winding(p, belly) == 1                    # inside the outline only
    eye_r = owl.OWL_EYE_RADIUS * HEIGHT               # unit drawing is 1 tall
    for c in eyes:
        assert _winding(p, c) == 3                    # outline + eye circle + pupil
        d = np.hypot(*(p - c).T)
        assert np.sum(np.abs(d - eye_r) < 0.1 * eye_r) >= 8   # a ring of points on the eye
        assert np.sum(d < 0.6 * eye_r) >= 3                    # and a pupil inside it


def test_ear_tufts_and_feet():
    p = owl.owl_outline(200)
    x, y = p[:, 0] - CENTER[0], p[:, 1] - CENTER[1]
    top = y.max()
    # two tuft tips, one on each side, well above the crown between them
    assert np.any((x < -0.15 * HEIGHT) & (y > top - 0.01 * HEIGHT))
    assert np.any((x > 0.15 * HEIGHT) & (y > top - 0.01 * HEIGHT))
    assert y[np.abs(x) < 0.1 * HEIGHT].max() < top - 0.15 * HEIGHT
    # talon tips: several separate local minima along the bottom edge
    low = y < y.min() + 0.02 * HEIGHT
    assert np.sum(low & (np.abs(x) < 0.25 * HEIGHT)) >= 6


def test_rejects_too_few_points():
    with pytest.raises(ValueError):
        owl.owl_outline(2)
