#!/usr/bin/env bash
# Sweeps on a real single-node Slurm cluster (slurm_cluster.sh): the same
# sweep through --engine slurm and through the local pool gives the same
# runs and the same summary (timing fields apart); Slurm's own records show
# the array tasks that ran it; results.db holds every run as sweep.csv does;
# a chunk cancelled mid-run loses only its unfinished runs, the aggregate
# names them and how to resubmit them (exit 1), and the resubmission
# completes the campaign without flying the finished runs again. Every
# daemon is stopped by its PID, and no process or cgroup folder is left.
#   slurm_test.sh HILBENCH SWEEP_FILE
set -uo pipefail
exe=$1 sweep=$2
here=$(cd "$(dirname "$(readlink -f "$0")")" && pwd)
py=/usr/bin/python3
fails=0 passes=0
ok() { echo "ok   $*"; passes=$((passes + 1)); }
bad() { echo "FAIL $*"; fails=$((fails + 1)); }

if [[ $(id -u) != 0 ]]; then
    # munged runs as user munge and the daemons as root.
    [[ ${CI:-} == true ]] && { echo "FAIL the Slurm test needs root (CI runs as root)"; exit 1; }
    echo "skip: the single-node cluster needs root"; exit 77
fi
work=$(mktemp -d /tmp/hil-slurm.XXXXXX)
chmod 0755 "$work"  # munged, as user munge, must reach its socket under it
cluster=$work/cluster
cgroups_before=$(find /sys/fs/cgroup -maxdepth 3 -name '*slurm*' 2>/dev/null | sort)
finish() {
    bash "$here/slurm_cluster.sh" stop "$cluster" || bad "a daemon did not stop"
    local left
    left=$(pgrep -af "slurmctld|slurmd|slurmstepd|munged" | grep -F "$work" || true)
    [[ -z $left ]] && ok "no slurm or munge process left" || bad "processes left: $left"
    local cg
    cg=$(find /sys/fs/cgroup -maxdepth 3 -name '*slurm*' 2>/dev/null | sort)
    [[ $cg == "$cgroups_before" ]] && ok "no cgroup folder left" || bad "cgroup folders left: $cg"
    [[ -n ${HIL_KEEP_WORK:-} ]] && echo "kept $work" || rm -rf "$work"
    echo "$passes passed, $fails failed"
    ((fails == 0 && passes > 0))
    exit $?
}
trap finish EXIT
start=$(bash "$here/slurm_cluster.sh" start "$cluster") || { bad "the cluster did not come up"; exit 1; }
eval "$start"
ok "single-node cluster up ($SLURM_CONF): $(sinfo -h -N -o '%N %t %c CPUs')"

wait_jobs() {  # job ids, comma-separated: until none is in the queue (120 s at most)
    for _ in $(seq 1200); do [[ -z $(squeue -h -j "$1" -o %i 2>/dev/null) ]] && return 0; sleep 0.1; done
    return 1
}

# 1. The same sweep on the local pool and as a Slurm campaign.
"$exe" sweep "$sweep" --workers 2 --out "$work/local" --quiet >"$work/local.txt" 2>&1
rc=$?
((rc == 0)) && ok "local pool: exit 0" || { bad "local pool: exit $rc"; sed 's/^/     /' "$work/local.txt"; }
"$exe" sweep "$sweep" --engine slurm --chunk-size 5 --cpus-per-task 1 --out "$work/slurm" --quiet >"$work/slurm.txt" 2>&1
rc=$?
((rc == 0)) && ok "--engine slurm: exit 0 ($(head -n 1 "$work/slurm.txt"))" || { bad "--engine slurm: exit $rc"; sed 's/^/     /' "$work/slurm.txt"; }
array_job=$(jq -r .array_job "$work/slurm/slurm/jobs.json" 2>/dev/null)
"$py" - "$work/local" "$work/slurm" "$cluster/log/jobcomp.txt" "$array_job" <<'PY'
import csv, json, re, sqlite3, sys
local, slurm, jobcomp, array_job = sys.argv[1:5]
rows = lambda d: {int(r["run"]): r for r in csv.DictReader(open(d + "/sweep.csv"))}
a, b = rows(local), rows(slurm)
assert len(a) >= 20 and sorted(a) == sorted(b), (len(a), len(b))
for i in a:
    for k in ("mse_attitude_deg2", "max_motor_cmd", "cycles", "verdict", "exit_code", "seed"):
        assert a[i][k] == b[i][k], (i, k, a[i][k], b[i][k])
print(f"ok   every one of {len(a)} runs has the same attitude MSE, motor maximum, cycles, seed and verdict")
timing = {"wall_s", "phases", "workers", "workers_kind", "keeper_pace", "cpus", "interfaces", "engine", "chunk_size",
          "chunks", "missing_runs", "missing_chunks", "results_db"}
sa, sb = (json.load(open(d + "/sweep_summary.json")) for d in (local, slurm))
da = {k: v for k, v in sa.items() if k not in timing}
db = {k: v for k, v in sb.items() if k not in timing}
assert da == db, [k for k in set(da) | set(db) if da.get(k) != db.get(k)]
print(f"ok   sweep_summary.json is the local engine's but for its timing fields ({sorted(da)})")
tasks = [l for l in open(jobcomp) if f"ArrayJobId={array_job} " in l]
states = {re.search(r"JobState=(\S+)", l).group(1) for l in tasks}
ids = sorted(int(re.search(r"ArrayTaskId=(\d+)", l).group(1)) for l in tasks)
assert ids == list(range(sb["chunks"])) and states == {"COMPLETED"}, (ids, states)
print(f"ok   Slurm's job records: array job {array_job} ran tasks {ids}, all COMPLETED")
con = sqlite3.connect(slurm + "/results.db")
n = con.execute("select count(*) from runs").fetchone()[0]
assert n == len(b), n
for run, mse, verdict in con.execute("select run, mse_attitude_deg2, verdict from runs"):
    assert float(b[run]["mse_attitude_deg2"]) == float(f"{mse:.10g}") and b[run]["verdict"] == verdict, (run, mse)
checks = con.execute("select count(*), count(distinct run) from checks").fetchone()
assert checks[1] == n and checks[0] >= n, checks
worst = con.execute("select run, mse_attitude_deg2 from runs order by mse_attitude_deg2 desc limit 1").fetchone()
print(f"ok   results.db: {n} runs and {checks[0]} check rows, the values of sweep.csv; worst run {worst[0]} at {worst[1]:.3f} deg^2")
PY
(($? == 0)) || bad "the Slurm campaign differs from the local sweep (above)"
kept=$(du -sb "$work/slurm/runs" | cut -f1) full=$(du -sb "$work/local/runs" | cut -f1)
n=$(($(wc -l <"$work/slurm/sweep.csv") - 1))
ok "bytes kept: $((kept / n)) per run on average in the campaign (failing runs and each chunk's worst in full), $((full / n)) per run with every output"

# 2. A chunk cancelled mid-run, the aggregate's account of it, the resubmission.
dur=$work/slow.yaml
cat >"$dur" <<EOF
sweep: slurm_cancel
scenario: $(sed -n 's/^scenario: *//p' "$sweep" | sed "s|^\.\.|$(dirname "$(readlink -f "$sweep")")/..|")
parameters:
  - {name: duration, set: [scenario:duration_s], values: [400]}
monte_carlo: {runs: 20, first_seed: 500, seeds: [scenario:disturbances.0.seed]}
slurm: {chunk_size: 5, cpus_per_task: 1}
EOF
out=$work/cancel
# The chunk size and CPUs from the sweep file's slurm: block.
"$exe" sweep "$dur" --engine slurm --no-wait --out "$out" --quiet >"$work/cancel.txt" 2>&1 \
    || { bad "submitting the second campaign: $(cat "$work/cancel.txt")"; exit 1; }
[[ $(jq -c '[.chunks, .chunk_size]' "$out/slurm/jobs.json") == '[4,5]' ]] && ok "the sweep file's slurm: block sets the chunks (4 of 5)" \
    || bad "the sweep file's slurm: block was not used: $(cat "$out/slurm/jobs.json")"
array_job=$(jq -r .array_job "$out/slurm/jobs.json") agg_job=$(jq -r .aggregate_job "$out/slurm/jobs.json")
cancelled=""
for _ in $(seq 600); do
    have=$(ls "$out/results/" 2>/dev/null | grep -c '^000[5-9]\.json$')
    if [[ $(squeue -h -j "${array_job}_1" -o %t 2>/dev/null) == R ]] && ((have >= 1 && have < 5)); then
        scancel "${array_job}_1" && cancelled=$have
        break
    fi
    sleep 0.05
done
[[ -n $cancelled ]] && ok "array task ${array_job}_1 cancelled mid-run, after $cancelled of its 5 runs" || bad "could not catch task 1 mid-run"
wait_jobs "$array_job,$agg_job" || bad "the jobs did not end"
before=$(cd "$out/results" && stat -c '%n %Y %i' 0*.json | sort)
missing=$(jq -c '[.exit_code, .missing_chunks, .runs, .not_run == (.missing_runs | length)]' "$out/sweep_summary.json")
if [[ $missing == '[1,[1],20,true]' ]] && grep -q -- "--array=1 " "$out/slurm/aggregate.out"; then
    ok "the aggregation job: exit 1, chunk 1's runs missing, resubmit with --array=1 ($(grep -c '^  run ' "$out/slurm/aggregate.out") runs named)"
else bad "the aggregation job: $missing"; sed 's/^/     /' "$out/slurm/aggregate.out"; fi
job=$(sbatch --parsable --array=1 --cpus-per-task=1 --output="$out/slurm/chunk-%a.retry.out" "$out/slurm/chunk.sh")
wait_jobs "$job" || bad "the resubmitted task did not end"
"$exe" sweep-aggregate "$out" >"$work/agg2.txt" 2>&1
rc=$?
after=$(cd "$out/results" && stat -c '%n %Y %i' 0*.json | sort)
untouched=$(comm -12 <(echo "$before") <(echo "$after") | wc -l) had=$(echo "$before" | wc -l)
if ((rc == 0)) && [[ $(jq '.missing_runs | length' "$out/sweep_summary.json") == 0 && $(jq .runs "$out/sweep_summary.json") == 20 ]]; then
    ok "after the resubmission the aggregate is complete (exit 0, 20 runs)"
else bad "after the resubmission: exit $rc"; sed 's/^/     /' "$work/agg2.txt"; fi
((untouched == had)) && ok "the $had runs finished before the cancel kept their results untouched" || bad "$((had - untouched)) finished runs were flown again"
