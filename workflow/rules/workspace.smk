rule workspace:
    """Fig. 1b: the desired positions, half training / half held-out."""
    input:
        lib=lib("workspace"),
    output:
        **stage_outputs("workspace"),
    params:
        record=record("workspace"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/workspace/{key}.log",
    script:
        "../scripts/workspace.py"
