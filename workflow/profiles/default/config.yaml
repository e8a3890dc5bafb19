# Picked up by Snakemake on its own for every run of this workflow (Snakefile + profiles/default/, a link to workflow/profiles/),
# also together with --profile workflow/profiles/slurm: so it holds only settings that are right
# everywhere, and leaves cores, latency and resources to the command line or the other profile
# (a workflow profile's values win over --profile ones). `--workflow-profile none` switches it off.
rerun-incomplete: true      # a job cut off by an interruption is rerun, never trusted (README's command just works)
show-failed-logs: false     # a failed job prints one line; its traceback stays in its rule log (named in the error)
keep-going: false           # stop at the first failing job (the audit needs every stage)
printshellcmds: false      # a `run:` job has no shell command to print (the log named "Shell command: None" for each)
force-use-threads: true     # `run:` jobs (config snapshots, copies) in a thread, not a fresh Snakemake process (~3 s each)
scheduler: greedy           # 22 % less of Snakemake's time a job than the ILP default on the study's DAG shape (17 vs 22 ms; benchmarks/bench_scheduler.py)
