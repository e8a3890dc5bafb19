rule statistics:
    """Lilliefors, Kruskal–Wallis, bootstrap CIs, Dunn–Holm, Friedman/Wilcoxon, improvement over the worst."""
    input:
        unpack(job_input("statistics")),
    output:
        **JOBS["statistics"]["output"],
    params:
        record=record("statistics"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        JOBS["statistics"]["log"],
    benchmark:
        "results/benchmarks/statistics/{key}.tsv"
    script:
        job_script("statistics")
