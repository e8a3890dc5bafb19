"""Stage `tables`: copy the default variant's result tables into reports/ as CSV and Markdown."""
import json
from pathlib import Path

from pdnstudy.audit import audit_markdown
from pdnstudy.audit.draws import with_stability
from pdnstudy.experiments.tables import MONTECARLO_SUMMARY_COLUMNS, REGULATION_COLUMNS, TRACKING_COLUMNS, table1
from pdnstudy.io import markdown_table, read_csv, write_csv, write_text
from pdnstudy_workflow.job import run_script
from pdnstudy_workflow.verify import check_inputs


def main(sm, log):
    inp, out = sm.input, sm.output
    check_inputs(inp, {json.loads(Path(m).read_text())["stage"]: Path(m).parent.name for m in inp.manifests})
    cfg = json.loads(Path(inp.cfg).read_text())
    contract = {"regulation": REGULATION_COLUMNS, "montecarlo_summary": MONTECARLO_SUMMARY_COLUMNS,
                "tracking": TRACKING_COLUMNS}
    for name in sm.params.tables:
        df = table1(cfg) if name == "table1_parameters" else read_csv(inp[name])
        if name in contract:
            df = df[contract[name]]
        write_csv(df, out[f"{name}_csv"])
        write_text(f"# {name}\n\n" + markdown_table(df), out[f"{name}_md"])
        log.info("%s: %d rows", name, len(df))
    audit = with_stability(read_csv(inp.audit), read_csv(inp.draw_stability), inp.draw_stability)
    write_csv(audit, out.audit_csv)
    write_text(audit_markdown(audit), out.audit_md)


run_script(snakemake, main)  # noqa: F821
