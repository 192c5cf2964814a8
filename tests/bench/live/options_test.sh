#!/usr/bin/env bash
# --live, --live-wait and --pace as a new user gets them wrong: each refused
# with exit 2, a message naming what was expected, and nothing written.
#   options_test.sh HILBENCH LOCKSTEP_SCENARIO REALTIME_SCENARIO WORKDIR
set -uo pipefail
exe=$1 sc=$2 rt=$3 work=$4
mkdir -p "$work"
fails=0
refused() {  # name, expected message part, args...
    local name=$1 want=$2
    shift 2
    rm -rf "$work/out"
    local msg rc
    msg=$("$exe" run "$@" --out "$work/out" --quiet 2>&1)
    rc=$?
    if [[ $rc == 2 && $msg == *"$want"* && ! -e $work/out ]]; then echo "ok   $name: exit 2: $(grep -o -- "$want.*" <<<"$msg" | head -c 150)"
    else echo "FAIL $name: exit $rc, output: $msg"; fails=1; fi
}
# A port another process holds (the kernel picks it, this script holds it).
/usr/bin/python3 -c '
import socket, sys, time
s = socket.socket(); s.bind(("127.0.0.1", 0)); s.listen(1)
print(s.getsockname()[1], flush=True); time.sleep(60)' >"$work/port" 2>/dev/null &
holder=$!
trap 'kill $holder 2>/dev/null' EXIT
for _ in $(seq 100); do [[ -s $work/port ]] && break; sleep 0.05; done
port=$(cat "$work/port")
refused "a port in use" "Address already in use" "$sc" --iface virtual --live "127.0.0.1:$port"
refused "not an address" "is not an IP address" "$sc" --iface virtual --live "localhost:8765"
refused "no port" "no ADDR:PORT" "$sc" --iface virtual --live "127.0.0.1"
refused "a port past 65535" "is past 65535" "$sc" --iface virtual --live "127.0.0.1:70000"
refused "an address not of this machine" "expected a free port on an address of this machine" "$sc" --iface virtual --live "192.0.2.1:8765"
refused "--live-wait without --live" "--live-wait needs --live" "$sc" --iface virtual --live-wait 5
refused "--pace on a realtime run" "--pace is for lockstep runs" "$rt" --iface virtual --pace 2
refused "--log-format of another name" "--log-format" "$sc" --iface virtual --log-format parquet
exit $fails
