# Section 4.1 in two stages (pdnstudy.method.calibration_sweep): the sweep simulates every candidate gain at every
# workspace point (keyed by what changes a trajectory); the calibration chooses among them (objective,
# criteria, settling definition) without simulating, so readings that differ only there share one sweep.


rule sweep_chunk:
    """Section 4.1: every candidate PD gain simulated at one chunk of the workspace points."""
    input:
        points=upstream("calibration_sweep", "workspace", "points"),
        manifests=upstream_manifests("calibration_sweep"),
        lib=lib("sweep_chunk"),
    output:
        chunk="results/calibration_sweep/{key}/chunks/{chunk}.npz",
    params:
        record=record("calibration_sweep"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/sweep_chunk/{key}/chunk{chunk}.log",
    benchmark:
        "results/benchmarks/sweep_chunk/{key}/chunk{chunk}.tsv"
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        "../scripts/sweep_chunk.py"


rule gather_sweep:
    """The sweep of all points in one file, each chunk checked."""
    input:
        chunks=sweep_chunks,
        points=upstream("calibration_sweep", "workspace", "points"),
        manifests=upstream_manifests("calibration_sweep"),
        lib=stage_lib("gather_sweep"),
    output:
        sweep="results/calibration_sweep/{key}/sweep.npz",
        manifest="results/calibration_sweep/{key}/manifest.json",
    params:
        record=record("calibration_sweep"),
    log:
        "logs/gather_sweep/{key}.log",
    run:
        run_stage("gather_sweep", input, output, params, wildcards, log, rule)


rule calibrate:
    """Section 4.1: the gains per workspace point, chosen among the swept candidates (no simulation)."""
    input:
        sweep=upstream("calibration", "calibration_sweep", "sweep"),
        points=upstream("calibration", "workspace", "points"),
        manifests=upstream_manifests("calibration"),
        lib=stage_lib("calibrate"),
    output:
        gains="results/calibration/{key}/gains.csv",
        manifest="results/calibration/{key}/manifest.json",
    params:
        record=record("calibration"),
    log:
        "logs/calibrate/{key}.log",
    run:
        run_stage("calibrate", input, output, params, wildcards, log, rule)
