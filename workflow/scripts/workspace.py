"""Stage `workspace`: the 100 desired positions of Fig. 1b."""
import numpy as np
import pandas as pd

from pdnstudy.io import get_logger, write_csv
from pdnstudy.workspace import in_hull, workspace_points

cfg = snakemake.params.cfg  # noqa: F821
log = get_logger(snakemake.log[0])  # noqa: F821
pts = workspace_points(cfg)
train = pts["qd_deg"][pts["train"]]
setpoints = np.array(snakemake.params.setpoints_deg, float)  # noqa: F821
inside = in_hull(setpoints, train)
for sp, ok in zip(setpoints, inside):
    log.info("set-point (%.1f, %.1f) deg inside the training hull: %s", *sp, bool(ok))
if not inside.all():
    raise ValueError(f"set-points {setpoints[~inside].tolist()} lie outside the convex hull of the training points")
df = pd.DataFrame({
    "point_id": pts["point_id"], "x_m": pts["xy_m"][:, 0], "y_m": pts["xy_m"][:, 1],
    "qd1_deg": pts["qd_deg"][:, 0], "qd2_deg": pts["qd_deg"][:, 1],
    "split": np.where(pts["train"], "train", "heldout"),
})
write_csv(df, snakemake.output.points)  # noqa: F821
log.info("wrote %d points (%d train)", len(df), int(pts["train"].sum()))
