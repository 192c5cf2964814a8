#!/usr/bin/env bash
# A single-node Slurm cluster on localhost in a scratch folder, for tests:
# munged (as user munge, its own key and socket), slurmctld and slurmd (as
# root, no systemd, no cgroups), all with their files in DIR. Nothing is
# written outside DIR, and stop ends every daemon by its PID.
#   slurm_cluster.sh start DIR    bring it up; prints "export SLURM_CONF=DIR/slurm.conf"
#   slurm_cluster.sh stop DIR     stop every daemon it started, and wait for them
# Debian 12's slurm-wlm 22.05 and munge 0.5.15 (./hil installs them).
set -uo pipefail
cmd=${1:-} dir=${2:-}
[[ $cmd == start || $cmd == stop ]] && [[ -n $dir ]] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }
die() { echo "slurm_cluster: $*" >&2; exit 1; }

stop_pid() {  # pidfile: TERM, then KILL after 10 s; waits until it is gone
    local f=$1 pid
    [[ -s $f ]] || return 0
    pid=$(<"$f")
    [[ $pid =~ ^[0-9]+$ ]] || return 0
    kill -TERM "$pid" 2>/dev/null || return 0
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.1; done
    echo "slurm_cluster: $f: process $pid did not end" >&2
    return 1
}

if [[ $cmd == stop ]]; then
    st=0
    stop_pid "$dir/slurmd.pid" || st=1
    stop_pid "$dir/slurmctld.pid" || st=1
    stop_pid "$dir/munge/munged.pid" || st=1
    exit $st
fi

for b in munged slurmctld slurmd sinfo sbatch; do command -v "$b" >/dev/null || die "$b not found (apt-get install slurmctld slurmd slurm-client munge)"; done
id munge >/dev/null 2>&1 || die "no user munge (the munge package makes it)"
[[ -e $dir/slurm.conf ]] && die "$dir already holds a cluster"
mkdir -p "$dir"/{munge/key,state,spool,log} || die "cannot create $dir"
dir=$(cd "$dir" && pwd)
# munged refuses a key folder others may read and a socket folder others
# may write or cannot enter.
chmod 0755 "$dir" "$dir/munge"
dd if=/dev/urandom of="$dir/munge/key/munge.key" bs=1024 count=1 status=none
chown -R munge: "$dir/munge" && chmod 0700 "$dir/munge/key" && chmod 0400 "$dir/munge/key/munge.key"
runuser -u munge -- munged --socket="$dir/munge/munge.socket" --key-file="$dir/munge/key/munge.key" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed" \
    || die "munged did not start: $(tail -n 3 "$dir/munge/munged.log" 2>/dev/null)"
cpus=$(nproc)
mem_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 * 8 / 10 ))
cat >"$dir/slurm.conf" <<CONF
ClusterName=hilbench
SlurmctldHost=localhost
SlurmctldPort=${HIL_SLURMCTLD_PORT:-16817}
SlurmdPort=${HIL_SLURMD_PORT:-16818}
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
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
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/log/jobcomp.txt
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0,bf_interval=1
DependencyParameters=kill_invalid_depend
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
Licenses=board:1
NodeName=localhost CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=hil Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$dir/slurm.conf
slurmctld -f "$SLURM_CONF" || die "slurmctld did not start: $(tail -n 5 "$dir/log/slurmctld.log")"
slurmd -f "$SLURM_CONF" -N localhost || die "slurmd did not start: $(tail -n 5 "$dir/log/slurmd.log")"
for _ in $(seq 150); do
    state=$(sinfo -h -N -o %t 2>/dev/null | head -n 1)
    [[ $state == idle ]] && { echo "export SLURM_CONF=$SLURM_CONF"; exit 0; }
    sleep 0.1
done
die "the node did not come up idle (state '$state'): $(tail -n 5 "$dir/log/slurmd.log")"
