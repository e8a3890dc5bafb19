"""Stage `montecarlo` (one chunk of trials at one set-point)."""

from __future__ import annotations

import time

import numpy as np

from pdnstudy.experiments.montecarlo import run_chunk
from pdnstudy.io import write_npz
from pdnstudy.method.rbf import GainNetwork
from pdnstudy_workflow.verify import start_job


def run(job) -> None:
    cfg, log = start_job(job)
    w = job.wildcards
    mc = cfg["montecarlo"]
    sp, chunk = int(w.sp), int(w.chunk)
    trials = np.arange(chunk * mc["chunk_size"], min((chunk + 1) * mc["chunk_size"], mc["trials"]))
    log.info("set-point %d %s deg, chunk %d: trials %d-%d (%s mode, sd %g, bound %g)", sp, mc["setpoints_deg"][sp],
             chunk, trials[0], trials[-1], mc["mode"], mc["rel_sd"], mc["rel_bound"])
    t0 = time.perf_counter()
    cols, bands = run_chunk(cfg, GainNetwork.from_json(job.input.network), sp, trials)
    log.info("set-point %d, chunk %d done in %.2f s", sp, chunk, time.perf_counter() - t0)
    write_npz(job.output.chunk, **{f"col_{k}": v for k, v in cols.items()},
              **{f"band_{k}": v for k, v in bands.items()})
