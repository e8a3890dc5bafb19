"""Stage `calibration_sweep`, its gather: the sweep chunks (each checked: its arrays and its points) in one file."""

from __future__ import annotations

import numpy as np

from pdnstudy.io import read_csv, write_npz
from pdnstudy.method.calibration_sweep import SWEEP_ARRAYS, gather
from pdnstudy_workflow.verify import fail, finish_job, load_npz, start_job

#: The stage's registry entry (pdnstudy_workflow.registry reads it from this file, without importing it).
STAGE = {
    "rank": 20,
    # what changes a trajectory, the candidates and the selections whose refine blocks it simulates (criteria
    # and settling bank): pdnstudy.method.calibration_sweep.sweep
    "config": ("simulation", "calibration.horizon_s", "calibration.kp1_bounds", "calibration.kp2_bounds",
               "calibration.coarse_grid", "calibration.refine_grid", "calibration.limits",
               "calibration.settling_bank", "calibration.chunks", "calibration.initial_state",
               "plant.coefficients", "plant.gravity_mps2", "plant.tau_max_Nm", "controllers.pdn.rho"),
    "inputs": ("workspace",),
    "files": {"sweep": "sweep.npz"},
    "rule": "calibration_sweep",
    "chunks": "chunks/{chunk}.npz",
}


def run(job) -> None:
    cfg, log = start_job(job)
    points = read_csv(job.input.points)
    chunks = list(job.input.chunks)
    parts = np.array_split(np.arange(len(points)), len(chunks))
    arrays = []
    for path, idx in zip(chunks, parts, strict=True):
        z = load_npz(path, "calibration_sweep_chunk", keys=SWEEP_ARRAYS)
        want = points[["q_des1_deg", "q_des2_deg"]].to_numpy(float)[idx]
        if z["q_des_deg"].shape != want.shape or not np.array_equal(z["q_des_deg"], want):
            raise fail(path, f"the {len(idx)} points of its chunk", f"{len(z['q_des_deg'])} other points",
                       "calibration_sweep_chunk")
        arrays.append(z)
    sw = gather(arrays)
    write_npz(job.output.sweep, **sw)
    finish_job(job, {"points": len(points), "candidates_simulated": int(sw["simulated"]),
                     "refine_blocks": len(sw["fine_cell"]), "chunks": len(chunks)})
    log.info("gathered %d points (%d trajectories) from chunks 0-%d", len(points), int(sw["simulated"]),
             len(chunks) - 1)
