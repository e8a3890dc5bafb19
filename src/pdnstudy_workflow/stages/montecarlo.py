"""Gather Monte Carlo chunks (each checked) into one trial table and the pooled Fig. 5 bands per set-point."""

from __future__ import annotations

from collections import defaultdict

import numpy as np
import pandas as pd

from pdnstudy.experiments.montecarlo import combine_bands
from pdnstudy.experiments.runs import CONTROLLERS
from pdnstudy.io import write_csv, write_npz
from pdnstudy_workflow.verify import fail, finish_job, load_npz, require_table, start_job

#: The stage's registry entry (pdnstudy_workflow.registry reads it from this file, without importing it).
STAGE = {
    "rank": 60,
    "config": ("seed", "simulation", "plant", "controllers", "metrics", "montecarlo"),
    "inputs": ("rbf",),
    "files": {"trials": "trials.csv", "bands": "bands.npz"},
    "rule": "montecarlo",
    "chunks": "sp{sp}/chunk{chunk}.npz",
}

ID_COLUMNS = ["setpoint_index", "controller", "trial"]


def run(job) -> None:
    cfg, log = start_job(job)
    mc = cfg["montecarlo"]
    frames, bands = [], defaultdict(list)
    for path in job.input.chunks:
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
    expected = pd.MultiIndex.from_product([range(len(mc["setpoints_deg"])), sorted(CONTROLLERS),
                                           range(mc["trials"])])
    found = pd.MultiIndex.from_frame(trials[ID_COLUMNS])
    if len(found) != len(expected) or not found.sort_values().equals(expected):
        raise fail(", ".join(job.input.chunks), f"{len(expected)} rows, one per set-point x controller x trial",
                   f"{len(found)} rows ({found.duplicated().sum()} repeated)", "montecarlo_chunk")
    write_csv(trials, job.output.trials)
    pooled = {sp: combine_bands(parts) for sp, parts in sorted(bands.items())}
    write_npz(job.output.bands, **{f"sp{sp}_{k}": v for sp, b in pooled.items() for k, v in b.items()})
    per = trials.groupby(["setpoint_index", "controller"]).size()
    finish_job(job, {"rows": len(trials), "per_setpoint_and_controller": int(per.iloc[0]),
                     "setpoints": len(mc["setpoints_deg"]), "controllers": len(CONTROLLERS),
                     "chunks": len(job.input.chunks)})
    log.info("gathered %d rows (%d set-points x %d controllers x %d trials) from %d chunks", len(trials),
             len(mc["setpoints_deg"]), len(CONTROLLERS), mc["trials"], len(job.input.chunks))
