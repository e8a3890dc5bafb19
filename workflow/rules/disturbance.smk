# Stage disturbance (Section 4.2, Fig. 7): a torque pulse at joint 2 after regulation.
# One job per key (shared by the variants with that key); each runs its stage function
# (pdnstudy_workflow.stages.<rule>) through run_stage (common.smk).


rule disturbance:
    """Fig. 7: a torque pulse after regulation."""
    input:
        network=upstream("disturbance", "rbf", "network"),
        manifests=upstream_manifests("disturbance"),
        lib=stage_lib("disturbance"),
    output:
        series="results/disturbance/{key}/timeseries.npz",
        table="results/disturbance/{key}/disturbance.csv",
        manifest="results/disturbance/{key}/manifest.json",
    params:
        record=record("disturbance"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/disturbance/{key}.log",
    run:
        run_stage("disturbance", input, output, params, wildcards, log, rule, conda_env, conda_base_path)
