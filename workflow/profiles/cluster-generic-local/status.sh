#!/usr/bin/env bash
# Status command for submit.sh's jobs: prints exactly one of running | success | failed (what the
# cluster-generic executor expects from --cluster-generic-status-cmd), given the job id.
set -uo pipefail
id="$1"
state="${PDNSTUDY_LOCAL_CLUSTER_DIR:-.snakemake/cluster-generic-local}"
verdict() { if [ "$(cat "$state/$id.exit")" = "0" ]; then echo success; else echo failed; fi; }
if [ -f "$state/$id.exit" ]; then verdict; exit 0; fi
if [ -f "$state/$id.pid" ] && kill -0 "$(cat "$state/$id.pid")" 2>/dev/null; then echo running; exit 0; fi
sleep 0.2  # the process may have ended between the two checks: look once more
if [ -f "$state/$id.exit" ]; then verdict; else echo failed; fi  # gone without an exit status: killed
