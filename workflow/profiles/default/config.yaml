# Local laptop run:  snakemake --workflow-profile workflow/profiles/default
# (equivalently --profile workflow/profiles/default). Snakemake only picks a "default" workflow
# profile up by itself from profiles/default/ beside the Snakefile; ours lives under workflow/,
# so name it on the command line. Any option given on the command line overrides its key here.
cores: 2                    # the whole default config runs in about a minute on 2 cores
printshellcmds: true        # show what each job runs
rerun-incomplete: true      # a job killed half-way is rerun, never trusted
keep-going: false           # stop at the first failing job (the audit needs every stage)
show-failed-logs: false     # a failed job prints one line; its traceback stays in its rule log (named in the error)
latency-wait: 5             # seconds to wait for an output to appear (slow network filesystems)
default-resources:
  mem_mb: 2000
  runtime: 30               # minutes
