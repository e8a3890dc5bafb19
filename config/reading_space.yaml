# The reading space on: snakemake --cores 2 --configfile config/reading_space.yaml (merged over config/config.yaml).
# About 20 min of 2 cores for the 96-reading design and one search round (docs/reading_space.md).
readings:
  run: true
