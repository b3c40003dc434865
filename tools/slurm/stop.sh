#!/usr/bin/env bash
# Stop the cluster started by start.sh: cancel its jobs, stop slurmd, slurmctld
# and munged (by their pid files, never by name: other Slurm or munge daemons on
# this machine are not ours), and remove its state directory and, if it is ours,
# /etc/slurm/slurm.conf.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"

if alive "$CTLD_PID"; then
    # jobs still running would outlive slurmd under proctrack/linuxproc
    SLURM_CONF="$SLURM_CONF_FILE" scancel --full --quiet --user="$(id -un)" 2>/dev/null || true
fi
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
# config, state, logs and the munge key: the next start.sh makes a new key
rm -rf "$COHESIVE_SLURM_DIR"
echo "slurm cluster stopped"
