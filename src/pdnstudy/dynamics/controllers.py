"""The three regulators compared in the paper, as pure torque laws.

* PD of Takegaki–Arimoto, eq. (5): ``τ = Kp q̃ − Kv q̇ + g(q)``.
* Tanh, eq. (18) read as docs/interpretations.md §2 says: ``τ = Kp tanh(q̃) − Kv tanh(q̇) + g(q)``
  (printed literally, ``tanh(k_pi)`` would make every gain ≈ 1); with config
  ``controllers.tanh.velocity: linear`` the law ``"tanh_p"``, ``τ = Kp tanh(q̃) − Kv q̇ + g(q)`` (the
  printed (18) leaves ``q̇`` outside the tanh).
* PDN, eq. (8) with ``q̃`` in place of the misprinted ``q̈`` (docs/interpretations.md §1): the PD
  law whose gains ``Kp(q_d) = diag{k_pi(q_d)}``, ``Kv = diag{ρ_i k_pi(q_d)}``
  come from a gain map evaluated at the desired position.

Every law compensates gravity with its own nominal model ``g_nom`` (Table 1),
whatever the plant's perturbed parameters are.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

LAWS = ("pd", "tanh", "tanh_p")
#: Per law, whether it saturates (``tanh``) its error input and its velocity input.
SATURATED_INPUTS = {"pd": (False, False), "tanh": (True, True), "tanh_p": (True, False)}
#: ``controllers.tanh.velocity`` -> the Tanh controller's law.
TANH_LAWS = {"saturated": "tanh", "linear": "tanh_p"}
CONTROLLERS = ("PD", "Tanh", "PDN")  # the compared controllers, in the order of every table and array


def pd_torque(err_rad, qdot_rad_s, kp, kv, g_nom_Nm):
    """Eq. (5) / eq. (8): ``Kp q̃ − Kv q̇ + g(q)``."""
    return kp * err_rad - kv * qdot_rad_s + g_nom_Nm


def tanh_torque(err_rad, qdot_rad_s, kp, kv, g_nom_Nm):
    """Eq. (18) as docs/interpretations.md §2 reads it: ``Kp tanh(q̃) − Kv tanh(q̇) + g(q)``."""
    return kp * np.tanh(err_rad) - kv * np.tanh(qdot_rad_s) + g_nom_Nm


def tanh_p_torque(err_rad, qdot_rad_s, kp, kv, g_nom_Nm):
    """Eq. (18) with the velocity term outside the tanh: ``Kp tanh(q̃) − Kv q̇ + g(q)``."""
    return kp * np.tanh(err_rad) - kv * qdot_rad_s + g_nom_Nm


TORQUE_LAWS = {"pd": pd_torque, "tanh": tanh_torque, "tanh_p": tanh_p_torque}


def saturate_torque(tau_Nm, tau_max_Nm):
    """Clip torques at ±τmax; returns the clipped torques and a mask of clipped entries."""
    clipped = np.clip(tau_Nm, -tau_max_Nm, tau_max_Nm)
    return clipped, clipped != tau_Nm


def pd_gains(kp, rho):
    """Derivative gains from eq. (7), ``k_vi = ρ_i k_pi``."""
    return np.asarray(kp, float) * np.asarray(rho, float)


def pdn_gains(kp_map: Callable[[np.ndarray], np.ndarray], q_des_deg: np.ndarray, rho) -> tuple[np.ndarray, np.ndarray]:
    """PDN gains (eq. 8-9) at desired positions ``q_des_deg`` (…, 2), degrees.

    ``kp_map`` maps desired joint positions in degrees to ``(…, 2)`` proportional
    gains (an RBF network, or any callable). Returns ``(kp, kv)``.
    """
    kp = np.asarray(kp_map(np.asarray(q_des_deg, float)), float)
    if np.any(kp <= 0):
        raise ValueError("the gain map returned k_p <= 0; stability (Section 3.2) needs k_p > 0")
    return kp, pd_gains(kp, rho)
