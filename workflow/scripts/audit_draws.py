"""Rule `audit_draws`: the default's audit over its Monte Carlo draws (pdnstudy.audit.draws) and its margin
curve (pdnstudy.audit.evaluate.margin_curve)."""
import json
from pathlib import Path

from pdnstudy.audit import load_claims, load_margins, margin_curve
from pdnstudy.audit.definitions import apply_definitions, claims_under
from pdnstudy.audit.draws import count_range, draw_table
from pdnstudy.io import read_csv, write_csv
from pdnstudy_workflow.job import run_script
from pdnstudy_workflow.verify import check_file, check_inputs, read_manifest, stage_keys_of

SKIP = {"audits", "manifests", "claims", "margins", "cfg", "lib"}


def main(sm, log):
    inp, out = sm.input, sm.output
    for audit, manifest in zip(inp.audits, inp.manifests):  # one audit per draw, each under its own key
        check_file(audit, read_manifest(manifest, "audit", Path(audit).parent.name, None), manifest)
    tables = {name: inp[name] for name in inp.keys() if name not in SKIP}
    check_inputs(tables, stage_keys_of(tables))
    cfg = json.loads(Path(inp.cfg).read_text())
    draws = draw_table([read_csv(a) for a in inp.audits])
    write_csv(draws, out.draws)
    write_csv(count_range(draws), out.counts)
    tables = apply_definitions({name: read_csv(path) for name, path in tables.items()}, cfg["definitions"])
    claims = claims_under(load_claims(inp.claims), cfg["definitions"])
    write_csv(margin_curve(claims, tables, load_margins(inp.margins)), out.margin_curve)
    log.info("%d draws of %d result claims", draws["draw"].nunique(), draws["claim_id"].nunique())


run_script(snakemake, main)  # noqa: F821
