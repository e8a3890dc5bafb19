# The paper's default reading alone, without the reading space (about 1 min 15 s on 2 cores instead of ~11 min):
# snakemake --cores 2 --configfile config/default_only.yaml (merged over config/config.yaml). Its report
# says the reading space was not run. `snakemake --cores 2 default` builds the same tables and figures
# without the README.
readings:
  run: false
