"""Stage `calibration_sweep` (one chunk of workspace points): every candidate gain of Section 4.1 simulated."""
import time

import numpy as np

from pdnstudy.calibration_sweep import sweep, sweep_sim
from pdnstudy.io import read_csv, write_npz
from pdnstudy.verify import start_job

cfg, log = start_job(snakemake)  # noqa: F821
chunk, n_chunks = int(snakemake.wildcards.chunk), cfg["calibration"]["chunks"]  # noqa: F821
points = read_csv(snakemake.input.points)  # noqa: F821
mine = points.iloc[np.array_split(np.arange(len(points)), n_chunks)[chunk]]
cal = cfg["calibration"]
log.info("chunk %d of chunks 0-%d: sweeping %d points", chunk, n_chunks - 1, len(mine))
t0 = time.perf_counter()
res = sweep(mine[["q_des1_deg", "q_des2_deg"]].to_numpy(), rho=cfg["controllers"]["pdn"]["rho"],
            kp1_bounds=cal["kp1_bounds"], kp2_bounds=cal["kp2_bounds"], coarse_grid=cal["coarse_grid"],
            refine_grid=cal["refine_grid"], limits=cal["limits"], sim=sweep_sim(cfg),
            settling_bank=cal["settling_bank"])
log.info("chunk %d of chunks 0-%d done in %.1f s: %d trajectories (%d refine blocks)", chunk, n_chunks - 1,
         time.perf_counter() - t0, int(res["simulated"]), len(res["fine_cell"]))
write_npz(snakemake.output.chunk, **res)  # noqa: F821
