# The experiments of Section 4 on the fitted network: one job per key (shared by the variants with that key).


rule regulation:
    """Fig. 3-4: the three regulators at one set-point, nominal plant; eq. (13) checked along PD/PDN."""
    input:
        network=upstream("regulation", "rbf", "network"),
        manifests=upstream_manifests("regulation"),
        lib=lib("regulation"),
    output:
        **stage_outputs("regulation"),
    params:
        record=record("regulation"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/regulation/{key}.log",
    script:
        "../scripts/regulation.py"


rule disturbance:
    """Fig. 7: a torque pulse after regulation."""
    input:
        network=upstream("disturbance", "rbf", "network"),
        manifests=upstream_manifests("disturbance"),
        lib=lib("disturbance"),
    output:
        **stage_outputs("disturbance"),
    params:
        record=record("disturbance"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/disturbance/{key}.log",
    script:
        "../scripts/disturbance.py"


rule tracking:
    """Fig. 8: point-to-point tracking of the owl."""
    input:
        network=upstream("tracking", "rbf", "network"),
        manifests=upstream_manifests("tracking"),
        lib=lib("tracking"),
    output:
        **stage_outputs("tracking"),
    params:
        record=record("tracking"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/tracking/{key}.log",
    benchmark:
        "results/benchmarks/tracking/{key}.tsv"
    script:
        "../scripts/tracking.py"


rule montecarlo_chunk:
    """Section 4.2: one chunk of Monte Carlo trials at one set-point, all three controllers."""
    input:
        network=upstream("montecarlo", "rbf", "network"),
        manifests=upstream_manifests("montecarlo"),
        lib=lib("montecarlo_chunk"),
    output:
        chunk="results/montecarlo/{key}/sp{sp}/chunk{chunk}.npz",
    params:
        record=record("montecarlo"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/montecarlo_chunk/{key}/sp{sp}_chunk{chunk}.log",
    benchmark:
        "results/benchmarks/montecarlo_chunk/{key}/sp{sp}_chunk{chunk}.tsv"
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        "../scripts/montecarlo_chunk.py"


rule montecarlo_gather:
    """All trials in one table (each chunk checked), and the Fig. 5 bands pooled over chunks."""
    input:
        chunks=mc_chunk_files,
        lib=lib("montecarlo_gather"),
    output:
        **stage_outputs("montecarlo"),
    params:
        record=record("montecarlo"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/montecarlo_gather/{key}.log",
    script:
        "../scripts/montecarlo_gather.py"
