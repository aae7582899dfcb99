# A one-node Slurm on this machine for the tests (tests/test_cli_run_slurm.sh,
# bench/bench_run.sh), after lib.sh: munged, slurmctld and slurmd as
# plain daemons (no systemd), with their key, sockets, state and
# configuration in a folder of their own; the node is "localhost".
#   slurm_start DIR     starts them; exports SLURM_CONF; returns non-zero
#                       with the reason in $slurm_why when they cannot run
#   slurm_stop          stops the daemons slurm_start started (by their
#                       pids), also from the EXIT trap
slurm_pids=()
slurm_why=""

slurm_stop() {
  local p
  for p in "${slurm_pids[@]+"${slurm_pids[@]}"}"; do
    kill "$p" 2>/dev/null
  done
  for p in "${slurm_pids[@]+"${slurm_pids[@]}"}"; do
    for _ in $(seq 1 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$p" 2>/dev/null
  done
  slurm_pids=()
  return 0
}

# The pid in file $1 once it is there (up to 10 s).
slurm_pid_of() {
  local i
  for i in $(seq 1 100); do
    [ -s "$1" ] && { cat "$1"; return 0; }
    sleep 0.1
  done
  return 1
}

slurm_start() {
  local d="$1" tool pid mem port
  for tool in munged mungekey slurmctld slurmd sbatch scontrol sinfo squeue; do
    command -v "$tool" >/dev/null 2>&1 || PATH="$PATH:/usr/sbin"
    command -v "$tool" >/dev/null 2>&1 || {
      slurm_why="$tool not found (scripts/install-deps.sh installs slurm-wlm and munge)"
      return 1
    }
  done
  [ "$(id -u)" -eq 0 ] || { slurm_why="slurmd must run as root to start jobs as the submitting user"; return 1; }
  mkdir -p "$d/munge" "$d/state" "$d/spool" && chmod 700 "$d" "$d/munge"
  dd if=/dev/urandom of="$d/munge/munge.key" bs=1024 count=1 2>/dev/null
  chmod 400 "$d/munge/munge.key"
  munged --force --key-file="$d/munge/munge.key" --socket="$d/munge/sock" \
    --pid-file="$d/munge/munged.pid" --log-file="$d/munge/munged.log" \
    --seed-file="$d/munge/seed" >"$d/munged.out" 2>&1 \
    || { slurm_why="munged did not start: $(tail -1 "$d/munged.out")"; return 1; }
  pid=$(slurm_pid_of "$d/munge/munged.pid") || { slurm_why="munged wrote no pid"; return 1; }
  slurm_pids+=("$pid")
  mem=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)
  # Ports of their own, so that the plain and the sanitizer build's test
  # (or another Slurm) do not meet.
  port=$((20000 + RANDOM % 20000))
  cat >"$d/slurm.conf" <<CONF
ClusterName=glissandotest
SlurmctldHost=localhost
SlurmUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$d/munge/sock
CredType=cred/munge
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/slurmctld.log
SlurmdLogFile=$d/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
KillWait=5
SchedulerParameters=sched_interval=1
NodeName=localhost CPUs=$(nproc) RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="$d/slurm.conf"
  slurmctld -i >"$d/slurmctld.out" 2>&1 \
    || { slurm_why="slurmctld did not start: $(tail -1 "$d/slurmctld.out")"; return 1; }
  pid=$(slurm_pid_of "$d/slurmctld.pid") || { slurm_why="slurmctld did not start: $(tail -1 "$d/slurmctld.log" 2>/dev/null)"; return 1; }
  slurm_pids+=("$pid")
  slurmd -N localhost >"$d/slurmd.out" 2>&1 \
    || { slurm_why="slurmd did not start: $(tail -1 "$d/slurmd.out")"; return 1; }
  pid=$(slurm_pid_of "$d/slurmd.pid") || { slurm_why="slurmd did not start: $(tail -1 "$d/slurmd.log" 2>/dev/null)"; return 1; }
  slurm_pids+=("$pid")
  # The node idle (up to 30 s).
  local i state=""
  for i in $(seq 1 60); do
    state=$(sinfo -h -n localhost -o %t 2>/dev/null)
    case "$state" in idle*|mix*|alloc*) return 0 ;; esac
    sleep 0.5
  done
  slurm_why="the node did not come up (state '$state'): $(tail -1 "$d/slurmd.log" 2>/dev/null)"
  return 1
}
