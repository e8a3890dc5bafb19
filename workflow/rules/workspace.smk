rule workspace:
    """Fig. 1b: the desired positions, half training / half held-out."""
    input:
        lib=stage_lib("workspace"),
    output:
        points="results/workspace/{key}/points.csv",
        manifest="results/workspace/{key}/manifest.json",
    params:
        record=record("workspace"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/workspace/{key}.log",
    run:
        run_stage("workspace", input, output, params, wildcards, log, rule, conda_env, conda_base_path)
