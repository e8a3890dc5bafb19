rule fit_rbf:
    """Eq. (9), (11), (12): one Gaussian interpolation network per joint."""
    input:
        unpack(job_input("fit_rbf")),
    output:
        **JOBS["fit_rbf"]["output"],
    params:
        record=record("rbf"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        JOBS["fit_rbf"]["log"],
    script:
        job_script("fit_rbf")
