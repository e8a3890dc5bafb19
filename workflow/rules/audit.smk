# Stage audit: every claim of the paper held against one key's results (pdnstudy.audit).
# The default's, the variants' and the draws' audits are one job per key (rule audit); the reading space's
# other audits are batches of keys (rules audit_batch_*, pdnstudy_workflow.stages.audit.run_batch), each
# key's files declared as outputs of its batch, so `snakemake --summary` lists every one.
from pdnstudy_workflow.layout import audit_batches

SINGLE_AUDITS = sorted({recs["audit"]["key"] for recs in [*RECORDS.values(), *DRAW_RECORDS]})
AUDIT_BATCHES = audit_batches({k: r for k, r in BY_KEY["audit"].items() if k not in SINGLE_AUDITS},
                              STAGES["audit"].batch)


rule audit:
    """Every claim of data/claims.yaml held against one key's results."""
    input:
        unpack(audit_tables),  # the tables of layout.audit_table_paths, by the names the audit reads
        manifests=upstream_manifests("audit"),
        claims="data/claims.yaml",
        margins="data/margins.yaml",
        lib=stage_lib("audit"),
    output:
        audit="results/audit/{key}/audit.csv",
        manifest="results/audit/{key}/manifest.json",
    params:
        record=record("audit"),
    wildcard_constraints:
        key="|".join(SINGLE_AUDITS),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/audit/{key}.log",
    run:
        run_stage("audit", input, output, params, wildcards, log, rule, conda_env, conda_base_path)


for _batch, _keys in AUDIT_BATCHES.items():

    rule:
        """The reading space's audits of one batch of keys (each as the audit rule would write it)."""
        name:
            f"audit_batch_{_batch}"
        input:
            tables=sorted({p for k in _keys for p in audit_table_paths(BY_KEY["audit"][k]["inputs"]).values()}),
            manifests=sorted({stage_path(s, i, "manifest") for k in _keys
                              for s, i in BY_KEY["audit"][k]["inputs"].items()}),
            claims="data/claims.yaml",
            margins="data/margins.yaml",
            lib=stage_lib("audit"),
        output:
            expand("results/audit/{key}/audit.csv", key=_keys),
            expand("results/audit/{key}/manifest.json", key=_keys),
        params:
            records=[BY_KEY["audit"][k] for k in _keys],
        conda:
            "../envs/pdnstudy.yaml"
        log:
            f"logs/audit_batch/{_batch}.log",
        run:
            run_stage("audit", input, output, params, wildcards, log, rule, conda_env, conda_base_path)

