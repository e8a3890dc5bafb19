# Stage tracking (Section 4.3, Fig. 8): point-to-point tracking of the owl path.
# One job per key (shared by the variants with that key); each runs its stage function
# (pdnstudy_workflow.stages.<rule>) through run_stage (common.smk).


rule tracking:
    """Fig. 8: point-to-point tracking of the owl."""
    input:
        network=upstream("tracking", "rbf", "network"),
        manifests=upstream_manifests("tracking"),
        lib=stage_lib("tracking"),
    output:
        owl="results/tracking/{key}/owl.csv",
        series="results/tracking/{key}/timeseries.npz",
        table="results/tracking/{key}/tracking.csv",
        manifest="results/tracking/{key}/manifest.json",
    params:
        record=record("tracking"),
    # measures this job where it has a Snakemake process of its own (a cluster job, --cores 1); in a
    # local run on the worker pool, the shared process tree: the job's log line 'job done in' is its own
    benchmark:
        "results/benchmarks/tracking/{key}.tsv"
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/tracking/{key}.log",
    run:
        run_stage("tracking", input, output, params, wildcards, log, rule, conda_env, conda_base_path)
