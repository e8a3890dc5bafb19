"""Stage `montecarlo` (one chunk of trials at one set-point)."""
import time

import numpy as np

from pdnstudy.io import write_npz
from pdnstudy.montecarlo import run_chunk
from pdnstudy.rbf import GainNetwork
from pdnstudy.verify import start_job

cfg, log = start_job(snakemake)  # noqa: F821
w = snakemake.wildcards  # noqa: F821
mc = cfg["montecarlo"]
sp, chunk = int(w.sp), int(w.chunk)
trials = np.arange(chunk * mc["chunk_size"], min((chunk + 1) * mc["chunk_size"], mc["trials"]))
log.info("set-point %d %s deg, chunk %d: trials %d-%d (%s mode, sd %g, bound %g)", sp, mc["setpoints_deg"][sp],
         chunk, trials[0], trials[-1], mc["mode"], mc["rel_sd"], mc["rel_bound"])
t0 = time.perf_counter()
cols, bands = run_chunk(cfg, GainNetwork.from_json(snakemake.input.network), sp, trials)  # noqa: F821
log.info("set-point %d, chunk %d done in %.2f s", sp, chunk, time.perf_counter() - t0)
write_npz(snakemake.output.chunk, **{f"col_{k}": v for k, v in cols.items()},  # noqa: F821
          **{f"band_{k}": v for k, v in bands.items()})
