rule calibrate_chunk:
    """Section 4.1: PD gains per workspace point that minimize L2 under the paper's criteria."""
    input:
        points=upstream("calibration", "workspace", "points"),
        manifests=upstream_manifests("calibration"),
        lib=lib("calibrate_chunk"),
    output:
        gains="results/calibration/{key}/chunks/{chunk}.csv",
    params:
        record=record("calibration"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/calibrate_chunk/{key}/chunk{chunk}.log",
    benchmark:
        "results/benchmarks/calibrate_chunk/{key}/chunk{chunk}.tsv"
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        "../scripts/calibrate_chunk.py"


rule gather_calibration:
    """All calibrated points in one table, each chunk checked."""
    input:
        chunks=calibration_chunks,
        points=upstream("calibration", "workspace", "points"),
        manifests=upstream_manifests("calibration"),
        lib=lib("gather_calibration"),
    output:
        **stage_outputs("calibration"),
    params:
        record=record("calibration"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/gather_calibration/{key}.log",
    script:
        "../scripts/gather_calibration.py"
