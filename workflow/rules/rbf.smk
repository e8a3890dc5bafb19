rule fit_rbf:
    """Eq. (9), (11), (12): one Gaussian interpolation network per joint."""
    input:
        gains=upstream("rbf", "calibration", "gains"),
        manifests=upstream_manifests("rbf"),
        lib=lib("fit_rbf"),
    output:
        **stage_outputs("rbf"),
    params:
        record=record("rbf"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/fit_rbf/{key}.log",
    script:
        "../scripts/fit_rbf.py"
