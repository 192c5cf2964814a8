#!/usr/bin/env bash
# vcan_setup/board-host, the host side of with-vcan --boards, on its own:
# its request protocol (every refusal names why), a real board started on a
# slot's socket and stopped again, and its end when its parent dies.
#   board_host_test.sh FIRMWARE_ELF PARAMS_WRITER(hilbench_controller_node) GAINS
set -u
here=$(cd "$(dirname "$0")" && pwd)
bh=$here/../../vcan_setup/board-host
elf=${1:?firmware ELF} node=${2:?hilbench_controller_node} gains=${3:?gains file}
fails=0 passes=0
tmp=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; rm -rf "$tmp"' EXIT
ok() { echo "ok   $1"; passes=$((passes + 1)); }
bad() { echo "FAIL $1"; fails=$((fails + 1)); }

mkfifo "$tmp/boardctl.in" "$tmp/boardctl.out"
sleep 300 & parent=$!
pids+=("$parent")
"$bh" "$tmp" 2 "$parent" 2>"$tmp/board-host.err" &
bhp=$!
pids+=("$bhp")
exec 7<>"$tmp/boardctl.out" 8<>"$tmp/boardctl.in"
ask() {  # request, expected reply (a prefix)
    local r=
    printf '%s\n' "$1" >&7
    read -r -t 10 r <&8 || r="(no reply within 10 s)"
    if [[ $r == "$2"* ]]; then ok "'$1' -> '$r'"; else bad "'$1': expected '$2...', got '$r'"; fi
}

ask "status 0" "error 0 the board's qemu-system-arm is not running"
# A request that arrives in two pieces, with board-host's 2 s read timeout
# between them, is one request.
printf 's' >&7
sleep 2.5
ask "tatus 0" "error 0 the board's qemu-system-arm is not running"
ask "stop 7" "error 7 no such board slot (with-vcan --boards 2)"
ask "reboot 1" "error 1 unknown request 'reboot'"
ask "status 1 a b c d e" "error 1 too many fields in 'status'"
ask "start 1 /nonexistent $elf 3 $tmp/log" "error 1 no such image"
ask "start 1 $elf $elf 11 $tmp/log" "error 1 bad icount shift '11'"
ask "start 1 $elf $elf 3 /nonexistent/log" "error 1 no directory for the log"
# No VM listening on the slot's socket: QEMU cannot connect and exits.
"$node" --gains "$gains" --write-params "$tmp/params.bin" >/dev/null || bad "cannot write a parameter image"
ask "start 0 $elf $tmp/params.bin 3 $tmp/board0.log" "error 0 qemu-system-arm exited at start-up"

# A listener in the VM's place: the board connects, boots, and says so.
/usr/bin/python3 - "$tmp/board1.sock" "$tmp/listener.ready" <<'PY' &
import os, socket, sys, time
s = socket.socket(socket.AF_UNIX)
s.bind(sys.argv[1]); s.listen(1)
open(sys.argv[2], "w").close()
c, _ = s.accept()
time.sleep(60)
PY
pids+=($!)
for _ in $(seq 100); do [[ -e $tmp/listener.ready ]] && break; sleep 0.05; done
ask "start 1 $elf $tmp/params.bin 3 $tmp/board1.log" "ok 1"
for _ in $(seq 100); do grep -q 'waiting for the CAN link to open' "$tmp/board1.log" 2>/dev/null && break; sleep 0.1; done
if grep -q 'waiting for the CAN link to open' "$tmp/board1.log"; then ok "the board booted on the host: $(grep -o 'cycle counter self-check: [0-9]* cycles' "$tmp/board1.log")"
else bad "the board did not boot: $(cat "$tmp/board1.log")"; fi
ask "status 1" "ok 1"
ask "stop 1" "stopped 1"
ask "status 1" "error 1 the board's qemu-system-arm is not running"

# with-vcan gone without ending it: board-host ends within its 2 s poll.
kill "$parent"
for _ in $(seq 50); do kill -0 "$bhp" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$bhp" 2>/dev/null; then bad "board-host still runs 5 s after its parent died"
else ok "board-host ended after its parent died"; fi
pgrep -f "qemu-system-arm.*$tmp" >/dev/null && bad "a board's QEMU outlived board-host" || ok "no board QEMU left behind"
echo "$passes passed, $fails failed"
((fails == 0))
