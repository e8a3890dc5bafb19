# Stage audit: every claim of the paper held against one key's results (pdnstudy.audit).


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
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/audit/{key}.log",
    run:
        run_stage("audit", input, output, params, wildcards, log, rule, conda_env, conda_base_path)

