# Sourced by tests/e2e/slurm_pg.sh, after pg_e2e.sh: a throw-away one-node Slurm cluster
# from Debian's slurm-wlm and munge, everything of it in a scratch dir, stopped (its job
# processes too) by slurm_stop, which slurm_start puts in $on_exit.
#
#   slurm_start LOGS: munged, slurmctld and slurmd (the node `localhost`, 2 CPUs, partition
#   `ra`) on free ports; exports SLURM_CONF; returns once sinfo shows the node idle. The
#   daemons' logs and spool go under LOGS (in the build dir: slurmstepd clears its
#   environment, so the procs fixture knows it as this build's by the files it holds open
#   there, tests/procs/leftover_processes.sh); sockets, keys and state under $work.
#
# Exits 77 (skipped) when the packages are missing or not root (slurmd must be root to
# start jobs).

slurm_skip_reason() {
  local c
  for c in munged mungekey munge slurmctld slurmd sbatch sinfo scancel scontrol; do
    command -v "$c" >/dev/null 2>&1 || { echo "no $c (Debian: apt-get install slurm-wlm munge)"; return 0; }
  done
  [ "$(id -u)" -eq 0 ] || { echo "slurmd must run as root to start jobs"; return 0; }
  return 1
}

# slurm_sbatch ARGS…: sbatch, the job's processes marked (sbatch passes its environment on)
# so that slurm_stop finds them.
slurm_sbatch() { RA_SLURM_RUN=$slurm_mark sbatch --parsable "$@"; }

# A process of this cluster: a job's process (it carries the mark) or a slurmstepd (it
# holds the node's log open under $slurm_logs).
slurm_own_pids() {
  local f pid
  for f in $(grep -lzxF "RA_SLURM_RUN=$slurm_mark" /proc/[0-9]*/environ 2>/dev/null); do
    pid=${f#/proc/}
    echo "${pid%/environ}"
  done
  for pid in $(pgrep -x slurmstepd); do
    ls -l "/proc/$pid/fd" 2>/dev/null | grep -qF " $slurm_logs/" && echo "$pid"
  done
  return 0
}

# Jobs first (a slurmstepd outlives slurmctld, retrying to report), then the daemons.
slurm_stop() {
  local p
  for p in $(slurm_own_pids) "${slurm_daemons[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  for p in "${slurm_daemons[@]}"; do wait "$p" 2>/dev/null || true; done
  local deadline=$(( ${EPOCHREALTIME/./} + 10000000 ))
  while [ -n "$(slurm_own_pids)" ] && [ "${EPOCHREALTIME/./}" -lt "$deadline" ]; do
    for p in $(slurm_own_pids); do kill -9 "$p" 2>/dev/null || true; done
    sleep 0.05
  done
  rm -rf "$slurm_logs"
}

node_state() { sinfo -h -N -n localhost -o %T; }
# (munge's own failure status is 2, which would end wait_until at once.)
munge_answers() { munge -S "$slurm_dir/munge/socket" -n | unmunge -S "$slurm_dir/munge/socket" >/dev/null || return 1; }

slurm_start() {
  local reason
  if reason=$(slurm_skip_reason); then echo "skipped: $reason"; exit 77; fi
  slurm_dir=$work/slurm
  slurm_logs=$(mktemp -d "${1:?logs dir}/run.XXXXXX")
  slurm_mark=$slurm_dir
  slurm_daemons=()
  on_exit+=(slurm_stop)
  # The socket's dir must be searchable by job users; the key readable by munged alone.
  mkdir -p "$slurm_dir/munge" "$slurm_dir/state" "$slurm_logs/spool"
  # fail() shows $work/*.log.
  for d in munged slurmctld slurmd; do ln -s "$slurm_logs/$d.out" "$work/$d.log"; done
  chmod 755 "$slurm_dir/munge"
  mungekey --create --keyfile="$slurm_dir/munge/key" >/dev/null
  # --force: munged declines to run as root otherwise.
  munged -F --force --socket="$slurm_dir/munge/socket" --key-file="$slurm_dir/munge/key" \
    --pid-file="$slurm_dir/munge/pid" --seed-file="$slurm_dir/munge/seed" \
    --log-file="$slurm_logs/munged.log" >"$slurm_logs/munged.out" 2>&1 &
  slurm_daemons+=($!)
  wait_until 30 "munged did not answer" munge_answers

  export SLURM_CONF=$slurm_dir/slurm.conf
  slurm_conf "$(free_port)" "$(free_port)" > "$SLURM_CONF"
  slurmctld -D -f "$SLURM_CONF" >"$slurm_logs/slurmctld.out" 2>&1 &
  slurm_daemons+=($!)
  slurmd -D -N localhost -f "$SLURM_CONF" >"$slurm_logs/slurmd.out" 2>&1 &
  slurm_daemons+=($!)
  wait_until 120 "the Slurm node did not come up idle" expect_eq idle node_state
}

# slurm_conf CTLD_PORT SLURMD_PORT: no accounting, no cgroups (a container has no
# delegated cgroup tree), processes tracked by parentage.
slurm_conf() {
  cat <<EOF
ClusterName=ratest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$1
SlurmdPort=$2
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$slurm_dir/munge/socket
StateSaveLocation=$slurm_dir/state
SlurmdSpoolDir=$slurm_logs/spool
SlurmctldPidFile=$slurm_dir/slurmctld.pid
SlurmdPidFile=$slurm_dir/slurmd.pid
SlurmctldLogFile=$slurm_logs/slurmctld.log
SlurmdLogFile=$slurm_logs/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
MailProg=/bin/true
ReturnToService=2
# The node's 2 CPUs whatever the machine reports: the array needs two one-CPU tasks at once.
SlurmdParameters=config_overrides
KillWait=30
MinJobAge=600
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=ra Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
}
