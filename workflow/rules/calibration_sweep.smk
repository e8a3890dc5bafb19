# Stage calibration_sweep (Section 4.1, pdnstudy.method.calibration_sweep): every candidate gain simulated at
# every workspace point, keyed by what changes a trajectory, in chunk jobs and their gather; the calibration
# (calibration.smk) chooses among them, so readings that differ only in how it chooses share one sweep.


rule calibration_sweep_chunk:
    """Section 4.1: every candidate PD gain simulated at one chunk of the workspace points."""
    input:
        points=upstream("calibration_sweep", "workspace", "points"),
        manifests=upstream_manifests("calibration_sweep"),
        lib=lib("calibration_sweep_chunk"),
    output:
        chunk="results/calibration_sweep/{key}/chunks/{chunk}.npz",
    params:
        record=record("calibration_sweep"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/calibration_sweep_chunk/{key}/chunk{chunk}.log",
    benchmark:
        "results/benchmarks/calibration_sweep_chunk/{key}/chunk{chunk}.tsv"
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        "../scripts/calibration_sweep_chunk.py"


rule calibration_sweep:
    """The sweep of all points in one file, each chunk checked."""
    input:
        chunks=sweep_chunks,
        points=upstream("calibration_sweep", "workspace", "points"),
        manifests=upstream_manifests("calibration_sweep"),
        lib=stage_lib("calibration_sweep"),
    output:
        sweep="results/calibration_sweep/{key}/sweep.npz",
        manifest="results/calibration_sweep/{key}/manifest.json",
    params:
        record=record("calibration_sweep"),
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/calibration_sweep/{key}.log",
    run:
        run_stage("calibration_sweep", input, output, params, wildcards, log, rule, conda_env, conda_base_path)
