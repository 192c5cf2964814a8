#!/usr/bin/env bash
# Installs the pinned candied package into the build tree (no lock file is
# committed; candied has no dependencies) and runs the cross-check.
#   run.sh VECTORS_EXE DBC WORKDIR
set -euo pipefail
vectors_exe=$1 dbc=$2 work=$3
here=$(cd "$(dirname "$0")" && pwd)
version=2.2.0
command -v node >/dev/null && command -v npm >/dev/null \
    || { echo "FAIL: node and npm are needed (./hil setup installs them)"; exit 1; }
mkdir -p "$work"
if [[ $(cat "$work/node_modules/candied/package.json" 2>/dev/null | grep -o '"version": *"[^"]*"' | grep -o '[0-9.]*') != "$version" ]]; then
    (cd "$work" && [[ -f package.json ]] || echo '{"name":"hilbench-dbc-crosscheck","private":true}' >package.json
     cd "$work" && npm install --no-audit --no-fund --no-package-lock --loglevel=error "candied@$version" >/dev/null) \
        || { echo "FAIL: npm install candied@$version failed"; exit 1; }
fi
"$vectors_exe" 300 20261214 >"$work/vectors.jsonl"
NODE_PATH=$work/node_modules node "$here/crosscheck.js" "$dbc" "$work/vectors.jsonl"
# protocol: fd: the two CAN FD containers against hilbench_fd.dbc.
# candied cannot represent CAN FD messages (exit 3, with the reason): then
# the containers are covered by the golden-byte tests (container_test.cpp)
# and python-can reading the FD log (acceptance.sh fd), and this says so.
"$vectors_exe" 300 20261215 fd >"$work/vectors_fd.jsonl"
rc=0
NODE_PATH=$work/node_modules node "$here/crosscheck.js" "$(dirname "$dbc")/hilbench_fd.dbc" "$work/vectors_fd.jsonl" || rc=$?
if [[ $rc == 3 ]]; then
    echo "NOTE: hilbench_fd.dbc (CAN FD containers) is not cross-checked here: candied@$version does not support CAN FD messages (can_protocol_fd_dbc_canmatrix_crosscheck checks it with canmatrix)"
elif [[ $rc != 0 ]]; then
    exit "$rc"
fi
