rule rbf:
    """Eq. (9), (11), (12): one Gaussian interpolation network per joint."""
    input:
        gains=upstream("rbf", "calibration", "gains"),
        manifests=upstream_manifests("rbf"),
        lib=stage_lib("rbf"),
    output:
        network="results/rbf/{key}/network.json",
        validation="results/rbf/{key}/validation.csv",
        fit="results/rbf/{key}/rbf_fit.csv",
        manifest="results/rbf/{key}/manifest.json",
    params:
        record=record("rbf"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/rbf/{key}.log",
    run:
        run_stage("rbf", input, output, params, wildcards, log, rule, conda_env, conda_base_path)
