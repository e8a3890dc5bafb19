# Runs every job as its own local process through the cluster-generic executor, the way a batch
# scheduler would (one job script per job, nothing shared in memory with the main Snakemake process).
# It is how tests/workflow/test_pipeline.py shows that every job is self-contained. Run from the project root:
#   snakemake --profile workflow/profiles/cluster-generic-local --configfile .test/config/config.yaml
# For a real scheduler, swap the three commands for sbatch/squeue/scancel or qsub/qstat/qdel wrappers.
executor: cluster-generic
cluster-generic-submit-cmd: "bash workflow/profiles/cluster-generic-local/submit.sh"
cluster-generic-status-cmd: "bash workflow/profiles/cluster-generic-local/status.sh"
cluster-generic-cancel-cmd: "workflow/profiles/cluster-generic-local/cancel.sh"
jobs: 2                             # jobs "queued" at once
seconds-between-status-checks: 1    # local jobs are short; a real cluster wants the default (10 s) or more
max-status-checks-per-second: 20
latency-wait: 5
rerun-incomplete: true
printshellcmds: true
default-resources:
  mem_mb: 2000
  runtime: 30
