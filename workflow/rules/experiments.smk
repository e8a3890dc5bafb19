# The experiments of Section 4 on the fitted network: one job per key (shared by the variants with that key).


rule regulation:
    """Fig. 3-4: the three regulators at one set-point, nominal plant; eq. (13) checked along PD/PDN."""
    input:
        unpack(job_input("regulation")),
    output:
        **JOBS["regulation"]["output"],
    params:
        record=record("regulation"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        JOBS["regulation"]["log"],
    script:
        job_script("regulation")


rule disturbance:
    """Fig. 7: a torque pulse after regulation."""
    input:
        unpack(job_input("disturbance")),
    output:
        **JOBS["disturbance"]["output"],
    params:
        record=record("disturbance"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        JOBS["disturbance"]["log"],
    script:
        job_script("disturbance")


rule tracking:
    """Fig. 8: point-to-point tracking of the owl."""
    input:
        unpack(job_input("tracking")),
    output:
        **JOBS["tracking"]["output"],
    params:
        record=record("tracking"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        JOBS["tracking"]["log"],
    benchmark:
        "results/benchmarks/tracking/{key}.tsv"
    script:
        job_script("tracking")


rule montecarlo_chunk:
    """Section 4.2: one chunk of Monte Carlo trials at one set-point, all three controllers."""
    input:
        unpack(job_input("montecarlo_chunk")),
    output:
        **JOBS["montecarlo_chunk"]["output"],
    params:
        record=record("montecarlo"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        JOBS["montecarlo_chunk"]["log"],
    benchmark:
        "results/benchmarks/montecarlo_chunk/{key}/sp{sp}_chunk{chunk}.tsv"
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        job_script("montecarlo_chunk")


rule montecarlo_gather:
    """All trials in one table (each chunk checked), and the Fig. 5 bands pooled over chunks."""
    input:
        unpack(job_input("montecarlo_gather")),
    output:
        **JOBS["montecarlo_gather"]["output"],
    params:
        record=record("montecarlo"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        JOBS["montecarlo_gather"]["log"],
    script:
        job_script("montecarlo_gather")
