# Shared by start.sh and stop.sh (sourced, not run): where the throw-away
# one-node cluster keeps its config, state, logs, pid files and munge socket.
# Everything lives under one directory so that stop.sh can remove it whole.
# The ports (6817/6818) and /etc/slurm/slurm.conf are machine-wide, so there
# is one such cluster per machine, shared by every checkout and test run:
#
# - start.sh and stop.sh run under one lock ($SLURM_LOCK), never interleaved;
# - each user of the cluster holds a lease, a file named by its pid in
#   $SLURM_LEASES (COHESIVE_SLURM_HOLDER, default: the caller of the script);
#   start.sh adds one, stop.sh removes the caller's and stops the daemons only
#   when no live holder is left (stop.sh --force stops them anyway).
#
# Without this, a second start (a second pytest-xdist worker, a second checkout)
# saw the node busy ("alloc", not "idle"), took the cluster for half-started and
# restarted it, killing the daemons under the first run's jobs.
COHESIVE_SLURM_DIR="${COHESIVE_SLURM_DIR:-/tmp/cohesive-slurm}"
SLURM_CONF_FILE="$COHESIVE_SLURM_DIR/etc/slurm.conf"
MUNGE_SOCKET="$COHESIVE_SLURM_DIR/munge/munge.socket.2"
MUNGE_PID="$COHESIVE_SLURM_DIR/munge/munged.pid"
CTLD_PID="$COHESIVE_SLURM_DIR/run/slurmctld.pid"
SLURMD_PID="$COHESIVE_SLURM_DIR/run/slurmd.pid"
# beside the directory, not in it: they outlive a restart of the daemons
SLURM_LOCK="$COHESIVE_SLURM_DIR.lock"
SLURM_LEASES="$COHESIVE_SLURM_DIR.leases"
HOLDER="${COHESIVE_SLURM_HOLDER:-$PPID}"
# Client commands (sbatch, squeue, sinfo, ...) look here when SLURM_CONF is unset,
# which is how Snakemake's executor calls them.
SYSTEM_SLURM_CONF=/etc/slurm/slurm.conf
# First line of every file we write, so that stop.sh removes only our own.
MARKER="# written by cohesive tools/slurm/start.sh"

# pid in file $1 is a live process
alive() { [[ -s "$1" ]] && kill -0 "$(cat "$1")" 2>/dev/null; }

# take the machine-wide lock for the rest of the calling script (fd 9)
take_lock() {
    exec 9>"$SLURM_LOCK"
    flock -w "${COHESIVE_SLURM_LOCK_TIMEOUT:-300}" 9 || { echo "$0: $SLURM_LOCK held for too long" >&2; exit 1; }
}

# live lease holders (pids), after removing the leases of dead ones
live_leases() {
    mkdir -p "$SLURM_LEASES"
    local f pid
    for f in "$SLURM_LEASES"/*; do
        [[ -e "$f" ]] || continue
        pid="$(basename "$f")"
        if kill -0 "$pid" 2>/dev/null; then echo "$pid"; else rm -f "$f"; fi
    done
}

# the three daemons run and the controller answers with a usable node state
# (idle, mixed, allocated, completing: a busy node is up, not half-started)
cluster_up() {
    alive "$CTLD_PID" && alive "$SLURMD_PID" && alive "$MUNGE_PID" || return 1
    local state
    state="$(SLURM_CONF="$SLURM_CONF_FILE" sinfo -h -n "$(hostname -s)" -o %t 2>/dev/null)" || return 1
    [[ "$state" =~ ^(idle|mix|alloc|comp) ]]
}

# stop the daemons (by their pid files, never by name: other Slurm or munge
# daemons on this machine are not ours) and remove the state directory
stop_daemons() {
    if alive "$CTLD_PID"; then
        # jobs still running would outlive slurmd under proctrack/linuxproc
        SLURM_CONF="$SLURM_CONF_FILE" scancel --full --quiet --user="$(id -un)" 2>/dev/null || true
    fi
    local pidfile pid
    for pidfile in "$SLURMD_PID" "$CTLD_PID" "$MUNGE_PID"; do
        if alive "$pidfile"; then
            pid="$(cat "$pidfile")"
            kill "$pid"
            # give it up to 10 s to exit cleanly, then force
            for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
            kill -0 "$pid" 2>/dev/null && kill -9 "$pid"
        fi
    done
    if [[ -e "$SYSTEM_SLURM_CONF" ]] && head -n1 "$SYSTEM_SLURM_CONF" | grep -qxF "$MARKER"; then
        rm -f "$SYSTEM_SLURM_CONF"
    fi
    # config, state, logs and the munge key: the next start makes a new key
    rm -rf "$COHESIVE_SLURM_DIR"
}
