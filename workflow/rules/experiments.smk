# The experiments of Section 4 on the fitted network: one job per key (shared by the variants with that key).
# Each job runs its stage function (pdnstudy_workflow.stages.<rule>) in this process (run_stage, common.smk).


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
    log:
        "logs/regulation/{key}.log",
    run:
        run_stage("regulation", input, output, params, wildcards, log, rule)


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
    log:
        "logs/disturbance/{key}.log",
    run:
        run_stage("disturbance", input, output, params, wildcards, log, rule)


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
    log:
        "logs/tracking/{key}.log",
    benchmark:
        "results/benchmarks/tracking/{key}.tsv"
    run:
        run_stage("tracking", input, output, params, wildcards, log, rule)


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
    log:
        "logs/montecarlo_chunk/{key}/sp{sp}_chunk{chunk}.log",
    benchmark:
        "results/benchmarks/montecarlo_chunk/{key}/sp{sp}_chunk{chunk}.tsv"
    resources:
        mem_mb=2000,
        runtime=30,
    run:
        run_stage("montecarlo_chunk", input, output, params, wildcards, log, rule)


rule montecarlo_gather:
    """All trials in one table (each chunk checked), and the Fig. 5 bands pooled over chunks."""
    input:
        chunks=mc_chunk_files,
        lib=stage_lib("montecarlo_gather"),
    output:
        trials="results/montecarlo/{key}/trials.csv",
        bands="results/montecarlo/{key}/bands.npz",
        manifest="results/montecarlo/{key}/manifest.json",
    params:
        record=record("montecarlo"),
    log:
        "logs/montecarlo_gather/{key}.log",
    run:
        run_stage("montecarlo_gather", input, output, params, wildcards, log, rule)
