#!/usr/bin/env bash
# The CAN FD containers against hilbench_fd.dbc as canmatrix reads it, then
# the same check on two planted DBC defects it must catch: a page-1 signal
# put in page 0's multiplexed group, and a slot signal one bit off.
#   run.sh VECTORS_EXE FD_DBC WORKDIR
set -euo pipefail
vectors_exe=$1 dbc=$2 work=$3
here=$(cd "$(dirname "$0")" && pwd)
/usr/bin/python3 -c 'import canmatrix' 2>/dev/null \
    || { echo "FAIL: python3-canmatrix is needed (./hil setup installs it)"; exit 1; }
mkdir -p "$work"
"$vectors_exe" 200 20261216 fd >"$work/vectors_fd.jsonl"
/usr/bin/python3 "$here/crosscheck_fd.py" "$dbc" "$work/vectors_fd.jsonl" 2>"$work/stderr.txt" \
    || { cat "$work/stderr.txt"; exit 1; }
plant() {  # name, sed expression
    sed "$2" "$dbc" >"$work/planted_$1.dbc"
    cmp -s "$dbc" "$work/planted_$1.dbc" && { echo "FAIL: planting $1 changed nothing"; exit 1; }
    if /usr/bin/python3 "$here/crosscheck_fd.py" "$work/planted_$1.dbc" "$work/vectors_fd.jsonl" >/dev/null 2>&1; then
        echo "FAIL: the cross-check passed a DBC with $1"; exit 1
    fi
    echo "planted $1: caught"
}
plant "a page-1 signal in page 0" 's/^\( SG_ FD_MC_Motor7\) m1 /\1 m0 /'
plant "a signal one bit off" 's/^\( SG_ FD_DOB_X m0 : \)208|/\1209|/'
