"""Stage `calibration`: the Section 4.1 gains chosen among the swept candidates (no simulation)."""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

from pdnstudy.dynamics.metrics import per_joint_columns
from pdnstudy.io import read_csv, write_csv
from pdnstudy.method.calibration_sweep import SWEEP_ARRAYS, SweepMiss, select
from pdnstudy_workflow.verify import fail, finish_job, load_npz, start_job

#: The stage's registry entry (pdnstudy_workflow.registry reads it from this file, without importing it).
STAGE = {
    "rank": 30,
    # the choice among the swept candidates (pdnstudy.method.calibration_sweep.select): no simulation
    "config": ("metrics", "calibration.objective", "calibration.limits"),
    "inputs": ("workspace", "calibration_sweep"),
    "files": {"gains": "gains.csv"},
    "rule": "calibration",
    "tables": {"calibration": {"file": "gains", "rank": 50}},
}


def run(job) -> None:
    cfg, log = start_job(job)
    path = job.input.sweep
    points = read_csv(job.input.points)
    sw = load_npz(path, "calibration_sweep", keys=SWEEP_ARRAYS)
    if not np.array_equal(sw["q_des_deg"], points[["q_des1_deg", "q_des2_deg"]].to_numpy(float)):
        raise fail(path, f"the {len(points)} workspace points of {job.input.points}", "other points",
                   "calibration_sweep")
    cal, m = cfg["calibration"], cfg["metrics"]
    t0 = time.perf_counter()
    try:
        res = select(sw, objective=cal["objective"], settling_band=m["settling_band"],
                     settling_min_step_deg=m["settling_min_step_deg"], limits=cal["limits"])
    except SweepMiss as exc:
        raise SweepMiss(f"{path}: {exc}") from None
    ids = points[["point_id", "split", "q_des1_deg", "q_des2_deg"]].reset_index(drop=True)
    df = pd.concat([ids, pd.DataFrame(per_joint_columns(res))], axis=1)
    log.info("objective %s, band %g, min step %g deg: %d/%d points feasible, chosen in %.3f s", cal["objective"],
             m["settling_band"], m["settling_min_step_deg"], int(df["feasible"].sum()), len(df),
             time.perf_counter() - t0)
    write_csv(df, job.output.gains)
    finish_job(job, {"points": len(df), "feasible": int(df["feasible"].sum())})
