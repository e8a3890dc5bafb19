# The paper's default reading alone, without the reading space (a fraction of the whole study's time,
# measured by benchmarks/bench_readings.py):
# snakemake --cores 2 --configfile config/default_only.yaml (merged over config/config.yaml). Its report
# says the reading space was not run. `snakemake --cores 2 default` builds the same tables and figures
# without the README.
readings:
  run: false
