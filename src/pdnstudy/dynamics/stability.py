"""Numerical check of the Lyapunov argument of Section 3.2, eq. (13)-(17).

``V = ½ q̇ᵀ M(q) q̇ + ½ q̃ᵀ Kp q̃`` must not increase along a PD/PDN
trajectory on the nominal plant; its derivative is ``−q̇ᵀ (Kv + B) q̇`` up to
what Table 1's rounding of C leaves in ``½ q̇ᵀ (Ṁ − 2C) q̇`` (docs/interpretations.md §6) and the
sampled-data (zero-order-hold) effect.

The increase of V is reported relative to ``max(V(0), V_ref)`` where
``V_ref = ½ Σ k_pi (min_step)²`` is V at rest with an error of
``metrics.settling_min_step_deg`` on every joint (``v_reference``): V(0) is the
natural scale, but it is 0 when the set-point equals q(0) and the arm starts at
rest, and the smallest step the study treats as a commanded move is the scale
below which "relative to V(0)" stops meaning anything (the same floor the
settling band uses, docs/interpretations.md §17).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from pdnstudy.dynamics.model import Coefficients, mass_matrix


def lyapunov_V(c: Coefficients, q_rad, qdot_rad_s, q_des_rad, kp) -> np.ndarray:
    """Eq. (13) along a series: arrays ``(..., 2)``; returns ``(...)``."""
    q, w = np.asarray(q_rad, float), np.asarray(qdot_rad_s, float)
    e = np.asarray(q_des_rad, float) - q
    kinetic = 0.5 * np.einsum("...i,...ij,...j->...", w, mass_matrix(c, q), w)
    return kinetic + 0.5 * np.sum(np.asarray(kp, float) * e * e, axis=-1)


def dissipation(c: Coefficients, qdot_rad_s, kv) -> np.ndarray:
    """Eq. (17): ``−q̇ᵀ (Kv + B) q̇``."""
    w = np.asarray(qdot_rad_s, float)
    return -np.sum((np.asarray(kv, float) + np.stack([c.b1, c.b2])) * w * w, axis=-1)


def v_reference(kp, min_step_deg: float) -> float:
    """``½ Σ k_pi (min_step)²`` (J): V of eq. (13) at rest with ``min_step_deg`` of error on each joint."""
    return float(0.5 * np.sum(np.asarray(kp, float)) * np.deg2rad(float(min_step_deg)) ** 2)


def lyapunov_check(c: Coefficients, t_s, q_rad, qdot_rad_s, q_des_rad, kp, kv, *, min_step_deg: float) -> dict:
    """Largest sample-to-sample increase of V and the largest dV/dt.

    Arrays are ``(K+1, 2)`` for one trajectory. ``max_V_increase_rel`` is the
    largest increase divided by ``max(V(0), v_reference(kp, min_step_deg))``
    (finite when V(0) = 0, e.g. a set-point equal to the initial position).
    """
    v = lyapunov_V(c, q_rad, qdot_rad_s, q_des_rad, kp)
    dv = np.diff(v)
    rate = dv / np.diff(t_s)
    scale = max(float(v[0]), v_reference(kp, min_step_deg))
    return {"V0": float(v[0]), "max_V_increase_rel": float(max(dv.max(), 0.0) / scale),
            "dVdt_max": float(rate.max()),
            "dissipation_min": float(dissipation(c, qdot_rad_s, kv).min())}


def lyapunov_table(c: Coefficients, res, gains: dict, controllers, tolerance_rel: float, *,
                   min_step_deg: float) -> pd.DataFrame:
    """``lyapunov_check`` for each PD-type controller of a regulation run (Tanh has another V).

    ``res`` is a ``SimResult`` with series, trajectory ``i`` = ``controllers[i]``; ``gains`` maps a
    controller to ``(kp, kv)``. ``passes``: no sample-to-sample increase of V above
    ``tolerance_rel · max(V(0), V_ref)`` (``min_step_deg`` is ``metrics.settling_min_step_deg``).
    """
    rows = []
    for i, name in enumerate(controllers):
        if name == "Tanh":
            continue  # eq. (13) is the PD/PDN Lyapunov function
        chk = lyapunov_check(c, res.t_s, res.q_rad[:, i], res.qdot_rad_s[:, i], res.q_des_rad[:, i], *gains[name],
                             min_step_deg=min_step_deg)
        rows.append({"controller": name, **chk, "passes": chk["max_V_increase_rel"] <= tolerance_rel})
    return pd.DataFrame(rows)
