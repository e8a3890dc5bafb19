#!/usr/bin/env bash
# A one-node SLURM on this machine, for the slurm tests (tests/slurm/) and .ci/slurm.sh.
#
#   bash tests/slurm/local_cluster.sh start    # install when missing, start munged/slurmctld/slurmd, wait for idle
#   eval "$(bash tests/slurm/local_cluster.sh env)"   # SLURM_CONF and PATH for sbatch/squeue/srun/...
#   bash tests/slurm/local_cluster.sh status   # running | stopped
#   bash tests/slurm/local_cluster.sh stop     # stops exactly the daemons it started, by pid
#
# Everything (slurm.conf, munge key and socket, state, spool, logs, pid files) lives in one directory,
# $PDNSTUDY_SLURM_DIR (default ${TMPDIR:-/tmp}/pdnstudy-slurm); nothing under /etc is read or written,
# so the client commands need SLURM_CONF. Inside a job the plugin's jobstep executor drops every SLURM_*
# variable but a few before it calls srun (snakemake-executor-plugin-slurm issue #164), so `env` also puts
# $dir/bin first on PATH: wrappers of the client commands that set SLURM_CONF themselves. The node advertises this
# host's cores and memory (`slurmd -C`). No accounting database: AccountingStorageType=none, so `sacct`
# answers "accounting storage is disabled" and the profile's status command is squeue; MinJobAge keeps
# finished jobs visible to squeue (docs/cluster.md says why 300 s). start and stop are idempotent.
# Needs root (the daemons run as root; a missing install is done with apt-get).
set -euo pipefail

dir="${PDNSTUDY_SLURM_DIR:-${TMPDIR:-/tmp}/pdnstudy-slurm}"
conf="$dir/etc/slurm.conf"
# How long finished jobs stay in slurmctld (so in `squeue --states=all` and `scontrol show job`): an hour, so a
# test reads every job of its run back (the profile needs >= 300 s, SLURM's default; docs/cluster.md).
min_job_age_s="${PDNSTUDY_SLURM_MIN_JOB_AGE_S:-3600}"
start_timeout_s="${PDNSTUDY_SLURM_START_TIMEOUT_S:-60}"
daemons=(slurmd slurmctld munged)  # stop order (start order is the reverse)

log() { echo "local_cluster: $*" >&2; }

pid_of() {  # the pid a daemon of this cluster wrote, when that process is alive
    local f="$dir/run/$1.pid" pid
    [ -s "$f" ] || return 1
    pid="$(cat "$f")"
    kill -0 "$pid" 2>/dev/null || return 1
    echo "$pid"
}

running() { local d; for d in "${daemons[@]}"; do pid_of "$d" >/dev/null || return 1; done; }

install_when_missing() {
    if command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v munged >/dev/null \
        && command -v sbatch >/dev/null; then
        return 0
    fi
    log "installing slurm-wlm and munge (apt-get)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
}

free_port() {  # a TCP port nothing listens on now (two clusters on one machine must not collide)
    python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

write_wrappers() {  # $dir/bin/<cmd>: the real client command with this cluster's SLURM_CONF
    local cmd real
    mkdir -p "$dir/bin"
    for cmd in sbatch srun squeue scancel sinfo scontrol sacct; do
        real="$(PATH="${PATH//"$dir/bin:"/}" command -v "$cmd")"  # never the wrapper itself
        printf '#!/bin/sh\nSLURM_CONF=%s exec %s "$@"\n' "$conf" "$real" > "$dir/bin/$cmd"
        chmod +x "$dir/bin/$cmd"
    done
}

write_config() {
    local host node ctld_port slurmd_port
    host="$(hostname -s)"
    # "NodeName=<host> CPUs=.. Boards=.. SocketsPerBoard=.. CoresPerSocket=.. ThreadsPerCore=.. RealMemory=.."
    node="$(slurmd -C | head -n 1)"
    case "$node" in NodeName=*) ;; *) log "slurmd -C did not describe this node: $node"; exit 1 ;; esac
    ctld_port="$(free_port)"
    slurmd_port="$(free_port)"
    cat > "$conf" <<EOF
# Written by tests/slurm/local_cluster.sh: a one-node cluster under $dir.
ClusterName=pdnstudy
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket.2
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=task=1
MinJobAge=$min_job_age_s
KillWait=5
InactiveLimit=0
ReturnToService=2
SlurmdTimeout=60
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=main Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
}

start_munge() {
    if [ ! -s "$dir/munge/munge.key" ]; then
        dd if=/dev/urandom of="$dir/munge/munge.key" bs=1 count=1024 status=none
    fi
    chmod 0700 "$dir/munge"
    chmod 0400 "$dir/munge/munge.key"
    # --force: the state directory may sit under a world-writable /tmp, which munged refuses otherwise
    munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket.2" \
        --pid-file="$dir/run/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed"
}

wait_for_idle() {
    local t0 state
    t0="$(date +%s)"
    while :; do
        state="$(SLURM_CONF="$conf" sinfo -h -N -o '%t' 2>/dev/null | head -n 1 || true)"
        if [ "$state" = "idle" ]; then return 0; fi
        if [ $(( $(date +%s) - t0 )) -ge "$start_timeout_s" ]; then
            log "the node is not idle after ${start_timeout_s} s (state: '${state:-none}'); logs in $dir/log"
            tail -n 20 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" >&2 || true
            return 1
        fi
        sleep 0.5
    done
}

start() {
    if running; then
        log "already running ($dir)"
        return 0
    fi
    stop_daemons  # a half-started earlier attempt: stop what is left of it first
    install_when_missing
    mkdir -p "$dir"/{etc,munge,state,spool,run,log}
    write_config
    write_wrappers
    start_munge
    slurmctld -f "$conf"
    slurmd -f "$conf"
    if ! wait_for_idle; then stop_daemons; exit 1; fi
    log "one node idle: $(SLURM_CONF="$conf" sinfo -h -N -o '%N %c CPUs %m MB %t'); SLURM_CONF=$conf"
}

stop_daemons() {
    local d pid i
    for d in "${daemons[@]}"; do
        pid="$(pid_of "$d")" || { rm -f "$dir/run/$d.pid"; continue; }
        kill -TERM "$pid" 2>/dev/null || true
        for i in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        if kill -0 "$pid" 2>/dev/null; then log "$d ($pid) ignored SIGTERM for 10 s: SIGKILL"; kill -KILL "$pid" || true; fi
        rm -f "$dir/run/$d.pid"
    done
}

stop() {
    # slurmstepd processes of jobs still running belong to slurmd's jobs: cancel them first
    if running; then SLURM_CONF="$conf" scancel --full --user "$(id -un)" 2>/dev/null || true; sleep 1; fi
    stop_daemons
    # a job's process can outlive its job (proctrack/linuxproc loses it, e.g. a Snakemake job of a run
    # that was scancelled, seen alive minutes after the tests ended): end every process of a job of this
    # cluster, known by its environment (SLURM_JOB_ID and this cluster's SLURM_CONF)
    for env in /proc/[0-9]*/environ; do
        pid=${env#/proc/}; pid=${pid%/environ}
        vars=$(tr '\0' '\n' 2>/dev/null < "$env") || continue   # gone meanwhile, or not ours to read
        if grep -qx "SLURM_CONF=$conf" <<< "$vars" && grep -q '^SLURM_JOB_ID=' <<< "$vars"; then
            kill -KILL "$pid" 2>/dev/null && log "ended a leftover process of job $(grep '^SLURM_JOB_ID=' <<< "$vars" | cut -d= -f2) (pid $pid)"
        fi
    done
    log "stopped ($dir)"
}

case "${1:-}" in
    start) start ;;
    stop) stop ;;
    status) if running; then echo running; else echo stopped; fi ;;
    env) printf 'export SLURM_CONF=%q\nexport PATH=%q:"$PATH"\n' "$conf" "$dir/bin" ;;
    *) echo "usage: $0 start|stop|status|env" >&2; exit 2 ;;
esac
