#!/usr/bin/env bash
# A private one-node Slurm cluster on this machine, for testing
# scripts/label_slurm.sh against the real slurmctld and slurmd (Debian's
# slurm-wlm and munge) instead of a faked environment.
#
#   bash scripts/slurm_local.sh start [STATE]   # default STATE: out/slurm
#   SLURM_CONF=STATE/slurm.conf sbatch ...; sinfo; squeue; scancel
#   bash scripts/slurm_local.sh stop [STATE]
#   bash scripts/slurm_local.sh kill-node [STATE]   # for fault tests: the
#   bash scripts/slurm_local.sh start-node [STATE]  # node dies, then reboots
#
# start writes STATE/slurm.conf (this machine's CPUs and memory, free ports,
# proctrack/linuxproc and task/none: no cgroups, so it runs in a container),
# a fresh munge key, starts munged, slurmctld and slurmd in STATE and waits
# (at most FLS3D_SLURM_START_TIMEOUT_S, default 60 s) until sinfo shows the
# node idle; on any failure it stops what it started and exits 1 with the
# reason. stop cancels the cluster's jobs, then ends exactly the processes
# start recorded in STATE/pids (and job step daemons listening in STATE), and
# removes STATE. kill-node is a power loss of the node: slurmd, the job
# step daemons and every job process are frozen and then SIGKILLed at once;
# start-node starts slurmd again and waits until the node is up. Nothing
# outside STATE is touched, so several clusters (one per test) can run side
# by side. It runs as root (slurmd starts each job as its user).
set -Eeuo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
NODE=fls3d-node

log() { printf '[slurm_local] %s\n' "$*" >&2; }
die() {
  log "error: $*"
  exit 1
}

# A TCP port nobody listens on (random, checked against `ss`).
free_port() {
  local port
  for _ in $(seq 100); do
    port=$((20000 + RANDOM % 40000))
    if ! ss -Htan "sport = :$port" | grep -q .; then
      echo "$port"
      return 0
    fi
  done
  die "no free TCP port found for Slurm"
}

pid_alive() { [ -n "$1" ] && kill -0 "$1" 2>/dev/null; }

# Ends one recorded process: TERM, up to 10 s, then KILL.
end_pid() {
  local pid=$1
  pid_alive "$pid" || return 0
  kill -TERM "$pid" 2>/dev/null || true
  for _ in $(seq 100); do
    pid_alive "$pid" || return 0
    sleep 0.1
  done
  log "pid $pid did not stop on TERM; killing it"
  kill -KILL "$pid" 2>/dev/null || true
}

# Job step daemons (slurmstepd) of this cluster: the processes listening on
# a unix socket in STATE's slurmd spool folder.
step_daemon_pids() {
  local spool=$1
  ss -Hxlp 2>/dev/null | awk -v dir="$spool/" 'index($0, dir) {print}' |
    grep -o "pid=[0-9]*" | cut -d= -f2 | sort -u || true
}

write_conf() {  # $1 = state dir
  local state=$1 cpus mem_mb host
  cpus=$(nproc)
  # slurmd drains a node configured with more memory than it has: 90 %.
  mem_mb=$(awk '/^MemTotal:/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)
  host=$(hostname -s)
  cat >"$state/slurm.conf" <<EOF
# Written by scripts/slurm_local.sh: a one-node cluster private to $state.
ClusterName=fls3dlocal
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=$(id -un)
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$state/munge/munge.socket
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
SlurmdParameters=config_overrides
ReturnToService=2
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
MinJobAge=600
DefMemPerCPU=$((mem_mb / cpus))
NodeName=$NODE NodeHostname=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=local Nodes=$NODE Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
}

# Starts `$@` in the background (stdin, stdout and stderr detached, so that
# a caller's pipes are not held) and records its pid under NAME.
start_daemon() {  # $1 = state, $2 = name, rest = command
  local state=$1 name=$2
  shift 2
  setsid "$@" </dev/null >>"$state/$name.out" 2>&1 &
  echo "$name $!" >>"$state/pids"
}

recorded_pid() { awk -v n="$2" '$1 == n {print $2}' "$1/pids" 2>/dev/null; }

# Fails with the reason when a daemon has exited (its log's last lines).
check_daemon() {  # $1 = state, $2 = name, $3 = its log
  local pid
  pid=$(recorded_pid "$1" "$2")
  pid_alive "$pid" && return 0
  log "$2 exited during start-up; last lines of $3:"
  tail -n 15 "$3" >&2 2>/dev/null || true
  tail -n 5 "$1/$2.out" >&2 2>/dev/null || true
  return 1
}

start() {
  local state=$1 timeout_s=${FLS3D_SLURM_START_TIMEOUT_S:-60}
  for tool in munged munge unmunge slurmctld slurmd sinfo ss; do
    command -v "$tool" >/dev/null ||
      die "'$tool' not found: install Debian's slurm-wlm and munge (bash scripts/fls3d.sh slurm-test does)"
  done
  [ "$(id -u)" -eq 0 ] ||
    die "run as root: slurmd starts each job as its user, which needs root"
  if [ -f "$state/pids" ]; then
    die "$state/pids exists: a cluster is running there (stop it first: $0 stop $state)"
  fi
  mkdir -p "$state"/{munge,ctld,spool}
  chmod 700 "$state" "$state/munge"
  : >"$state/pids"
  # From here on a failure stops what was started.
  trap 'log "start failed; stopping what was started"; stop "$state"; exit 1' ERR

  dd if=/dev/urandom of="$state/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$state/munge/munge.key"
  start_daemon "$state" munged munged --foreground --force \
    --socket="$state/munge/munge.socket" --key-file="$state/munge/munge.key" \
    --log-file="$state/munge/munged.log" --pid-file="$state/munge/munged.pid" \
    --seed-file="$state/munge/munged.seed"
  local ok=0
  for _ in $(seq 50); do
    if munge -S "$state/munge/munge.socket" -n 2>/dev/null |
      unmunge -S "$state/munge/munge.socket" >/dev/null 2>&1; then
      ok=1
      break
    fi
    check_daemon "$state" munged "$state/munge/munged.log" || false
    sleep 0.1
  done
  [ $ok = 1 ] || {
    log "munged does not answer on $state/munge/munge.socket"
    false
  }

  write_conf "$state"
  export SLURM_CONF=$state/slurm.conf
  start_daemon "$state" slurmctld slurmctld -D -c -f "$SLURM_CONF"
  start_daemon "$state" slurmd slurmd -D -f "$SLURM_CONF" -N "$NODE"
  local node_state="" waited=0
  while [ "$waited" -lt $((timeout_s * 2)) ]; do
    check_daemon "$state" slurmctld "$state/slurmctld.log" || false
    check_daemon "$state" slurmd "$state/slurmd.log" || false
    node_state=$(sinfo -h -n "$NODE" -o %T 2>/dev/null || true)
    [ "$node_state" = idle ] && break
    sleep 0.5
    waited=$((waited + 1))
  done
  if [ "$node_state" != idle ]; then
    log "node $NODE is '${node_state:-unknown}', not idle, after ${timeout_s} s"
    sinfo -N -l -R 2>&1 | sed 's/^/  /' >&2 || true
    tail -n 15 "$state/slurmctld.log" "$state/slurmd.log" >&2 2>/dev/null || true
    false
  fi
  trap - ERR
  log "cluster up: node $NODE idle ($(nproc) CPUs); use SLURM_CONF=$SLURM_CONF"
}

descendants() {  # all processes below the given pids
  local pid
  for pid in "$@"; do
    local children
    children=$(pgrep -P "$pid" || true)
    [ -n "$children" ] || continue
    echo "$children"
    # shellcheck disable=SC2086
    descendants $children
  done
}

kill_node() {
  local state=$1 slurmd_pid steps victims
  [ -f "$state/pids" ] || die "no cluster in $state"
  slurmd_pid=$(recorded_pid "$state" slurmd)
  steps=$(step_daemon_pids "$state/spool")
  # shellcheck disable=SC2086
  victims=$(echo $slurmd_pid $steps $(descendants $steps))
  [ -n "$victims" ] || die "nothing of node $NODE is running in $state"
  # shellcheck disable=SC2086
  kill -STOP $victims 2>/dev/null || true
  # shellcheck disable=SC2086
  kill -KILL $victims 2>/dev/null || true
  for pid in $victims; do
    for _ in $(seq 50); do
      pid_alive "$pid" || break
      sleep 0.1
    done
  done
  log "node $NODE died: killed pids $victims"
}

start_node() {
  local state=$1 timeout_s=${FLS3D_SLURM_START_TIMEOUT_S:-60} node_state=""
  [ -f "$state/pids" ] || die "no cluster in $state"
  export SLURM_CONF=$state/slurm.conf
  pid_alive "$(recorded_pid "$state" slurmd)" && die "slurmd is running"
  sed -i '/^slurmd /d' "$state/pids"
  start_daemon "$state" slurmd slurmd -D -f "$SLURM_CONF" -N "$NODE"
  for _ in $(seq $((timeout_s * 2))); do
    check_daemon "$state" slurmd "$state/slurmd.log" || die "slurmd exited"
    node_state=$(sinfo -h -n "$NODE" -o %T 2>/dev/null || true)
    case "$node_state" in
      idle | allocated | mixed) break ;;  # up (still running a dead job?)
      down* | drain* | fail*)
        scontrol update nodename="$NODE" state=resume 2>/dev/null || true
        ;;
    esac
    sleep 0.5
  done
  case "$node_state" in
    idle | allocated | mixed) log "node $NODE is back ($node_state)" ;;
    *) die "node $NODE is '$node_state' after ${timeout_s} s" ;;
  esac
}

stop() {
  local state=$1
  [ -f "$state/pids" ] || {
    log "nothing to stop in $state (no pids file)"
    return 0
  }
  export SLURM_CONF=$state/slurm.conf
  # Jobs first, while slurmctld and slurmd can still end them cleanly.
  if pid_alive "$(recorded_pid "$state" slurmctld)" &&
    pid_alive "$(recorded_pid "$state" slurmd)"; then
    scancel --quiet --full --state=RUNNING 2>/dev/null || true
    scancel --quiet 2>/dev/null || true
    for _ in $(seq 100); do
      [ -z "$(squeue -h -t RUNNING,COMPLETING -o %i 2>/dev/null)" ] && break
      sleep 0.1
    done
  fi
  for name in slurmd slurmctld; do
    end_pid "$(recorded_pid "$state" "$name")"
  done
  for pid in $(step_daemon_pids "$state/spool"); do
    log "ending job step daemon $pid left in $state/spool"
    end_pid "$pid"
  done
  end_pid "$(recorded_pid "$state" munged)"
  rm -rf "$state"
  log "stopped; removed $state"
}

case "${1:-}" in
  start) start "$(realpath -m "${2:-$ROOT/out/slurm}")" ;;
  stop) stop "$(realpath -m "${2:-$ROOT/out/slurm}")" ;;
  kill-node) kill_node "$(realpath -m "${2:-$ROOT/out/slurm}")" ;;
  start-node) start_node "$(realpath -m "${2:-$ROOT/out/slurm}")" ;;
  *)
    sed -n '2,25p' "$0"
    exit 2
    ;;
esac
