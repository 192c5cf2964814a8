#!/usr/bin/env bash
# The README's example verdict table is a real run's: each block that follows
# a line `<!-- verdict-table: SCENARIO -->` must be what `hilbench run SCENARIO`
# prints now, up to its verdict line. The figures that measure the machine
# (latency, wall time, real-time factor) and the interface's name are
# compared by shape only: pure lockstep makes every other figure depend on
# the inputs alone, so the run is made in process and stands for ./hil demo's
# run over vcan0.
#   readme_test.sh HILBENCH README [--update]   --update rewrites the blocks from the runs
set -uo pipefail
exe=$1 readme=$2 update=${3:-}
py=/usr/bin/python3
[[ -x $py ]] || py=python3
root=$(cd "$(dirname "$(readlink -f "$0")")/../.." && pwd)
work=$(mktemp -d /tmp/hil-readme.XXXXXX)
trap 'rm -rf "$work"' EXIT
n=0
while IFS= read -r sc; do
    n=$((n + 1))
    "$exe" run "$root/$sc" --iface virtual --out "$work/run$n" --no-plots 2>/dev/null \
        | sed -n '/^scenario /,/^  verdict: /p' >"$work/got$n.txt"
    printf '%s\n' "$sc" >"$work/sc$n.txt"
done < <(sed -n 's/^<!-- verdict-table: \(.*\) -->$/\1/p' "$readme")
"$py" - "$readme" "$work" "$n" "$update" <<'PY'
import re, sys
readme, work, n, update = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
text = open(readme).read()
blocks = list(re.finditer(r"<!-- verdict-table: (.*) -->\n```\n(.*?)```\n", text, re.S))
if len(blocks) != n or n == 0:
    print(f"FAIL {readme}: {len(blocks)} verdict-table blocks for {n} markers (each marker is followed by a ``` block)")
    sys.exit(1)
# Machine-measured figures and the interface, by shape.
def shape(s):
    s = re.sub(r"^(scenario \S+ \(\S+), [^)]+\)", r"\1, IFACE)", s, flags=re.M)
    s = re.sub(r"latency p50/p99/max [0-9]+/[0-9]+/[0-9]+ us", "latency p50/p99/max L/L/L us", s)
    s = re.sub(r"simulated in [0-9.]+ s \([0-9.]+x\)", "simulated in W s (Rx)", s)
    return s
fails = 0
out = text
for i, m in enumerate(blocks, 1):
    got = open(f"{work}/got{i}.txt").read()
    sc = open(f"{work}/sc{i}.txt").read().strip()
    if not got.strip():
        print(f"FAIL {sc}: the run printed no verdict table"); fails += 1; continue
    if update == "--update":
        out = out.replace(m.group(0), m.group(0).replace(m.group(2), got), 1)
        print(f"updated {sc}")
        continue
    if shape(m.group(2)) == shape(got):
        print(f"ok   README's verdict table of {sc} is what the run prints")
    else:
        fails += 1
        print(f"FAIL README's verdict table of {sc} differs from the run's (regenerate: readme_test.sh HILBENCH README --update):")
        import difflib
        for line in difflib.unified_diff(shape(m.group(2)).splitlines(), shape(got).splitlines(), "README", "run", lineterm="", n=0):
            print("     " + line)
if update == "--update":
    open(readme, "w").write(out)
sys.exit(1 if fails else 0)
PY
