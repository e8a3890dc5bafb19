"""The owl-shaped closed trajectory of Section 4.3 / Fig. 8a (our stand-in).

The paper tracks an "owl" interpolated from 200 points over 25 s, but the points
are not published (docs/interpretations.md §10). This module generates a deterministic owl from a
parametric line drawing, resampled uniformly by arc length, so that the
point-to-point set-point steps are even.

The drawing is one continuous closed stroke (a front-facing "horned owl" icon):

* outline: a rounded body flanked by two folded wings (each a lobe hanging
  beside the body, separated from it by a cleft, its tip at the bottom), a
  shoulder notch, a broad head with two pointed ear tufts, and a V-shaped
  crown dipping between the tufts to a point above the eyes;
* feet: two three-toed talon zigzags along the bottom of the body;
* face, hanging off the bottom of the crown's V: two big round eyes, each a
  circle with a concentric pupil (entered and left along a short radial spoke),
  and a diamond beak below and between the eyes, reached along a short ridge.

Short segments (spokes, ridge) are traversed twice, which is invisible in the
drawing. The shape is exactly left-right symmetric about its vertical axis.

``center_xy_m`` is the centre of the bounding box and ``height_m`` its height
(talon tips to ear tips). The defaults keep every point reachable, below the
shoulder and inside q1 in [-60, 0] deg, q2 in [60, 140] deg (the RBF training
grid) for ``l1 = l2 = 0.45 m``: with the defaults (centre (0.20, -0.51) m,
height 0.25 m, width 0.23 m) the owl spans q1 in [-46.9, -13.4] deg and q2 in
[78.8, 126.9] deg, at least 13 deg inside every edge of that box.
"""

from __future__ import annotations

import numpy as np

from pdnstudy.dynamics.model import inverse_kinematics

__all__ = ["interpolated_setpoints", "owl_eye_centers", "owl_joint_path", "owl_outline"]

# Unit drawing: x in about [-0.47, 0.47], y in [0, 1] (talon tips to ear tips).
OWL_EYE_CENTERS = ((-0.13, 0.655), (0.13, 0.655))  # unit coordinates
OWL_EYE_RADIUS = 0.11
_PUPIL_RADIUS = 0.045
_CROWN = (0.0, 0.78)  # bottom of the V between the ear tufts


def _lines(*pts) -> list[np.ndarray]:
    """Straight pieces joining consecutive vertices (every vertex is a corner)."""
    p = np.asarray(pts, float)
    return [p[i:i + 2] for i in range(len(p) - 1)]


def _bezier(p0, p1, p2, p3, n: int = 40) -> np.ndarray:
    t = np.linspace(0.0, 1.0, n)[:, None]
    p0, p1, p2, p3 = (np.asarray(p, float) for p in (p0, p1, p2, p3))
    return (1 - t) ** 3 * p0 + 3 * (1 - t) ** 2 * t * p1 + 3 * (1 - t) * t**2 * p2 + t**3 * p3


def _arc(center, radius: float, a0_deg: float, a1_deg: float, n: int = 72) -> np.ndarray:
    a = np.radians(np.linspace(a0_deg, a1_deg, n))
    return np.asarray(center, float) + radius * np.stack([np.cos(a), np.sin(a)], -1)


def _right_half() -> list[np.ndarray]:
    """Right half of the outline, from the bottom centre up to the crown V."""
    return [
        *_lines((0.0, 0.11), (0.05, 0.11),                        # belly bottom
                (0.06, 0.0), (0.10, 0.08), (0.13, 0.0),           # three talons
                (0.16, 0.08), (0.20, 0.0), (0.21, 0.11),
                (0.25, 0.11)),
        _bezier((0.25, 0.11), (0.30, 0.17), (0.33, 0.30), (0.33, 0.42)),  # body side
        _bezier((0.33, 0.42), (0.36, 0.28), (0.38, 0.15), (0.42, 0.04)),  # wing, inner edge
        _bezier((0.42, 0.04), (0.49, 0.20), (0.48, 0.46), (0.41, 0.57)),  # wing, outer edge
        *_lines((0.41, 0.57), (0.36, 0.62)),                      # shoulder notch
        _bezier((0.36, 0.62), (0.41, 0.69), (0.41, 0.82), (0.34, 0.89)),  # head side
        *_lines((0.34, 0.89), (0.33, 1.0), (0.19, 0.87), _CROWN),  # ear tuft, crown
    ]


def _eye(center) -> list[np.ndarray]:
    """From the crown: spoke, eye circle, pupil circle, back along the spokes."""
    c = np.asarray(center, float)
    d = np.asarray(_CROWN) - c
    a = np.degrees(np.arctan2(d[1], d[0]))
    outer = _arc(c, OWL_EYE_RADIUS, a, a + 360.0)  # counter-clockwise, like the outline
    inner = _arc(c, _PUPIL_RADIUS, a, a + 360.0)
    return [*_lines(_CROWN, outer[0]), outer, *_lines(outer[0], inner[0]), inner,
            *_lines(inner[0], outer[0], _CROWN)]


def _pieces() -> list[np.ndarray]:
    """The whole closed stroke as consecutive pieces in unit coordinates."""
    right = _right_half()
    left = [p[::-1] * np.array([-1.0, 1.0]) for p in right[::-1]]
    beak = _lines(_CROWN, (0.0, 0.60), (-0.045, 0.55), (0.0, 0.46), (0.045, 0.55),
                  (0.0, 0.60), _CROWN)  # ridge down between the eyes, diamond beak
    return [*right, *_eye(OWL_EYE_CENTERS[0]), *_eye(OWL_EYE_CENTERS[1]), *beak, *left]


def _resample(pieces: list[np.ndarray], n_points: int) -> np.ndarray:
    """``n_points`` points along the closed chain of pieces, evenly spaced by arc length.

    Each corner (piece boundary) is snapped to the nearest point of the uniform
    grid (cumulative rounding), so ear tips, talons and the beak stay sharp;
    inside a piece the points are equally spaced by arc length.
    """
    lengths = np.array([np.hypot(*np.diff(p, axis=0).T).sum() for p in pieces])
    edges = np.r_[0.0, np.cumsum(lengths)]
    idx = np.round(edges / edges[-1] * n_points).astype(int)  # grid index of each corner
    out = []
    for p, k0, k1 in zip(pieces, idx[:-1], idx[1:]):
        if k1 <= k0:
            continue  # piece shorter than about half a step: its start corner is skipped
        s = np.r_[0.0, np.cumsum(np.hypot(*np.diff(p, axis=0).T))]
        t = np.arange(k1 - k0) * s[-1] / (k1 - k0)
        out.append(np.stack([np.interp(t, s, p[:, 0]), np.interp(t, s, p[:, 1])], -1))
    return np.concatenate(out)


def _unit_frame() -> tuple[np.ndarray, float]:
    """Bounding-box centre and height of the unit drawing."""
    pts = np.concatenate(_pieces())
    return 0.5 * (pts.min(0) + pts.max(0)), float(np.ptp(pts[:, 1]))


def owl_outline(n_points: int = 200, *, center_xy_m=(0.20, -0.51), height_m=0.25) -> np.ndarray:
    """Owl trajectory in the task plane, shape ``(n_points, 2)`` in m.

    A single closed path (the point after the last is the first; the first
    point is not repeated), equally spaced by arc length, starting at the
    bottom centre of the body. ``center_xy_m`` is the bounding-box centre and
    ``height_m`` the bounding-box height.
    """
    if n_points < 3:
        raise ValueError("n_points must be at least 3")
    unit = _resample(_pieces(), int(n_points))
    mid, span = _unit_frame()
    return np.asarray(center_xy_m, float) + (unit - mid) * (float(height_m) / span)


def owl_eye_centers(*, center_xy_m=(0.20, -0.51), height_m=0.25) -> np.ndarray:
    """Task-plane centres of the two eyes (left, right), shape ``(2, 2)`` in m."""
    mid, span = _unit_frame()
    return np.asarray(center_xy_m, float) + (np.asarray(OWL_EYE_CENTERS) - mid) * (float(height_m) / span)


def owl_joint_path(n_points: int = 200, *, center_xy_m=(0.20, -0.51), height_m=0.25,
                   l1_m: float = 0.45, l2_m: float = 0.45) -> np.ndarray:
    """The owl points in joint space (elbow-up IK), shape ``(n_points, 2)``, radians."""
    xy = owl_outline(n_points, center_xy_m=center_xy_m, height_m=height_m)
    return inverse_kinematics(xy, l1_m, l2_m)


def interpolated_setpoints(points, samples_per_point: int) -> np.ndarray:
    """Set-points moving linearly along the closed path through ``points`` (n, d).

    Returns ``(n * samples_per_point, d)``: sample ``k`` of segment ``i`` is
    ``p_i + (k / samples_per_point) (p_{i+1} - p_i)`` with ``p_n = p_0``, so the
    path starts on the first point and ends one sample short of returning to
    it (a reading of "an owl interpolated from 200 points", Section 4.3).
    """
    p = np.asarray(points, float)
    per = int(samples_per_point)
    if per < 1:
        raise ValueError("samples_per_point must be >= 1")
    frac = (np.arange(per) / per)[None, :, None]
    seg = p[:, None, :] + frac * (np.roll(p, -1, axis=0) - p)[:, None, :]
    return seg.reshape(-1, p.shape[1])
