#!/usr/bin/env bash
# A Slurm cluster on localhost in a scratch folder, for tests: munged (as
# user munge, its own key and socket), slurmctld and one slurmd per node (as
# root, no systemd, no cgroups), all with their files in DIR. Nothing is
# written outside DIR, and stop ends every daemon by its PID.
#   slurm_cluster.sh start DIR [NODES]   bring it up with NODES slurmd (default 1); prints
#                                        "export SLURM_CONF=DIR/slurm.conf"
#   slurm_cluster.sh stop DIR            stop every daemon it started, and wait for them
#   slurm_cluster.sh kill-node DIR NAME  SIGKILL node NAME's slurmd and every process of
#                                        its jobs (slurmstepd, the job's own), as a lost node
# One node is "localhost" with every CPU; several are n1, n2, ... sharing
# the CPUs, each slurmd on its own port: Debian's build runs several slurmd
# on one host (NodeHostname=localhost, -N NAME, %n in their file names).
# Debian 12's slurm-wlm 22.05 and munge 0.5.15 (./hil installs them).
set -uo pipefail
cmd=${1:-} dir=${2:-} arg=${3:-}
[[ $cmd == start || $cmd == stop || $cmd == kill-node ]] && [[ -n $dir ]] || { echo "usage: $0 start DIR [NODES] | stop DIR | kill-node DIR NAME" >&2; exit 2; }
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

node_names() { sed -n 's/^NodeName=\([^ ]*\).*/\1/p' "$dir/slurm.conf" 2>/dev/null; }

if [[ $cmd == kill-node ]]; then
    [[ -n $arg && -s $dir/slurmd-$arg.pid ]] || { echo "slurm_cluster: no node '$arg' in $dir" >&2; exit 2; }
    # The node's daemon first (it would start the jobs' replacements), then
    # the job's processes, which carry the node's name (one pass over /proc,
    # no process per entry), and the node's slurmstepd.
    kill -KILL "$(<"$dir/slurmd-$arg.pid")" 2>/dev/null
    victims=$(grep -lzx "SLURMD_NODENAME=$arg" /proc/[0-9]*/environ 2>/dev/null | cut -d/ -f3 | tr '\n' ' ')
    # The slurmstepd of each job: the parent of its processes (it is not
    # their session's leader).
    [[ -n $victims ]] && victims+=$(ps -eo pid=,ppid=,comm= | awk -v v=" $victims " '
        { comm[$1] = $3; parent[$1] = $2 }
        END { for (p in parent) if (index(v, " " p " ") && comm[parent[p]] == "slurmstepd") printf " %s", parent[p] }')
    # shellcheck disable=SC2086
    [[ -n ${victims// /} ]] && kill -KILL $victims 2>/dev/null
    echo "$victims"
    exit 0
fi

if [[ $cmd == stop ]]; then
    st=0
    for n in $(node_names); do stop_pid "$dir/slurmd-$n.pid" || st=1; done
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
nodes=${arg:-1}
[[ $nodes =~ ^[1-9]$ ]] || die "NODES: 1 to 9, got '$nodes'"
cpus=$(( $(nproc) / nodes )); ((cpus >= 1)) || cpus=1
mem_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 * 8 / 10 / nodes ))
slurmd_port=${HIL_SLURMD_PORT:-16818}
names=localhost
((nodes > 1)) && names=$(seq -s ' ' -f 'n%g' 1 "$nodes")
cat >"$dir/slurm.conf" <<CONF
ClusterName=hilbench
SlurmctldHost=localhost
SlurmctldPort=${HIL_SLURMCTLD_PORT:-16817}
SlurmdPort=$slurmd_port
AuthType=auth/munge
# cred_expire: a requeued job waits this long (default 120 s) to start again.
AuthInfo=socket=$dir/munge/munge.socket,cred_expire=5
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool/%n
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd-%n.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd-%n.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/log/jobcomp.txt
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
# A lost node is noticed within seconds (the node-kill test), not minutes.
SlurmdTimeout=5
MessageTimeout=3
JobRequeue=0
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0,bf_interval=1
DependencyParameters=kill_invalid_depend
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
Licenses=board:1
$(i=0; for n in $names; do
    echo "NodeName=$n NodeHostname=localhost NodeAddr=127.0.0.1 Port=$((slurmd_port + i)) CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN"
    i=$((i + 1))
done)
PartitionName=hil Nodes=${names// /,} Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$dir/slurm.conf
slurmctld -f "$SLURM_CONF" || die "slurmctld did not start: $(tail -n 5 "$dir/log/slurmctld.log")"
for n in $names; do
    mkdir -p "$dir/spool/$n"
    slurmd -f "$SLURM_CONF" -N "$n" || die "slurmd $n did not start: $(tail -n 5 "$dir/log/slurmd-$n.log")"
done
for _ in $(seq 150); do
    state=$(sinfo -h -N -o %t 2>/dev/null | sort -u | tr '\n' ' ')
    [[ $state == "idle " ]] && { echo "export SLURM_CONF=$SLURM_CONF"; exit 0; }
    sleep 0.1
done
die "the nodes did not come up idle (states '$state'): $(tail -n 5 "$dir"/log/slurmd-*.log)"
