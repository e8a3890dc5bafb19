rule audit:
    """Every claim of data/claims.yaml held against this variant's results."""
    input:
        unpack(audit_tables),
        claims="data/claims.yaml",
        lib=lib("audit", "verdicts"),
    output:
        audit="results/{variant}/audit.csv",
    conda:
        "../envs/pdnstudy.yaml"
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
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/sensitivity.log",
    script:
        "../scripts/sensitivity.py"
