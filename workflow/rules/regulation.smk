# Stage regulation (Section 4.2, Fig. 3-4): the three regulators at one set-point on the fitted network.
# One job per key (shared by the variants with that key); each runs its stage function
# (pdnstudy_workflow.stages.<rule>) through run_stage (common.smk).


rule regulation:
    """Fig. 3-4: the three regulators at one set-point, nominal plant; eq. (13) checked along PD/PDN."""
    input:
        network=upstream("regulation", "rbf", "network"),
        manifests=upstream_manifests("regulation"),
        lib=stage_lib("regulation"),
    output:
        series="results/regulation/{key}/timeseries.npz",
        table="results/regulation/{key}/regulation.csv",
        stability="results/regulation/{key}/stability.csv",
        tuning="results/regulation/{key}/tuning_rule.csv",
        manifest="results/regulation/{key}/manifest.json",
    params:
        record=record("regulation"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/regulation/{key}.log",
    run:
        run_stage("regulation", input, output, params, wildcards, log, rule, conda_env, conda_base_path)
