# The sensitivity table lines up the audits of every variant run; its key covers the variant -> audit key list.
SENSITIVITY = {v: RECORDS[v]["audit"]["key"] for v in VARIANTS}
SENSITIVITY_KEY = config_hash(SENSITIVITY)


rule audit:
    """Every claim of data/claims.yaml held against one key's results."""
    input:
        unpack(audit_tables),  # the tables of layout.audit_table_paths, by the names the audit reads
        manifests=upstream_manifests("audit"),
        claims="data/claims.yaml",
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


rule sensitivity:
    """Claim x variant -> verdict; claims whose verdict flips first."""
    input:
        audits=[stage_path("audit", k, "audit") for k in SENSITIVITY.values()],
        manifests=[stage_path("audit", k, "manifest") for k in SENSITIVITY.values()],
        lib=lib("sensitivity"),
    output:
        table=f"results/sensitivity/{SENSITIVITY_KEY}/sensitivity.csv",
    params:
        variants=SENSITIVITY,
    conda:
        "../envs/pdnstudy.yaml"
    log:
        f"logs/sensitivity/{SENSITIVITY_KEY}.log",
    script:
        "../scripts/sensitivity.py"
