"""The paper's two-link arm (Table 1, eq. 1-2 and eq. 10), vectorized.

Conventions (docs/interpretations.md §3-§7):

* Joint angles are in radians inside the dynamics; ``q1`` is measured from the
  downward vertical, ``q2`` relative to link 1 (Fig. 1a). At ``q = 0`` the arm
  hangs straight down and ``g(q) = 0``.
* The lumped coefficients of Table 1 are the model. ``Coefficients`` holds them
  as fields that may be scalars or arrays of shape ``(N,)`` (one plant per
  trajectory, as the Monte Carlo needs).
* Table 1's ``C(q, q̇)`` is not a Christoffel factorization; only the vector
  ``C(q, q̇) q̇`` is physical, so only that vector is exposed.
* ``PhysicalParams`` is a set of link masses, lengths and inertias that
  reproduces Table 1 to its printed precision (docs/interpretations.md §7); it is used for an
  independent Lagrangian check and for the physically consistent Monte Carlo.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np

COEFFICIENT_NAMES = (
    "m11_const", "m11_cos", "m12_const", "m12_cos", "m22",
    "c11", "c12", "c21", "g1", "g2", "b1", "b2",
)


@dataclass(frozen=True)
class Coefficients:
    """Lumped Table 1 coefficients of one plant or of a batch of plants.

    ``M(q) = [[m11_const + m11_cos cos q2, m12_const + m12_cos cos q2],
    [m12_const + m12_cos cos q2, m22]]`` (kg m²);
    ``C(q, q̇) = [[-c11 sin q2 q̇2, -c12 sin q2 q̇2], [c21 sin q2 q̇1, 0]]``;
    ``g(q) = gravity_mps2 [g1 sin q1 + g2 sin(q1 + q2), g2 sin(q1 + q2)]``
    (g1, g2 in kg m); ``B = diag(b1, b2)`` (N m s/rad).

    There are no defaults: the paper's values live in ``config/config.yaml``
    (``plant.coefficients``, ``plant.gravity_mps2``); build the nominal plant
    with ``config.nominal_coefficients``.
    """

    m11_const: float | np.ndarray
    m11_cos: float | np.ndarray
    m12_const: float | np.ndarray
    m12_cos: float | np.ndarray
    m22: float | np.ndarray
    c11: float | np.ndarray
    c12: float | np.ndarray
    c21: float | np.ndarray
    g1: float | np.ndarray
    g2: float | np.ndarray
    b1: float | np.ndarray
    b2: float | np.ndarray
    gravity_mps2: float

    @classmethod
    def from_mapping(cls, values: dict) -> Coefficients:
        """Build from a config mapping (unknown keys are an error)."""
        known = {f.name for f in fields(cls)}
        unknown, missing = set(values) - known, known - set(values)
        if unknown:
            raise ValueError(f"unknown plant coefficient(s): {sorted(unknown)}")
        if missing:
            raise ValueError(f"missing plant coefficient(s): {sorted(missing)}")
        return cls(**{k: (np.asarray(v, float) if np.ndim(v) else float(v)) for k, v in values.items()})

    def stacked(self) -> np.ndarray:
        """Coefficients as an array ``(..., 12)`` in ``COEFFICIENT_NAMES`` order."""
        return np.stack(np.broadcast_arrays(*[np.asarray(getattr(self, n), float) for n in COEFFICIENT_NAMES]), axis=-1)

    @classmethod
    def from_stacked(cls, arr: np.ndarray, gravity_mps2: float) -> Coefficients:
        """Inverse of ``stacked``; ``gravity_mps2`` is not part of the stack."""
        arr = np.asarray(arr, float)
        return cls(**{n: arr[..., i] for i, n in enumerate(COEFFICIENT_NAMES)}, gravity_mps2=gravity_mps2)


@dataclass(frozen=True)
class PhysicalParams:
    """Link parameters that reproduce Table 1 (docs/interpretations.md §7).

    Lengths in m, masses in kg, ``lc*`` distance of the link's centre of mass
    from its proximal joint (m), ``I*`` inertia about the centre of mass (kg m²).
    No defaults: build it from the config with ``config.physical_params``
    (``plant.physical``, ``plant.l_m``, ``plant.coefficients.b1/b2``, ``plant.gravity_mps2``).
    """

    l1_m: float | np.ndarray
    l2_m: float | np.ndarray
    m1_kg: float | np.ndarray
    lc1_m: float | np.ndarray
    I1_kgm2: float | np.ndarray
    m2_kg: float | np.ndarray
    lc2_m: float | np.ndarray
    I2_kgm2: float | np.ndarray
    b1: float | np.ndarray
    b2: float | np.ndarray
    gravity_mps2: float

    def coefficients(self) -> Coefficients:
        """Lumped coefficients of the Lagrangian model of this arm.

        ``M11 = m1 lc1² + m2 (l1² + lc2²) + I1 + I2 + 2 m2 l1 lc2 cos q2``,
        ``M12 = m2 lc2² + I2 + m2 l1 lc2 cos q2``, ``M22 = m2 lc2² + I2``; the
        Christoffel form gives ``c11 = 2 m2 l1 lc2`` and ``c12 = c21 = m2 l1 lc2``;
        ``g1 = m1 lc1 + m2 l1``, ``g2 = m2 lc2``.
        """
        h = self.m2_kg * self.l1_m * self.lc2_m
        m22 = self.m2_kg * self.lc2_m**2 + self.I2_kgm2
        return Coefficients(
            m11_const=self.m1_kg * self.lc1_m**2 + self.m2_kg * (self.l1_m**2 + self.lc2_m**2)
            + self.I1_kgm2 + self.I2_kgm2,
            m11_cos=2 * h, m12_const=m22, m12_cos=h, m22=m22,
            c11=2 * h, c12=h, c21=h,
            g1=self.m1_kg * self.lc1_m + self.m2_kg * self.l1_m, g2=self.m2_kg * self.lc2_m,
            b1=self.b1, b2=self.b2, gravity_mps2=self.gravity_mps2,
        )


# --- dynamics, eq. (1) ------------------------------------------------------

def mass_matrix(c: Coefficients, q: np.ndarray) -> np.ndarray:
    """Inertia matrix M(q) of Table 1, shape ``(..., 2, 2)`` for ``q`` of shape ``(..., 2)``."""
    cos2 = np.cos(np.asarray(q, float)[..., 1])
    m11 = c.m11_const + c.m11_cos * cos2
    m12 = c.m12_const + c.m12_cos * cos2
    m22 = np.broadcast_to(c.m22, m11.shape)
    return np.stack([np.stack([m11, m12], -1), np.stack([m12, m22], -1)], -2)


def coriolis_vector(c: Coefficients, q: np.ndarray, qdot: np.ndarray) -> np.ndarray:
    """The vector ``C(q, q̇) q̇`` of Table 1 (N m), shape ``(..., 2)``."""
    sin2 = np.sin(np.asarray(q, float)[..., 1])
    w1, w2 = np.asarray(qdot, float)[..., 0], np.asarray(qdot, float)[..., 1]
    return np.stack([-c.c11 * sin2 * w1 * w2 - c.c12 * sin2 * w2 * w2, c.c21 * sin2 * w1 * w1], -1)


def gravity_torque(c: Coefficients, q: np.ndarray) -> np.ndarray:
    """Gravity vector g(q) of Table 1 / eq. (2) (N m), shape ``(..., 2)``."""
    q = np.asarray(q, float)
    g2 = c.gravity_mps2 * c.g2 * np.sin(q[..., 0] + q[..., 1])
    return np.stack([c.gravity_mps2 * c.g1 * np.sin(q[..., 0]) + g2, g2], -1)


def friction_torque(c: Coefficients, qdot: np.ndarray) -> np.ndarray:
    """Viscous friction ``f(q̇) = B q̇`` (N m)."""
    qdot = np.asarray(qdot, float)
    return np.stack([c.b1 * qdot[..., 0], c.b2 * qdot[..., 1]], -1)


def forward_dynamics(c: Coefficients, q: np.ndarray, qdot: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """Joint accelerations from eq. (1): ``q̈ = M⁻¹ (τ − C q̇ − g − B q̇)``."""
    rhs = np.asarray(tau, float) - coriolis_vector(c, q, qdot) - gravity_torque(c, q) - friction_torque(c, qdot)
    return np.linalg.solve(mass_matrix(c, q), rhs[..., None])[..., 0]


# --- kinematics, Fig. 1a and eq. (10) ---------------------------------------

def forward_kinematics(q: np.ndarray, l1_m: float, l2_m: float) -> np.ndarray:
    """End-effector position ``(x, y)`` in m; y points up, the shoulder is the origin."""
    q = np.asarray(q, float)
    q12 = q[..., 0] + q[..., 1]
    x = l1_m * np.sin(q[..., 0]) + l2_m * np.sin(q12)
    y = -l1_m * np.cos(q[..., 0]) - l2_m * np.cos(q12)
    return np.stack([x, y], -1)


def inverse_kinematics(xy: np.ndarray, l1_m: float, l2_m: float) -> np.ndarray:
    """Elbow-up inverse kinematics with atan2 (docs/interpretations.md §5), radians.

    Equals eq. (10) wherever eq. (10) applies (targets below the shoulder,
    ``y < 0``) and is valid everywhere else in the annulus
    ``|l1 − l2| < r ≤ l1 + l2``. Raises ``ValueError`` naming the first
    unreachable target and the reachable radius.
    """
    xy = np.asarray(xy, float)
    r2 = xy[..., 0] ** 2 + xy[..., 1] ** 2
    r = np.sqrt(r2)
    r_max, r_min = l1_m + l2_m, abs(l1_m - l2_m)
    bad = (r > r_max * (1 + 1e-12)) | (r <= r_min + 1e-12) | ~np.isfinite(r)
    if np.any(bad):
        target = xy.reshape(-1, 2)[np.flatnonzero(bad)[0]]
        raise ValueError(
            f"target (x, y) = ({target[0]:.4g}, {target[1]:.4g}) m is unreachable: its radius "
            f"{np.hypot(*target):.4g} m is outside the reachable annulus ({r_min:.4g}, {r_max:.4g}] m"
        )
    cos_q2 = np.clip((r2 - l1_m**2 - l2_m**2) / (2 * l1_m * l2_m), -1.0, 1.0)
    q2 = np.arccos(cos_q2)
    q1 = np.arctan2(xy[..., 0], -xy[..., 1]) - np.arctan2(l2_m * np.sin(q2), l1_m + l2_m * cos_q2)
    return np.stack([q1, q2], -1)


# --- tuning rule, eq. (6)-(7) ------------------------------------------------

def tuning_rule_kp(tau_max_Nm: np.ndarray, kg_Nm: np.ndarray, initial_error_rad: np.ndarray) -> np.ndarray:
    """Upper bound on k_pi from eq. (6): ``(τ_i^max − k_gi) / |q̃_i(0)|``."""
    return (np.asarray(tau_max_Nm, float) - np.asarray(kg_Nm, float)) / np.abs(np.asarray(initial_error_rad, float))


def perturbed(c: Coefficients, factors: np.ndarray) -> Coefficients:
    """Multiply each coefficient by a factor, ``factors`` shape ``(N, 12)`` in ``COEFFICIENT_NAMES`` order."""
    factors = np.asarray(factors, float)
    scaled = {n: np.asarray(getattr(c, n), float) * factors[..., i] for i, n in enumerate(COEFFICIENT_NAMES)}
    return replace(c, **scaled)
