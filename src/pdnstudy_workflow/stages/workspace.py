"""Stage `workspace`: the desired positions of Fig. 1b (the set-points' hull check is in the config check)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from pdnstudy.io import write_csv
from pdnstudy.method.workspace import workspace_points
from pdnstudy_workflow.verify import finish_job, start_job

#: The stage's registry entry (pdnstudy_workflow.registry reads it from this file, without importing it).
STAGE = {
    "rank": 10,
    "config": ("seed", "workspace", "plant.l_m"),
    "inputs": (),
    "files": {"points": "points.csv"},
    "rule": "workspace",
}


def run(job) -> None:
    cfg, log = start_job(job)
    pts = workspace_points(cfg)
    df = pd.DataFrame({
        "point_id": pts["point_id"], "x_m": pts["xy_m"][:, 0], "y_m": pts["xy_m"][:, 1],
        "q_des1_deg": pts["q_des_deg"][:, 0], "q_des2_deg": pts["q_des_deg"][:, 1],
        "split": np.where(pts["train"], "train", "heldout"),
    })
    write_csv(df, job.output.points)
    finish_job(job, {"points": len(df), "train": int(pts["train"].sum())})
    log.info("wrote %d points (%d train)", len(df), int(pts["train"].sum()))
