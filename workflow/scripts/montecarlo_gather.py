"""Gather Monte Carlo chunks (each checked) into one trial table and the pooled Fig. 5 bands per set-point."""
from collections import defaultdict

import numpy as np
import pandas as pd

from pdnstudy.experiments import CONTROLLERS
from pdnstudy.io import write_csv, write_npz
from pdnstudy.montecarlo import combine_bands
from pdnstudy.verify import fail, finish_job, load_npz, require_table, start_job

cfg, log = start_job(snakemake)  # noqa: F821
mc = cfg["montecarlo"]
ID_COLUMNS = ["setpoint_index", "controller", "trial"]
frames, bands = [], defaultdict(list)
for path in snakemake.input.chunks:  # noqa: F821
    z = load_npz(path, "montecarlo_chunk", keys=[f"col_{c}" for c in ID_COLUMNS] + ["band_n"])
    df = pd.DataFrame({k[4:]: v for k, v in z.items() if k.startswith("col_")})
    sps = np.unique(df["setpoint_index"])
    n = int(z["band_n"])
    require_table(df, path, "montecarlo_chunk", rows=n * len(CONTROLLERS), no_nan=ID_COLUMNS,
                  dtypes={"setpoint_index": "iu", "trial": "iu"})
    if len(sps) != 1:
        raise fail(path, "one set-point per chunk", f"set-points {sps.tolist()}", "montecarlo_chunk")
    frames.append(df)
    bands[int(sps[0])].append({k[5:]: v for k, v in z.items() if k.startswith("band_")})
trials = pd.concat(frames, ignore_index=True).sort_values(ID_COLUMNS, kind="stable")
# one row per set-point x controller x trial, each exactly once
expected = pd.MultiIndex.from_product([range(len(mc["setpoints_deg"])), sorted(CONTROLLERS), range(mc["trials"])])
found = pd.MultiIndex.from_frame(trials[ID_COLUMNS])
if len(found) != len(expected) or not found.sort_values().equals(expected):
    raise fail(", ".join(snakemake.input.chunks), f"{len(expected)} rows, one per set-point x controller x trial",  # noqa: F821
               f"{len(found)} rows ({found.duplicated().sum()} repeated)", "montecarlo_chunk")
write_csv(trials, snakemake.output.trials)  # noqa: F821
pooled = {sp: combine_bands(parts) for sp, parts in sorted(bands.items())}
write_npz(snakemake.output.bands, **{f"sp{sp}_{k}": v for sp, b in pooled.items() for k, v in b.items()})  # noqa: F821
per = trials.groupby(["setpoint_index", "controller"]).size()
finish_job(snakemake, {"rows": len(trials), "per_setpoint_and_controller": int(per.iloc[0]),  # noqa: F821
                       "setpoints": len(mc["setpoints_deg"]), "controllers": len(CONTROLLERS),
                       "chunks": len(snakemake.input.chunks)})  # noqa: F821
log.info("gathered %d rows (%d set-points x %d controllers x %d trials) from %d chunks", len(trials),
         len(mc["setpoints_deg"]), len(CONTROLLERS), mc["trials"], len(snakemake.input.chunks))  # noqa: F821
