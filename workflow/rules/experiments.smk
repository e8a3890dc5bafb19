EXPERIMENT_LIB = lib("experiments", "simulate", "metrics", "controllers", "model", "rbf", "tables")
SIM_SECTIONS = ("simulation", "plant", "controllers", "metrics")


rule regulation:
    """Fig. 3-4: the three regulators at one set-point, nominal plant; eq. (13) checked along PD/PDN
    (per variant, where the variant changes it: the settling band enters its Ts columns)."""
    input:
        network="results/rbf/network.json",
        lib=EXPERIMENT_LIB + lib("stability"),
    output:
        series="results/{variant}/regulation/timeseries.npz",
        table="results/{variant}/regulation/regulation.csv",
        stability="results/{variant}/regulation/stability.csv",
        tuning="results/{variant}/regulation/tuning_rule.csv",
    params:
        cfg=lambda w: sections(vcfg(w), *STAGE_SECTIONS["regulation"]),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/{variant}/regulation.log",
    script:
        "../scripts/regulation.py"


rule disturbance:
    """Fig. 7: a torque pulse after regulation."""
    input:
        network="results/rbf/network.json",
        lib=EXPERIMENT_LIB,
    output:
        series="results/disturbance/timeseries.npz",
        table="results/disturbance/disturbance.csv",
    params:
        cfg=sections(config, *SIM_SECTIONS, "regulation", "disturbance"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/disturbance.log",
    script:
        "../scripts/disturbance.py"


rule tracking:
    """Fig. 8: point-to-point tracking of the owl (per variant, where the variant changes it)."""
    input:
        network="results/rbf/network.json",
        lib=EXPERIMENT_LIB + lib("owl"),
    output:
        owl="results/{variant}/tracking/owl.csv",
        series="results/{variant}/tracking/timeseries.npz",
        table="results/{variant}/tracking/tracking.csv",
    params:
        cfg=lambda w: sections(vcfg(w), *STAGE_SECTIONS["tracking"]),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/{variant}/tracking.log",
    benchmark:
        "results/benchmarks/{variant}/tracking.tsv"
    script:
        "../scripts/tracking.py"


rule montecarlo_chunk:
    """Section 4.2: one chunk of Monte Carlo trials at one set-point, all three controllers."""
    input:
        network="results/rbf/network.json",
        lib=EXPERIMENT_LIB + lib("montecarlo"),
    output:
        chunk="results/{variant}/montecarlo/sp{sp}/chunk{chunk}.npz",
    params:
        cfg=lambda w: sections(vcfg(w), *STAGE_SECTIONS["montecarlo"]),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/{variant}/montecarlo/sp{sp}_chunk{chunk}.log",
    benchmark:
        "results/benchmarks/{variant}/montecarlo_sp{sp}_chunk{chunk}.tsv"
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        "../scripts/montecarlo_chunk.py"


rule montecarlo_gather:
    """All trials in one table, and the Fig. 5 bands pooled over chunks."""
    input:
        chunks=mc_chunk_files,
        lib=lib("montecarlo"),
    output:
        trials="results/{variant}/montecarlo/trials.csv",
        bands="results/{variant}/montecarlo/bands.npz",
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/{variant}/montecarlo/gather.log",
    script:
        "../scripts/montecarlo_gather.py"
