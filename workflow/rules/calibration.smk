# Stage calibration (Section 4.1): the choice among the swept candidates (objective, criteria, settling
# definition), without simulating (pdnstudy.method.calibration_sweep.select).


rule calibration:
    """Section 4.1: the gains per workspace point, chosen among the swept candidates (no simulation)."""
    input:
        sweep=upstream("calibration", "calibration_sweep", "sweep"),
        points=upstream("calibration", "workspace", "points"),
        manifests=upstream_manifests("calibration"),
        lib=stage_lib("calibration"),
    output:
        gains="results/calibration/{key}/gains.csv",
        manifest="results/calibration/{key}/manifest.json",
    params:
        record=record("calibration"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/calibration/{key}.log",
    run:
        run_stage("calibration", input, output, params, wildcards, log, rule, conda_env, conda_base_path)
