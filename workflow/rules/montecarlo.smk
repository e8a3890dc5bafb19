# Stage montecarlo (Section 4.2, Fig. 5-6): the chunk jobs (set-point x chunk of trials) and their gather.
# One job per key (shared by the variants with that key); each runs its stage function
# (pdnstudy_workflow.stages.<rule>) through run_stage (common.smk).


rule montecarlo_chunk:
    """Section 4.2: one chunk of Monte Carlo trials at one set-point, all three controllers."""
    input:
        network=upstream("montecarlo", "rbf", "network"),
        manifests=upstream_manifests("montecarlo"),
        lib=stage_lib("montecarlo_chunk"),
    output:
        chunk="results/montecarlo/{key}/sp{sp}/chunk{chunk}.npz",
    params:
        record=record("montecarlo"),
    # measures this job where it has a Snakemake process of its own (a cluster job, --cores 1); in a
    # local run on the worker pool, the shared process tree: the job's log line 'job done in' is its own
    benchmark:
        "results/benchmarks/montecarlo_chunk/{key}/sp{sp}_chunk{chunk}.tsv"
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/montecarlo_chunk/{key}/sp{sp}_chunk{chunk}.log",
    resources:
        mem_mb=2000,
        runtime=30,
    run:
        run_stage("montecarlo_chunk", input, output, params, wildcards, log, rule, conda_env, conda_base_path)


rule montecarlo:
    """All trials in one table (each chunk checked), and the Fig. 5 bands pooled over chunks."""
    input:
        chunks=mc_chunk_files,
        lib=stage_lib("montecarlo"),
    output:
        trials="results/montecarlo/{key}/trials.csv",
        bands="results/montecarlo/{key}/bands.npz",
        manifest="results/montecarlo/{key}/manifest.json",
    params:
        record=record("montecarlo"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/montecarlo/{key}.log",
    run:
        run_stage("montecarlo", input, output, params, wildcards, log, rule, conda_env, conda_base_path)
