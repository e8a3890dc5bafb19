rule calibrate_chunk:
    """Section 4.1: PD gains per workspace point that minimize L2 under the paper's criteria."""
    input:
        points="results/workspace/points.csv",
        lib=lib("calibration", "simulate", "metrics", "controllers", "model"),
    output:
        gains="results/calibration/chunks/{chunk}.csv",
    params:
        cfg=sections(config, "simulation", "plant", "metrics", "calibration", "controllers"),
        n_chunks=len(CAL_CHUNKS),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/calibration/{chunk}.log",
    benchmark:
        "results/benchmarks/calibrate_{chunk}.tsv"
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        "../scripts/calibrate_chunk.py"


rule gather_calibration:
    """All 100 calibrated points in one table."""
    input:
        chunks=expand("results/calibration/chunks/{chunk}.csv", chunk=CAL_CHUNKS),
    output:
        gains="results/calibration/gains.csv",
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/calibration/gather.log",
    script:
        "../scripts/gather_csv.py"
