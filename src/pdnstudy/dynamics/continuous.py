"""The regulation in continuous time: the same torque laws without the sampler, by a variable-step solver.

The study's loop is sampled (``pdnstudy.dynamics.simulate``: the torque is held over each 2.5 ms period, Section
4.3), so its "initial" torque of Fig. 4 is the law at t = 0. The paper ran "Matlab simulations" (abstract)
and does not say whether its loop was sampled; a continuous-time model integrated by a variable-step
solver plots its first point after t = 0 at the solver's first step. Config
``definitions.torque_instant: continuous_step`` (``pdnstudy.dynamics.metric_bank``) reads the torques of Fig. 4
there: at the first step of :func:`scipy.integrate.solve_ivp` (``regulation.continuous``: its method and
tolerances, by default ``RK45`` with MATLAB ``ode45``'s default tolerances ``RelTol = 1e-3``,
``AbsTol = 1e-6``; scipy's own initial-step rule, not ode45's, which also plots ``Refine`` points inside
its first step), the peak the signed largest torque over the solver's steps after t = 0.

The largest torque over the first sample period is not a reading of its own: from rest the law's torque
falls off from t = 0 in continuous time as in the sampled loop, so it is the first sample's torque.

Eq. (1) is :func:`pdnstudy.dynamics.model.forward_dynamics`; the laws are
``pdnstudy.dynamics.controllers.TORQUE_LAWS`` with the controller's own gravity model, clipped at
``plant.tau_max_Nm`` when ``simulation.saturate_torque``.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from pdnstudy.dynamics.controllers import TORQUE_LAWS, saturate_torque
from pdnstudy.dynamics.metrics import signed_peak
from pdnstudy.dynamics.model import Coefficients, forward_dynamics, gravity_torque


def torque_law(law: str, nominal: Coefficients, q_des_rad, kp, kv, tau_max_Nm=None):
    """``τ(y)`` of state ``y = (q1, q2, q̇1, q̇2)`` (…, 4): the law at the state, clipped at ``tau_max_Nm``
    when it is given."""
    q_des, kp, kv = (np.asarray(a, float) for a in (q_des_rad, kp, kv))

    def tau(y):
        y = np.asarray(y, float)
        q, w = y[..., :2], y[..., 2:]
        t = TORQUE_LAWS[law](q_des - q, w, kp, kv, gravity_torque(nominal, q))
        return t if tau_max_Nm is None else saturate_torque(t, np.asarray(tau_max_Nm, float))[0]
    return tau


def solve(plant: Coefficients, tau, q0_rad, qdot0_rad_s, t_end_s: float, *, method: str, rtol: float,
          atol: float):
    """Eq. (1) under the continuous law ``tau`` from ``(q0, q̇0)`` over ``[0, t_end_s]``: the solver's
    result (``dense_output``)."""
    def rhs(_t, y):
        return np.concatenate([y[2:], forward_dynamics(plant, y[:2], y[2:], tau(y))])
    y0 = np.concatenate([np.asarray(q0_rad, float), np.asarray(qdot0_rad_s, float)])
    sol = solve_ivp(rhs, (0.0, float(t_end_s)), y0, method=method, rtol=rtol, atol=atol, dense_output=True)
    if not sol.success:
        raise RuntimeError(f"continuous-time regulation failed: {sol.message}")
    return sol


def continuous_torques(plant: Coefficients, nominal: Coefficients, laws, q_des_rad, gains, *, q0_rad,
                       qdot0_rad_s, t_end_s: float, method: str, rtol: float, atol: float,
                       tau_max_Nm=None) -> dict[str, np.ndarray]:
    """Per controller (``laws`` and ``gains`` ``[(kp, kv), ...]`` in one order), the torques of Fig. 4 read in
    continuous time (module docstring): ``tau{j}_initial_ct_Nm`` (at the solver's first step),
    ``tau{j}_peak_ct_Nm`` (the signed peak over its steps after t = 0) and ``first_step_ct_s``, one ``(C,)``
    array each."""
    cols: dict[str, list] = {k: [] for k in ("first_step_ct_s", *(f"tau{j}_{w}_Nm" for j in (1, 2)
                                                                  for w in ("initial_ct", "peak_ct")))}
    for law, (kp, kv) in zip(laws, gains, strict=True):
        tau = torque_law(law, nominal, q_des_rad, kp, kv, tau_max_Nm)
        sol = solve(plant, tau, q0_rad, qdot0_rad_s, t_end_s, method=method, rtol=rtol, atol=atol)
        steps = tau(sol.y[:, 1:].T)                      # (steps after t = 0, 2)
        cols["first_step_ct_s"].append(float(sol.t[1]))
        for j in (1, 2):
            cols[f"tau{j}_initial_ct_Nm"].append(float(steps[0, j - 1]))
            cols[f"tau{j}_peak_ct_Nm"].append(float(signed_peak(steps[:, j - 1])))
    return {k: np.asarray(v) for k, v in cols.items()}
