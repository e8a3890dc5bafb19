rule workspace:
    """Fig. 1b: the desired positions, half training / half held-out."""
    input:
        unpack(job_input("workspace")),
    output:
        **JOBS["workspace"]["output"],
    params:
        record=record("workspace"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        JOBS["workspace"]["log"],
    script:
        job_script("workspace")
