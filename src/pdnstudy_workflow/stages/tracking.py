"""Stage `tracking` (Fig. 8): point-to-point tracking of our owl."""

from __future__ import annotations

import numpy as np
import pandas as pd

from pdnstudy.config import nominal_coefficients
from pdnstudy.dynamics.model import gravity_torque, inverse_kinematics
from pdnstudy.experiments.runs import CONTROLLERS, owl_path_rad, tracking
from pdnstudy.experiments.tables import tracking_table
from pdnstudy.io import write_csv
from pdnstudy.method.owl import owl_outline
from pdnstudy.method.rbf import GainNetwork
from pdnstudy_workflow.verify import finish_job, start_job

#: The stage's registry entry (pdnstudy_workflow.registry reads it from this file, without importing it).
STAGE = {
    "rank": 80,
    "config": ("simulation", "plant", "controllers", "metrics", "tracking"),
    "inputs": ("rbf",),
    "files": {"owl": "owl.csv", "series": "timeseries.npz", "table": "tracking.csv"},
    "rule": "tracking",
    "tables": {"tracking": {"file": "table", "rank": 40}},
}


def run(job) -> None:
    cfg, log = start_job(job)
    out = job.output
    tr = cfg["tracking"]
    xy = owl_outline(tr["n_points"], center_xy_m=tuple(tr["owl_center_m"]), height_m=tr["owl_height_m"])
    q_deg = np.rad2deg(inverse_kinematics(xy, *cfg["plant"]["l_m"]))
    log.info("owl: %d points, q1 in [%.1f, %.1f] deg, q2 in [%.1f, %.1f] deg", len(xy), q_deg[:, 0].min(),
             q_deg[:, 0].max(), q_deg[:, 1].min(), q_deg[:, 1].max())
    res = tracking(cfg, GainNetwork.from_json(job.input.network), q_deg)
    g_nom = gravity_torque(nominal_coefficients(cfg), res.q_rad)
    table = tracking_table(res, g_nom, owl_path_rad(cfg, q_deg, len(res.t_s)), cfg["plant"]["l_m"])
    log.info("tracking:\n%s", table.to_string(index=False))
    write_csv(pd.DataFrame({"point": np.arange(len(xy)), "x_m": xy[:, 0], "y_m": xy[:, 1],
                            "q_des1_deg": q_deg[:, 0], "q_des2_deg": q_deg[:, 1]}), out.owl)
    res.save(out.series)
    write_csv(table, out.table)
    finish_job(job, {"owl_points": len(xy), "controllers": len(CONTROLLERS), "samples": len(res.t_s)})
