# The sensitivity of the verdicts to the config's variants (sensitivity.run): the audits of every variant
# lined up; its key covers the variant -> audit key list.
SENSITIVITY = {v: RECORDS[v]["audit"]["key"] for v in VARIANTS}
SENSITIVITY_KEY = config_hash(SENSITIVITY)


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
