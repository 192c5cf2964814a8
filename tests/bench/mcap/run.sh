#!/usr/bin/env bash
# Installs the pinned @mcap/core into WORKDIR (no lock file is committed;
# its dependencies are @foxglove/crc, heap-js and tslib) and runs the
# checker on the run folders given.
#   run.sh WORKDIR full|partial RUN_DIR...
set -euo pipefail
work=$1
shift
here=$(cd "$(dirname "$0")" && pwd)
version=2.2.2
command -v node >/dev/null && command -v npm >/dev/null \
    || { echo "FAIL: node and npm are needed (./hil setup installs them)"; exit 1; }
mkdir -p "$work"
if [[ $(grep -o '"version": *"[^"]*"' "$work/node_modules/@mcap/core/package.json" 2>/dev/null | grep -o '[0-9.]*') != "$version" ]]; then
    (cd "$work" && { [[ -f package.json ]] || echo '{"name":"hilbench-mcap-check","private":true}' >package.json; } \
        && flock "$work/.lock" npm install --no-audit --no-fund --no-package-lock --loglevel=error "@mcap/core@$version" >/dev/null) \
        || { echo "FAIL: npm install @mcap/core@$version failed"; exit 1; }
fi
NODE_PATH=$work/node_modules exec node "$here/check_mcap.js" "$@"
