# A throwaway single-node Slurm cluster on this machine (slurmctld + slurmd, auth/none, private
# ports, all state under one directory), for tests/slurm/ and scripts/slurm/bench.sh. Source it:
#   . scripts/slurm/local_cluster.sh
#   tb_slurm_start DIR      writes DIR/slurm.conf, exports SLURM_CONF, starts both daemons (their PIDs
#                           in TB_SLURM_PIDS) and waits until the node is idle; returns 1 if it never is
#   tb_slurm_stop           scontrol shutdown, then kills any daemon still alive by its recorded PID
# Needs slurm-wlm and root (the daemons run as root here).

tb_slurm_start() {
  local dir="$1" host port
  mkdir -p "$dir/state" "$dir/spool" "$dir/log"
  host=$(hostname -s)
  port=$((20000 + $$ % 20000))  # not 6817/6818: another cluster (or test) may own those
  export SLURM_CONF="$dir/slurm.conf"
  cat > "$SLURM_CONF" <<CONF
ClusterName=tbtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/none
CredType=cred/none
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MailProg=/bin/true
SchedulerParameters=batch_sched_delay=0
ReturnToService=2
$(slurmd -C | head -n 1) NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  slurmctld -D -i -f "$SLURM_CONF" > "$dir/log/ctld.out" 2>&1 &
  TB_SLURM_PIDS="$!"
  slurmd -D -f "$SLURM_CONF" > "$dir/log/slurmd.out" 2>&1 &
  TB_SLURM_PIDS="$! $TB_SLURM_PIDS"  # slurmd first: it is stopped first
  local _
  for _ in $(seq 1 300); do
    [ "$(sinfo -h -N -o %t 2> /dev/null | head -n 1)" = "idle" ] && return 0
    sleep 0.2
  done
  echo "local slurm: node not idle after 60 s" >&2
  cat "$dir/log/"* >&2
  return 1
}

tb_slurm_stop() {
  scontrol shutdown > /dev/null 2>&1 || true
  sleep 1
  local p
  for p in ${TB_SLURM_PIDS:-}; do kill "$p" 2> /dev/null || true; done
  for p in ${TB_SLURM_PIDS:-}; do wait "$p" 2> /dev/null || true; done
  TB_SLURM_PIDS=""
}
