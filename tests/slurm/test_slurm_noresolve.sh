#!/usr/bin/env bash
# The private SLURM (scripts/cluster/slurm_local.sh) on a machine whose host name does not
# resolve: in a UTS namespace of its own (unshare --uts) the machine is renamed to a name no
# resolver knows; the cluster must still come up, run a batch job on that node, and shut down by
# PID with nothing left. Before the cluster used explicit 127.0.0.1 addresses, slurmd logged
# `slurm_set_addr: Unable to resolve` and the node never came up.
# Usage: test_slurm_noresolve.sh WORKDIR
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
W=$(realpath -m "${1:?usage: test_slurm_noresolve.sh WORKDIR}")
if [ "$(id -u)" -ne 0 ]; then
  echo "slurm_noresolve: SKIP: the private SLURM daemons run as root (run the suite as root)"; exit 77
fi
for c in munged slurmctld slurmd sbatch unshare; do
  command -v "$c" >/dev/null || { echo "slurm_noresolve: FAIL: $c missing; run scripts/install_deps.sh --slurm"; exit 1; }
done
if ! unshare --uts true 2>/dev/null; then
  echo "slurm_noresolve: SKIP: this machine allows no UTS namespace (unshare --uts), so no renaming"; exit 77
fi
# Again, inside a UTS namespace of its own: the renaming stays there.
[ "${NORESOLVE_INSIDE:-}" = 1 ] || NORESOLVE_INSIDE=1 exec unshare --uts "$0" "$W"
rm -rf "$W" && mkdir -p "$W"

NAME=huauv-noresolve-$$-$RANDOM
hostname "$NAME"
getent hosts "$NAME" >/dev/null && { echo "slurm_noresolve: FAIL: $NAME resolves; cannot test"; exit 1; }
CL=$(mktemp -d /tmp/huauv-slurm-nr.XXXXXX)
cleanup() {
  rc=$?
  "$REPO/scripts/cluster/slurm_local.sh" down "$CL" || rc=1
  left=$(pgrep -f -- "$CL" || true)
  [ -z "$left" ] || { echo "slurm_noresolve: FAIL: still running after down: $left"; rc=1; }
  cp -r "$CL/log" "$W/cluster-log" 2>/dev/null || true
  rm -rf "$CL"
  [ $rc -eq 0 ] && echo "slurm_noresolve: PASS"
  exit $rc
}
trap cleanup EXIT
SLURM_LOCAL_UP_TIMEOUT=60 "$REPO/scripts/cluster/slurm_local.sh" up "$CL"
export SLURM_CONF=$CL/slurm.conf
sbatch --wait -t 1 -o "$W/job.out" --wrap 'echo "job on $(hostname -s) as $SLURM_JOB_NODELIST"' >/dev/null
got=$(cat "$W/job.out")
[ "$got" = "job on $NAME as $NAME" ] || { echo "slurm_noresolve: FAIL: job printed '$got', expected 'job on $NAME as $NAME'"; exit 1; }
