#!/usr/bin/env bash
# A campaign's bookkeeping at scale (docs/campaigns.md, "What it costs"):
# for each RUNS, a Monte Carlo campaign of RUNS runs of a 1 s scenario,
# planned, flown on the local pool, aggregated again on its own, and flown
# as a Slurm campaign on a two-node cluster on this machine
# (slurm_cluster.sh; root). Prints a table row per step: wall time, peak
# RSS (GNU time's, the process and the workers it waits for), and the disk
# the campaign takes; writes the figures to OUT/RUNS/scale.json; and, given
# two RUNS, extrapolates to 10^6 runs from them (a line through the two).
#   scale.sh HILBENCH OUT RUNS...     e.g. scale.sh build/default/bench/hilbench /tmp/scale 10000 100000
# SCALE_CHUNK=N: the chunk size (default: hilbench's); SCALE_SLURM_ONLY=1:
# the plan and the Slurm campaign only.
set -uo pipefail
[[ $# -ge 3 ]] || { echo "usage: $0 HILBENCH OUT RUNS..." >&2; exit 2; }
exe=$(readlink -f "$1") top=$2
shift 2
here=$(cd "$(dirname "$(readlink -f "$0")")" && pwd)
[[ -x $exe ]] || { echo "scale: $exe is not an executable" >&2; exit 2; }
for r in "$@"; do [[ $r =~ ^[1-9][0-9]*$ ]] || { echo "scale: RUNS must be positive integers, got '$r'" >&2; exit 2; }; done
[[ -e $top ]] && { echo "scale: $top exists; choose another OUT" >&2; exit 2; }
[[ -x /usr/bin/time ]] || { echo "scale: /usr/bin/time not found (apt-get install time)" >&2; exit 2; }
mkdir -p "$top" && top=$(cd "$top" && pwd)
if (($# > 1)); then
    for r in "$@"; do bash "$0" "$exe" "$top/$r" "$r" || exit 1; done
    /usr/bin/python3 - "$top" "$@" <<'PY'
import json, sys
top, runs = sys.argv[1], [int(r) for r in sys.argv[2:]]
d = [json.load(open(f"{top}/{r}/scale.json")) for r in runs]
a, b = d[0], d[-1]
def line(get):
    x0, x1, y0, y1 = a["runs"], b["runs"], get(a), get(b)
    k = (y1 - y0) / (x1 - x0)
    return y0 + k * (10**6 - x0), k
print(f"\n10^6 runs, extrapolated along the line through {a['runs']} and {b['runs']} runs (not measured):")
for step in ("plan", "local_pool", "aggregate", "slurm_two_nodes"):
    if step in a["steps"] and step in b["steps"]:
        w, k = line(lambda x: x["steps"][step]["wall_s"])
        m, _ = line(lambda x: x["steps"][step]["peak_rss_MB"])
        print(f"  {step}: {w:.0f} s ({k * 1e3:.3f} ms a run), peak RSS {m:.0f} MB")
if "disk_per_run_B" in a and "disk_per_run_B" in b:
    disk, _ = line(lambda x: x["disk_per_run_B"] * x["runs"])
    db, _ = line(lambda x: x["results_db_B"])
    print(f"  disk: {disk / 1e9:.1f} GB ({disk / 1e6 / 1e3:.2f} kB a run), results.db {db / 1e6:.0f} MB")
PY
    exit 0
fi
runs=$1 out=$top chunk=${SCALE_CHUNK:-}
src=$(cd "$here/../.." && pwd)
cat >"$out/scale.yaml" <<EOF
sweep: scale_$runs
description: $runs Monte Carlo runs of a 1 s flight in Dryden gusts
scenario: $src/scenarios/gusts/dryden_strong.yaml
parameters:
  - {name: duration, set: [scenario:duration_s], values: [1]}
monte_carlo: {runs: $runs, first_seed: 1, seeds: [scenario:disturbances.0.seed]}
EOF
cs=()
[[ -n $chunk ]] && cs=(--chunk-size "$chunk")
rows=()
# measure NAME CMD...: wall s and peak kB of CMD (its output in OUT/NAME.txt)
measure() {
    local name=$1
    shift
    /usr/bin/time -f "%e %M" -o "$out/$name.time" "$@" >"$out/$name.txt" 2>&1
    local rc=$?
    read -r wall kb <"$out/$name.time"
    ((rc == 0)) || { echo "scale: $name: exit $rc (see $out/$name.txt)" >&2; tail -n 5 "$out/$name.txt" >&2; }
    rows+=("$name $wall $kb $rc")
}
disk() { du -s --block-size=1 "$1" | cut -f1; }

measure plan "$exe" sweep-plan "$out/scale.yaml" --out "$out/plan" "${cs[@]}"
if [[ -z ${SCALE_SLURM_ONLY:-} ]]; then
    measure local_pool "$exe" sweep "$out/scale.yaml" --workers 2 --quiet --out "$out/local" "${cs[@]}"
    measure aggregate "$exe" sweep-aggregate "$out/local"
fi
slurm=0
if [[ $(id -u) == 0 ]] && command -v slurmctld >/dev/null; then
    slurm=1
    cluster=$(mktemp -d /tmp/hil-scale.XXXXXX)
    chmod 0755 "$cluster"
    trap 'bash "$here/slurm_cluster.sh" stop "$cluster/c"; rm -rf "$cluster"' EXIT
    eval "$(bash "$here/slurm_cluster.sh" start "$cluster/c" 2)" || { echo "scale: the cluster did not come up" >&2; exit 1; }
    measure slurm_two_nodes "$exe" sweep "$out/scale.yaml" --engine slurm --cpus-per-task 1 --quiet --out "$out/slurm" "${cs[@]}"
fi
[[ -d $out/local ]] || mkdir "$out/local"
/usr/bin/python3 - "$out" "$runs" "$slurm" "$(disk "$out/local")" "$(disk "$out/plan")" "${rows[@]}" <<'PY'
import csv, json, os, sys
out, runs, slurm, local_disk, plan_disk = sys.argv[1], int(sys.argv[2]), sys.argv[3] == "1", int(sys.argv[4]), int(sys.argv[5])
def span_fraction(d, cpus):
    # The cluster's CPU time from the first task's start to the last one's
    # end, and the share of it spent flying runs (scheduling gaps count).
    t = list(csv.DictReader(open(d + "/tasks.csv")))
    span = max(float(r["end_unix_s"]) for r in t) - min(float(r["start_unix_s"]) for r in t)
    return span, sum(float(r["flight_s"]) for r in t) / (span * cpus), len(t)
steps = {}
for r in sys.argv[6:]:
    name, wall, kb, rc = r.split()
    steps[name] = {"wall_s": float(wall), "peak_rss_MB": int(kb) / 1024, "exit": int(rc)}
plan = json.load(open(out + "/plan/campaign.json"))
res = {"runs": runs, "chunk_size": plan["chunk_size"], "chunks": plan["chunks"], "steps": steps, "plan_disk_B": plan_disk}
if os.path.exists(out + "/local/sweep_summary.json"):
    s = json.load(open(out + "/local/sweep_summary.json"))
    res.update({"disk_per_run_B": local_disk / runs, "results_db_B": os.path.getsize(out + "/local/results.db"),
                "local_node_time_fraction": s["attempts"]["node_time_fraction"], "passed": s["passed"]})
if slurm:
    t = json.load(open(out + "/slurm/sweep_summary.json"))
    span, frac, tasks = span_fraction(out + "/slurm", 2)
    res.update({"slurm_task_time_fraction": t["attempts"]["node_time_fraction"], "slurm_passed": t["passed"],
                "slurm_span_s": span, "slurm_cluster_fraction": frac, "slurm_tasks": tasks})
json.dump(res, open(out + "/scale.json", "w"), indent=2)
print(f"runs {runs}, chunks of {res['chunk_size']} ({res['chunks']}), passed: local {res.get('passed', '-')}, "
      f"Slurm {res.get('slurm_passed', '-')}")
print("| step | wall s | peak RSS MB |")
print("|---|---|---|")
for n, v in steps.items():
    print(f"| {n} | {v['wall_s']:.2f} | {v['peak_rss_MB']:.0f} |" + ("" if v["exit"] == 0 else f" exit {v['exit']}"))
if "disk_per_run_B" in res:
    print(f"disk: {res['disk_per_run_B'] / 1e3:.2f} kB a run (the local pool's campaign folder), "
          f"results.db {res['results_db_B'] / 1e6:.1f} MB, plan {plan_disk / 1e3:.0f} kB")
    print(f"local pool: {res['local_node_time_fraction']:.3f} of its chunks' worker time flying runs")
if slurm:
    print(f"Slurm, two nodes of one CPU: {res['slurm_tasks']} tasks over {res['slurm_span_s']:.1f} s; "
          f"{res['slurm_task_time_fraction']:.3f} of the tasks' time and {res['slurm_cluster_fraction']:.3f} of the "
          f"cluster's CPU time over that span flying runs")
PY
