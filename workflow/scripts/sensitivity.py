"""Stage `sensitivity`: which verdicts change under the alternative analysis choices."""
from pdnstudy.sensitivity import sensitivity_table
from pdnstudy.io import get_logger, read_csv, write_csv

log = get_logger(snakemake.log[0])  # noqa: F821
audits = {v: read_csv(p) for v, p in zip(snakemake.params.variants, snakemake.input.audits)}  # noqa: F821
table = sensitivity_table(audits)
write_csv(table, snakemake.output.table)  # noqa: F821
log.info("%d of %d claims change verdict in some variant", int((table["flips"] > 0).sum()), len(table))
