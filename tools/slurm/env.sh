# Shared by start.sh and stop.sh (sourced, not run): where the throw-away
# one-node cluster keeps its config, state, logs, pid files and munge socket.
# Everything lives under one directory so that stop.sh can remove it whole
# and two checkouts can use different directories.
COHESIVE_SLURM_DIR="${COHESIVE_SLURM_DIR:-/tmp/cohesive-slurm}"
SLURM_CONF_FILE="$COHESIVE_SLURM_DIR/etc/slurm.conf"
MUNGE_SOCKET="$COHESIVE_SLURM_DIR/munge/munge.socket.2"
MUNGE_PID="$COHESIVE_SLURM_DIR/munge/munged.pid"
CTLD_PID="$COHESIVE_SLURM_DIR/run/slurmctld.pid"
SLURMD_PID="$COHESIVE_SLURM_DIR/run/slurmd.pid"
# Client commands (sbatch, squeue, sinfo, ...) look here when SLURM_CONF is unset,
# which is how Snakemake's executor calls them.
SYSTEM_SLURM_CONF=/etc/slurm/slurm.conf
# First line of every file we write, so that stop.sh removes only our own.
MARKER="# written by cohesive tools/slurm/start.sh"

# pid in file $1 is a live process
alive() { [[ -s "$1" ]] && kill -0 "$(cat "$1")" 2>/dev/null; }
