# A one-node Slurm cluster on localhost for one test, in a folder of its own: munged,
# slurmctld and slurmd with a generated slurm.conf, started by slurm_cluster_start and
# stopped by slurm_cluster_stop (call it from an EXIT trap: it runs on failure too).
# Sourced by bash scripts; needs root (slurmd runs jobs as their user) and the Debian
# packages slurm-wlm and munge.

# slurm_cluster_start DIR: starts the daemons with everything under DIR; exports SLURM_CONF.
slurm_cluster_start() {
  local dir=$1
  mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
  chmod 700 "$dir/munge"
  # munged wants a key only its owner reads, in a folder nobody else may write.
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$dir/munge/munge.key"
  munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/socket" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/seed" ||
    { echo "munged did not start:"; cat "$dir/munge/munged.log"; return 1; }
  # Ports of this process's own, so two clusters on one machine do not meet.
  local base=$(( 20000 + ($$ % 20000) * 2 ))
  local host
  host=$(hostname -s)
  cat > "$dir/slurm.conf" <<CONF
ClusterName=obsctltest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$base
SlurmdPort=$(( base + 1 ))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
SwitchType=switch/none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
# Four CPUs whatever the machine has, so a 4-task array runs in one wave (the tests size
# their jobs for that; a real cluster describes its nodes).
SlurmdParameters=config_overrides
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
NodeName=obsctlnode NodeAddr=127.0.0.1 NodeHostname=$host CPUs=4 State=UNKNOWN
PartitionName=obsctl Nodes=obsctlnode Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$dir/slurm.conf
  slurmctld -f "$SLURM_CONF" || { echo "slurmctld did not start:"; cat "$dir/slurmctld.log"; return 1; }
  slurmd -f "$SLURM_CONF" -N obsctlnode || { echo "slurmd did not start:"; cat "$dir/slurmd.log"; return 1; }
  # Up when the node takes jobs.
  local i
  for i in $(seq 1 100); do
    if sinfo -h -N -o '%t' 2>/dev/null | grep -qE '^(idle|mix|alloc)'; then return 0; fi
    sleep 0.2
  done
  echo "the node never became idle:"; sinfo -N 2>&1; tail -20 "$dir/slurmctld.log" "$dir/slurmd.log"
  return 1
}

# slurm_cluster_stop DIR: ends the daemons this cluster started, by their pid files.
slurm_cluster_stop() {
  local dir=$1 f pid
  for f in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"; do
    [ -f "$f" ] || continue
    pid=$(cat "$f")
    [ -n "$pid" ] && kill "$pid" 2>/dev/null
  done
  # Until they are gone, so the folder can go too.
  for f in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"; do
    [ -f "$f" ] || continue
    pid=$(cat "$f")
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
}
