#!/usr/bin/env bash
# Cancel command for submit.sh's jobs (--cluster-generic-cancel-cmd): kills each job's process group.
state="${PDNSTUDY_LOCAL_CLUSTER_DIR:-.snakemake/cluster-generic-local}"
for id in "$@"; do
    pid="$(cat "$state/$id.pid" 2>/dev/null)" || continue
    kill -TERM -- "-$pid" 2>/dev/null || true
done
