"""Stage `audit`: hold every claim of the paper against one key's results."""
from pdnstudy.audit import load_claims, run_audit, verdict_counts
from pdnstudy.io import read_csv, write_csv
from pdnstudy.verify import finish_job, start_job

_, log = start_job(snakemake)  # noqa: F821
inp = snakemake.input  # noqa: F821
skip = {"claims", "lib", "manifests"}
tables = {name: read_csv(path) for name, path in inp.items() if name not in skip}
audit = run_audit(load_claims(inp.claims), tables)
write_csv(audit, snakemake.output.audit)  # noqa: F821
finish_job(snakemake, {"claims": len(audit)})  # noqa: F821
log.info("%s", verdict_counts(audit))
