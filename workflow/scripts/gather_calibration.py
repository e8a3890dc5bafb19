"""Gather the calibration chunks (each checked: its points, columns, dtypes) into one table."""
import numpy as np
import pandas as pd

from pdnstudy.io import read_csv, write_csv
from pdnstudy.verify import fail, finish_job, read_table, start_job

cfg, log = start_job(snakemake)  # noqa: F821
points = read_csv(snakemake.input.points)  # noqa: F821
chunks = list(snakemake.input.chunks)  # noqa: F821
parts = np.array_split(np.arange(len(points)), len(chunks))
frames = []
for path, idx in zip(chunks, parts):
    df = read_table(path, "calibrate_chunk", rows=len(idx),
                    columns=["point_id", "split", "q_des1_deg", "q_des2_deg", "kp1", "kp2", "feasible"],
                    # a grid of whole degrees (a workspace_region reading) reads back as int
                    dtypes={"point_id": "iu", "q_des1_deg": "fi", "q_des2_deg": "fi", "feasible": "b"},
                    no_nan=["point_id", "split", "q_des1_deg", "q_des2_deg", "feasible"])
    if df["point_id"].tolist() != points["point_id"].iloc[idx].tolist():
        raise fail(path, f"points {points['point_id'].iloc[idx].tolist()}", f"points {df['point_id'].tolist()}",
                   "calibrate_chunk")
    frames.append(df)
gains = pd.concat(frames, ignore_index=True)
write_csv(gains, snakemake.output.gains)  # noqa: F821
finish_job(snakemake, {"points": len(gains), "feasible": int(gains["feasible"].sum()), "chunks": len(chunks)})  # noqa: F821
log.info("gathered %d rows from chunks 0-%d", len(gains), len(chunks) - 1)
