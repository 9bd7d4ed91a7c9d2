#!/usr/bin/env bash
# A real single-node SLURM on this machine, for testing the workflow's SLURM
# profile: Debian's munge, slurmctld and slurmd, started as plain daemons with
# pid files under one state folder, and stopped by those pids.  Needs root.
#
#   profiles/slurm/local-cluster.sh install  # only install the Debian packages (if missing)
#   profiles/slurm/local-cluster.sh start    # install if needed, start, wait until `srun true` works
#   profiles/slurm/local-cluster.sh status
#   profiles/slurm/local-cluster.sh stop     # stop exactly what start started, remove the state
#
# Clients find the cluster through SLURM_CONF=$GG_SLURM_DIR/slurm.conf
# (default folder /tmp/granular-gas-slurm); `start` prints the export line.
# Job steps started inside batch jobs read /etc/slurm/slurm.conf, so while the
# cluster runs that path is a link to the state folder's file (unless the
# machine already has a slurm.conf of its own, which is left alone).
set -euo pipefail

STATE=${GG_SLURM_DIR:-/tmp/granular-gas-slurm}
CONF=$STATE/slurm.conf
# munged runs as the munge user, which must reach its files: keep them out of
# $STATE, whose parent folders may be private to root
MUNGE=${GG_MUNGE_DIR:-/run/granular-gas-munge}

log() { echo "local-cluster: $*" >&2; }

install_packages() {
    # one install at a time: `start` waits for an `install` already under way (.ci/run);
    # the lock's descriptor is closed again so that no daemon inherits it
    exec 9>/tmp/granular-gas-slurm-install.lock
    flock 9
    if ! { command -v slurmctld && command -v slurmd && command -v munged && command -v sbatch; } >/dev/null; then
        log "installing munge, slurmctld, slurmd, slurm-client (Debian packages)"
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -qq >/dev/null
        apt-get install -y -qq munge slurmctld slurmd slurm-client >/dev/null
    fi
    exec 9>&-
}

write_conf() {
    local host cpus mem
    host=$(hostname -s)
    cpus=$(nproc)
    # a job asking more memory than RealMemory never starts: stay below what is free
    mem=$(awk '/MemAvailable/ {printf "%d", $2 / 1024 * 0.8}' /proc/meminfo)
    mkdir -p "$STATE/spool" "$STATE/ctld" "$STATE/log"
    cat >"$CONF" <<CONF
ClusterName=granulargas
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmctldPort=6817
SlurmdPort=6818
AuthType=auth/munge
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/spool
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/log/slurmctld.log
SlurmdLogFile=$STATE/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
# finished jobs stay visible to squeue (the status command without accounting)
MinJobAge=300
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
}

running() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

start() {
    install_packages
    stop quiet
    rm -rf "$STATE"  # saved state can show the node idle before slurmd registered
    write_conf
    rm -rf "$MUNGE" && mkdir -p "$MUNGE" && chown munge:munge "$MUNGE"
    mkdir -p /run/munge && chown munge:munge /run/munge
    [ -f /etc/munge/munge.key ] || { log "no /etc/munge/munge.key (the munge package makes it)"; exit 1; }
    runuser -u munge -- /usr/sbin/munged --pid-file="$MUNGE/munged.pid" --log-file="$MUNGE/munged.log" --seed-file="$MUNGE/munged.seed"
    if [ ! -e /etc/slurm/slurm.conf ] || [ -L /etc/slurm/slurm.conf ]; then
        mkdir -p /etc/slurm
        ln -sfn "$CONF" /etc/slurm/slurm.conf
    fi
    slurmctld -f "$CONF"
    slurmd -f "$CONF"
    export SLURM_CONF=$CONF
    for _ in $(seq 1 60); do
        if timeout 10 srun -N1 -t 1 true 2>/dev/null; then
            log "up: $(sinfo -h -o '%N %c CPUs %m MB %t')"
            echo "export SLURM_CONF=$CONF"
            return
        fi
        sleep 1
    done
    log "slurm did not come up; logs in $STATE/log"
    tail -n 20 "$STATE/log/"*.log >&2 || true
    exit 1
}

stop() {
    local quiet=${1:-}
    for pidfile in "$STATE/slurmd.pid" "$STATE/slurmctld.pid" "$MUNGE/munged.pid"; do
        if running "$pidfile"; then
            local pid
            pid=$(cat "$pidfile")
            kill "$pid"
            for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
            kill -9 "$pid" 2>/dev/null || true
            [ -n "$quiet" ] || log "stopped $(basename "$pidfile" .pid) ($pid)"
        fi
    done
    if [ -L /etc/slurm/slurm.conf ] && [ "$(readlink /etc/slurm/slurm.conf)" = "$CONF" ]; then
        [ -n "$quiet" ] || rm -f /etc/slurm/slurm.conf
    fi
    [ -n "$quiet" ] || rm -rf "$STATE" "$MUNGE"
}

status() {
    local up=0
    for pidfile in "$MUNGE/munged.pid" "$STATE/slurmctld.pid" "$STATE/slurmd.pid"; do
        if running "$pidfile"; then echo "$(basename "$pidfile" .pid): running ($(cat "$pidfile"))"; else echo "$(basename "$pidfile" .pid): stopped"; up=1; fi
    done
    return $up
}

case "${1:-}" in
    install) install_packages ;;
    start) start ;;
    stop) stop ;;
    status) status ;;
    *) echo "usage: $0 install|start|status|stop" >&2; exit 2 ;;
esac
