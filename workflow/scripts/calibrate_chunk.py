"""Stage `calibration` (one chunk of workspace points): Section 4.1 gain calibration."""
import time

import numpy as np
import pandas as pd

from pdnstudy.calibration import calibrate
from pdnstudy.config import nominal_coefficients, sim_kwargs
from pdnstudy.io import read_csv, write_csv
from pdnstudy.metrics import per_joint_columns
from pdnstudy.verify import start_job

cfg, log = start_job(snakemake)  # noqa: F821
chunk, n_chunks = int(snakemake.wildcards.chunk), cfg["calibration"]["chunks"]  # noqa: F821
points = read_csv(snakemake.input.points)  # noqa: F821
mine = points.iloc[np.array_split(np.arange(len(points)), n_chunks)[chunk]]
cal = cfg["calibration"]
nominal = nominal_coefficients(cfg)
sim = {**sim_kwargs(cfg), "plant": nominal, "nominal": nominal, "horizon_s": cal["horizon_s"]}
log.info("chunk %d of chunks 0-%d: calibrating %d points", chunk, n_chunks - 1, len(mine))
t0 = time.perf_counter()
res = calibrate(mine[["q_des1_deg", "q_des2_deg"]].to_numpy(), rho=cfg["controllers"]["pdn"]["rho"],
                kp1_bounds=cal["kp1_bounds"], kp2_bounds=cal["kp2_bounds"], coarse_grid=cal["coarse_grid"],
                refine_grid=cal["refine_grid"], limits=cal["limits"], sim=sim, objective=cal["objective"])
cols = per_joint_columns(res)
ids = mine[["point_id", "split", "q_des1_deg", "q_des2_deg"]].reset_index(drop=True)
df = pd.concat([ids, pd.DataFrame(cols)], axis=1)
log.info("chunk %d of chunks 0-%d done in %.1f s; %d/%d feasible", chunk, n_chunks - 1, time.perf_counter() - t0,
         int(df["feasible"].sum()), len(df))
write_csv(df, snakemake.output.gains)  # noqa: F821
