#!/usr/bin/env bash
# A private one-node SLURM (Debian's slurm-wlm 22.05 + munge) for tests and trials.
#
#   scripts/cluster/slurm_local.sh up     DIR   start munged, slurmctld, slurmd; wait until the node is idle
#   scripts/cluster/slurm_local.sh status DIR   say what runs; exit 0 only when all three daemons are alive
#   scripts/cluster/slurm_local.sh env    DIR   print the export line that points sbatch/squeue at DIR
#   scripts/cluster/slurm_local.sh down   DIR   cancel jobs, stop the daemons by their PIDs, verify none is left
#
# Everything lives under DIR: slurm.conf, the munge key and socket, state and spool directories,
# logs and pid files. Clients find the cluster through SLURM_CONF=DIR/slurm.conf, and munge is
# reached through a private socket (AuthInfo=socket=...), so a system-wide SLURM or munge on the
# same machine is neither used nor disturbed. Ports are picked free at the first `up` and kept in
# slurm.conf. `up` is idempotent; stale pid files from a crash are detected and cleared.
# Needs root (the daemons run as root, SlurmUser=root) and the packages of
# `scripts/install_deps.sh --slurm`. No cgroups: proctrack/linuxproc and task/none. Daemons and
# clients talk over 127.0.0.1, so the machine's host name need not resolve.
set -euo pipefail

usage() { echo "usage: $0 up|down|status|env DIR" >&2; exit 2; }
[ $# -eq 2 ] || usage
cmd=$1
D=$(mkdir -p "$2" && cd "$2" && pwd)
CONF=$D/slurm.conf
cd /  # no process of ours keeps a cwd under DIR (down looks for those)
export SLURM_CONF=$CONF
SOCK=$D/munge/munge.socket
UP_TIMEOUT=${SLURM_LOCAL_UP_TIMEOUT:-60}

log() { echo "slurm_local: $*" >&2; }

# PID from a pid file DIR/run/NAME.pid, if that process is alive and is NAME: a stale file from
# a crash, or one whose PID now belongs to another program, counts as none.
alive_pid() {
  local f=$1 pid name
  name=$(basename "$f" .pid)
  [ -s "$f" ] || return 1
  pid=$(tr -dc '0-9' <"$f")
  [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null || return 1
  tr '\0' ' ' </proc/"$pid"/cmdline 2>/dev/null | grep -q -- "$name" || return 1
  echo "$pid"
}

# Processes (other than this script and its ancestors) holding a file or cwd under DIR:
# slurmstepd and job processes left behind by a daemon that died.
procs_under_dir() {
  local anc=" " p
  p=$$
  while [ -n "$p" ] && [ "$p" != 0 ]; do
    anc+="$p "
    p=$(awk '/^PPid:/{print $2}' /proc/"$p"/status 2>/dev/null || true)
  done
  # (processes vanish while find reads /proc: its non-zero status means nothing)
  { find /proc/[0-9]*/fd /proc/[0-9]*/cwd -maxdepth 1 \( -lname "$D/*" -o -lname "$D" \) 2>/dev/null || true; } |
    cut -d/ -f3 | sort -un | with_descendants | while read -r p; do
      case "$anc" in *" $p "*) ;; *) echo "$p" ;; esac
    done
}

# The PIDs read on stdin and all their descendants (a job's `sleep` holds no file under DIR,
# but its slurmstepd does).
with_descendants() {
  local seeds
  seeds=$(cat)
  [ -n "$seeds" ] || return 0
  ps -e -o pid=,ppid= | awk -v seeds="$seeds" '
    BEGIN { n = split(seeds, s); for (i = 1; i <= n; i++) stack[++top] = s[i] }
    { kids[$2] = kids[$2] " " $1 }
    END { while (top > 0) { p = stack[top--]; if (p in seen) continue; seen[p] = 1; print p
            n = split(kids[p], c, " "); for (i = 1; i <= n; i++) stack[++top] = c[i] } }' | sort -un
}

free_port() { /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }

write_conf() {
  local host cpus mem ctld_port slurmd_port
  host=$(hostname -s)
  cpus=$(nproc)
  # RealMemory a little below the total, so slurmd's own check never marks the node down.
  mem=$(awk '/^MemTotal:/{printf "%d", $2/1024*0.9}' /proc/meminfo)
  ctld_port=$(free_port)
  slurmd_port=$(free_port)
  while [ "$slurmd_port" = "$ctld_port" ]; do slurmd_port=$(free_port); done
  cat >"$CONF" <<EOF
# Written by scripts/cluster/slurm_local.sh for a private one-node test cluster.
ClusterName=huauvlocal
# Explicit loopback addresses: no daemon or client needs the host name to resolve.
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$SOCK
CredType=cred/munge
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/run/slurmctld.pid
SlurmdPidFile=$D/run/slurmd.pid
SlurmctldLogFile=$D/log/slurmctld.log
SlurmdLogFile=$D/log/slurmd.log
PlugStackConfig=$D/plugstack.conf
# No cgroups in this container.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
MpiDefault=none
# Jobs without --mem get 1 GB per CPU, not the whole node.
DefMemPerCPU=1000
MailProg=/bin/true
ReturnToService=2
# Finished jobs stay visible to scontrol for 10 min (no accounting database here).
MinJobAge=600
# Seconds between the SIGTERM of the time limit and the SIGKILL.
KillWait=30
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  : >"$D/plugstack.conf"
}

start_munged() {
  if alive_pid "$D/run/munged.pid" >/dev/null; then return; fi
  rm -f "$D/run/munged.pid" "$SOCK" "$SOCK.lock"
  if [ ! -s "$D/munge/munge.key" ]; then
    dd if=/dev/urandom of="$D/munge/munge.key" bs=1024 count=1 status=none
  fi
  chmod 0400 "$D/munge/munge.key"
  munged --socket="$SOCK" --key-file="$D/munge/munge.key" --pid-file="$D/run/munged.pid" --origin=127.0.0.1 \
    --log-file="$D/log/munged.log" --seed-file="$D/munge/munged.seed" --force
  # Check the socket answers before anything uses it.
  local i
  for i in $(seq 50); do
    munge -n --socket="$SOCK" 2>/dev/null | unmunge --socket="$SOCK" >/dev/null 2>&1 && return
    sleep 0.1
  done
  log "munged does not answer on $SOCK (see $D/log/munged.log)"; exit 1
}

status() {
  local ok=0 name pid
  for name in munged slurmctld slurmd; do
    if pid=$(alive_pid "$D/run/$name.pid"); then echo "$name running, pid $pid"
    else echo "$name not running"; ok=1; fi
  done
  if [ $ok -eq 0 ]; then sinfo -h -N -o '%N %T %c CPUs %m MB' 2>/dev/null || ok=1; fi
  return $ok
}

up() {
  mkdir -p "$D"/{munge,state,spool,log,run}
  chmod 0700 "$D/munge"
  [ -s "$CONF" ] || write_conf
  start_munged
  if ! alive_pid "$D/run/slurmctld.pid" >/dev/null; then
    rm -f "$D/run/slurmctld.pid"
    slurmctld -i -f "$CONF"
  fi
  if ! alive_pid "$D/run/slurmd.pid" >/dev/null; then
    rm -f "$D/run/slurmd.pid"
    slurmd -f "$CONF"
  fi
  local t0=$SECONDS state=""
  while [ $((SECONDS - t0)) -lt "$UP_TIMEOUT" ]; do
    state=$(sinfo -h -N -o '%T' 2>/dev/null | head -1 || true)
    case "$state" in
      idle|mixed|allocated) log "node $(hostname -s) $state after $((SECONDS - t0)) s ($CONF)"; return 0 ;;
      down*|drain*) scontrol update nodename="$(hostname -s)" state=resume 2>/dev/null || true ;;
    esac
    sleep 0.5
  done
  log "node not idle after $UP_TIMEOUT s (state '$state'); logs in $D/log"
  tail -n 20 "$D"/log/*.log >&2 || true
  exit 1
}

stop_pid() {  # stop_pid NAME: TERM, wait up to 10 s, then KILL
  local name=$1 pid i
  pid=$(alive_pid "$D/run/$name.pid") || { rm -f "$D/run/$name.pid"; return 0; }
  kill -TERM "$pid" 2>/dev/null || true
  for i in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "$pid" 2>/dev/null; then log "$name (pid $pid) ignores TERM, killing"; kill -KILL "$pid" 2>/dev/null || true; sleep 0.2; fi
  rm -f "$D/run/$name.pid"
}

down() {
  [ -d "$D/run" ] || { log "nothing under $D"; return 0; }
  local i left
  if alive_pid "$D/run/slurmctld.pid" >/dev/null && [ -n "$(squeue -h -o %i 2>/dev/null)" ]; then
    scancel --full $(squeue -h -o %i) 2>/dev/null || true
    for i in $(seq 30); do [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break; sleep 0.5; done
  fi
  stop_pid slurmd
  stop_pid slurmctld
  # slurmstepd outlives slurmd by design; those of this cluster hold its spool sockets and logs.
  local m
  m=$(alive_pid "$D/run/munged.pid" || echo none)
  left=$(procs_under_dir | grep -vx "$m" || true)
  if [ -n "$left" ]; then log "killing leftover job processes: $(echo $left)"; kill -KILL $left 2>/dev/null || true; sleep 0.3; fi
  stop_pid munged
  left=$(procs_under_dir)
  for i in munged slurmctld slurmd; do [ -e "$D/run/$i.pid" ] && left+=" $i"; done
  if [ -n "${left// /}" ]; then log "still running after down: $left"; exit 1; fi
  log "stopped; nothing of $D left running"
}

case "$cmd" in
  up) up ;;
  down) down ;;
  status) status ;;
  env) echo "export SLURM_CONF=$CONF" ;;
  *) usage ;;
esac
