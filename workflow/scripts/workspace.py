"""Stage `workspace`: the desired positions of Fig. 1b (the set-points' hull check is in the config check)."""
import numpy as np
import pandas as pd

from pdnstudy.io import write_csv
from pdnstudy.verify import finish_job, start_job
from pdnstudy.workspace import workspace_points

cfg, log = start_job(snakemake)  # noqa: F821
pts = workspace_points(cfg)
df = pd.DataFrame({
    "point_id": pts["point_id"], "x_m": pts["xy_m"][:, 0], "y_m": pts["xy_m"][:, 1],
    "q_des1_deg": pts["q_des_deg"][:, 0], "q_des2_deg": pts["q_des_deg"][:, 1],
    "split": np.where(pts["train"], "train", "heldout"),
})
write_csv(df, snakemake.output.points)  # noqa: F821
finish_job(snakemake, {"points": len(df), "train": int(pts["train"].sum())})  # noqa: F821
log.info("wrote %d points (%d train)", len(df), int(pts["train"].sum()))
