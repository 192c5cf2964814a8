#!/usr/bin/env bash
# A real Foxglove client watches a run: `hilbench run --live` (paced so that
# it lasts a few seconds, waiting for the client to subscribe), the client
# (live_client.js) subscribed to every channel; then what it received is
# compared with signals.csv and bus.log (live_compare.js).
#   live_test.sh HILBENCH IFACE SCENARIO PACE WORKDIR
set -uo pipefail
exe=$1 iface=$2 sc=$3 pace=$4 work=$5
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/bench/live/live_lib.sh
source "$here/live_lib.sh"
npm_dir=${LIVE_NPM_DIR:-$work/npm}
bash "$here/npm_install.sh" "$npm_dir" || exit 1
rm -rf "$work/run" "$work/bench.err" "$work/dump.json"
mkdir -p "$work"
# Port 0: the kernel picks a free one; the bench says which on stderr.
"$exe" run "$sc" --iface "$iface" --out "$work/run" --no-plots --live 127.0.0.1:0 --live-wait 60 --pace "$pace" \
    >"$work/bench.out" 2>"$work/bench.err" &
pid=$!
url=$(live_url "$work/bench.err" "$pid")
if [[ -z $url ]]; then
    echo "FAIL the bench did not report its live address"; cat "$work/bench.err"; kill "$pid" 2>/dev/null; exit 1
fi
echo "ok   the bench serves $url"
NODE_PATH=$npm_dir/node_modules node "$here/live_client.js" "$url" "$work/dump.json" 120 "$work/run"
crc=$?
wait "$pid"
rc=$?
[[ $rc == 0 ]] || { echo "FAIL the run exited $rc"; cat "$work/bench.out" "$work/bench.err"; exit 1; }
[[ $crc == 0 ]] || { echo "FAIL what the client received differs from the run's outputs (above)"; exit 1; }
