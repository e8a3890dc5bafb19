"""Latents on a continuum, pinned by the paper's printed numbers, and the predictive checks they allow
(docs/reading_space.md, "Latents and predictive checks").

* **The instant the torques of Fig. 4 are read** (:func:`instant_posterior`): a continuous-time simulation that
  logs the control law inside its right-hand side records it at the solver's stage times, anywhere in
  ``[0, h]``. The law's torque along the continuous-time trajectory from rest (:func:`torque_path`, the dense
  output of ``pdnstudy.dynamics.continuous.solve``) is held against PD's and Tanh's printed torques (fixed gains,
  no network): a uniform prior on ``[0, h]``, the interval likelihood of ``pdnstudy.readings.likelihood``.
* **The settling band** (:func:`band_posterior`): the slowest controller's settling time of each joint in the
  nominal regulation as a function of the band, held against the printed "around 2.5 s".
* **PDN's gains at the regulation set-point** (:func:`pinned_gains`): solved from PDN's printed torques at each
  read instant (at t = 0 in closed form, ``k_p = (tau - g(q0)) / q~(0)``, later by a root solve), bypassing the
  network that the stand-in workspace points feed.
* **Predictive checks** (:func:`predictive_checks`): the regulation run with the pinned gains predicts PDN's
  other printed numbers (those that did not pin them), over the gains' interval.

Pure functions of the config, the gains and the printed numbers; they simulate (the nominal plant, one
set-point: milliseconds to a second).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd
from scipy.optimize import fsolve

from pdnstudy.config import nominal_coefficients, sim_kwargs
from pdnstudy.dynamics.continuous import solve, torque_law
from pdnstudy.dynamics.controllers import CONTROLLERS, pd_gains
from pdnstudy.dynamics.metrics import settling_time_s
from pdnstudy.dynamics.model import gravity_torque
from pdnstudy.experiments.runs import fixed_gains, regulation
from pdnstudy.experiments.tables import regulation_table
from pdnstudy.readings.likelihood import Z95, interval_loglik

LATENT_COLUMNS = ["latent", "unit", "map", "lo90", "hi90", "prior_lo", "prior_hi", "pinned_by"]
CHECK_COLUMNS = ["check", "predicted_lo", "predicted_hi", "paper", "inside"]


def grid_summary(x: np.ndarray, logpost: np.ndarray, level: float) -> tuple[float, float, float, np.ndarray]:
    """``(map, lo, hi, weights)`` of a posterior on the 1-D grid ``x`` (log densities ``logpost`` up to a
    constant, uniform prior): the grid point of largest posterior and the equal-tailed ``level`` interval of
    the cumulative weights."""
    w = np.exp(logpost - np.max(logpost))
    w = w / w.sum()
    cdf = np.cumsum(w)
    tail = (1 - level) / 2
    lo = float(x[min(np.searchsorted(cdf, tail), len(x) - 1)])
    hi = float(x[min(np.searchsorted(cdf, 1 - tail), len(x) - 1)])
    return float(x[int(np.argmax(w))]), lo, hi, w


def torque_path(cfg: dict, law: str, kp, kv, t_s: np.ndarray) -> np.ndarray:
    """The law's torque ``(len(t_s), 2)`` along the continuous-time regulation from rest (the study's plant,
    set-point and initial state; ``regulation.continuous``'s solver), at the instants ``t_s``."""
    kw, ct = sim_kwargs(cfg), cfg["regulation"]["continuous"]
    plant = nominal_coefficients(cfg)
    tau = torque_law(law, plant, np.deg2rad(cfg["regulation"]["setpoint_deg"]), kp, kv,
                     kw["tau_max_Nm"] if kw["saturate"] else None)
    t_end = max(float(np.max(t_s)), kw["sample_period_s"])
    sol = solve(plant, tau, kw["q0_rad"], kw["qdot0_rad_s"], t_end, method=ct["method"], rtol=ct["rtol"],
                atol=ct["atol"])
    return tau(sol.sol(np.asarray(t_s, float)).T)


def instant_posterior(cfg: dict, laws: Mapping[str, str], printed: Mapping[str, tuple[float, float]],
                      pins: Mapping[str, tuple[str, int]], delta: float, n_points: int
                      ) -> tuple[np.ndarray, np.ndarray]:
    """``(t_s grid on [0, h], log-likelihood)`` of the instant the printed torques ``pins`` (``{claim id:
    (controller, joint)}``, PD's and Tanh's) were read at, each within ``delta * |tau|`` (the amplitude's
    declared discrepancy, relative to our torque as in ``likelihood.member_loglik``) of the continuous law's
    torque."""
    h = cfg["simulation"]["sample_period_s"]
    t = np.linspace(0.0, h, int(n_points))
    gains = fixed_gains(cfg)                  # PD's and Tanh's: no network
    paths = {c: torque_path(cfg, laws[c], *gains[c], t) for c in {c for c, _ in pins.values()}}
    ll = np.zeros_like(t)
    for cid, (ctrl, joint) in pins.items():
        p, half = printed[cid]
        tau = paths[ctrl][:, joint - 1]
        ll += interval_loglik(p, half, tau, delta * np.abs(tau))
    return t, ll


def pinned_gains(cfg: dict, t_read_s: float, tau_Nm) -> np.ndarray:
    """PDN's ``(kp1, kp2)`` whose continuous-time torque at ``t_read_s`` equals ``tau_Nm`` (its printed torques):
    at t = 0 in closed form (at rest ``tau = kp q~(0) + g(q0)``), later by ``scipy.optimize.fsolve`` from it."""
    kw = sim_kwargs(cfg)
    q0 = np.asarray(kw["q0_rad"], float)
    err0 = np.deg2rad(cfg["regulation"]["setpoint_deg"]) - q0
    tau = np.asarray(tau_Nm, float)
    kp0 = (tau - gravity_torque(nominal_coefficients(cfg), q0)) / err0
    if t_read_s <= 0:
        return kp0
    rho = cfg["controllers"]["pdn"]["rho"]

    def gap(kp):
        return torque_path(cfg, "pd", kp, pd_gains(kp, rho), np.array([t_read_s]))[0] - tau

    kp, _, ok, msg = fsolve(gap, kp0, full_output=True)
    if ok != 1:
        raise RuntimeError(f"PDN's gains at t = {t_read_s:g} s: {msg}")
    return kp


def band_posterior(cfg: dict, series, printed: Mapping[str, tuple[float, float]], pins: Mapping[str, int],
                   delta: float, lo_pct: float, hi_pct: float, n_points: int) -> tuple[np.ndarray, np.ndarray]:
    """``(band % grid, log-likelihood)``: the slowest controller's settling time of each joint in the nominal
    regulation (``series``: its ``SimResult``) under each band, against the printed ``pins`` (``{claim id:
    joint}``), within the sample grid's rounding (``h / sqrt(12)``) and ``delta`` of the time."""
    bands = np.linspace(lo_pct, hi_pct, int(n_points))
    h = cfg["simulation"]["sample_period_s"]
    err = series.err_deg                      # (samples, controllers, 2)
    ll = np.zeros_like(bands)
    for i, b in enumerate(bands):
        ts = settling_time_s(series.t_s, err, b / 100.0, cfg["metrics"]["settling_min_step_deg"])   # (C, 2)
        for cid, joint in pins.items():
            p, half = printed[cid]
            slowest = np.max(np.where(np.isnan(ts[:, joint - 1]), np.inf, ts[:, joint - 1]))
            sigma = np.hypot(h / np.sqrt(12), delta * slowest) if np.isfinite(slowest) else np.nan
            ll[i] += interval_loglik(p, half, slowest, sigma) if np.isfinite(slowest) else -np.inf
    return bands, ll


def constant_map(kp) -> callable:
    """A gain map returning ``kp`` at every desired position (PDN with pinned gains, no network)."""
    kp = np.asarray(kp, float)
    return lambda q_des_deg: np.broadcast_to(kp, np.shape(q_des_deg)).copy()


def predictive_checks(cfg: dict, gain_sets, checks: Mapping[str, Mapping], printed: Mapping[str, tuple[float, float]],
                      delta: float) -> pd.DataFrame:
    """``posterior_checks.csv``: per check (``{claim id: {controller, column}}``, a column of the regulation
    table), the range of the regulation's value with PDN's pinned ``gain_sets`` (map and interval ends), the
    paper's printed number, and ``inside``: the paper within the range widened by its printed half-unit and the
    95 % band of the declared discrepancy ``delta * |p|`` (the likelihood's own allowance)."""
    values = {cid: [] for cid in checks}
    for kp in gain_sets:
        res, gains = regulation(cfg, constant_map(kp))
        table = regulation_table(res, gains, settling_band=cfg["metrics"]["settling_band"]).set_index("controller")
        for cid, spec in checks.items():
            values[cid].append(float(table.at[spec["controller"], spec["column"]]))
    rows = []
    for cid, v in values.items():
        p, half = printed[cid]
        lo, hi = min(v), max(v)
        slack = half + Z95 * delta * abs(p)
        rows.append({"check": cid, "predicted_lo": lo, "predicted_hi": hi, "paper": p,
                     "inside": bool(lo - slack <= p <= hi + slack)})
    return pd.DataFrame(rows, columns=CHECK_COLUMNS)


def latent_tables(cfg: dict, spec: Mapping, printed: Mapping[str, tuple[float, float]], delta: Mapping[str, float],
                  series, laws: Mapping[str, str], level: float) -> dict[str, pd.DataFrame]:
    """``posterior_latent`` and ``posterior_checks`` (``spec``: ``data/likelihood.yaml``'s ``latents`` and
    ``checks``; ``series``: the default's nominal regulation; ``laws``: the controllers' laws)."""
    h = cfg["simulation"]["sample_period_s"]
    ti = spec["latents"]["torque_instant"]
    pins = {cid: (v[0], int(v[1])) for cid, v in ti["claims"].items()}
    t, ll = instant_posterior(cfg, laws, printed, pins, delta["amplitude"], ti["points"])
    t_map, t_lo, t_hi, w = grid_summary(t, ll, level)
    sb = spec["latents"]["settling_band"]
    bands, bll = band_posterior(cfg, series, printed, {c: int(j) for c, j in sb["claims"].items()}, delta["time"],
                                sb["lo_pct"], sb["hi_pct"], sb["points"])
    b_map, b_lo, b_hi, _ = grid_summary(bands, bll, level)
    pg = spec["latents"]["pdn_gains"]
    tau = [printed[cid][0] for cid in pg["claims"]]
    gain_sets = [pinned_gains(cfg, x, tau) for x in (t_map, t_lo, t_hi)]
    kp = np.array(gain_sets)
    cal = cfg["calibration"]
    rows = [
        {"latent": "torque_instant_ms", "unit": "ms", "map": 1e3 * t_map, "lo90": 1e3 * t_lo, "hi90": 1e3 * t_hi,
         "prior_lo": 0.0, "prior_hi": 1e3 * h, "pinned_by": ";".join(pins)},
        {"latent": "settling_band_pct", "unit": "%", "map": b_map, "lo90": b_lo, "hi90": b_hi,
         "prior_lo": sb["lo_pct"], "prior_hi": sb["hi_pct"], "pinned_by": ";".join(sb["claims"])},
    ]
    for j in (1, 2):
        rows.append({"latent": f"pdn_kp{j}_Nm_per_rad", "unit": "Nm/rad", "map": float(kp[0, j - 1]),
                     "lo90": float(kp[:, j - 1].min()), "hi90": float(kp[:, j - 1].max()),
                     "prior_lo": cal[f"kp{j}_bounds"][0], "prior_hi": cal[f"kp{j}_bounds"][1],
                     "pinned_by": ";".join(pg["claims"]) + " at the read instant"})
    checks = predictive_checks(cfg, gain_sets, spec["checks"], printed, delta["amplitude"])
    return {"posterior_latent": pd.DataFrame(rows, columns=LATENT_COLUMNS), "posterior_checks": checks,
            "instant_weights": pd.DataFrame({"t_s": t, "weight": w}), "controllers": list(CONTROLLERS)}
