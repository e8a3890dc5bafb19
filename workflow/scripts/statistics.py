"""Stage `statistics`: the Monte Carlo tests of Section 4.2 for one variant."""
import numpy as np

from pdnstudy.analysis import analyze, robustness
from pdnstudy.io import get_logger, read_csv, write_csv

cfg = snakemake.params.cfg  # noqa: F821
out = snakemake.output  # noqa: F821
log = get_logger(snakemake.log[0])  # noqa: F821
s = cfg["statistics"]
trials = read_csv(snakemake.input.trials)  # noqa: F821
log.info("%d trial rows; alpha %g, %d bootstrap resamples (%s)", len(trials), s["alpha"],
         s["bootstrap_resamples"], s["ci_method"])
tables = analyze(trials, seed=cfg["seed"], alpha=s["alpha"], ci_level=s["ci_level"],
                 n_resamples=s["bootstrap_resamples"], ci_method=s["ci_method"])
with np.load(snakemake.input.bands) as z:  # noqa: F821
    tables["robustness"] = robustness(trials, {k: z[k] for k in z.files}, cfg["montecarlo"]["horizon_s"])
for name, df in tables.items():
    write_csv(df, out[name])
imp = tables["improvement"]
log.info("improvement over the worst:\n%s", imp.to_string(index=False))
