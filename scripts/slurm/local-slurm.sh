#!/usr/bin/env bash
# A single-node Slurm of its own on this machine, for the sweep's slow test
# (tests/test_sweep_slurm.py; docs/sweeps.md, "Slurm"): munged, slurmctld
# and slurmd as root, everything (config, munge key, sockets, state, logs)
# in one directory, on ports of its own, so that nothing of a system Slurm
# is touched.
#
#   bash scripts/slurm/local-slurm.sh start DIR   # installs slurm-wlm and
#                                                 # munge when missing
#   export SLURM_CONF=DIR/slurm.conf              # then sbatch, squeue ...
#   bash scripts/slurm/local-slurm.sh stop DIR    # stops what start started
set -euo pipefail
cmd=${1:?start or stop}; d=${2:?a directory}
mkdir -p "$d"; d=$(cd "$d" && pwd)
host=$(hostname -s)
port=${XD_SLURM_PORT:-16817}

stop() {
  for p in slurmd slurmctld munged; do
    if [ -f "$d/$p.pid" ]; then
      pid=$(cat "$d/$p.pid")
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null || true
      rm -f "$d/$p.pid"
    fi
  done
}

install_missing() {
  local missing=()
  for p in slurmctld slurmd slurm-client munge; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "local-slurm: installing ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

write_config() {
  local cpus; cpus=$(nproc)
  mkdir -p "$d/state" "$d/spool/slurmd-$host" "$d/munge"
  cat > "$d/slurm.conf" <<CONF
ClusterName=crossdyn-test
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$d/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool/slurmd-%n
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/slurmctld.log
SlurmdLogFile=$d/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SchedulerType=sched/backfill
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
}

start() {
  install_missing
  stop
  write_config
  [ -f "$d/munge/munge.key" ] || {
    dd if=/dev/urandom of="$d/munge/munge.key" bs=1024 count=1 2>/dev/null
    chmod 400 "$d/munge/munge.key"
  }
  chmod 700 "$d/munge"
  munged --force --key-file="$d/munge/munge.key" \
         --socket="$d/munge/munge.socket" --pid-file="$d/munged.pid" \
         --log-file="$d/munged.log" --seed-file="$d/munge/munge.seed"
  slurmctld -f "$d/slurm.conf"
  slurmd -f "$d/slurm.conf"
  export SLURM_CONF=$d/slurm.conf
  for _ in $(seq 100); do
    if sinfo -h -o %T 2>/dev/null | grep -Eq '^(idle|mixed|allocated)'; then
      echo "local-slurm: up ($host, $(nproc) CPUs, SLURM_CONF=$d/slurm.conf)"
      return 0
    fi
    sleep 0.2
  done
  echo "local-slurm: the node did not come up; logs in $d" >&2
  sinfo >&2 || true
  return 1
}

case $cmd in
  start) start ;;
  stop) stop ;;
  *) echo "usage: $0 start|stop DIR" >&2; exit 2 ;;
esac
