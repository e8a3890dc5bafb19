"""Stage `statistics`: the Monte Carlo tests of Section 4.2."""
from pdnstudy.analysis import analyze, robustness
from pdnstudy.io import read_csv, write_csv
from pdnstudy.verify import finish_job, load_npz, start_job

cfg, log = start_job(snakemake)  # noqa: F821
out = snakemake.output  # noqa: F821
s = cfg["statistics"]
trials = read_csv(snakemake.input.trials)  # noqa: F821
log.info("%d trial rows; alpha %g, %d bootstrap resamples (%s)", len(trials), s["alpha"],
         s["bootstrap_resamples"], s["ci_method"])
tables = analyze(trials, seed=cfg["seed"], alpha=s["alpha"], ci_level=s["ci_level"],
                 n_resamples=s["bootstrap_resamples"], ci_method=s["ci_method"])
tables["robustness"] = robustness(trials, load_npz(snakemake.input.bands, "montecarlo_gather"),  # noqa: F821
                                  cfg["montecarlo"]["horizon_s"])
for name, df in tables.items():
    write_csv(df, out[name])
finish_job(snakemake, {"trial_rows": len(trials)})  # noqa: F821
imp = tables["improvement"]
log.info("improvement over the worst:\n%s", imp.to_string(index=False))
