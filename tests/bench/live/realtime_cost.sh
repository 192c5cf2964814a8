#!/usr/bin/env bash
# What a watching client costs a realtime run: PAIRS pairs of the same
# realtime scenario, one run without --live and one with a Foxglove client
# (live_client.js) subscribed to every channel, alternated; prints each
# run's deadline misses, answer latency (p50/p99/max) and period lateness
# (p99/max) from summary.json, and the medians of each side, as a markdown
# table (docs/performance.md, Telemetry).
#   realtime_cost.sh HILBENCH SCENARIO PAIRS WORKDIR [IFACE]
set -uo pipefail
exe=$1 sc=$2 pairs=$3 work=$4 iface=${5:-virtual}
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/bench/live/live_lib.sh
source "$here/live_lib.sh"
npm_dir=${LIVE_NPM_DIR:-$work/npm}
bash "$here/npm_install.sh" "$npm_dir" || exit 1
mkdir -p "$work"
for i in $(seq "$pairs"); do
    rm -rf "$work/plain_$i" "$work/live_$i"
    "$exe" run "$sc" --iface "$iface" --out "$work/plain_$i" --no-plots --quiet >/dev/null 2>&1
    "$exe" run "$sc" --iface "$iface" --out "$work/live_$i" --no-plots --live 127.0.0.1:0 --live-wait 30 \
        >/dev/null 2>"$work/live_$i.err" &
    pid=$!
    url=$(live_url "$work/live_$i.err" "$pid")
    NODE_PATH=$npm_dir/node_modules node "$here/live_client.js" "$url" "$work/live_$i.dump.json" 300 >/dev/null
    wait "$pid"
done
/usr/bin/python3 - "$work" "$pairs" <<'PY'
import json, statistics, sys
work, pairs = sys.argv[1], int(sys.argv[2])
def row(d):
    m = json.load(open(f"{work}/{d}/summary.json"))["metrics"]
    lat = m["latency_us"]
    late = m.get("period_lateness_us") or {}
    return [m["deadline_misses"], lat["p50"], lat["p99"], lat["max"], late.get("p99", float("nan")), late.get("max", float("nan"))]
cols = ["deadline misses", "latency p50 us", "latency p99 us", "latency max us", "lateness p99 us", "lateness max us"]
print("| run | " + " | ".join(cols) + " |")
print("|---" * (len(cols) + 1) + "|")
sides = {"without a client": [], "with a client on every channel": []}
for i in range(1, pairs + 1):
    for name, d in (("without a client", f"plain_{i}"), ("with a client on every channel", f"live_{i}")):
        r = row(d)
        sides[name].append(r)
        print(f"| {name} #{i} | " + " | ".join(f"{v:.4g}" for v in r) + " |")
for name, rows in sides.items():
    med = [statistics.median(c) for c in zip(*rows)]
    print(f"| **{name}, median** | " + " | ".join(f"{v:.4g}" for v in med) + " |")
PY
