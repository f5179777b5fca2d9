#!/usr/bin/env bash
# Brings up (start) or tears down (stop) a real single-node Slurm cluster on this machine,
# everything (munge key and socket, slurm.conf, state, spool, pid and log files) under STATE_DIR,
# for tests of commands that submit Slurm job arrays.
#
#   bash tests/sweep/slurm_single_node.sh start STATE_DIR
#       installs slurm-wlm and munge when missing (root only), starts munged, slurmctld and slurmd,
#       waits until the node is idle, then prints exactly one line on stdout:
#           export SLURM_CONF=/abs/STATE_DIR/slurm.conf
#       Diagnostics go to stderr. Exit 0 up, 1 failed (logs printed, everything stopped),
#       77 cannot run here (not root, or packages missing and not installable).
#   bash tests/sweep/slurm_single_node.sh stop STATE_DIR
#       stops what start started in STATE_DIR; idempotent; exit 0.
set -uo pipefail

log() { echo "[slurm-single-node] $*" >&2; }
die77() { log "SKIP: $*"; exit 77; }

usage() { echo "usage: $0 start|stop STATE_DIR" >&2; exit 2; }
[ $# -eq 2 ] || usage
cmd=$1
[ -n "$2" ] || usage
if [ "$cmd" = stop ] && [ ! -d "$2" ]; then exit 0; fi
if [ "$cmd" = start ] && [ "$(id -u)" -ne 0 ]; then
  die77 "needs root (SlurmUser=root, slurmd launches jobs; installing needs apt)"
fi
mkdir -p "$2" 2>/dev/null || { log "cannot create $2"; exit 1; }
STATE_DIR=$(cd "$2" && pwd -P) || exit 1
CONF=$STATE_DIR/slurm.conf
MARK="GRAINLAB_SLURM_STATE_DIR=$STATE_DIR"   # in the environment of every daemon (and slurmstepd) we start

# The munge socket and slurmd's spool (it holds the steps' sockets, e.g. spool/vm_12.4294967291)
# live under STATE_DIR unless its path is too long for unix sockets (108 bytes): then under a
# short /tmp/grainlab-slurm.XXXXXX folder, named in STATE_DIR/short_dir.
sock_base() {
  if [ -f "$STATE_DIR/short_dir" ]; then cat "$STATE_DIR/short_dir"; else echo "$STATE_DIR"; fi
}

alive() { [ -n "${1:-}" ] && kill -0 "$1" 2>/dev/null; }

# pids of processes whose environment carries our marker
marked_pids() {
  local f pid
  for f in $(grep -lzxF "$MARK" /proc/[0-9]*/environ 2>/dev/null); do
    pid=${f#/proc/}; pid=${pid%/environ}
    [ "$pid" = "$$" ] || [ "$pid" = "$BASHPID" ] || echo "$pid"
  done
}
is_ours() { grep -qzxF "$MARK" "/proc/$1/environ" 2>/dev/null; }

# stop_pids PID...: TERM all at once, wait up to 10 s, then KILL (each daemon takes ~2 s to exit)
stop_pids() {
  local p i left=()
  [ $# -gt 0 ] || return 0
  kill -TERM "$@" 2>/dev/null
  for i in $(seq 1 100); do
    left=(); for p in "$@"; do alive "$p" && left+=("$p"); done
    [ ${#left[@]} -eq 0 ] && return 0
    sleep 0.1
  done
  log "pids ${left[*]} ignored SIGTERM; SIGKILL"
  kill -KILL "${left[@]}" 2>/dev/null
  for i in $(seq 1 20); do
    left=(); for p in "$@"; do alive "$p" && left+=("$p"); done
    [ ${#left[@]} -eq 0 ] && return 0
    sleep 0.1
  done
}

do_stop() {
  local f pid name p
  # cancel jobs first so slurmd tears down their steps (proctrack/linuxproc)
  if [ -f "$CONF" ] && [ -f "$STATE_DIR/slurmctld.pid" ] && alive "$(cat "$STATE_DIR/slurmctld.pid" 2>/dev/null)"; then
    if [ -n "$(SLURM_CONF=$CONF timeout 5 squeue -h -o %i 2>/dev/null)" ]; then
      SLURM_CONF=$CONF timeout 5 scancel --full --user=root >/dev/null 2>&1 || true
      for _ in $(seq 1 50); do
        [ -z "$(SLURM_CONF=$CONF timeout 5 squeue -h -o %i 2>/dev/null)" ] && break
        sleep 0.2
      done
    fi
  fi
  local pids=()
  for name in slurmd slurmctld munged; do
    f=$STATE_DIR/$name.pid
    [ -f "$f" ] || continue
    pid=$(cat "$f" 2>/dev/null)
    # only if that pid is still a daemon we started (pids get reused)
    if alive "$pid" && is_ours "$pid"; then pids+=("$pid"); fi
  done
  stop_pids "${pids[@]}"
  rm -f "$STATE_DIR"/slurmd.pid "$STATE_DIR"/slurmctld.pid "$STATE_DIR"/munged.pid
  # leftovers: slurmstepd, job processes or daemons whose pid file was lost
  pids=($(marked_pids))
  if [ ${#pids[@]} -gt 0 ]; then
    for p in "${pids[@]}"; do log "stopping leftover $(cat /proc/$p/comm 2>/dev/null) (pid $p)"; done
    stop_pids "${pids[@]}"
  fi
  if [ -f "$STATE_DIR/short_dir" ]; then
    case $(cat "$STATE_DIR/short_dir") in /tmp/grainlab-slurm.*) rm -rf "$(cat "$STATE_DIR/short_dir")" ;; esac
    rm -f "$STATE_DIR/short_dir"
  fi
  return 0
}

if [ "$cmd" = stop ]; then
  do_stop
  log "stopped (state in $STATE_DIR)"
  exit 0
fi
[ "$cmd" = start ] || usage

t0=$(date +%s.%N)
elapsed() { awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN{printf "%.1f", b-a}'; }

[ "$(id -u)" -eq 0 ] || die77 "needs root (SlurmUser=root, slurmd launches jobs; installing needs apt)"

# ---- packages ----
missing=0
for b in sbatch squeue sinfo scontrol slurmctld slurmd munged mungekey; do
  command -v "$b" >/dev/null 2>&1 || { PATH=$PATH:/usr/sbin:/sbin command -v "$b" >/dev/null 2>&1 || missing=1; }
done
export PATH=$PATH:/usr/sbin:/sbin
if [ $missing -eq 1 ]; then
  command -v apt-get >/dev/null 2>&1 || die77 "slurm/munge missing and apt-get unavailable"
  log "installing slurm-wlm munge"
  export DEBIAN_FRONTEND=noninteractive
  if ! apt-get install -y -q --no-install-recommends slurm-wlm munge >&2; then
    apt-get update -q >&2 && apt-get install -y -q --no-install-recommends slurm-wlm munge >&2 \
      || die77 "apt-get install slurm-wlm munge failed"
  fi
  for b in sbatch slurmctld slurmd munged; do
    command -v "$b" >/dev/null 2>&1 || die77 "$b still missing after install"
  done
  log "installed in $(elapsed) s"
fi

# ---- a previous start in the same STATE_DIR ----
if [ -n "$(marked_pids)" ]; then
  log "daemons of a previous start in $STATE_DIR are running; stopping them first"
  do_stop
fi

started=0
on_exit() {
  local rc=$?
  if [ $started -eq 0 ]; then
    log "start FAILED; log tails:"
    for f in munged.log slurmctld.log slurmd.log; do
      if [ -f "$STATE_DIR/$f" ]; then
        echo "----- $STATE_DIR/$f (tail) -----" >&2
        tail -n 30 "$STATE_DIR/$f" >&2
      fi
    done
    do_stop
    [ $rc -eq 0 ] && rc=1
    exit $rc
  fi
}
trap on_exit EXIT
trap 'exit 1' INT TERM HUP
fail() { log "$*"; exit 1; }

# munged wants every directory above its socket searchable by all (and not writable by others)
chmod 755 "$STATE_DIR"
rm -rf "$STATE_DIR/spool" "$STATE_DIR/statesave"
rm -f "$STATE_DIR"/munged.log "$STATE_DIR"/slurmctld.log "$STATE_DIR"/slurmd.log   # tails on failure are this start's
mkdir -p "$STATE_DIR/munge" "$STATE_DIR/spool" "$STATE_DIR/statesave"
chmod 755 "$STATE_DIR/munge"

# ---- munge: own key, socket, pid, log, seed ----
KEY=$STATE_DIR/munge/munge.key
if [ ! -s "$KEY" ]; then
  mungekey --create --keyfile="$KEY" 2>/dev/null \
    || dd if=/dev/urandom of="$KEY" bs=1024 count=1 status=none || fail "cannot create $KEY"
fi
chmod 400 "$KEY"
# munged refuses a socket below a folder that is not searchable by all (mktemp -d makes 0700 ones)
all_searchable() {
  local d=$1
  while [ "$d" != / ] && [ -n "$d" ]; do
    [ "$(( 0$(stat -c %a "$d") & 01 ))" -ne 0 ] || return 1
    d=$(dirname "$d")
  done
}
rm -f "$STATE_DIR/short_dir"
if [ ${#STATE_DIR} -gt 60 ] || ! all_searchable "$(dirname "$STATE_DIR")"; then
  d=$(mktemp -d /tmp/grainlab-slurm.XXXXXX) || fail "mktemp failed"
  chmod 755 "$d"
  mkdir -p "$d/munge" "$d/spool" && chmod 755 "$d/munge"
  echo "$d" >"$STATE_DIR/short_dir"
  log "STATE_DIR too long for unix sockets or below a folder closed to others; munge socket and slurmd spool in $d"
fi
SOCK=$(sock_base)/munge/munge.socket
SPOOL=$(sock_base)/spool
rm -f "$SOCK" "$SOCK.lock"
env "$MARK" munged --socket="$SOCK" --key-file="$KEY" --pid-file="$STATE_DIR/munged.pid" \
  --log-file="$STATE_DIR/munged.log" --seed-file="$STATE_DIR/munge/munged.seed" >&2 \
  || fail "munged did not start"
for _ in $(seq 1 50); do [ -S "$SOCK" ] && break; sleep 0.1; done
munge -s selftest -S "$SOCK" 2>/dev/null | unmunge -S "$SOCK" >/dev/null 2>&1 \
  || fail "munge/unmunge round trip through $SOCK failed"
log "munged up ($SOCK) at $(elapsed) s"

# ---- slurm.conf ----
NODE=$(hostname -s)
[ -n "$NODE" ] || fail "hostname -s is empty"
HWLINE=$(slurmd -C 2>/dev/null | head -n 1)
CPUS=$(sed -n 's/.* CPUs=\([0-9]*\).*/\1/p' <<<"$HWLINE")
BOARDS=$(sed -n 's/.* Boards=\([0-9]*\).*/\1/p' <<<"$HWLINE")
SPB=$(sed -n 's/.* SocketsPerBoard=\([0-9]*\).*/\1/p' <<<"$HWLINE")
CPS=$(sed -n 's/.* CoresPerSocket=\([0-9]*\).*/\1/p' <<<"$HWLINE")
TPC=$(sed -n 's/.* ThreadsPerCore=\([0-9]*\).*/\1/p' <<<"$HWLINE")
MEM=$(sed -n 's/.* RealMemory=\([0-9]*\).*/\1/p' <<<"$HWLINE")
[ -n "$CPUS" ] || CPUS=$(nproc)
[ -n "$MEM" ] || MEM=$(awk '/MemTotal/{print int($2/1024)}' /proc/meminfo)
TOPO=""
[ -n "$BOARDS" ] && [ -n "$SPB" ] && [ -n "$CPS" ] && [ -n "$TPC" ] \
  && TOPO="Boards=$BOARDS SocketsPerBoard=$SPB CoresPerSocket=$CPS ThreadsPerCore=$TPC"

port_free() {
  if command -v ss >/dev/null 2>&1; then
    [ -z "$(ss -Hltn "sport = :$1" 2>/dev/null)" ] || return 1
  fi
  ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null
}
pick_port() {
  local p i
  for i in $(seq 1 200); do
    p=$((20000 + RANDOM % 40000))
    [ "$p" = "${1:-}" ] && continue
    port_free "$p" && { echo "$p"; return 0; }
  done
  return 1
}
CTLD_PORT=$(pick_port) || fail "no free port"
SLURMD_PORT=$(pick_port "$CTLD_PORT") || fail "no free port"

: >"$STATE_DIR/plugstack.conf"
cat >"$CONF" <<EOF
# written by tests/sweep/slurm_single_node.sh $(date -u +%FT%TZ)
ClusterName=grainlab-test
SlurmctldHost=$NODE(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCK
StateSaveLocation=$STATE_DIR/statesave
SlurmdSpoolDir=$SPOOL
SlurmctldPidFile=$STATE_DIR/slurmctld.pid
SlurmdPidFile=$STATE_DIR/slurmd.pid
SlurmctldLogFile=$STATE_DIR/slurmctld.log
SlurmdLogFile=$STATE_DIR/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$STATE_DIR/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=60
InactiveLimit=0
KillWait=5
MinJobAge=300
MaxArraySize=10001
MailProg=/bin/true
NodeName=$NODE NodeAddr=127.0.0.1 CPUs=$CPUS $TOPO RealMemory=$MEM State=UNKNOWN
PartitionName=debug Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
log "wrote $CONF (node $NODE CPUs=$CPUS RealMemory=$MEM, ports $CTLD_PORT/$SLURMD_PORT)"
export SLURM_CONF=$CONF

# ---- slurmctld, slurmd ----
env "$MARK" slurmctld -f "$CONF" -i >&2 || fail "slurmctld did not start"
for _ in $(seq 1 100); do
  timeout 5 scontrol ping 2>/dev/null | grep -q 'is UP' && break
  sleep 0.2
done
timeout 5 scontrol ping 2>/dev/null | grep -q 'is UP' || fail "slurmctld does not answer scontrol ping"
log "slurmctld up at $(elapsed) s"
env "$MARK" slurmd -f "$CONF" -N "$NODE" >&2 || fail "slurmd did not start"

state=""
for i in $(seq 1 120); do
  state=$(timeout 5 sinfo -h -N -n "$NODE" -o '%T' 2>/dev/null | head -n 1)
  case $state in
    idle) break ;;
    down*|drain*|fail*) [ $((i % 10)) -eq 0 ] && timeout 5 scontrol update NodeName="$NODE" State=RESUME >/dev/null 2>&1 ;;
  esac
  [ -f "$STATE_DIR/slurmd.pid" ] && ! alive "$(cat "$STATE_DIR/slurmd.pid")" && fail "slurmd exited"
  sleep 0.5
done
[ "$state" = idle ] || fail "node $NODE not idle after 60 s (state '$state')"
log "node $NODE idle at $(elapsed) s"

started=1
echo "export SLURM_CONF=$CONF"
exit 0
