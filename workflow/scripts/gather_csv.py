"""Concatenate chunk tables in the order given."""
import pandas as pd

from pdnstudy.io import get_logger, read_csv, write_csv

log = get_logger(snakemake.log[0])  # noqa: F821
df = pd.concat([read_csv(p) for p in snakemake.input.chunks], ignore_index=True)  # noqa: F821
write_csv(df, snakemake.output[0])  # noqa: F821
log.info("gathered %d rows from %d chunks", len(df), len(snakemake.input.chunks))  # noqa: F821
