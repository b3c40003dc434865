#!/usr/bin/env bash
# Start a one-node Slurm cluster on this machine (munged + slurmctld + slurmd),
# for running the workflow with `snakemake --profile profiles/slurm` in tests.
#
#   sudo tools/slurm/start.sh [--install]     # --install: apt-get slurm-wlm munge first
#   tools/slurm/stop.sh [--force]
#
# Idempotent and shared: a cluster that is already up (even busy) is kept, and
# the caller (COHESIVE_SLURM_HOLDER, default its parent pid) gets a lease; stop.sh
# stops the daemons when the last live holder leaves (env.sh).
# The node is this host, with all its CPUs and the memory slurmd detects.  No
# systemd and no cgroups are assumed (containers/sandboxes have neither), hence
# proctrack/linuxproc and task/none; no accounting database, hence
# accounting_storage/none and a MinJobAge long enough for `squeue` to report
# finished jobs to Snakemake.  Exits 0 only once `sinfo` shows the node idle.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"

if [[ "${1:-}" == "--install" ]]; then
    if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
    fi
fi
for exe in munged slurmctld slurmd sinfo sbatch; do
    command -v "$exe" >/dev/null || { echo "start.sh: $exe not found (apt-get install slurm-wlm munge, or pass --install)" >&2; exit 2; }
done
[[ $EUID -eq 0 ]] || { echo "start.sh: must run as root (the daemons run as root here)" >&2; exit 2; }

node="$(hostname -s)"
take_lock
mkdir -p "$SLURM_LEASES"
if cluster_up; then
    # up, possibly busy with another holder's jobs: never restart it under them
    touch "$SLURM_LEASES/$HOLDER"
    echo "slurm cluster already up ($COHESIVE_SLURM_DIR; holders: $(live_leases | tr '\n' ' '))"
    exit 0
fi
# A half-started or dead cluster from an earlier run would keep its ports: clear it first.
stop_daemons

mkdir -p "$COHESIVE_SLURM_DIR"/{etc,munge,run,log,ctld,spool}
chmod 700 "$COHESIVE_SLURM_DIR/munge"

# --- munge: a private key and socket, so an existing munged (if any) is untouched
key="$COHESIVE_SLURM_DIR/munge/munge.key"
if [[ ! -s "$key" ]]; then
    # 1024 random bytes, the size mungekey(8) creates by default
    head -c 1024 /dev/urandom >"$key"
fi
chmod 400 "$key"
# --force: munged refuses to run as root or with a key outside /etc/munge otherwise
# (every daemon is started with the lock's fd 9 closed: it would hold the lock for its lifetime)
munged --force --key-file="$key" --socket="$MUNGE_SOCKET" --pid-file="$MUNGE_PID" \
    --log-file="$COHESIVE_SLURM_DIR/log/munged.log" --seed-file="$COHESIVE_SLURM_DIR/munge/munged.seed" 9>&-

# --- slurm.conf
cpus="$(nproc)"
# RealMemory must not exceed what slurmd detects, or the node is drained ("Low RealMemory")
mem_mb="$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p')"
[[ -n "$mem_mb" ]] || { echo "start.sh: could not read RealMemory from 'slurmd -C'" >&2; exit 1; }
cat >"$SLURM_CONF_FILE" <<CONF
$MARKER
ClusterName=cohesive
SlurmctldHost=$node
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$MUNGE_SOCKET
CredType=cred/munge
StateSaveLocation=$COHESIVE_SLURM_DIR/ctld
SlurmdSpoolDir=$COHESIVE_SLURM_DIR/spool
SlurmctldPidFile=$CTLD_PID
SlurmdPidFile=$SLURMD_PID
SlurmctldLogFile=$COHESIVE_SLURM_DIR/log/slurmctld.log
SlurmdLogFile=$COHESIVE_SLURM_DIR/log/slurmd.log
SlurmctldPort=6817
SlurmdPort=6818
# no systemd/cgroup v2 delegation inside the sandbox
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
# cores and memory are the consumable resources Snakemake's cpus_per_task/mem_mb request
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
# a node that was down comes back as soon as slurmd registers
ReturnToService=2
# squeue (Snakemake's status query without an accounting DB) must still see
# finished jobs between two status checks
MinJobAge=600
SlurmctldTimeout=30
# a loaded 2-core CI host can be slow to answer: a node marked down kills its jobs
SlurmdTimeout=300
MessageTimeout=60
InactiveLimit=0
KillWait=10
Waittime=0
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=main Nodes=$node Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
CONF
export SLURM_CONF="$SLURM_CONF_FILE"

# Clients without SLURM_CONF (Snakemake's sbatch/squeue calls) read /etc/slurm/slurm.conf:
# point it at ours, but never replace a configuration that someone else wrote.
if [[ -e "$SYSTEM_SLURM_CONF" ]] && ! head -n1 "$SYSTEM_SLURM_CONF" | grep -qxF "$MARKER"; then
    echo "start.sh: $SYSTEM_SLURM_CONF exists and is not ours; leaving it alone." >&2
    echo "          Export SLURM_CONF=$SLURM_CONF_FILE before using this cluster." >&2
else
    mkdir -p "$(dirname "$SYSTEM_SLURM_CONF")"
    cp "$SLURM_CONF_FILE" "$SYSTEM_SLURM_CONF"
fi

# -c: start from a clean state (no jobs left over from an earlier cluster)
slurmctld -c -f "$SLURM_CONF_FILE" 9>&-
slurmd -f "$SLURM_CONF_FILE" -N "$node" 9>&-

# Wait for the node to register and become schedulable.
deadline=$((SECONDS + ${COHESIVE_SLURM_TIMEOUT:-60}))
state=""
until [[ "$state" == idle* ]]; do
    if (( SECONDS >= deadline )); then
        echo "start.sh: node $node not idle after ${COHESIVE_SLURM_TIMEOUT:-60} s (state '${state:-none}')" >&2
        tail -n 20 "$COHESIVE_SLURM_DIR"/log/slurm*.log >&2 || true
        exit 1
    fi
    sleep 0.5
    state="$(sinfo -h -n "$node" -o %t 2>/dev/null || true)"
done
touch "$SLURM_LEASES/$HOLDER"
echo "slurm cluster up: node $node, $cpus CPUs, $mem_mb MB, partition main ($COHESIVE_SLURM_DIR)"
