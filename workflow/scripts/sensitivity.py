"""Stage `sensitivity`: which verdicts change under the alternative analysis choices."""
from pdnstudy.audit.sensitivity import sensitivity_table
from pdnstudy.io import read_csv, write_csv
from pdnstudy_workflow.job import run_script
from pdnstudy_workflow.verify import check_inputs


def main(sm, log):
    variants = sm.params.variants  # {variant: audit key}
    for key in set(variants.values()):
        check_inputs(sm.input.audits, {"audit": key})
    audits = {v: read_csv(p) for v, p in zip(variants, sm.input.audits)}
    table = sensitivity_table(audits)
    write_csv(table, sm.output.table)
    log.info("%d of %d claims change verdict in some variant", int((table["flips"] > 0).sum()), len(table))


run_script(snakemake, main)  # noqa: F821
