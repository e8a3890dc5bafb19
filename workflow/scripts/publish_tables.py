"""Stage `tables`: copy the default variant's result tables into reports/ as CSV and Markdown."""
import json
import shutil
from pathlib import Path

from pdnstudy.audit import audit_markdown, load_claims
from pdnstudy.audit.causes import with_cause_evidence
from pdnstudy.audit.definitions import claims_under
from pdnstudy.audit.draws import with_pooled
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
    for name in sm.params.audit_inputs:  # the audit's inputs, byte for byte (checked above)
        shutil.copyfile(inp[f"audit_input_{name}"], out[f"input_{name}"])
    # the claims as the audit read them (its definitions): the pooled decision rebuilds values from them
    claims = claims_under(load_claims(inp.claims), cfg["definitions"])
    audit = with_pooled(read_csv(inp.audit), read_csv(inp.draws), claims)
    optional = {name: read_csv(inp[name]) for name in ("claim_robustness", "axis_reach") if name in inp.keys()}
    audit = with_cause_evidence(audit, sensitivity=read_csv(inp.sensitivity),
                                robustness=optional.get("claim_robustness"), axis_reach=optional.get("axis_reach"),
                                stand_in=dict(sm.params.stand_in_axes))
    write_csv(audit, out.audit_csv)
    write_text(audit_markdown(audit), out.audit_md)


run_script(snakemake, main)  # noqa: F821
