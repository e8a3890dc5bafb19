rule fit_rbf:
    """Eq. (9), (11), (12): one Gaussian interpolation network per joint."""
    input:
        gains="results/calibration/gains.csv",
        lib=lib("rbf", "workspace", "model"),
    output:
        network="results/rbf/network.json",
        validation="results/rbf/validation.csv",
        fit="results/rbf/rbf_fit.csv",
    params:
        cfg=sections(config, "rbf", "workspace", "controllers"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/rbf.log",
    script:
        "../scripts/fit_rbf.py"
