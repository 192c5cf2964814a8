#!/usr/bin/env bash
# summary.json's published schema: it is what the field tables generate, an
# independent validator (Debian's python3-jsonschema) accepts the summary of
# every shipped scenario and of an interrupted run, and it refuses summaries
# planted with what it must catch (a missing field, a wrong type, an unknown
# key, a non-finite number written as null).
#   schema_test.sh HILBENCH SCHEMA_FILE
set -uo pipefail
exe=$1 shipped=$2
py=/usr/bin/python3
[[ -x $py ]] || py=python3
root=$(cd "$(dirname "$(readlink -f "$0")")/../.." && pwd)
work=$(mktemp -d /tmp/hil-schema.XXXXXX)
trap 'rm -rf "$work"' EXIT
fails=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fails=$((fails + 1)); }

if "$exe" schema summary >"$work/generated.json" && cmp -s "$work/generated.json" "$shipped"; then
    ok "the shipped schema is what 'hilbench schema summary' generates"
else
    bad "$shipped differs from 'hilbench schema summary' (regenerate it with: hilbench schema summary > $shipped)"
    diff "$shipped" "$work/generated.json" | head -n 20
fi

n=0
while IFS= read -r -d '' sc; do
    grep -q '^sweep:' "$sc" && continue
    n=$((n + 1))
    # A statistical scenario's summary has its shape after a few runs
    # (bench_statistical_virtual flies them in full).
    few=(); grep -q '^statistics:' "$sc" && few=(--fixed-runs 5)
    # Without signals.mcap: its summary block comes from the interrupted
    # run below, which keeps one and serves --live.
    "$exe" run "$sc" --iface virtual --mode lockstep --out "$work/runs/$n" --quiet --no-plots --log-format csv "${few[@]}" \
        >/dev/null 2>&1
done < <(find "$root/scenarios" -name '*.yaml' ! -path '*/bad/*' -print0 | sort -z)
# An interrupted run's summary (verdict incomplete) follows the schema too.
"$exe" run "$root/scenarios/paper/table1_proposed.yaml" --iface virtual --out "$work/runs/interrupted" --quiet --no-plots \
    --live 127.0.0.1:0 --pace 5 >/dev/null 2>&1 &
pid=$!
for _ in $(seq 200); do [[ -s $work/runs/interrupted/summary.json ]] && break; sleep 0.01; done
kill -INT "$pid" 2>/dev/null
wait "$pid"

"$py" - "$shipped" "$work/runs" "$n" <<'PY'
import copy, glob, json, math, sys
import jsonschema
schema = json.load(open(sys.argv[1]))
jsonschema.Draft202012Validator.check_schema(schema)
v = jsonschema.Draft202012Validator(schema)
paths = sorted(glob.glob(sys.argv[2] + "/*/summary.json"))
want = int(sys.argv[3]) + 1
fails = 0
def say(ok, what):
    global fails
    print(("ok   " if ok else "FAIL ") + what)
    fails += 0 if ok else 1
say(len(paths) == want, f"{len(paths)} summaries written for {want} runs")
bad = []
for p in paths:
    errs = list(v.iter_errors(json.load(open(p))))
    if errs:
        bad.append(p)
        print(f"     {p}: {errs[0].json_path}: {errs[0].message}")
say(not bad, f"every summary validates ({len(paths) - len(bad)} of {len(paths)})")
tele = json.load(open(sys.argv[2] + "/interrupted/summary.json")).get("telemetry", {})
say(tele.get("mcap_messages", 0) > 0 and "live" in tele,
    "the interrupted run's summary has its telemetry block, signals.mcap's and the live server's, and it validates")
verdicts = {json.load(open(p))["verdict"] for p in paths}
say({"pass", "fail", "undecided", "incomplete"} <= verdicts, f"the summaries cover every verdict ({sorted(verdicts)})")

base = json.load(open(paths[0]))
def planted(what, change):
    d = copy.deepcopy(base)
    change(d)
    say(not v.is_valid(d), f"refuses a summary with {what}")
planted("no metrics.cycles", lambda d: d["metrics"].pop("cycles"))
planted("verdict a number", lambda d: d.__setitem__("verdict", 1))
planted("an unknown key", lambda d: d.__setitem__("verdit", "pass"))
planted("an unknown metric", lambda d: d["metrics"].__setitem__("mse", 1.0))
planted("a NaN written as null", lambda d: d["metrics"]["mse_deg2"].__setitem__("roll", None))
planted("a negative frame count", lambda d: d["metrics"].__setitem__("frames_tx", -1))
planted("three motor ripples (no airframe has fewer than four rotors)",
        lambda d: d["metrics"].__setitem__("motor_ripple_rms_per_motor", [0.0] * 3))
planted("thirteen motor ripples (no airframe has more than twelve rotors)",
        lambda d: d["metrics"].__setitem__("motor_ripple_rms_per_motor", [0.0] * 13))
planted("a check without its value", lambda d: d["checks"][0].pop("value") if d["checks"] else d.pop("checks"))
sys.exit(1 if fails else 0)
PY
rc=$?
((rc == 0)) || fails=$((fails + 1))
if ((fails == 0)); then echo "summary schema: every check holds"; else echo "summary schema: $fails check(s) failed"; fi
((fails == 0))
