#!/usr/bin/env bash
# CI step: the slurm profile against a real one-node SLURM on this machine (tests/slurm/, docs/cluster.md).
# Starts the local cluster (installs slurm-wlm and munge when missing), runs the tests marked `slurm` with
# CI=true (a test that cannot reach the cluster is then an error, not a skip), stops the cluster. The cluster
# is stopped on every exit (trap), also when a test fails or the step is interrupted. Run it with the
# project's environment active (.ci/run calls it after installing ".[test]").
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
cluster=tests/slurm/local_cluster.sh
state="$(mktemp -d)"
export PDNSTUDY_SLURM_DIR="$state/slurm"
tests_pid=""
finish() {
    rc=$?
    # the tests run in their own process group (setsid): end it, with the Snakemake runs it started
    # (a Snakemake main process may take its time over SIGTERM: SIGKILL after 15 s)
    if [ -n "$tests_pid" ] && kill -0 -- "-$tests_pid" 2>/dev/null; then
        kill -TERM -- "-$tests_pid" 2>/dev/null || true
        for _ in $(seq 1 30); do kill -0 -- "-$tests_pid" 2>/dev/null || break; sleep 0.5; done
        kill -KILL -- "-$tests_pid" 2>/dev/null || true
    fi
    if [ "$rc" -ne 0 ] && [ -d "$PDNSTUDY_SLURM_DIR/log" ]; then
        echo "CI: slurm step failed (exit $rc); the cluster's logs:" >&2
        tail -n 15 "$PDNSTUDY_SLURM_DIR"/log/*.log >&2 || true
    fi
    bash "$cluster" stop || true
    rm -rf "$state"
    exit "$rc"
}
trap finish EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
bash "$cluster" start
eval "$(bash "$cluster" env)"
echo "CI: the slurm profile on a one-node SLURM ($(sinfo -h -N -o '%N: %c CPUs, %m MB'))"
# in the background and waited for, so that an INT/TERM runs the traps at once, not after the tests
CI=true setsid "${PYTHON:-python}" -m pytest -q -p no:cacheprovider -n 0 -m slurm tests/slurm &
tests_pid=$!
wait "$tests_pid"
echo "CI: slurm step wall time $(( $(date +%s) - start )) s"
