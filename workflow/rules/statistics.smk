rule statistics:
    """Lilliefors, Kruskal–Wallis, bootstrap CIs, Dunn–Holm, Friedman/Wilcoxon, improvement over the worst."""
    input:
        trials=upstream("statistics", "montecarlo", "trials"),
        bands=upstream("statistics", "montecarlo", "bands"),
        manifests=upstream_manifests("statistics"),
        lib=lib("statistics"),
    output:
        **stage_outputs("statistics"),
    params:
        record=record("statistics"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/statistics/{key}.log",
    benchmark:
        "results/benchmarks/statistics/{key}.tsv"
    script:
        "../scripts/statistics.py"
