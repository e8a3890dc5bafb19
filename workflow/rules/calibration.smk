rule calibrate_chunk:
    """Section 4.1: PD gains per workspace point that minimize L2 under the paper's criteria."""
    input:
        unpack(job_input("calibrate_chunk")),
    output:
        **JOBS["calibrate_chunk"]["output"],
    params:
        record=record("calibration"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        JOBS["calibrate_chunk"]["log"],
    benchmark:
        "results/benchmarks/calibrate_chunk/{key}/chunk{chunk}.tsv"
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        job_script("calibrate_chunk")


rule gather_calibration:
    """All calibrated points in one table, each chunk checked."""
    input:
        unpack(job_input("gather_calibration")),
    output:
        **JOBS["gather_calibration"]["output"],
    params:
        record=record("calibration"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        JOBS["gather_calibration"]["log"],
    script:
        job_script("gather_calibration")
