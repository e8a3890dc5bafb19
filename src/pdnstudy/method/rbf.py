"""Gaussian RBF interpolation networks for the proportional gains, eq. (9), (11), (12).

One network per joint ``i``: ``k_pi(q_d) = Σ_j w_ij exp(-(‖q_d − C_j‖ / σ_i)²)``
with centres ``C_j`` the training desired positions in joint space and all
distances in degrees (docs/interpretations.md §4: σ = 7.8 and 13.8 only make sense in degrees).
The weights solve the interpolation system (12), ``Φ_i w_i = k_i``.

Stability (Section 3.2) needs ``k_pi > 0``; a Gaussian interpolant need not be
positive away from its centres, so the gain map clamps to a configured floor
and ``positivity_report`` says where that happens.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.linalg import solve
from scipy.spatial.distance import cdist, pdist

LN2 = math.log(2.0)


def activation_matrix(centers_deg, sigma_deg: float) -> np.ndarray:
    """Φ of eq. (11)-(12): ``exp(-(‖C_k − C_j‖/σ)²)``, shape (m, m)."""
    d = cdist(centers_deg, centers_deg)
    return np.exp(-((d / sigma_deg) ** 2))


def max_offdiag_activation(centers_deg, sigma_deg: float) -> float:
    """Largest off-diagonal activation; condition (11) asks for < 0.5 (0 for a single centre)."""
    d = pdist(centers_deg)
    return float(np.exp(-((d.min() / sigma_deg) ** 2))) if d.size else 0.0


def sigma_rule11(centers_deg, safety: float = 0.99) -> float:
    """A σ that satisfies (11): ``safety × d_min / sqrt(ln 2)``, d_min the closest centre pair."""
    d = pdist(centers_deg)
    if not d.size:
        raise ValueError("rule (11) needs at least two centres")
    return safety * float(d.min()) / math.sqrt(LN2)


@dataclass(frozen=True)
class GainNetwork:
    """Two interpolation networks (one per joint) and the positivity floor."""

    centers_deg: np.ndarray   # (m, 2)
    weights: np.ndarray       # (m, 2): column i is joint i's w_i
    sigma_deg: np.ndarray     # (2,)
    floor: np.ndarray         # (2,)

    def raw(self, q_des_deg) -> np.ndarray:
        """Eq. (9) without the floor, ``(..., 2)`` for ``q_des_deg`` of shape ``(..., 2)``."""
        q_des = np.asarray(q_des_deg, float)
        d2 = cdist(q_des.reshape(-1, 2), self.centers_deg, "sqeuclidean")
        out = np.stack([np.exp(-d2 / s**2) @ self.weights[:, i] for i, s in enumerate(self.sigma_deg)], -1)
        return out.reshape(q_des.shape)

    def __call__(self, q_des_deg) -> np.ndarray:
        """The gain map used by PDN: eq. (9) clamped at the positivity floor."""
        return np.maximum(self.raw(q_des_deg), self.floor)

    def to_dict(self) -> dict:
        return {k: np.asarray(getattr(self, k)).tolist() for k in ("centers_deg", "weights", "sigma_deg", "floor")}

    @classmethod
    def from_dict(cls, d: dict) -> GainNetwork:
        return cls(**{k: np.asarray(d[k], float) for k in ("centers_deg", "weights", "sigma_deg", "floor")})

    @classmethod
    def from_json(cls, path) -> GainNetwork:
        with open(path) as fh:
            return cls.from_dict(json.load(fh)["network"])


def fit_network(centers_deg, kp_train, sigma_deg, floor, *, max_condition_number=1e12,
                strict_condition11=False) -> tuple[GainNetwork, dict]:
    """Solve eq. (12) for each joint; returns the network and a fit report.

    Raises ``ValueError`` when Φ is singular or worse conditioned than
    ``max_condition_number`` (naming the σ to lower), and, with
    ``strict_condition11``, when a σ violates (11).
    """
    centers = np.asarray(centers_deg, float)
    kp_train = np.asarray(kp_train, float)
    report, weights = {"joints": []}, []
    for i, s in enumerate(np.asarray(sigma_deg, float)):
        phi = activation_matrix(centers, s)
        act = max_offdiag_activation(centers, s)
        cond = float(np.linalg.cond(phi))
        if strict_condition11 and act >= 0.5:
            raise ValueError(
                f"rbf.sigma_deg[{i}] = {s} violates condition (11): largest off-diagonal activation "
                f"{act:.3f} >= 0.5; use sigma < {sigma_rule11(centers, 1.0):.3f} deg")  # act > 0: >= 2 centres
        if not np.isfinite(cond) or cond > max_condition_number:
            raise ValueError(
                f"interpolation system (12) for joint {i + 1} is singular or badly conditioned "
                f"(cond = {cond:.3g} > {max_condition_number:.3g}); lower rbf.sigma_deg[{i}] = {s}")
        weights.append(solve(phi, kp_train[:, i], assume_a="pos"))
        report["joints"].append({"joint": i + 1, "sigma_deg": s, "max_offdiag_activation": act,
                                 "condition11_holds": act < 0.5, "condition_number": cond})
    net = GainNetwork(centers, np.stack(weights, -1), np.asarray(sigma_deg, float), np.asarray(floor, float))
    return net, report


def positivity_report(net: GainNetwork, q1_range_deg, q2_range_deg, n: int, inside=None) -> dict:
    """Evaluate the raw interpolants on an ``n x n`` grid (optionally masked by ``inside``).

    Returns per joint the minimum raw gain, its location, and the fraction of
    grid points where the floor acts.
    """
    g1, g2 = np.meshgrid(np.linspace(*q1_range_deg, n), np.linspace(*q2_range_deg, n), indexing="ij")
    q = np.stack([g1.ravel(), g2.ravel()], -1)
    if inside is not None:
        q = q[inside(q)]
    raw = net.raw(q)
    out = []
    for i in range(2):
        j = int(np.argmin(raw[:, i]))
        out.append({"joint": i + 1, "kp_min": float(raw[j, i]), "at_q1_deg": float(q[j, 0]),
                    "at_q2_deg": float(q[j, 1]), "floor": float(net.floor[i]),
                    "floor_fraction": float(np.mean(raw[:, i] < net.floor[i]))})
    return {"grid_points": int(q.shape[0]), "joints": out}


FIT_COLUMNS = ["joint", "sigma_deg", "max_offdiag_activation", "condition11_holds", "condition_number",
               "kp_min_workspace", "floor_fraction", "heldout_rel_err_median", "heldout_rel_err_max",
               "n_train", "n_heldout", "n_train_infeasible"]


def validation_table(net: GainNetwork, held: pd.DataFrame) -> pd.DataFrame:
    """Held-out points: calibrated vs network gain and the relative error ``(network − calibrated)/calibrated``.

    ``held`` has ``point_id, q_des1_deg, q_des2_deg, kp1, kp2`` (the calibration table's held-out rows).
    """
    q = held[["q_des1_deg", "q_des2_deg"]].to_numpy(float)
    pred = net(q)
    val = pd.DataFrame({"point_id": held["point_id"].to_numpy(), "q_des1_deg": q[:, 0], "q_des2_deg": q[:, 1]})
    for i in (1, 2):
        calibrated = held[f"kp{i}"].to_numpy(float)
        val[f"kp{i}_calibrated"] = calibrated
        val[f"kp{i}_network"] = pred[:, i - 1]
        val[f"kp{i}_rel_err"] = (pred[:, i - 1] - calibrated) / calibrated
    return val


def fit_table(report: dict, positivity: dict, validation: pd.DataFrame, *, n_train: int,
              n_train_infeasible: int) -> pd.DataFrame:
    """One row per joint: condition (11), conditioning, positivity and held-out error."""
    rows = []
    for j, p in zip(report["joints"], positivity["joints"]):
        err = np.abs(validation[f"kp{j['joint']}_rel_err"].to_numpy())
        rows.append({**j, "kp_min_workspace": p["kp_min"], "floor_fraction": p["floor_fraction"],
                     "heldout_rel_err_median": float(np.median(err)), "heldout_rel_err_max": float(err.max()),
                     "n_train": n_train, "n_heldout": len(validation), "n_train_infeasible": n_train_infeasible})
    return pd.DataFrame(rows)[FIT_COLUMNS]
