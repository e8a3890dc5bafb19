#!/usr/bin/env bash
# Stand-in for a batch scheduler's submit command (sbatch, qsub) on one machine, for the cluster-generic
# executor test: `--cluster-generic-submit-cmd "bash workflow/profiles/cluster-generic-local/submit.sh"`.
# Snakemake calls it with the job script as the last argument. The script is copied (Snakemake may
# clean its temp folder), started as a separate, detached process (own session, no stdin), and a
# job id is printed on stdout, as sbatch --parsable does. status.sh and cancel.sh use that id.
# State lives in $PDNSTUDY_LOCAL_CLUSTER_DIR (default .snakemake/cluster-generic-local, beside the run).
set -euo pipefail
jobscript="${!#}"
state="${PDNSTUDY_LOCAL_CLUSTER_DIR:-.snakemake/cluster-generic-local}"
mkdir -p "$state"
id="job$(date +%s%N)$$"
cp "$jobscript" "$state/$id.sh"
# The exit status is written to a temp file and renamed, so status.sh never reads a half-written one.
setsid nohup bash -c 'bash "$1.sh" > "$1.out" 2>&1; echo $? > "$1.exit.tmp"; mv "$1.exit.tmp" "$1.exit"' \
    _ "$state/$id" < /dev/null > /dev/null 2>&1 &
echo $! > "$state/$id.pid"
echo "$id"
