#!/usr/bin/env bash
# Hostile clients against a running bench (hostile.js): the run finishes
# with the verdict and metrics of the same run without them, and
# summary.json counts every refusal.
#   hostile_test.sh HILBENCH SCENARIO WORKDIR
set -uo pipefail
exe=$1 sc=$2 work=$3
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/bench/live/live_lib.sh
source "$here/live_lib.sh"
npm_dir=${LIVE_NPM_DIR:-$work/npm}
bash "$here/npm_install.sh" "$npm_dir" || exit 1
rm -rf "$work/quiet" "$work/hostile"
mkdir -p "$work"
"$exe" run "$sc" --iface virtual --out "$work/quiet" --no-plots --quiet >/dev/null 2>&1
"$exe" run "$sc" --iface virtual --out "$work/hostile" --no-plots --live 127.0.0.1:0 --pace 1 \
    >"$work/bench.out" 2>"$work/bench.err" &
pid=$!
url=$(live_url "$work/bench.err" "$pid")
[[ -n $url ]] || { echo "FAIL no live address"; cat "$work/bench.err"; kill "$pid"; exit 1; }
fails=0
NODE_PATH=$npm_dir/node_modules node "$here/hostile.js" "$url" || fails=1
wait "$pid"
rc=$?
/usr/bin/python3 - "$work/quiet/summary.json" "$work/hostile/summary.json" "$rc" <<'PY' || fails=1
import json, sys
quiet, hostile = (json.load(open(p)) for p in sys.argv[1:3])
rc = int(sys.argv[3])
bad = []
if rc != quiet["exit_code"] or hostile["verdict"] != quiet["verdict"]:
    bad.append(f"verdict {hostile['verdict']} (exit {rc}) against {quiet['verdict']} without clients")
for k in ("mse_deg2", "mse_rate_dps2", "max_motor_cmd", "cycles", "motor_ripple_rms"):
    if hostile["metrics"][k] != quiet["metrics"][k]:
        bad.append(f"metrics.{k} {hostile['metrics'][k]} against {quiet['metrics'][k]}")
live = hostile["telemetry"]["live"]
want = {"refused_bad_json": 2, "refused_unknown_op": 1, "refused_bad_subscription": 1, "refused_binary": 1,
        "refused_too_big": 1, "refused_handshake": 1, "refused_too_many_clients": 40 - 16}
if live["max_clients_at_once"] > 16:
    bad.append(f"{live['max_clients_at_once']} clients at once, past the limit of 16")
for k, n in want.items():
    if live[k] < n:
        bad.append(f"telemetry.live.{k} = {live[k]}, expected at least {n}")
if bad:
    print("FAIL " + "; ".join(bad))
    sys.exit(1)
print(f"ok   the run's verdict ({hostile['verdict']}) and metrics equal the quiet run's; refusals counted: " +
      ", ".join(f"{k} {live[k]}" for k in want))
PY
# A client that stops reading, on an unpaced run long enough to fill any
# socket buffer (two minutes of flight, about 40 MB of messages): the run
# is not held back by it (the verdict and metrics of a run without it), and
# what it did not take is counted as skipped.
sed 's/^duration_s: .*/duration_s: 120/' "$sc" >"$work/long.yaml"
sed -i "s|\.\./\.\./|$(cd "$(dirname "$sc")/../.." && pwd)/|g" "$work/long.yaml"
rm -rf "$work/long_quiet" "$work/long_slow"
"$exe" run "$work/long.yaml" --iface virtual --out "$work/long_quiet" --no-plots --quiet --log-format csv >/dev/null 2>&1
"$exe" run "$work/long.yaml" --iface virtual --out "$work/long_slow" --no-plots --log-format csv --live 127.0.0.1:0 \
    --live-wait 30 >"$work/slow.out" 2>"$work/slow.err" &
pid=$!
url=$(live_url "$work/slow.err" "$pid")
[[ -n $url ]] || { echo "FAIL no live address"; cat "$work/slow.err"; kill "$pid"; exit 1; }
NODE_PATH=$npm_dir/node_modules node "$here/slow_client.js" "$url" &
client=$!
wait "$pid"
rc=$?
kill "$client" 2>/dev/null  # a paused socket may never see the close: the client's fate is not the test
wait "$client" 2>/dev/null
/usr/bin/python3 - "$work/long_quiet/summary.json" "$work/long_slow/summary.json" "$rc" <<'PY' || fails=1
import json, sys
quiet, slow = (json.load(open(p)) for p in sys.argv[1:3])
live = slow["telemetry"]["live"]
same = all(slow["metrics"][k] == quiet["metrics"][k] for k in ("mse_deg2", "cycles", "max_motor_cmd"))
skipped = live["dropped_slow_client"] + live["dropped_queue_full"]
if int(sys.argv[3]) != quiet["exit_code"] or not same or skipped == 0:
    print(f"FAIL a client that stops reading: exit {sys.argv[3]}, metrics the same: {same}, skipped {skipped}: {live}")
    sys.exit(1)
print(f"ok   a client that stops reading: the run ends as without it (verdict {slow['verdict']}); "
      f"{live['messages_sent']} messages sent to it, {live['dropped_slow_client']} skipped, {live['dropped_queue_full']} dropped")
PY
exit $fails
