"""Stage `sensitivity`: which verdicts change under the alternative analysis choices."""
from pdnstudy.io import get_logger, read_csv, write_csv
from pdnstudy.sensitivity import sensitivity_table
from pdnstudy.verify import check_inputs

log = get_logger(snakemake.log[0])  # noqa: F821
variants = snakemake.params.variants  # noqa: F821  {variant: audit key}
for key in set(variants.values()):
    check_inputs(snakemake.input.audits, {"audit": key})  # noqa: F821
audits = {v: read_csv(p) for v, p in zip(variants, snakemake.input.audits)}  # noqa: F821
table = sensitivity_table(audits)
write_csv(table, snakemake.output.table)  # noqa: F821
log.info("%d of %d claims change verdict in some variant", int((table["flips"] > 0).sum()), len(table))
