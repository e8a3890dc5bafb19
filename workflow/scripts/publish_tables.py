"""Stage `tables`: copy the default variant's result tables into reports/ as CSV and Markdown."""
import json
from pathlib import Path

from pdnstudy.audit import audit_markdown
from pdnstudy.io import get_logger, markdown_table, read_csv, write_csv, write_text
from pdnstudy.tables import MONTECARLO_SUMMARY_COLUMNS, REGULATION_COLUMNS, TRACKING_COLUMNS, table1
from pdnstudy.verify import check_inputs

inp, out = snakemake.input, snakemake.output  # noqa: F821
log = get_logger(snakemake.log[0])  # noqa: F821
check_inputs(inp, {json.loads(Path(m).read_text())["stage"]: Path(m).parent.name for m in inp.manifests})
cfg = json.loads(Path(inp.cfg).read_text())
contract = {"regulation": REGULATION_COLUMNS, "montecarlo_summary": MONTECARLO_SUMMARY_COLUMNS,
            "tracking": TRACKING_COLUMNS}
for name in snakemake.params.tables:  # noqa: F821
    df = table1(cfg) if name == "table1_parameters" else read_csv(inp[name])
    if name in contract:
        df = df[contract[name]]
    write_csv(df, out[f"{name}_csv"])
    write_text(f"# {name}\n\n" + markdown_table(df), out[f"{name}_md"])
    log.info("%s: %d rows", name, len(df))
audit = read_csv(inp.audit)
write_csv(audit, out.audit_csv)
write_text(audit_markdown(audit), out.audit_md)
