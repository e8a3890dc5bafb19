"""Stage `calibration_sweep` (one chunk of workspace points): every candidate gain of Section 4.1 simulated.

A script job (its own process: the sweep is the study's heaviest simulation, and processes run it on
every core), logged by pdnstudy_workflow.job.run_script like every job."""
import time

import numpy as np

from pdnstudy.io import read_csv, write_npz
from pdnstudy.method.calibration import initial_states
from pdnstudy.method.calibration_sweep import sweep, sweep_sim
from pdnstudy_workflow.job import run_script
from pdnstudy_workflow.verify import start_job


def main(sm, log):
    cfg, _ = start_job(sm, log)
    chunk, n_chunks = int(sm.wildcards.chunk), cfg["calibration"]["chunks"]
    points = read_csv(sm.input.points)
    rows = np.array_split(np.arange(len(points)), n_chunks)[chunk]
    mine = points.iloc[rows]
    cal = cfg["calibration"]
    q0 = initial_states(points[["q_des1_deg", "q_des2_deg"]].to_numpy(), cal["initial_state"],
                        cfg["simulation"]["initial_q_deg"])
    log.info("chunk %d of chunks 0-%d: sweeping %d points", chunk, n_chunks - 1, len(mine))
    t0 = time.perf_counter()
    res = sweep(mine[["q_des1_deg", "q_des2_deg"]].to_numpy(), rho=cfg["controllers"]["pdn"]["rho"],
                kp1_bounds=cal["kp1_bounds"], kp2_bounds=cal["kp2_bounds"], coarse_grid=cal["coarse_grid"],
                refine_grid=cal["refine_grid"], limits=cal["limits"], sim=sweep_sim(cfg),
                settling_bank=cal["settling_bank"], q0_deg=None if q0 is None else q0[rows])
    log.info("chunk %d of chunks 0-%d done in %.1f s: %d trajectories (%d refine blocks)", chunk, n_chunks - 1,
             time.perf_counter() - t0, int(res["simulated"]), len(res["fine_cell"]))
    write_npz(sm.output.chunk, **res)


run_script(snakemake, main)  # noqa: F821
