rule statistics:
    """Lilliefors, Kruskal–Wallis, bootstrap CIs, Dunn–Holm, Friedman/Wilcoxon, improvement over the worst."""
    input:
        unpack(mc_source),
        lib=lib("analysis", "stats"),
    output:
        **{t: f"results/{{variant}}/stats/{t}.csv" for t in STAT_TABLES},
    params:
        cfg=lambda w: sections(vcfg(w), "statistics", "seed", "montecarlo"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/{variant}/statistics.log",
    benchmark:
        "results/benchmarks/{variant}/statistics.tsv"
    script:
        "../scripts/statistics.py"
