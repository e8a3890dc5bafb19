"""Gather Monte Carlo chunks: one trial table and the pooled Fig. 5 bands per set-point."""
import re
from collections import defaultdict

import numpy as np
import pandas as pd

from pdnstudy.io import get_logger, write_csv, write_npz
from pdnstudy.montecarlo import combine_bands

log = get_logger(snakemake.log[0])  # noqa: F821
frames, bands = [], defaultdict(list)
for path in snakemake.input.chunks:  # noqa: F821
    sp = int(re.search(r"sp(\d+)", path).group(1))
    with np.load(path) as z:
        frames.append(pd.DataFrame({k[4:]: z[k] for k in z.files if k.startswith("col_")}))
        bands[sp].append({k[5:]: z[k] for k in z.files if k.startswith("band_")})
trials = pd.concat(frames, ignore_index=True).sort_values(["setpoint_index", "controller", "trial"], kind="stable")
write_csv(trials, snakemake.output.trials)  # noqa: F821
pooled = {sp: combine_bands(parts) for sp, parts in sorted(bands.items())}
write_npz(snakemake.output.bands, **{f"sp{sp}_{k}": v for sp, b in pooled.items() for k, v in b.items()})  # noqa: F821
log.info("gathered %d rows from %d chunks", len(trials), len(snakemake.input.chunks))  # noqa: F821
