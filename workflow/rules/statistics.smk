rule statistics:
    """Lilliefors, Kruskal–Wallis, bootstrap CIs, Dunn–Holm, Friedman/Wilcoxon, improvement over the worst."""
    input:
        trials=upstream("statistics", "montecarlo", "trials"),
        bands=upstream("statistics", "montecarlo", "bands"),
        manifests=upstream_manifests("statistics"),
        lib=stage_lib("statistics"),
    output:
        summary="results/statistics/{key}/summary.csv",
        lilliefors="results/statistics/{key}/lilliefors.csv",
        kruskal_wallis="results/statistics/{key}/kruskal_wallis.csv",
        dunn="results/statistics/{key}/dunn.csv",
        paired="results/statistics/{key}/paired.csv",
        improvement="results/statistics/{key}/improvement.csv",
        robustness="results/statistics/{key}/robustness.csv",
        pairwise="results/statistics/{key}/pairwise.csv",
        manifest="results/statistics/{key}/manifest.json",
    params:
        record=record("statistics"),
    # measures this job where it has a Snakemake process of its own (a cluster job, --cores 1); in a
    # local run on the worker pool, the shared process tree: the job's log line 'job done in' is its own
    benchmark:
        "results/benchmarks/statistics/{key}.tsv"
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/statistics/{key}.log",
    run:
        run_stage("statistics", input, output, params, wildcards, log, rule, conda_env, conda_base_path)
