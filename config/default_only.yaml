# The paper's default reading alone, without the reading space (a fraction of the whole study's time,
# measured by benchmarks/bench_study.py):
# snakemake --cores 2 --configfile config/default_only.yaml (merged over config/config.yaml). Its report
# says the reading space was not run, so it goes to a folder of its own under results/ (git-ignored), never
# over the committed reports/. `snakemake --cores 2 default` builds the same tables and figures without the README.
reports_dir: results/reports_default_only
readings:
  run: false
