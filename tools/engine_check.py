"""The simulator and the model checked against the field's own engines (MuJoCo, Pinocchio).

Both engines get the arm of ``PhysicalParams`` (docs/interpretations.md §7), built
independently of the project's equations:

* MuJoCo: an MJCF string generated from the config (``arm_mjcf``): two hinge
  links in the vertical x–z plane, q = 0 hanging, viscous joint damping
  ``b1, b2``, link masses, centres of mass and inertias; stepped with its RK4
  integrator at the sample period with the torque held over each step
  (zero-order hold), under the project's control laws (``controllers``) and
  gains. ``regulation_comparison`` runs the same closed loop in the project's
  simulator (``simulate``) on the same physical plant (``PhysicalParams.coefficients``,
  as the ``physical`` Monte Carlo mode builds it) and compares the Fig. 3–4
  quantities: L2 (eq. 19), peak and final torques, settling times, peak speeds.
* Pinocchio: the same arm as a kinematic tree (``pinocchio_arm``); ``M(q)`` from
  CRBA, ``g(q)`` and ``C(q, q̇)q̇ + g(q)`` from RNEA, against ``model.mass_matrix``,
  ``model.coriolis_vector`` and ``model.gravity_torque`` at random states
  (``dynamics_comparison``).

Both plants are the exact Lagrangian arm, so what remains is floating-point
rounding (and, for MuJoCo, the same RK4 evaluated in another order); the
tolerances (``TOLERANCES``) are a few orders of magnitude above what was measured
and far below Table 1's rounding (~0.1 %), which a modelling error would exceed.

The engines are imported inside the functions: they are a test extra, not a
runtime dependency.

Run on demand (needs the ``test`` extra: ``mujoco``, ``pin``); it writes ``data/engine_check.csv``:

    python tools/engine_check.py [--config config/config.yaml] [--out data/engine_check.csv]

``tests/tools/test_engines.py`` recomputes the table and fails when the committed one is stale. The last
line printed is the report's line (``pdnstudy.report.engines.engine_check_line``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from pdnstudy.checks import check_config
from pdnstudy.config import nominal_coefficients, physical_params, sim_kwargs
from pdnstudy.dynamics.controllers import TORQUE_LAWS, pd_gains, saturate_torque
from pdnstudy.dynamics.metrics import series_metrics
from pdnstudy.dynamics.model import PhysicalParams, coriolis_vector, gravity_torque, mass_matrix
from pdnstudy.dynamics.simulate import constant_schedule, simulate
from pdnstudy.experiments.runs import control_laws
from pdnstudy.io import write_csv
from pdnstudy.report.engines import engine_check_line

COLUMNS = ("engine", "engine_version", "quantity", "controller", "ours", "engine_value", "rel_diff",
           "tolerance", "passes")
ENGINE_CONTROLLERS = ("PD", "Tanh")   # the fixed-gain controllers checked (their laws: experiments.control_laws)
# Regulation quantities: (table name, key of metrics.series_metrics, joint index or None).
REGULATION_QUANTITIES = (
    ("L2_deg", "L2_deg", None),
    ("tau1_peak_Nm", "tau_peak_Nm", 0), ("tau2_peak_Nm", "tau_peak_Nm", 1),
    ("tau1_final_Nm", "tau_final_Nm", 0), ("tau2_final_Nm", "tau_final_Nm", 1),
    ("Ts1_s", "Ts_s", 0), ("Ts2_s", "Ts_s", 1),
    ("qdot1_max_dps", "qdot_max_dps", 0), ("qdot2_max_dps", "qdot_max_dps", 1),
)
DYNAMICS_QUANTITIES = ("M", "Cqdot", "g")
# Relative tolerances. Measured (config defaults, data/engine_check.csv): MuJoCo ≤ 3e-16 on
# the regulation quantities after 2000 RK4 steps (the trajectories agree to 2e-16 rad),
# Pinocchio ≤ 4e-15 over 300 states: both are the same exact Lagrangian arm integrated by
# the same classical RK4, so only floating-point rounding separates them. The bounds leave
# orders of magnitude for other platforms/BLAS (rounding amplified along a trajectory) and
# stay 1e5 times below Table 1's rounding (≈ 1e-3, what our simulator on Table 1's
# coefficients differs from MuJoCo by), the size a wrong inertia, centre of mass or damping
# would show. A settling time is a sample index: both runs must pick the same sample (a
# one-sample flip would be a relative change of h / Ts ≈ 0.2 %).
TOLERANCES = {"regulation": 1e-8, "settling": 0.0, "dynamics": 1e-12}
STATE_WMAX_RAD_S = 5.0   # random joint speeds for the dynamics check, |q̇_i| ≤ this
N_STATES = 300           # random states of the dynamics check
ENGINE_STREAM = 3        # spawn-key entry of the config seed reserved for the engine check


def _fmt(x: float) -> str:
    return repr(float(x))


def arm_mjcf(phys: PhysicalParams, timestep_s: float) -> str:
    """MJCF of the two-link arm of ``phys`` (scalar fields), RK4 at ``timestep_s``.

    The arm hangs along −z at q = 0; the hinges turn about −y so that the
    tip is at ``x = l1 sin q1 + l2 sin(q1 + q2)`` (Fig. 1a). Each link is a body
    with an explicit ``inertial`` (mass, centre of mass on the link axis,
    inertia about the hinge-parallel axis through the centre of mass); there are
    no geoms, contacts, limits, armature or actuators: the torques are applied
    as ``qfrc_applied``.
    """
    g = _fmt(phys.gravity_mps2)
    i1, i2 = _fmt(phys.I1_kgm2), _fmt(phys.I2_kgm2)
    return f"""<mujoco model="pdnstudy_arm">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="{_fmt(timestep_s)}" integrator="RK4" gravity="0 0 -{g}">
    <flag contact="disable" constraint="disable"/>
  </option>
  <worldbody>
    <body name="link1" pos="0 0 0">
      <joint name="q1" type="hinge" axis="0 -1 0" pos="0 0 0" damping="{_fmt(phys.b1)}"/>
      <inertial pos="0 0 -{_fmt(phys.lc1_m)}" mass="{_fmt(phys.m1_kg)}" diaginertia="{i1} {i1} {i1}"/>
      <body name="link2" pos="0 0 -{_fmt(phys.l1_m)}">
        <joint name="q2" type="hinge" axis="0 -1 0" pos="0 0 0" damping="{_fmt(phys.b2)}"/>
        <inertial pos="0 0 -{_fmt(phys.lc2_m)}" mass="{_fmt(phys.m2_kg)}" diaginertia="{i2} {i2} {i2}"/>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


def _regulation_setup(cfg: dict, controller: str):
    """The law (as the config reads eq. (18): ``controllers.tanh.velocity``), gains and set-point of a
    fixed-gain controller of :data:`ENGINE_CONTROLLERS`."""
    if controller not in ENGINE_CONTROLLERS:
        raise ValueError(f"unknown controller {controller!r}; expected one of {ENGINE_CONTROLLERS}")
    law = control_laws(cfg)[controller]
    c = cfg["controllers"][controller.lower()]
    kp = np.asarray(c["kp"], float)
    kv = pd_gains(kp, c["rho"])
    q_des_rad = np.deg2rad(np.asarray(cfg["regulation"]["setpoint_deg"], float))
    return law, kp, kv, q_des_rad


def mujoco_regulation(cfg: dict, controller: str) -> dict:
    """Regulation to ``regulation.setpoint_deg`` in MuJoCo under ``controller`` ("PD" or "Tanh").

    The torque law, its gains and its gravity compensation (the nominal Table 1
    model, as in the project) are the project's; the plant is MuJoCo's arm of
    ``physical_params(cfg)``. Returns ``{"metrics": series_metrics(...), "version": str}``.
    """
    import mujoco

    kw = sim_kwargs(cfg)
    h, substeps = kw["sample_period_s"], kw["substeps"]
    model = mujoco.MjModel.from_xml_string(arm_mjcf(physical_params(cfg), h / substeps))
    data = mujoco.MjData(model)
    data.qpos[:] = kw["q0_rad"]
    data.qvel[:] = kw["qdot0_rad_s"]
    mujoco.mj_forward(model, data)
    law, kp, kv, q_des = _regulation_setup(cfg, controller)
    nominal = nominal_coefficients(cfg)
    tau_max = np.asarray(kw["tau_max_Nm"], float)
    n_samples = round(cfg["regulation"]["horizon_s"] / h)
    q, w, tau = (np.empty((n_samples + 1, 2)) for _ in range(3))
    for k in range(n_samples + 1):
        q[k], w[k] = data.qpos, data.qvel
        tau[k] = TORQUE_LAWS[law](q_des - q[k], w[k], kp, kv, gravity_torque(nominal, q[k]))
        if kw["saturate"]:
            tau[k] = saturate_torque(tau[k], tau_max)[0]
        if k == n_samples:
            break
        data.qfrc_applied[:] = tau[k]
        for _ in range(substeps):
            mujoco.mj_step(model, data)
    t = np.arange(n_samples + 1) * h
    m = series_metrics(t, np.broadcast_to(q_des, q.shape), q, w, tau, kw["settling_band"],
                       kw["settling_min_step_deg"])
    return {"metrics": m, "version": mujoco.__version__}


def ours_regulation(cfg: dict, controller: str) -> dict:
    """The same closed loop in ``simulate.simulate`` on ``physical_params(cfg).coefficients()``."""
    kw = sim_kwargs(cfg)
    law, kp, kv, q_des = _regulation_setup(cfg, controller)
    res = simulate(physical_params(cfg).coefficients(), nominal_coefficients(cfg), law,
                   constant_schedule(q_des, kp, kv), t_end_s=cfg["regulation"]["horizon_s"], record=True, **kw)
    m = series_metrics(res.t_s, res.q_des_rad[:, 0], res.q_rad[:, 0], res.qdot_rad_s[:, 0], res.tau_Nm[:, 0],
                       kw["settling_band"], kw["settling_min_step_deg"])
    return {"metrics": m}


def rel_diff(ours, engine) -> float:
    """``|ours − engine| / |engine|`` (0 when both are 0; NaN-aware: both NaN is 0, one NaN is inf)."""
    ours, engine = float(ours), float(engine)
    if np.isnan(ours) and np.isnan(engine):
        return 0.0
    if np.isnan(ours) or np.isnan(engine):
        return float("inf")
    if ours == engine:
        return 0.0
    return abs(ours - engine) / abs(engine) if engine != 0 else float("inf")


def _row(engine, version, quantity, controller, ours, value, tol) -> dict:
    r = rel_diff(ours, value)
    return {"engine": engine, "engine_version": version, "quantity": quantity, "controller": controller,
            "ours": float(ours), "engine_value": float(value), "rel_diff": r, "tolerance": tol,
            "passes": bool(r <= tol)}


def regulation_comparison(cfg: dict, controllers=tuple(ENGINE_CONTROLLERS)) -> pd.DataFrame:
    """MuJoCo vs the project's simulator, one row per (quantity, controller)."""
    rows = []
    for name in controllers:
        eng, ours = mujoco_regulation(cfg, name), ours_regulation(cfg, name)
        for quantity, key, j in REGULATION_QUANTITIES:
            a, b = np.asarray(ours["metrics"][key]), np.asarray(eng["metrics"][key])
            a, b = (a, b) if j is None else (a[j], b[j])
            tol = TOLERANCES["settling"] if key == "Ts_s" else TOLERANCES["regulation"]
            rows.append(_row("MuJoCo", eng["version"], quantity, name, a, b, tol))
    return pd.DataFrame(rows, columns=COLUMNS)


def pinocchio_arm(phys: PhysicalParams):
    """The arm of ``phys`` as a Pinocchio kinematic tree (two revolute joints about −y)."""
    import pinocchio as pin

    model = pin.Model()
    model.gravity.linear = np.array([0.0, 0.0, -float(phys.gravity_mps2)])
    parent = 0
    links = ((phys.m1_kg, phys.lc1_m, phys.I1_kgm2, 0.0), (phys.m2_kg, phys.lc2_m, phys.I2_kgm2, phys.l1_m))
    for i, (mass, lc, inertia, offset) in enumerate(links, start=1):
        placement = pin.SE3(np.eye(3), np.array([0.0, 0.0, -float(offset)]))
        parent = model.addJoint(parent, pin.JointModelRevoluteUnaligned(0.0, -1.0, 0.0), placement, f"q{i}")
        body = pin.Inertia(float(mass), np.array([0.0, 0.0, -float(lc)]), float(inertia) * np.eye(3))
        model.appendBodyToJoint(parent, body, pin.SE3.Identity())
    return model


def random_states(n: int, seed: int, wmax_rad_s: float = STATE_WMAX_RAD_S):
    """``n`` joint positions in [−π, π)² and speeds in [−wmax, wmax]², drawn from
    ``SeedSequence(seed, spawn_key=(ENGINE_STREAM,))`` (``seed`` is the config's)."""
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(ENGINE_STREAM,)))
    return rng.uniform(-np.pi, np.pi, (n, 2)), rng.uniform(-wmax_rad_s, wmax_rad_s, (n, 2))


def pinocchio_dynamics(phys: PhysicalParams, q, qdot) -> dict:
    """``M`` (CRBA), ``g`` (RNEA at q̇ = q̈ = 0) and ``C q̇`` (RNEA at q̈ = 0, minus g) per state."""
    import pinocchio as pin

    model = pinocchio_arm(phys)
    data = model.createData()
    out = {k: [] for k in DYNAMICS_QUANTITIES}
    zero = np.zeros(model.nv)
    for qi, wi in zip(np.asarray(q, float), np.asarray(qdot, float)):
        m = pin.crba(model, data, qi).copy()
        out["M"].append(np.triu(m) + np.triu(m, 1).T)   # CRBA fills the upper triangle
        g = pin.rnea(model, data, qi, zero, zero).copy()
        out["g"].append(g)
        out["Cqdot"].append(pin.rnea(model, data, qi, wi, zero).copy() - g)
    return {k: np.array(v) for k, v in out.items()} | {"version": pin.__version__}


def dynamics_comparison(cfg: dict, n_states: int = N_STATES) -> pd.DataFrame:
    """Pinocchio vs ``model`` on ``physical_params(cfg)`` at ``n_states`` random states (``random_states``).

    ``rel_diff`` of a quantity is ``max |ours − pin| / max |pin|`` over the
    states and entries (the scale of the quantity, not of each near-zero entry);
    ``ours`` and ``engine_value`` are the largest magnitudes.
    """
    phys = physical_params(cfg)
    c = phys.coefficients()
    q, w = random_states(n_states, cfg["seed"])
    pin_out = pinocchio_dynamics(phys, q, w)
    ours = {"M": mass_matrix(c, q), "Cqdot": coriolis_vector(c, q, w), "g": gravity_torque(c, q)}
    rows = []
    for k in DYNAMICS_QUANTITIES:
        scale = np.max(np.abs(pin_out[k]))
        r = float(np.max(np.abs(ours[k] - pin_out[k])) / scale)
        rows.append({"engine": "Pinocchio", "engine_version": pin_out["version"], "quantity": k,
                     "controller": "", "ours": float(np.max(np.abs(ours[k]))), "engine_value": float(scale),
                     "rel_diff": r, "tolerance": TOLERANCES["dynamics"], "passes": bool(r <= TOLERANCES["dynamics"])})
    return pd.DataFrame(rows, columns=COLUMNS)


def engine_table(cfg: dict, n_states: int = N_STATES) -> pd.DataFrame:
    """The committed table ``data/engine_check.csv``: MuJoCo rows, then Pinocchio rows."""
    return pd.concat([regulation_comparison(cfg), dynamics_comparison(cfg, n_states)], ignore_index=True)


REPO = Path(__file__).resolve().parents[1]


def main() -> None:
    """Write the engine table and print it with its report line."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=str(REPO / "config/config.yaml"))
    ap.add_argument("--out", default=str(REPO / "data/engine_check.csv"))
    args = ap.parse_args()
    cfg = yaml.safe_load(Path(args.config).read_text())
    check_config(cfg, yaml.safe_load((REPO / "workflow/schemas/config.schema.yaml").read_text()))
    df = engine_table(cfg)
    write_csv(df, args.out)
    print(df.to_string(index=False))
    print(engine_check_line(df))


if __name__ == "__main__":
    main()
