from pdnstudy.layout import STAT_TABLES


def mc_source(wildcards):
    v = effective_variant(config, wildcards.variant, "montecarlo")
    return {"trials": f"results/{v}/montecarlo/trials.csv", "bands": f"results/{v}/montecarlo/bands.npz"}


rule statistics:
    """Lilliefors, Kruskal–Wallis, bootstrap CIs, Dunn–Holm, Friedman/Wilcoxon, improvement over the worst."""
    input:
        unpack(mc_source),
        lib=lib("analysis", "stats"),
    output:
        **{t: f"results/{{variant}}/stats/{t}.csv" for t in STAT_TABLES},
    params:
        cfg=lambda w: sections(vcfg(w), "statistics", "seed", "montecarlo"),
    log:
        "logs/{variant}/statistics.log",
    benchmark:
        "results/benchmarks/{variant}/statistics.tsv"
    script:
        "../scripts/statistics.py"
