"""Monte Carlo robustness study (Section 4.2, Fig. 5-6; docs/interpretations.md §9).

Each trial perturbs the plant by independent relative factors ``1 + δ``
(Section 4.2: "truncated Gaussian perturbations (±15 %) applied to all the
Tab. 1 coefficients"; the sd is not stated):

* ``distribution``: ``truncnorm`` (the paper's), ``δ ~ N(0, rel_sd²)``
  truncated at ``±rel_bound``; or ``uniform`` on ``[-rel_bound, rel_bound]``
  (another reading of "±15 %"; ``rel_sd`` is then unused);
* mode ``coefficients`` (the paper's): every Table 1 coefficient on its own;
* mode ``physical``: the link masses, centre-of-mass distances, inertias and
  friction coefficients of docs/interpretations.md §7, so the perturbed plant is still a
  physically consistent arm (symmetric positive definite M, Christoffel C);
* ``perturb``: which parameters of the mode move (:data:`PERTURBED`): ``all``;
  ``inertial`` (the coefficients of M and C; in physical mode the two link
  inertias, the only physical parameters that leave g(q) unchanged);
  ``payload`` (what a link-2 payload changes, the paper's example: in physical
  mode m2 and lc2; in coefficient mode every coefficient but the friction);
  the others keep factor 1;
* ``controller_gravity``: ``nominal`` (controllers compensate gravity with the
  nominal Table 1 model) or ``plant`` (each controller uses its perturbed
  plant's own g(q), as a simulation sharing one parameter set would).

The three controllers of a set-point see the same perturbed plants (common
random numbers), and trial ``t`` of set-point ``s`` draws from
``SeedSequence(seed, spawn_key=(1, s, t))``, so a trial's plant does not
depend on how trials are chunked into jobs. Every reading draws the same
uniforms (one per parameter of the mode), so readings that differ in
distribution, sd or perturbed set share their random numbers too.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from scipy.special import ndtr, ndtri

from pdnstudy.config import nominal_coefficients, physical_params, sim_kwargs, study_entropy
from pdnstudy.dynamics.metric_bank import bank_columns
from pdnstudy.dynamics.metrics import per_joint_columns
from pdnstudy.dynamics.model import COEFFICIENT_NAMES, Coefficients, PhysicalParams, perturbed
from pdnstudy.dynamics.simulate import Schedule, simulate
from pdnstudy.experiments.runs import CONTROLLERS, control_laws, controller_gains

PHYSICAL_NAMES = ("m1_kg", "lc1_m", "I1_kgm2", "m2_kg", "lc2_m", "I2_kgm2", "b1", "b2")
MC_STREAM = 1  # first spawn-key entry reserved for the Monte Carlo
DISTRIBUTIONS = ("truncnorm", "uniform")
CONTROLLER_GRAVITY = ("nominal", "plant")
_FRICTION = ("b1", "b2")
#: mode -> perturbed set -> the parameters that move (the others keep factor 1).
PERTURBED = {
    "coefficients": {
        "all": COEFFICIENT_NAMES,
        "inertial": ("m11_const", "m11_cos", "m12_const", "m12_cos", "m22", "c11", "c12", "c21"),
        "payload": tuple(n for n in COEFFICIENT_NAMES if n not in _FRICTION),
    },
    "physical": {
        "all": PHYSICAL_NAMES,
        "inertial": ("I1_kgm2", "I2_kgm2"),
        "payload": ("m2_kg", "lc2_m"),
    },
}


def parameter_names(mode: str) -> tuple[str, ...]:
    return {"coefficients": COEFFICIENT_NAMES, "physical": PHYSICAL_NAMES}[mode]


def perturbed_mask(mode: str, perturb: str) -> np.ndarray:
    """Boolean mask over ``parameter_names(mode)``: which parameters the ``perturb`` set moves."""
    try:
        moved = PERTURBED[mode][perturb]
    except KeyError:
        raise ValueError(f"unknown Monte Carlo mode/perturb {mode!r}/{perturb!r}; "
                         f"known: { {m: sorted(v) for m, v in PERTURBED.items()} }") from None
    return np.array([n in moved for n in parameter_names(mode)])


def truncated_normal(u, a: float):
    """Standard normal truncated to ``[-a, a]`` by inverse CDF of uniforms ``u`` in [0, 1)."""
    lo = ndtr(-a)
    return np.clip(ndtri(lo + np.asarray(u) * (1.0 - 2.0 * lo)), -a, a)


def trial_factors(seed: int | list[int], setpoint_index: int, trials, n_params: int, rel_sd: float, rel_bound: float,
                  distribution: str = "truncnorm", mask=None):
    """Relative perturbation factors, shape ``(len(trials), n_params)``.

    ``distribution="truncnorm"``: ``1 + rel_sd z`` with ``z`` standard normal
    truncated at ``±rel_bound/rel_sd``; ``"uniform"``: uniform on
    ``[1 - rel_bound, 1 + rel_bound]``. Both map the same uniforms by their
    inverse CDF. ``mask`` (``(n_params,)`` bool, default all): parameters
    outside it get factor 1. Row ``i`` depends only on
    ``(seed, setpoint_index, trials[i])``.
    """
    if distribution not in DISTRIBUTIONS:
        raise ValueError(f"unknown distribution {distribution!r}; expected one of {DISTRIBUTIONS}")
    u = np.empty((len(trials), n_params))
    for row, t in enumerate(trials):
        rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(MC_STREAM, setpoint_index, int(t))))
        u[row] = rng.random(n_params)
    if distribution == "truncnorm":
        factors = 1.0 + rel_sd * truncated_normal(u, rel_bound / rel_sd)
    else:
        factors = 1.0 + rel_bound * (2.0 * u - 1.0)
    if mask is not None:
        factors = np.where(np.asarray(mask, bool), factors, 1.0)
    return factors


def perturbed_plant(nominal: Coefficients, physical: PhysicalParams, mode: str, factors) -> Coefficients:
    """A batch of plants, one per row of ``factors``."""
    if mode == "coefficients":
        return perturbed(nominal, factors)
    scaled = replace(physical, **{n: getattr(physical, n) * factors[:, i] for i, n in enumerate(PHYSICAL_NAMES)})
    return scaled.coefficients()


def run_chunk(cfg: dict, kp_map, setpoint_index: int, trials) -> tuple[dict, dict]:
    """Simulate ``trials`` (indices) at one set-point for the three controllers.

    Returns ``(columns, bands)``: ``columns`` is a dict of 1-D arrays, one row
    per (controller, trial); ``bands`` holds ``n`` and the per-sample mean and
    sd of q̃ over these trials, ``(K+1, 3, 2)``, for Fig. 5.
    """
    mc = cfg["montecarlo"]
    trials = np.asarray(trials)
    q_des_deg = np.asarray(mc["setpoints_deg"][setpoint_index], float)
    names = parameter_names(mc["mode"])
    factors = trial_factors(study_entropy(cfg), setpoint_index, trials, len(names), mc["rel_sd"], mc["rel_bound"],
                            mc["distribution"], perturbed_mask(mc["mode"], mc["perturb"]))
    nominal = nominal_coefficients(cfg)
    plants = perturbed_plant(nominal, physical_params(cfg), mc["mode"], factors)
    n, c = len(trials), len(CONTROLLERS)
    plant3 = Coefficients.from_stacked(np.tile(plants.stacked(), (c, 1)), nominal.gravity_mps2)
    if mc["controller_gravity"] not in CONTROLLER_GRAVITY:
        raise ValueError(f"unknown montecarlo.controller_gravity {mc['controller_gravity']!r}; "
                         f"expected one of {CONTROLLER_GRAVITY}")
    model = nominal if mc["controller_gravity"] == "nominal" else plant3  # the controllers' g(q)
    gains = controller_gains(cfg, kp_map, q_des_deg[None])
    kp = np.concatenate([np.repeat(gains[k][0], n, 0) for k in CONTROLLERS])
    kv = np.concatenate([np.repeat(gains[k][1], n, 0) for k in CONTROLLERS])
    sched = Schedule(np.array([0]), np.deg2rad(q_des_deg)[None, None, :], kp[None], kv[None])
    law = control_laws(cfg)
    laws = [law[k] for k in CONTROLLERS for _ in range(n)]
    res = simulate(plant3, model, laws, sched, t_end_s=mc["horizon_s"], band_groups=c, record=True, **sim_kwargs(cfg))
    cols = {
        "setpoint_index": np.full(n * c, setpoint_index),
        "q_des1_deg": np.full(n * c, q_des_deg[0]), "q_des2_deg": np.full(n * c, q_des_deg[1]),
        "controller": np.repeat(np.array(CONTROLLERS), n), "trial": np.tile(trials, c),
        **per_joint_columns(res.metrics),
        # the other definitions of the metrics, from the same trajectories (pdnstudy.dynamics.metric_bank)
        **bank_columns(res.t_s, res.q_rad, res.q_des_rad, threshold=mc["stepinfo_threshold"],
                       final_window_s=mc["final_window_s"], settling_s=res.metrics["Ts_s"]),
        "saturated_samples": res.saturated_samples,
    }
    for i, name in enumerate(names):
        cols[f"factor_{name}"] = np.tile(factors[:, i], c)
    return cols, {"n": np.array(n), "mean_deg": res.err_mean_deg, "sd_deg": res.err_sd_deg}


def combine_bands(parts) -> dict:
    """Pool per-chunk ``(n, mean, sd)`` into the mean and sd over all trials (Chan et al.)."""
    ns = np.array([float(p["n"]) for p in parts])
    means = np.stack([p["mean_deg"] for p in parts])
    sds = np.stack([p["sd_deg"] for p in parts])
    total = ns.sum()
    w = ns[:, None, None, None]
    mean = (w * means).sum(0) / total
    ss = ((w - 1) * sds**2).sum(0) + (w * (means - mean) ** 2).sum(0)
    return {"n": np.array(total), "mean_deg": mean, "sd_deg": np.sqrt(ss / max(total - 1, 1))}
