#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for testing `stickwhirl map --slurm`:
# munged, slurmctld and slurmd on localhost (ProctrackType=proctrack/linuxproc,
# TaskPlugin=task/none; config, state, spool, logs and pid files in a temporary folder, ports
# picked free), a small map run locally and as a job array of 3 shards with its merge
# job, and the merged file compared with the local one byte for byte (so cell for cell).
# Prints the wall time of both paths (the Slurm overhead). Stops its daemons by their pid
# files on every exit.
#
#   scripts/slurm-local.sh [STICKWHIRL]     # default: target/release/stickwhirl
#
# Debian's slurm-wlm and munge are installed when absent (needs root and the Debian
# mirror). Exit status: 0 equal, 1 a failure, 77 skipped (Slurm absent and not
# installable; the message says why).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=$(realpath "${1:-target/release/stickwhirl}")
[ -x "$BIN" ] || { echo "slurm-local: no program at $BIN (cargo build --release)"; exit 1; }

skip() { echo "slurm-local: SKIPPED: $*"; exit 77; }

have_slurm() { command -v slurmctld && command -v slurmd && command -v munged && command -v sbatch; } >/dev/null

if ! have_slurm; then
  [ "$(id -u)" = 0 ] || skip "slurm-wlm and munge are not installed and this is not root"
  command -v apt-get >/dev/null || skip "slurm-wlm and munge are not installed and there is no apt-get"
  echo "slurm-local: installing slurm-wlm and munge (apt-get)"
  export DEBIAN_FRONTEND=noninteractive
  if ! apt-get install -y -q --no-install-recommends slurm-wlm munge >/tmp/slurm-local-apt.log 2>&1; then
    apt-get update -q >>/tmp/slurm-local-apt.log 2>&1 || true
    apt-get install -y -q --no-install-recommends slurm-wlm munge >>/tmp/slurm-local-apt.log 2>&1 ||
      skip "apt-get could not install slurm-wlm and munge (see /tmp/slurm-local-apt.log)"
  fi
  have_slurm || skip "slurm-wlm installed but slurmctld, slurmd, munged or sbatch is missing"
fi

T=$(mktemp -d /tmp/slurm-local.XXXXXX)
chmod 755 "$T"
mkdir -p "$T/state" "$T/spool" "$T/munge"
HOST=$(hostname -s)

stop() {
  local status=$?
  for d in slurmd slurmctld munged; do
    if [ -s "$T/$d.pid" ]; then
      local pid; pid=$(cat "$T/$d.pid")
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    fi
  done
  if [ "$status" -ne 0 ] && [ "$status" -ne 77 ]; then
    for log in "$T"/*.log "$T"/job/logs/*; do
      [ -f "$log" ] && { echo "--- $log"; tail -n 20 "$log"; }
    done
  fi
  rm -rf "$T"
}
trap stop EXIT

# Two free TCP ports for slurmctld and slurmd.
read -r P1 P2 < <(python3 -c 'import socket
s=[socket.socket() for _ in range(2)]
[x.bind(("127.0.0.1",0)) for x in s]
print(*[x.getsockname()[1] for x in s])')

# munge: a key of our own, its socket in the temporary folder.
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$T/munge/munge.key"
chmod 700 "$T/munge"
munged --force --key-file="$T/munge/munge.key" --socket="$T/munge/munge.socket" \
  --pid-file="$T/munged.pid" --log-file="$T/munged.log" --seed-file="$T/munge/seed"

cat >"$T/slurm.conf" <<EOF
ClusterName=local
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$P1
SlurmdPort=$P2
AuthType=auth/munge
AuthInfo=socket=$T/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=1000 State=UNKNOWN
PartitionName=local Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$T/slurm.conf"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF" -N "$HOST"
for _ in $(seq 120); do
  state=$(sinfo -h -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || { echo "slurm-local: the node did not come up (state '${state:-none}')"; exit 1; }
echo "slurm-local: single-node Slurm up on $HOST (ports $P1, $P2): $(sinfo -h -o '%P %D %c %T')"

MAP=(map --omega 0.5:2.5:5 --param T0=0.1:0.4:6 --dwell 20 --transient 20 --samples 2 --seed 7)
now() { date +%s.%N; }
t0=$(now)
"$BIN" "${MAP[@]}" --yaml "$T/local.yaml" --quiet >/dev/null
t1=$(now)
"$BIN" "${MAP[@]}" --shards 3 --slurm "$T/job" --submit --time 00:10:00 --mem 200M
# Until the queue is empty: the array's tasks and the merge have run (or failed).
for _ in $(seq 600); do
  [ -z "$(squeue -h 2>/dev/null)" ] && break
  sleep 0.2
done
t2=$(now)
[ -z "$(squeue -h 2>/dev/null)" ] || { echo "slurm-local: jobs still queued after 120 s"; squeue; exit 1; }
[ -f "$T/job/map.yaml" ] || { echo "slurm-local: the jobs ended without a merged map"; exit 1; }
if ! cmp -s "$T/local.yaml" "$T/job/map.yaml"; then
  echo "slurm-local: the merged map differs from the local run:"
  diff "$T/local.yaml" "$T/job/map.yaml" | head -n 40
  exit 1
fi
echo "slurm-local: merged map equals the local run ($(grep -c '^- row:' "$T/local.yaml") cells and basins, byte for byte)"
awk -v a="$t0" -v b="$t1" -v c="$t2" 'BEGIN {
  printf "slurm-local: local run %.2f s wall; Slurm (submit to merged file, 3 tasks + merge) %.2f s wall; overhead %.2f s\n", b - a, c - b, (c - b) - (b - a) }'
