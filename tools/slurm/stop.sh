#!/usr/bin/env bash
# Release the caller's lease on the cluster started by start.sh; when no live
# holder is left (or with --force), cancel its jobs, stop slurmd, slurmctld and
# munged (by their pid files, never by name) and remove its state directory and,
# if it is ours, /etc/slurm/slurm.conf.  See env.sh for the leases.
#
#   tools/slurm/stop.sh [--force]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"

take_lock
rm -f "$SLURM_LEASES/$HOLDER"
holders="$(live_leases | tr '\n' ' ')"
if [[ -n "$holders" && "${1:-}" != "--force" ]]; then
    echo "slurm cluster left running: still in use by pid(s) ${holders% } (stop.sh --force stops it)"
    exit 0
fi
stop_daemons
rm -rf "$SLURM_LEASES"
echo "slurm cluster stopped"
