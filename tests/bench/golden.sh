#!/usr/bin/env bash
# Golden outputs: a refactor of the bench must not change what a run produces.
#
#   golden.sh record HILBENCH DIR     run every shipped scenario in lockstep, in
#                                     process (--iface virtual), and keep its
#                                     normalised outputs in DIR
#   golden.sh compare HILBENCH DIR    run them again with HILBENCH and compare
#                                     with DIR: exit 0 only if all are equal
#   golden.sh rev REV [HILBENCH]      build REV (git worktree, build/golden-REV),
#                                     record with it, then compare HILBENCH
#                                     (default build/default/bench/hilbench)
#
# Compared per scenario: signals.csv byte for byte; bus.log without its
# timestamp column (candump -L "(sec.usec) iface id#data": the payloads, in
# order); summary.json with the fields that measure the machine rather than
# the run removed (wall time, realtime factor, latency, period lateness,
# realtime options, the values of latency checks); junit.xml without its
# time attribute and latency figures; the exit code. summary.json's
# plant_solver block (CVODE's counts, deterministic) is kept apart in
# plant_solver.json, and a file or a summary key the golden set does not
# have (one recorded before it existed) is not compared. A scenario the
# golden set does not have is listed as NEW and not counted as a difference.
# GOLDEN_RUN_ARGS: extra arguments for the runs of `compare` (not of the
# golden record), e.g. "--plant-integration restart" to check that the old
# integration path still gives the old outputs.
# Realtime scenarios are run with --mode lockstep: their lockstep outputs
# are as deterministic as any other's.
set -euo pipefail
# Debian's interpreter: a python3 earlier in PATH may be a wrapper script.
py=/usr/bin/python3
[[ -x $py ]] || py=python3
here=$(cd "$(dirname "$(readlink -f "$0")")" && pwd)
root=$(cd "$here/../.." && pwd)

scenarios() {
    # Every shipped scenario but the malformed ones (bad/), and sweep files.
    find "$root/scenarios" -name '*.yaml' ! -path '*/bad/*' -print0 | sort -z | while IFS= read -r -d '' f; do
        grep -q '^sweep:' "$f" || printf '%s\n' "$f"
    done
}

normalise_summary() {  # summary.json -> stdout
    GOLDEN_SCHEMA=$root/bench/schema/summary.schema.json "$py" - "$@" <<'PY'
import json, os, sys
d = json.load(open(sys.argv[1]))
# The fields that measure the machine are marked so in summary.json's
# schema, in any block (metrics, statistics, link, ...): each is removed
# wherever the schema puts it.
schema = json.load(open(os.environ["GOLDEN_SCHEMA"]))
def strip(node, sch):
    if isinstance(node, dict):
        props = sch.get("properties", {})
        for k in list(node):
            sub = props.get(k)
            if sub is None:
                continue
            if sub.get("x-measures-machine"):
                node.pop(k)
            else:
                strip(node[k], sub)
    elif isinstance(node, list) and isinstance(sch.get("items"), dict):
        for x in node:
            strip(x, sch["items"])
strip(d, schema)
d.pop("scenario_file", None)  # absolute path of the checkout
if len(sys.argv) > 2:
    json.dump(d.pop("plant_solver", {}), open(sys.argv[2], "w"), indent=1, sort_keys=True)
else:
    d.pop("plant_solver", None)
import re
d["cause"] = re.sub(r"[0-9.]+ us vs limit", "(latency) us vs limit", d.get("cause", ""))
for c in d.get("checks", []):
    if c.get("unit") == "us":  # latency checks measure the machine: keep the verdict, not the value
        c.pop("value", None)
print(json.dumps(d, indent=1, sort_keys=True))
PY
}

record() {  # hilbench dir [extra run args]
    local exe=$1 dir=$2 extra=${3:-} sc name out rc n=0
    mkdir -p "$dir"
    while IFS= read -r sc; do
        name=$(realpath --relative-to="$root/scenarios" "$sc" | tr '/' '_')
        name=${name%.yaml}
        out=$(mktemp -d /tmp/hil-golden.XXXXXX)
        rc=0
        "$exe" run "$sc" --iface virtual --mode lockstep --out "$out/run" --quiet --no-plots $extra >"$out/console.txt" 2>&1 || rc=$?
        mkdir -p "$dir/$name"
        echo "$rc" >"$dir/$name/exit_code"
        if [[ -f $out/run/signals.csv ]]; then cp "$out/run/signals.csv" "$dir/$name/signals.csv"; fi
        if [[ -f $out/run/bus.log ]]; then cut -d' ' -f2- "$out/run/bus.log" >"$dir/$name/bus_payloads.txt"; fi
        if [[ -f $out/run/summary.json ]]; then normalise_summary "$out/run/summary.json" "$dir/$name/plant_solver.json" >"$dir/$name/summary.json"; fi
        if [[ -f $out/run/junit.xml ]]; then sed -e 's/ time="[^"]*"//' -e 's/value [0-9.]* us/value (latency) us/' "$out/run/junit.xml" >"$dir/$name/junit.xml"; fi
        if [[ -f $out/run/autotune.json ]]; then cp "$out/run/autotune.json" "$dir/$name/autotune.json"; fi
        rm -rf "$out"
        n=$((n + 1))
        printf '  %-40s exit %s\n' "$name" "$rc"
    done < <(scenarios)
    echo "recorded $n scenarios in $dir"
}

drop_new_keys() {  # golden.json new.json: rewrites new.json without the keys golden.json lacks
    "$py" - "$1" "$2" <<'PY'
import json, sys
old = json.load(open(sys.argv[1]))
new = json.load(open(sys.argv[2]))
def keep(o, n):
    if isinstance(o, dict) and isinstance(n, dict):
        return {k: keep(o[k], v) for k, v in n.items() if k in o}
    if isinstance(o, list) and isinstance(n, list) and len(o) == len(n):
        return [keep(a, b) for a, b in zip(o, n)]
    return n
open(sys.argv[2], "w").write(json.dumps(keep(old, new), indent=1, sort_keys=True) + "\n")
PY
}

compare() {  # hilbench dir
    local exe=$1 want=$2 got diffs=0 name
    got=$(mktemp -d /tmp/hil-golden-new.XXXXXX)
    record "$exe" "$got" "${GOLDEN_RUN_ARGS:-}" >/dev/null
    local f differ
    for d in "$want"/*/; do
        name=$(basename "$d")
        if [[ ! -d $got/$name ]]; then echo "MISSING $name (no longer run)"; diffs=$((diffs + 1)); continue; fi
        differ=""
        for f in "$d"*; do
            # A summary key the golden set does not have (added since it was
            # recorded) is not compared; every key it has must be equal.
            if [[ $(basename "$f") == summary.json && -f $got/$name/summary.json ]]; then
                drop_new_keys "$f" "$got/$name/summary.json"
            fi
            cmp -s "$f" "$got/$name/$(basename "$f")" || differ+=" $(basename "$f")"
        done
        if [[ -z $differ ]]; then
            echo "same    $name"
        else
            echo "DIFFERS $name:$differ"
            for f in $differ; do { diff "$d$f" "$got/$name/$f" 2>&1 || true; } | head -n 6 | sed 's/^/        /'; done
            diffs=$((diffs + 1))
        fi
    done
    for d in "$got"/*/; do
        [[ -d $want/$(basename "$d") ]] || echo "NEW     $(basename "$d") (not in the golden set: nothing to compare)"
    done
    rm -rf "$got"
    if ((diffs == 0)); then echo "golden: all scenarios identical"; else echo "golden: $diffs scenario(s) differ"; fi
    ((diffs == 0))
}

cmd=${1:-}
case $cmd in
record) record "$2" "$3" ;;
compare) compare "$2" "$3" ;;
rev)
    rev=$2
    exe=${3:-$root/build/default/bench/hilbench}
    sha=$(git -C "$root" rev-parse --short "$rev")
    tree=$root/build/golden-src-$sha
    bdir=$root/build/golden-$sha
    [[ -d $tree ]] || git -C "$root" worktree add --detach "$tree" "$sha" >/dev/null
    if [[ ! -x $bdir/bench/hilbench ]]; then
        cmake -S "$tree" -B "$bdir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHILBENCH_BUILD_TESTS=OFF \
            -DHILBENCH_BUILD_BENCHMARKS=OFF >/dev/null
        cmake --build "$bdir" -j"$(nproc)" --target hilbench >/dev/null
    fi
    [[ -d $bdir/golden ]] || record "$bdir/bench/hilbench" "$bdir/golden"
    compare "$exe" "$bdir/golden"
    ;;
*) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 2 ;;
esac
