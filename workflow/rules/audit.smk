from pdnstudy.layout import audit_table_paths


def audit_tables(wildcards):
    """The result tables the audit of one variant reads."""
    v = wildcards.variant
    return audit_table_paths(v, effective_variant(config, v, "tracking"))


rule audit:
    """Every claim of data/claims.yaml held against this variant's results."""
    input:
        unpack(audit_tables),
        claims="data/claims.yaml",
        lib=lib("audit"),
    output:
        audit="results/{variant}/audit.csv",
    log:
        "logs/{variant}/audit.log",
    script:
        "../scripts/audit.py"


rule sensitivity:
    """Claim x variant -> verdict; claims whose verdict flips first."""
    input:
        audits=expand("results/{variant}/audit.csv", variant=VARIANTS),
        lib=lib("sensitivity"),
    output:
        table="results/sensitivity.csv",
    params:
        variants=VARIANTS,
    log:
        "logs/sensitivity.log",
    script:
        "../scripts/sensitivity.py"
