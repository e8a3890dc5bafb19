"""The paper's experiments (Section 4) as functions of the config and the gain map.

* ``controller_gains``: PD and Tanh keep their fixed gains (tuned for
  (−40°, 120°)); PDN evaluates its network at the desired position.
* ``regulation``: Fig. 3-4, one set-point, nominal plant, all three laws
  (``regulation_continuous``: its torques read in continuous time).
* ``disturbance``: Fig. 7, regulation plus a torque pulse on one joint.
* ``tracking``: Fig. 8, point-to-point through the owl, PDN re-evaluating its
  gains at every new set-point.
"""

from __future__ import annotations

import numpy as np

from pdnstudy.config import nominal_coefficients, sim_kwargs
from pdnstudy.dynamics.continuous import continuous_torques
from pdnstudy.dynamics.controllers import CONTROLLERS, TANH_LAWS, pd_gains, pdn_gains
from pdnstudy.dynamics.simulate import Pulse, Schedule, disturbance_samples, disturbance_samples_exact, simulate
from pdnstudy.method.owl import interpolated_setpoints


def control_laws(cfg: dict) -> dict[str, str]:
    """``{controller: law of simulate}``: PD and PDN the PD law (5), (8); Tanh eq. (18) with its
    velocity term as ``controllers.tanh.velocity`` says (``controllers.TANH_LAWS``)."""
    return {"PD": "pd", "Tanh": TANH_LAWS[cfg["controllers"]["tanh"]["velocity"]], "PDN": "pd"}


def fixed_gains(cfg: dict, q_des_deg=(0.0, 0.0)) -> dict:
    """``{name: (kp, kv)}`` of PD and Tanh, whose gains do not depend on the desired position (arrays shaped as
    ``q_des_deg``, (..., 2))."""
    shape = np.shape(np.asarray(q_des_deg, float))
    c = cfg["controllers"]
    out = {}
    for name, key in (("PD", "pd"), ("Tanh", "tanh")):
        kp = np.broadcast_to(np.asarray(c[key]["kp"], float), shape)
        out[name] = (kp, pd_gains(kp, c[key]["rho"]))
    return out


def controller_gains(cfg: dict, kp_map, q_des_deg) -> dict:
    """``{name: (kp, kv)}`` with arrays ``(..., 2)`` for desired positions ``q_des_deg`` (..., 2)."""
    q_des_deg = np.asarray(q_des_deg, float)
    return {**fixed_gains(cfg, q_des_deg), "PDN": pdn_gains(kp_map, q_des_deg, cfg["controllers"]["pdn"]["rho"])}


def _batch(cfg, kp_map, q_des_deg_per_segment, starts, controllers=CONTROLLERS):
    """Schedule and laws for the listed controllers (one trajectory each)."""
    gains = controller_gains(cfg, kp_map, q_des_deg_per_segment)          # (S, 2) each
    q_des = np.deg2rad(np.asarray(q_des_deg_per_segment, float))
    stack = lambda i: np.stack([gains[c][i] for c in controllers], 1)   # (S, C, 2)  # noqa: E731
    sched = Schedule(np.asarray(starts), np.repeat(q_des[:, None, :], len(controllers), 1), stack(0), stack(1))
    law = control_laws(cfg)
    return sched, [law[c] for c in controllers], gains


def regulation(cfg: dict, kp_map, setpoint_deg=None, horizon_s=None, pulses=(), window="held_sample",
               start_at_setpoint=False):
    """Simulate the three regulators on the nominal plant with full series.

    ``window`` (``held_sample`` | ``exact``) says how ``pulses`` map to samples
    (``simulate.disturbance_samples`` / ``disturbance_samples_exact``). The arm starts at rest at
    ``simulation.initial_q_deg``, or at rest on the set-point with ``start_at_setpoint``.

    Returns ``(SimResult, gains)`` where trajectory ``i`` is ``CONTROLLERS[i]`` (``SimResult.controllers``).
    """
    sp = np.asarray(cfg["regulation"]["setpoint_deg"] if setpoint_deg is None else setpoint_deg, float)
    t_end = cfg["regulation"]["horizon_s"] if horizon_s is None else horizon_s
    sched, laws, gains = _batch(cfg, kp_map, sp[None], [0])
    nominal = nominal_coefficients(cfg)
    kw = sim_kwargs(cfg)
    if start_at_setpoint:
        kw["q0_rad"], kw["qdot0_rad_s"] = tuple(np.deg2rad(sp)), (0.0, 0.0)
    n_samples = int(round(t_end / kw["sample_period_s"]))
    sampler = {"held_sample": disturbance_samples, "exact": disturbance_samples_exact}[window]
    dist = sampler(pulses, n_samples, kw["sample_period_s"]) if pulses else None
    res = simulate(nominal, nominal, laws, sched, t_end_s=t_end, record=True, disturbance_Nm=dist, **kw)
    res.controllers = CONTROLLERS
    return res, {c: (gains[c][0][0], gains[c][1][0]) for c in CONTROLLERS}


def regulation_continuous(cfg: dict, gains: dict) -> dict:
    """The regulation's torques read in continuous time (``pdnstudy.dynamics.continuous.continuous_torques``): the
    same laws, gains, plant and initial state as :func:`regulation`, integrated by ``regulation.continuous``'s
    variable-step solver; one value per controller, ``CONTROLLERS`` order."""
    kw, ct = sim_kwargs(cfg), cfg["regulation"]["continuous"]
    nominal = nominal_coefficients(cfg)
    law = control_laws(cfg)
    return continuous_torques(
        nominal, nominal, [law[c] for c in CONTROLLERS], np.deg2rad(cfg["regulation"]["setpoint_deg"]),
        [gains[c] for c in CONTROLLERS], q0_rad=kw["q0_rad"], qdot0_rad_s=kw["qdot0_rad_s"],
        t_end_s=cfg["regulation"]["horizon_s"], method=ct["method"], rtol=ct["rtol"], atol=ct["atol"],
        tau_max_Nm=kw["tau_max_Nm"] if kw["saturate"] else None)


def disturbance_pulse(cfg: dict) -> Pulse:
    d = cfg["disturbance"]
    return Pulse(joint=d["joint"] - 1, torque_Nm=d["torque_Nm"], start_s=d["start_s"], duration_s=d["duration_s"])


def disturbance(cfg: dict, kp_map):
    """Fig. 7: regulation to the disturbance set-point with the configured torque pulse, from rest hanging
    or (``disturbance.initial_state: setpoint``) from rest on the set-point."""
    d = cfg["disturbance"]
    if d["initial_state"] not in ("hanging", "setpoint"):
        raise ValueError(f"unknown disturbance.initial_state {d['initial_state']!r}; expected hanging or setpoint")
    return regulation(cfg, kp_map, d["setpoint_deg"], d["horizon_s"], pulses=[disturbance_pulse(cfg)],
                      window=d["window"], start_at_setpoint=d["initial_state"] == "setpoint")


def tracking(cfg: dict, kp_map, owl_q_deg):
    """Fig. 8: point-to-point tracking of the owl set-points ``owl_q_deg`` (n, 2).

    ``tracking.initial_state``: ``first_point`` (default) starts the arm at
    rest on the first owl point (the previous point is the initial condition,
    Section 1) and the set-point steps through points 2, ..., n and back to 1,
    closing the path; ``hanging`` starts it at ``simulation.initial_q_deg`` (at
    rest, hanging, as the regulation runs) and steps through points 1, ..., n.
    Each point is held for ``duration_s / n`` (an integer number of samples).
    ``tracking.reference: interpolated`` instead moves the set-point linearly
    between consecutive points at every sample (``owl.interpolated_setpoints``),
    PDN re-evaluating its gains at every sample.
    """
    tr = cfg["tracking"]
    kw = sim_kwargs(cfg)
    owl_q_deg = np.asarray(owl_q_deg, float)
    n_samples = int(round(tr["duration_s"] / kw["sample_period_s"]))
    per = n_samples // len(owl_q_deg)
    if tr["initial_state"] not in ("first_point", "hanging") or tr["reference"] not in ("steps", "interpolated"):
        raise ValueError(f"unknown tracking.initial_state / reference {tr['initial_state']!r} / {tr['reference']!r}")
    if tr["reference"] == "interpolated":
        targets, starts = interpolated_setpoints(owl_q_deg, per), np.arange(len(owl_q_deg) * per)
    else:
        targets = np.roll(owl_q_deg, -1, axis=0) if tr["initial_state"] == "first_point" else owl_q_deg
        starts = np.arange(len(owl_q_deg)) * per
    sched, laws, _ = _batch(cfg, kp_map, targets, starts)
    if tr["initial_state"] == "first_point":
        kw["q0_rad"], kw["qdot0_rad_s"] = tuple(np.deg2rad(owl_q_deg[0])), (0.0, 0.0)
    nominal = nominal_coefficients(cfg)
    res = simulate(nominal, nominal, laws, sched, t_end_s=tr["duration_s"], record=True, **kw)
    res.controllers = CONTROLLERS
    return res


def owl_path_rad(cfg: dict, owl_q_deg, n_samples: int) -> np.ndarray:
    """The ideal owl trajectory at each of ``n_samples`` samples, radians ``(n_samples, 1, 2)``: linearly
    through the points and back to the first (Fig. 8a "interpolated from 200 points and completed in 25
    seconds"; the set-point of ``tracking.reference: interpolated``, which :func:`tracking` moves for
    ``(n_samples - 1) // n`` samples per point), then on the first point to the horizon; an error against it
    is the error against the path, not against the held point. It leaves the first point at t = 0, as the
    held steps of ``tracking.initial_state: first_point`` command point 2 from t = 0; from ``hanging`` the
    steps command point 1 for the first hold, so the path holds point 1 for it and then runs one hold
    behind (it always moves towards the point the steps command)."""
    owl_q_deg = np.asarray(owl_q_deg, float)
    tr = cfg["tracking"]
    per = (n_samples - 1) // len(owl_q_deg)
    lag = per if tr["initial_state"] == "hanging" and tr["reference"] == "steps" else 0
    moving = np.vstack([np.repeat(owl_q_deg[:1], lag, axis=0), interpolated_setpoints(owl_q_deg, per)])[:n_samples]
    path = np.vstack([moving, np.repeat(owl_q_deg[:1], n_samples - len(moving), axis=0)])
    return np.deg2rad(path)[:, None, :]
