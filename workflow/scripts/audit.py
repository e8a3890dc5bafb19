"""Stage `audit`: hold every claim of the paper against one variant's results."""
from pdnstudy.audit import load_claims, run_audit, verdict_counts
from pdnstudy.io import get_logger, read_csv, write_csv

log = get_logger(snakemake.log[0])  # noqa: F821
inp = snakemake.input  # noqa: F821
skip = {"claims", "lib"}
tables = {name: read_csv(path) for name, path in inp.items() if name not in skip}
audit = run_audit(load_claims(inp.claims), tables)
write_csv(audit, snakemake.output.audit)  # noqa: F821
log.info("variant %s: %s", snakemake.wildcards.variant, verdict_counts(audit))  # noqa: F821
