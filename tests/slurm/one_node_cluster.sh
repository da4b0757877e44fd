#!/usr/bin/env bash
# A one-node Slurm cluster on localhost for tests/test_app_slurm.cpp, everything under
# one folder: a MUNGE key and daemon, slurm.conf, slurmctld and slurmd in the foreground
# of background processes whose pids are recorded, unique ports.
#   one_node_cluster.sh start DIR   -> exit 0 once the node is idle (SLURM_CONF=DIR/slurm.conf);
#                                      exit 77 when Slurm or MUNGE is not installed or
#                                      cannot run here (the test then skips, saying why)
#   one_node_cluster.sh stop DIR    -> every daemon stopped (TERM, then KILL after 10 s)
set -u
cmd="${1:-}"
dir="${2:-}"
[ -n "$cmd" ] && [ -n "$dir" ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }

stop() {
  for name in slurmd slurmctld munged; do
    pidfile="$dir/$name.pid"
    [ -f "$pidfile" ] || continue
    pid=$(cat "$pidfile")
    if kill -0 "$pid" 2>/dev/null; then
      kill -TERM "$pid" 2>/dev/null
      for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -KILL "$pid" 2>/dev/null
    fi
    rm -f "$pidfile"
  done
}

if [ "$cmd" = stop ]; then stop; exit 0; fi
[ "$cmd" = start ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }

for tool in munged slurmctld slurmd sbatch squeue sinfo scontrol; do
  command -v "$tool" >/dev/null 2>&1 || {
    echo "skip: $tool is not installed (Debian packages slurm-wlm and munge)"; exit 77; }
done
if [ "$(id -u)" -ne 0 ]; then
  echo "skip: slurmd must run as root to start jobs (running as $(id -un))"; exit 77
fi

mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
chmod 700 "$dir/munge"
dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$dir/munge/munge.key"
sock="$dir/munge/munge.socket"

# Two free ports, distinct for concurrent test runs.
free_port() {
  python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()'
}
ctl_port=$(free_port)
d_port=$(free_port)
while [ "$d_port" = "$ctl_port" ]; do d_port=$(free_port); done
host=$(hostname -s)
cpus=$(nproc)

cat >"$dir/slurm.conf" <<CONF
ClusterName=tomatotest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctl_port
SlurmdPort=$d_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pidfile
SlurmdPidFile=$dir/slurmd.pidfile
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SlurmdParameters=config_overrides
SchedulerType=sched/builtin
MaxArraySize=10000
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=1000 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"

munged -F --force --key-file "$dir/munge/munge.key" --socket "$sock" \
  --pid-file "$dir/munge/munged.pidfile" --log-file "$dir/munge/munged.log" \
  --seed-file "$dir/munge/munge.seed" >"$dir/munged.out" 2>&1 &
echo $! >"$dir/munged.pid"
for _ in $(seq 1 50); do [ -S "$sock" ] && break; sleep 0.1; done
if [ ! -S "$sock" ]; then
  echo "skip: munged did not start here:"; cat "$dir/munged.out" "$dir/munge/munged.log" 2>/dev/null | tail -5
  stop; exit 77
fi

slurmctld -D -i -f "$SLURM_CONF" >"$dir/slurmctld.out" 2>&1 &
echo $! >"$dir/slurmctld.pid"
slurmd -D -f "$SLURM_CONF" >"$dir/slurmd.out" 2>&1 &
echo $! >"$dir/slurmd.pid"

# Ready when the node reports idle (60 s at most).
for _ in $(seq 1 120); do
  state=$(sinfo -h -N -o '%T' 2>/dev/null | head -1)
  case "$state" in
    idle*) exit 0 ;;
    *drain*|*down*) scontrol update nodename="$host" state=resume >/dev/null 2>&1 ;;
  esac
  for name in slurmctld slurmd; do
    if ! kill -0 "$(cat "$dir/$name.pid")" 2>/dev/null; then
      echo "skip: $name exited at start:"; tail -5 "$dir/$name.out" "$dir/$name.log" 2>/dev/null
      stop; exit 77
    fi
  done
  sleep 0.5
done
echo "skip: the node did not become idle within 60 s (state '$state'):"
tail -5 "$dir/slurmctld.log" "$dir/slurmd.log" 2>/dev/null
stop
exit 77
