#!/usr/bin/env bash
# The signals.mcap checker (check_mcap.js) must catch what it exists for:
# one run in process, checked clean, then each planted defect on a copy of
# its folder must fail the check.
#   plant_test.sh HILBENCH SCENARIO WORKDIR
set -uo pipefail
exe=$1 sc=$2 work=$3
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work/run" "$work/planted"
mkdir -p "$work"
"$exe" run "$sc" --iface virtual --out "$work/run" --quiet --no-plots >"$work/run.txt" 2>&1 || true
fails=0
check() { bash "$here/run.sh" "${MCAP_NPM_DIR:-$work/npm_mcap}" "$@" >"$work/check.txt" 2>&1; }
if check full "$work/run"; then echo "ok   the clean run passes: $(cat "$work/check.txt")"
else echo "FAIL the clean run fails the check:"; cat "$work/check.txt"; exit 1; fi
plant() {  # name, mode, command run in the planted copy
    rm -rf "$work/planted"
    cp -r "$work/run" "$work/planted"
    (cd "$work/planted" && eval "$3")
    if check "$2" "$work/planted"; then echo "FAIL planted $1: the check passed"; fails=1
    else echo "ok   planted $1: caught ($(grep -v '^mcap ' "$work/check.txt" | head -1 | cut -c1-140))"; fi
}
size=$(stat -c %s "$work/run/signals.mcap")
# A byte in the middle of the file is inside a chunk's records.
plant "a flipped byte inside a chunk" full \
    "printf '\\xff' | dd of=signals.mcap bs=1 seek=$((size / 2)) conv=notrunc status=none"
plant "a signals.csv value changed" full "sed -i '100s/^\\([^,]*\\),[^,]*,/\\1,12.5,/' signals.csv"
plant "a bus.log line missing" full "sed -i '50d' bus.log"
plant "a file cut short (no footer) read as complete" full "truncate -s $((size * 2 / 3)) signals.mcap"
plant "a verdict that summary.json does not give" full "sed -i 's/\"verdict\": \"pass\"/\"verdict\": \"fail\"/' summary.json"
# The channels signals.csv does not hold, against summary.json.
plant "a deadline miss that /timing does not flag" full \
    "python3 -c 'import json; s = json.load(open(\"summary.json\")); s[\"metrics\"][\"deadline_misses\"] += 1; json.dump(s, open(\"summary.json\", \"w\"))'"
plant "a final check value that /checks does not end with" full \
    "python3 -c 'import json; s = json.load(open(\"summary.json\")); s[\"checks\"][0][\"value\"] += 0.01; json.dump(s, open(\"summary.json\", \"w\"))'"
plant "a complete file passed off as a killed run's" partial ":"
exit $fails
