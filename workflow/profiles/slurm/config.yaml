# SLURM cluster run (snakemake-executor-plugin-slurm, Snakemake >= 9):
#   snakemake --profile workflow/profiles/slurm --configfile my_montecarlo.yaml
# See docs/cluster.md. Every job of the DAG becomes one sbatch job; no rule needs editing.
executor: slurm             # = --executor slurm
jobs: 100                   # at most 100 jobs queued/running at once (Monte Carlo chunks are independent)
latency-wait: 60            # shared filesystems can be slow to show a finished job's outputs
rerun-incomplete: true      # a job killed by the scheduler (time/memory limit) is rerun, never trusted
retries: 1                  # resubmit a failed job once (node failure, time limit); a real error fails twice
printshellcmds: true
show-failed-logs: false     # one line per failed job; the rule log (named in the error) has the traceback
max-jobs-per-second: 10     # be kind to the scheduler
local-cores: 1              # cores of the login node for local rules (none here) and bookkeeping

# How the run learns that a job ended (docs/cluster.md, "Status checks"; tests/slurm/ checks both on a real SLURM):
# squeue reads slurmctld, which keeps a finished job for MinJobAge seconds (SLURM's default 300). The plugin
# waits at most 180 s between two checks, so squeue works on any cluster whose MinJobAge is >= 300 s, with or
# without an accounting database. sacct (the plugin's own default) needs slurmdbd: without accounting it
# answers "Slurm accounting storage is disabled" and the run never sees a job end. On a cluster with
# accounting and a MinJobAge below 300 s, use `--slurm-status-command sacct`.
slurm-status-command: squeue
# First check this many seconds after a job is submitted or another one ended; each check that finds nothing
# finished waits 10 s longer (the plugin's fixed step, up to 180 s). The plugin's default (40 s) made the .test
# run 15x slower than a local run; 10 s matches the shortest jobs (two Snakemake starts, ~10 s) and costs one
# squeue call per 10 s at most.
slurm-init-seconds-before-status-checks: 10

# Resources are declared generically; the plugin maps them to sbatch options:
#   threads -> --cpus-per-task, mem_mb -> --mem, runtime (minutes) -> -t.
# A rule's own resources: (calibration_sweep_chunk, montecarlo_chunk declare mem_mb/runtime) win over these.
default-resources:
  mem_mb: 2000
  runtime: 30
  threads: 1
  # slurm_account: "<your account>"      # uncomment if your cluster requires one
  # slurm_partition: "<your partition>"  # otherwise the cluster's default partition is used

# Heavier stages at 10^5 trials (per job, not per workflow; docs/cluster.md has the arithmetic);
# adjust to what results/benchmarks/ reports for your runs.
set-resources:
  montecarlo:        # reads every chunk of a variant, writes ~300 MB of trials.csv at 10^5
    mem_mb: 8000
    runtime: 60
  statistics:               # bootstrap CIs: 2000 resamples x 3*10^5 pooled trials held at once
    mem_mb: 16000
    runtime: 120
