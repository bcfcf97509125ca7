#!/usr/bin/env bash
# A real single-node Slurm cluster on this machine, configured in a folder of
# its own, for the nightly's Slurm test (and for trying `granfem nightly
# --scheduler slurm` without a cluster):
#
#   scripts/slurm_local.sh start DIR   # installs slurm-wlm and munge if missing,
#                                      # starts munged, slurmctld, slurmd; prints
#                                      # the SLURM_CONF line to export
#   scripts/slurm_local.sh stop DIR    # stops the three daemons started in DIR
#
# No systemd: the daemons run in the background as plain processes, their
# state, logs, sockets and keys all under DIR. Ports are derived from the
# caller's process id so that two clusters on one machine do not collide.
# Exits non-zero with the reason when a daemon does not come up.
set -euo pipefail
cmd=${1:?usage: slurm_local.sh start|stop DIR}
dir=${2:?usage: slurm_local.sh start|stop DIR}
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)

# The cluster's state (keys, sockets, spool, logs) lives in a short folder of
# its own, named in DIR/state_dir: a Unix socket's path may be at most 108
# bytes, and slurmd puts its step sockets in its spool folder, so a test's
# long temporary folder cannot hold them. DIR gets slurm.conf (a link) and
# the logs' folder (a link).
stop() {
  [ -f "$dir/state_dir" ] || return 0
  local st
  st=$(cat "$dir/state_dir")
  for d in slurmd slurmctld munged; do
    [ -f "$st/$d.pid" ] || continue
    pid=$(cat "$st/$d.pid")
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
    rm -f "$st/$d.pid"
  done
  # Keep the logs for whoever looks after a failure; drop the rest.
  rm -rf "$dir/log" "$dir/slurm.conf"
  cp -r "$st/log" "$dir/log" 2>/dev/null || true
  rm -rf "$st" "$dir/state_dir"
}

if [ "$cmd" = stop ]; then
  stop
  exit 0
fi
[ "$cmd" = start ] || { echo "slurm_local.sh: unknown command $cmd (start|stop)" >&2; exit 2; }

# Debian's packages, only when missing (scripts/install_deps.sh's pattern).
missing=()
for p in slurm-wlm munge; do
  dpkg-query -W -f='${db:Status-Abbrev}' "$p" 2>/dev/null | grep -q '^ii' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "slurm_local.sh: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

stop  # a previous cluster in the same folder
st=$(mktemp -d /tmp/granfem-slurm.XXXXXX)
echo "$st" >"$dir/state_dir"
chmod 755 "$st"
mkdir -p "$st/munge" "$st/spool/ctld" "$st/spool/d" "$st/log" "$st/sock"
chmod 700 "$st/munge"
chmod 755 "$st/sock"
ln -sfn "$st/log" "$dir/log"
# munge: a fresh key (1024 random bytes, mode 0400, as mungekey makes it).
head -c 1024 /dev/urandom >"$st/munge/munge.key"
chmod 400 "$st/munge/munge.key"
sock="$st/sock/munge.socket"
munged --force --key-file="$st/munge/munge.key" --socket="$sock" --pid-file="$st/munged.pid" \
  --log-file="$st/log/munged.log" --seed-file="$st/munge/munge.seed" ||
  { echo "slurm_local.sh: munged did not start: $(tail -n 3 "$st/log/munged.log" 2>/dev/null)" >&2; exit 1; }

host=$(hostname -s)
cpus=$(nproc)
mem_mb=$(awk '/MemTotal/ {print int($2 / 1024 * 0.8)}' /proc/meminfo)
base=$((20000 + ($$ % 2000) * 2))
user=$(id -un)
cat >"$st/slurm.conf" <<EOF
ClusterName=granfem-test
SlurmctldHost=$host
SlurmctldPort=$base
SlurmdPort=$((base + 1))
SlurmUser=$user
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$sock
CredType=cred/munge
StateSaveLocation=$st/spool/ctld
SlurmdSpoolDir=$st/spool/d
SlurmctldPidFile=$st/slurmctld.pid
SlurmdPidFile=$st/slurmd.pid
SlurmctldLogFile=$st/log/slurmctld.log
SlurmdLogFile=$st/log/slurmd.log
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$st/log/jobcomp.txt
MpiDefault=none
ReturnToService=2
# Finished jobs stay visible to scontrol for 10 minutes: with no accounting
# database this is where granfem reads the tasks' final states.
MinJobAge=600
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
NodeName=$host CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
ln -sfn "$st/slurm.conf" "$dir/slurm.conf"
export SLURM_CONF="$st/slurm.conf"
slurmctld -f "$SLURM_CONF" ||
  { echo "slurm_local.sh: slurmctld did not start: $(tail -n 5 "$st/log/slurmctld.log" 2>/dev/null)" >&2; stop; exit 1; }
slurmd -f "$SLURM_CONF" ||
  { echo "slurm_local.sh: slurmd did not start: $(tail -n 5 "$st/log/slurmd.log" 2>/dev/null)" >&2; stop; exit 1; }
# The node must come up idle before jobs can start (30 s is ample: it takes
# about a second here; slurmd registers at once).
for _ in $(seq 300); do
  state=$(sinfo -h -n "$host" -o %T 2>/dev/null || true)
  case "$state" in idle*|mixed*|allocated*) echo "export SLURM_CONF=$SLURM_CONF"; exit 0 ;; esac
  sleep 0.1
done
echo "slurm_local.sh: node $host did not become idle (state '${state:-none}'): " \
  "$(tail -n 5 "$st/log/slurmctld.log" "$st/log/slurmd.log" 2>/dev/null)" >&2
stop
exit 1
