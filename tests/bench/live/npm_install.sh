#!/usr/bin/env bash
# Installs the pinned Foxglove WebSocket client and its WebSocket transport
# into WORKDIR (no lock file is committed): @foxglove/ws-protocol, ws.
#   npm_install.sh WORKDIR
set -euo pipefail
work=$1
proto=0.8.0 ws=8.23.4
command -v node >/dev/null && command -v npm >/dev/null \
    || { echo "FAIL: node and npm are needed (./hil setup installs them)"; exit 1; }
mkdir -p "$work"
have() { grep -o '"version": *"[^"]*"' "$work/node_modules/$1/package.json" 2>/dev/null | grep -o '[0-9.]*'; }
if [[ $(have @foxglove/ws-protocol) != "$proto" || $(have ws) != "$ws" ]]; then
    (cd "$work" && { [[ -f package.json ]] || echo '{"name":"hilbench-live-check","private":true}' >package.json; } \
        && flock "$work/.lock" npm install --no-audit --no-fund --no-package-lock --loglevel=error \
            "@foxglove/ws-protocol@$proto" "ws@$ws" >/dev/null) \
        || { echo "FAIL: npm install @foxglove/ws-protocol@$proto ws@$ws failed"; exit 1; }
fi
