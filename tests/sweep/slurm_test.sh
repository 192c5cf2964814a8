#!/usr/bin/env bash
# Sweeps on a real two-node Slurm cluster on this machine (slurm_cluster.sh:
# munged, slurmctld, two slurmd). Placement does not matter: the same sweep
# on the local pool, as a campaign pinned to one node and as one spread over
# both gives the same sweep.csv rows and the same results.db (machine fields
# apart), and Slurm's own records show both nodes ran array tasks. With
--licenses board:1 no two tasks run at once, though two nodes are free. A chunk
# cancelled mid-run loses only its unfinished runs, the aggregate names them
# and how to resubmit them (exit 1), and the resubmission completes the
# campaign without flying the finished runs again. A node killed mid-chunk
# (SIGKILL to its slurmd and every process of its jobs) under --requeue: the
# campaign completes on the other node by itself, no run lost or counted
# twice, the results finished before the kill untouched, and the aggregate
# names the chunk cut short and where it flew again. Every daemon is stopped
# by its PID, and no process or cgroup folder is left.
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
    echo "skip: the cluster needs root"; exit 77
fi
work=$(mktemp -d /tmp/hil-slurm.XXXXXX)
chmod 0755 "$work"  # munged, as user munge, must reach its socket under it
cluster=$work/cluster
cgroups_before=$(find /sys/fs/cgroup -maxdepth 3 -name '*slurm*' 2>/dev/null | sort)
finish() {
    bash "$here/slurm_cluster.sh" stop "$cluster" || bad "a daemon did not stop"
    local left
    left=$(pgrep -af "slurmctld|slurmd|slurmstepd|munged|sweep-run-chunk|sweep-worker" | grep -F "$work" || true)
    [[ -z $left ]] && ok "no slurm, munge or hilbench process left" || bad "processes left: $left"
    local cg
    cg=$(find /sys/fs/cgroup -maxdepth 3 -name '*slurm*' 2>/dev/null | sort)
    [[ $cg == "$cgroups_before" ]] && ok "no cgroup folder left" || bad "cgroup folders left: $cg"
    [[ -n ${HIL_KEEP_WORK:-} ]] && echo "kept $work" || rm -rf "$work"
    echo "$passes passed, $fails failed"
    ((fails == 0 && passes > 0))
    exit $?
}
trap finish EXIT
start=$(bash "$here/slurm_cluster.sh" start "$cluster" 2) || { bad "the cluster did not come up"; exit 1; }
eval "$start"
ok "two-node cluster up ($SLURM_CONF): $(sinfo -h -N -o '%N %t %c CPUs' | tr '\n' ';')"

wait_jobs() {  # job ids, comma-separated: until none is in the queue (180 s at most)
    for _ in $(seq 1800); do [[ -z $(squeue -h -j "$1" -o %i 2>/dev/null) ]] && return 0; sleep 0.1; done
    return 1
}

# 1. The same sweep on the local pool, on one node, and over both nodes.
"$exe" sweep "$sweep" --workers 2 --out "$work/local" --quiet >"$work/local.txt" 2>&1
rc=$?
((rc == 0)) && ok "local pool: exit 0" || { bad "local pool: exit $rc"; sed 's/^/     /' "$work/local.txt"; }
"$exe" sweep "$sweep" --engine slurm --chunk-size 5 --cpus-per-task 1 --sbatch-arg=--nodelist=n1 --out "$work/one" --quiet \
    >"$work/one.txt" 2>&1
rc=$?
((rc == 0)) && ok "--engine slurm on node n1: exit 0" || { bad "--engine slurm on n1: exit $rc"; sed 's/^/     /' "$work/one.txt"; }
"$exe" sweep "$sweep" --engine slurm --chunk-size 5 --cpus-per-task 1 --out "$work/two" --quiet >"$work/two.txt" 2>&1
rc=$?
((rc == 0)) && ok "--engine slurm over both nodes: exit 0 ($(head -n 1 "$work/two.txt"))" || { bad "--engine slurm: exit $rc"; sed 's/^/     /' "$work/two.txt"; }
"$py" - "$work" "$cluster/log/jobcomp.txt" "$(jq -r .array_job "$work/one/slurm/jobs.json")" "$(jq -r .array_job "$work/two/slurm/jobs.json")" <<'PY'
import csv, json, re, sqlite3, sys
work, jobcomp, job_one, job_two = sys.argv[1:5]
dirs = {k: f"{work}/{k}" for k in ("local", "one", "two")}
machine = {"wall_s"}  # the machine's, not the run's
def rows(d):
    return {int(r["run"]): {k: v for k, v in r.items() if k not in machine} for r in csv.DictReader(open(d + "/sweep.csv"))}
r = {k: rows(d) for k, d in dirs.items()}
assert len(r["local"]) >= 20 and r["local"] == r["one"] == r["two"], {k: len(v) for k, v in r.items()}
print(f"ok   sweep.csv: the same {len(r['local'])} rows, every column but wall_s, on the local pool, one node and two")
def db(d):
    con = sqlite3.connect(d + "/results.db")
    cols = [c[1] for c in con.execute("pragma table_info(runs)") if c[1] not in machine]
    runs = con.execute(f"select {','.join(cols)} from runs order by run").fetchall()
    checks = con.execute("select * from checks order by run, name").fetchall()
    return cols, runs, checks
b = {k: db(d) for k, d in dirs.items()}
assert b["local"] == b["one"] == b["two"], "results.db differs"
print(f"ok   results.db: the same {len(b['local'][1])} runs and {len(b['local'][2])} check rows in all three")
timing = {"wall_s", "phases", "workers", "workers_kind", "keeper_pace", "cpus", "interfaces", "engine", "chunk_size",
          "chunks", "missing_runs", "missing_chunks", "results_db", "attempts"}
s = {k: {x: y for x, y in json.load(open(d + "/sweep_summary.json")).items() if x not in timing} for k, d in dirs.items()}
assert s["local"] == s["one"] == s["two"], [x for x in s["local"] if s["local"][x] != s["two"].get(x)]
print(f"ok   sweep_summary.json: the same but for its timing fields ({sorted(s['local'])})")
recs = [l for l in open(jobcomp)]
def tasks(job):
    t = [l for l in recs if f"ArrayJobId={job} " in l]
    return {int(re.search(r"ArrayTaskId=(\d+)", l).group(1)): (re.search(r"JobState=(\S+)", l).group(1),
            re.search(r"NodeList=(\S+)", l).group(1)) for l in t}
one, two = tasks(job_one), tasks(job_two)
chunks = json.load(open(dirs["two"] + "/campaign.json"))["chunks"]
assert sorted(one) == sorted(two) == list(range(chunks)), (one, two)
assert {s for s, _ in one.values()} == {s for s, _ in two.values()} == {"COMPLETED"}, (one, two)
assert {n for _, n in one.values()} == {"n1"}, one
nodes = sorted({n for _, n in two.values()})
assert nodes == ["n1", "n2"], two
per = {n: sorted(k for k, (_, m) in two.items() if m == n) for n in nodes}
print(f"ok   Slurm's job records: job {job_one} ran tasks 0-{chunks - 1} on n1 alone; job {job_two} on both nodes {per}")
att = json.load(open(dirs["two"] + "/sweep_summary.json"))["attempts"]
log = list(csv.DictReader(open(dirs["two"] + "/tasks.csv")))
assert sorted(int(t["chunk"]) for t in log) == list(range(chunks)), log
assert {int(t["chunk"]): t["node"] for t in log} == {k: n for k, (_, n) in two.items()}, (log, two)
assert all(t["end_unix_s"] and t["flown"] == "5" and float(t["end_unix_s"]) > float(t["start_unix_s"]) for t in log), log
assert att["cut_short"] == [] and att["attempts"] == chunks and 0 < att["node_time_fraction"] <= 1, att
print(f"ok   tasks.csv: each chunk once, on the node Slurm's records name, with its start, end and runs; "
      f"{att['node_time_fraction']:.2f} of the tasks' worker time flying runs")
PY
(($? == 0)) || bad "placement changed the campaign's results (above)"

# 1b. A license (the one bench board): two nodes, but never two tasks at once.
"$exe" sweep "$sweep" --engine slurm --chunk-size 5 --cpus-per-task 1 --licenses board:1 --out "$work/board" --quiet \
    >"$work/board.txt" 2>&1
rc=$?
if ((rc == 0)) && "$py" - "$work/board/tasks.csv" <<'PY'
import csv, sys
t = sorted(csv.DictReader(open(sys.argv[1])), key=lambda r: float(r["start_unix_s"]))
assert len(t) == 4, t
gaps = [float(b["start_unix_s"]) - float(a["end_unix_s"]) for a, b in zip(t, t[1:])]
assert min(gaps) >= 0, gaps
print(f"ok   --licenses board:1: the 4 tasks ran one at a time (on {sorted({r['node'] for r in t})}), gaps {[round(g, 2) for g in gaps]} s")
PY
then :; else bad "--licenses board:1: exit $rc, or tasks overlapped"; sed 's/^/     /' "$work/board.txt"; fi

# 2. A chunk cancelled mid-run, the aggregate's account of it, the resubmission.
# The slower campaign of this and of 3, flown undisturbed on the local pool
# first: both must end with its rows.
dur=$work/slow.yaml
cat >"$dur" <<EOF
sweep: slurm_slow
scenario: $(sed -n 's/^scenario: *//p' "$sweep" | sed "s|^\.\.|$(dirname "$(readlink -f "$sweep")")/..|")
parameters:
  - {name: duration, set: [scenario:duration_s], values: [200]}
monte_carlo: {runs: 20, first_seed: 500, seeds: [scenario:disturbances.0.seed]}
slurm: {chunk_size: 5, cpus_per_task: 1}
EOF
"$exe" sweep "$dur" --workers 2 --out "$work/slow_local" --quiet >"$work/slow_local.txt" 2>&1 || bad "the undisturbed slow campaign (local pool) did not pass"
same_rows() {  # DIR: its sweep.csv has the undisturbed campaign's rows (wall_s apart)
    "$py" - "$1" "$work/slow_local" <<'PY'
import csv, sys
rows = lambda d: {int(r["run"]): {k: v for k, v in r.items() if k != "wall_s"} for r in csv.DictReader(open(d + "/sweep.csv"))}
a, b = rows(sys.argv[1]), rows(sys.argv[2])
assert len(a) == 20 and a == b, (len(a), len(b), [i for i in a if a[i] != b.get(i)][:3])
PY
}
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
same_rows "$out" && ok "the resubmitted campaign's rows are the undisturbed campaign's" || bad "the resubmitted campaign's rows differ"
((untouched == had)) && ok "the $had runs finished before the cancel kept their results untouched" || bad "$((had - untouched)) finished runs were flown again"

# 3. A node lost mid-chunk, under --requeue: SIGKILL to n2's slurmd and every
# process of its jobs while n2 flies a chunk.
out=$work/lost
"$exe" sweep "$dur" --engine slurm --no-wait --sbatch-arg=--requeue --out "$out" --quiet >"$work/lost.txt" 2>&1 \
    || { bad "submitting the node-loss campaign: $(cat "$work/lost.txt")"; exit 1; }
array_job=$(jq -r .array_job "$out/slurm/jobs.json") agg_job=$(jq -r .aggregate_job "$out/slurm/jobs.json")
killed="" chunk="" before=""
chunk_results() {  # chunk: how many of its 5 runs have a result
    local i n=0
    for i in $(seq $(($1 * 5)) $(($1 * 5 + 4))); do [[ -e $(printf '%s/results/%04d.json' "$out" "$i") ]] && n=$((n + 1)); done
    echo "$n"
}
for _ in $(seq 1200); do
    while read -r task node state; do
        [[ $node == n2 && $state == R && $task =~ ^[0-9]+$ ]] || continue
        # At least one of its runs finished and at least two to go (one may
        # finish before the kill lands); counted again once the node is dead.
        if (($(chunk_results "$task") >= 1 && $(chunk_results "$task") <= 3)); then
            bash "$here/slurm_cluster.sh" kill-node "$cluster" n2 >/dev/null || break 2
            sleep 0.2
            killed=$(chunk_results "$task") chunk=$task
            before=$(cd "$out/results" && stat -c '%n %Y %i' 0*.json | sort)
            break 2
        fi
    done < <(squeue -h -j "$array_job" -o '%K %N %t' 2>/dev/null)
    sleep 0.05
done
[[ -n $killed ]] && ((killed < 5)) && ok "node n2 killed (slurmd and its jobs, SIGKILL) while flying chunk $chunk, after $killed of its 5 runs" \
    || bad "could not catch a chunk mid-flight on n2 (${killed:-no} runs of chunk ${chunk:-none} done)"
wait_jobs "$array_job,$agg_job" || bad "the jobs did not end after the node was lost"
after=$(cd "$out/results" && stat -c '%n %Y %i' 0*.json | sort)
untouched=$(comm -12 <(echo "$before") <(echo "$after") | grep -c .) had=$(echo "$before" | grep -c .)
((untouched == had)) && ok "the $had results finished before the kill kept their inode and mtime" \
    || bad "$((had - untouched)) of the $had results finished before the kill were rewritten"
[[ $(sinfo -h -n n2 -o %t) == down* ]] && ok "Slurm marked n2 down ($(sinfo -h -n n2 -o %t))" || bad "n2 is $(sinfo -h -n n2 -o %t), not down"
"$py" - "$out" "$work/slow_local" "${chunk:--1}" "${killed:-0}" "$cluster/log/jobcomp.txt" "$array_job" <<'PY'
import csv, glob, json, os, re, sys
out, ref, chunk, killed, jobcomp, job = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5], sys.argv[6]
s = json.load(open(out + "/sweep_summary.json"))
assert s["exit_code"] == 0 and s["runs"] == 20 and s["missing_runs"] == [] and s["passed"] == 20, s
files = sorted(os.listdir(out + "/results"))
assert files == [f"{i:04d}.json" for i in range(20)], files  # one result each, no temporary left
machine = {"wall_s"}
rows = lambda d: {int(r["run"]): {k: v for k, v in r.items() if k not in machine} for r in csv.DictReader(open(d + "/sweep.csv"))}
assert rows(out) == rows(ref), "the campaign's rows differ from the undisturbed campaign's"
print(f"ok   the campaign completed by itself: 20 runs, one result each, rows equal to the undisturbed campaign's")
recs = [json.load(open(p)) for p in glob.glob(out + f"/attempts/chunk-{chunk}.*.json")]
recs.sort(key=lambda a: a["start_unix_s"])
assert len(recs) == 2, recs
cut, again = recs
assert cut["node"] == "n2" and cut["end_unix_s"] is None, cut
assert again["node"] == "n1" and again["restart"] >= 1 and again["complete"] and again["to_fly"] == 5 - killed, again
assert again["flown"] == 5 - killed, again
print(f"ok   chunk {chunk}: its attempt on n2 has no end; the requeued one (restart {again['restart']}) on n1 flew "
      f"only the {again['to_fly']} runs without a result")
cs = s["attempts"]["cut_short"]
assert [(c["chunk"], c["node"], c.get("then_on")) for c in cs] == [(chunk, "n2", "n1")], cs
agg = open(out + "/slurm/aggregate.out").read()
line = f"chunk {chunk}: an attempt on n2 was cut short, then flown on n1"
assert line in agg, agg
recs = [l for l in open(jobcomp) if f"JobId={job}_{chunk} " in l or (f"ArrayJobId={job} " in l and f"ArrayTaskId={chunk} " in l)]
states = [re.search(r"JobState=(\S+)", l).group(1) for l in recs]
assert "NODE_FAIL" in states and states[-1] == "COMPLETED", states
print(f"ok   the aggregate names it (\"{line}\"); Slurm's records for task {chunk}: {states}")
PY
(($? == 0)) || bad "the node-loss campaign (above)"
