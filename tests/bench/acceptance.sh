#!/usr/bin/env bash
# Scenario acceptance tests, run by ctest.
#   acceptance.sh scenarios HILBENCH IFACE SCENARIO...  each run's exit code matches its 'expect:'
#   acceptance.sh bad HILBENCH SCENARIO...             each bad file: exit 2, file:line:column, nothing written
#   acceptance.sh rerun HILBENCH IFACE SCENARIO        two lockstep runs: identical signals.csv and bus.log payloads
#   acceptance.sh killed HILBENCH NODE IFACE SCENARIO GAINS  the controller SIGKILLed mid-run: detected, exit 1, outputs kept
#   acceptance.sh signal HILBENCH IFACE SIGNAL SCENARIO  the bench gets SIGINT/SIGTERM mid-run: exit 1, incomplete, nothing lost
#   acceptance.sh fd HILBENCH IFACE FD_SCENARIO RT_FD_SCENARIO CLASSIC_SCENARIO  CAN FD containers in lockstep and realtime: 2 FD frames a period, python-can reads them, bus load < 70 %; the classic counterpart's bus-load check fails
#   acceptance.sh dronecan HILBENCH IFACE LOCKSTEP_SC REALTIME_SC TIMEOUT_SC BENCH_SC  the bench as a DroneCAN vehicle:
#                                                        lockstep and realtime pass, python-can reads the transfers and
#                                                        their bus load agrees; the command timeout spins the rotors
#                                                        down; the attitude MSE compares with BENCH_SC's (bench protocol)
#   acceptance.sh bench-killed HILBENCH IFACE SCENARIO   the bench SIGKILLed mid-run: outputs intact to the last period, incomplete
#   acceptance.sh sweep HILBENCH IFACES WORKERS RUNS SWEEP  a sweep: exit 0, RUNS rows, every run's summary agrees with the CSV
#   acceptance.sh sweep-bad HILBENCH SWEEP               a bad sweep file: exit 2 with file:line:column, nothing run
#   acceptance.sh sweep-pool HILBENCH SWEEP              pooled workers and a process per run: the same runs, byte for byte
#   acceptance.sh sweep-crash HILBENCH SWEEP             a pooled worker dies holding run 2: that run exit 3, the rest run
#   acceptance.sh sweep-signal HILBENCH SWEEP            SIGTERM to a sweep of long runs: exit 1, incomplete, runs in flight
#                                                        marked incomplete, nothing started after, no worker left
#   acceptance.sh netem HILBENCH IFACE DELAY SCENARIO    a realtime scenario under `tc ... netem delay DELAY` on IFACE
#   acceptance.sh node-stop HILBENCH NODE IFACE SCENARIO GAINS     the node SIGSTOPped for 0.5 s mid-run, then SIGCONT
#   acceptance.sh node-restart HILBENCH NODE IFACE SCENARIO GAINS  the node SIGKILLed mid-run and started again
#   acceptance.sh iface-down HILBENCH IFACE SCENARIO     the interface taken down mid-run: exit 3, cause named, outputs kept
#   acceptance.sh unprivileged HILBENCH IFACE SCENARIO   a run as user nobody with every capability dropped: passes
#   acceptance.sh perf HILBENCH IFACE                    a short hilbench perf: every section measured, perf.md written
#   acceptance.sh inputs HILBENCH SCENARIO               inputs nobody shipped: each refused with exit 2 (3 for a missing
#                                                        interface), a clear message, nothing written, no hang
#   acceptance.sh realtime HILBENCH IFACE SCENARIO       a realtime run: the counts it reports are consistent (mechanism)
#   acceptance.sh realtime-stop HILBENCH NODE IFACE SCENARIO GAINS  the node SIGSTOPped 0.5 s in real time: counted as missing answers
#   acceptance.sh calibrate HILBENCH RELAY_SCENARIO VEHICLE  a small calibration: a vehicle that loads, with its
#                                                        residuals; bad inputs exit 2 before any run
#   acceptance.sh order HILBENCH BETTER WORSE           two scenarios in process: BETTER's attitude MSE below WORSE's
#                                                        (the paper's Table 1 ordering)
#   acceptance.sh inproc-paths HILBENCH SCENARIO         in process, inline and node-thread paths: identical outputs
#   acceptance.sh firmware HILBENCH SCENARIO             the firmware on the emulated board (SLCAN): passes, twice
#                                                        identically, and within FW_MAX_DIFF_DEG of the double-precision
#                                                        node in process; compute time reported as emulated
#   acceptance.sh adapters HILBENCH LOCKSTEP_SC REALTIME_SC A B   the bench on CAN adapter A, the node on B (emulated
#                                                        SJA1000s on one bus): a lockstep and a realtime run (mechanism
#                                                        checks) pass; driver, bus state, error counters reported
# Every run also checks that nothing was lost: bus.log holds exactly
# frames_tx + frames_rx lines, and summary.json's verdict matches the exit code.
set -u
cmd=$1
shift
# Scratch. In with-vcan's VM, /tmp is the host's, over 9p without a page
# cache: a 7 s run's two logs, written there with write(2), cost the VM 1-2 s
# of CPU (in process 1.8-2.5 s against 0.65 s on a tmpfs, docs/ci.md), so
# there the guest's own tmpfs holds it. ACCEPT_TMPDIR overrides:
# bench_sigkill_bench_vcan keeps /tmp, for the write(2) fallback on 9p.
scratch=${ACCEPT_TMPDIR:-/tmp}
[[ -z ${ACCEPT_TMPDIR:-} && ${HILBENCH_VCAN_PATH:-} == vm && -d /dev/shm && -w /dev/shm ]] && scratch=/dev/shm
work=$(mktemp -d "$scratch/hil-accept.XXXXXX")
trap 'rm -rf "$work"' EXIT
passes=0
fails=0
ok() { echo "ok   $*"; passes=$((passes + 1)); }
bad() { echo "FAIL $*"; fails=$((fails + 1)); }
py=/usr/bin/python3
# json FILE FILTER: one value of a JSON file (jq; strings printed raw). jq
# starts in a fraction of a second inside the emulated VM, where a Python
# start costs 1.5-3 s and most tests read several values (docs/ci.md).
json() { jq -r "$2" "$1"; }
# pyjson FILE EXPR: a Python expression over the file's data d, for what jq
# would make unreadable (formatting).
pyjson() { "$py" -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

# Lines "ok WHAT" and "bad WHAT" from a checker (one Python run that
# prints a verdict a line) into ok and bad; other lines are shown. Sets
# verdicts to their number, so that a checker that died early is caught.
take_verdicts() {
    verdicts=0
    local line
    while IFS= read -r line; do
        case $line in
            ok\ *) ok "${line#ok }"; verdicts=$((verdicts + 1)) ;;
            bad\ *) bad "${line#bad }"; verdicts=$((verdicts + 1)) ;;
            *) echo "$line" ;;
        esac
    done
}

proof() {  # test-name iface: record that this ran on a kernel CAN interface
    if [[ -n ${HILBENCH_VCAN_PROOF:-} && $(cat "/sys/class/net/$2/type" 2>/dev/null) == 280 ]]; then
        echo "$1 iface=$2 arphrd=280 path=${HILBENCH_VCAN_PATH:-unknown}" >>"$HILBENCH_VCAN_PROOF"
    fi
}

long_copy() {  # scenario out.yaml: the scenario made an hour long (paths made absolute), so
    # that an action taken a few hundred periods in lands while it runs,
    # however fast the machine
    local dir
    dir=$(cd "$(dirname "$1")" && pwd)
    sed "s/^duration_s: .*/duration_s: 3600/; s#\.\./\.\./#$dir/../../#g" "$1" >"$2"
}

wait_rows() {  # dir n: until dir/signals.csv has more than n lines (at most 60 s)
    local dir=$1 want=$2 n
    for _ in $(seq 600); do
        n=$( { wc -l <"$dir/signals.csv"; } 2>/dev/null || echo 0)
        ((n > want)) && return 0
        sleep 0.1
    done
    return 1
}

# signals.mcap read back by @mcap/core (tests/bench/mcap/): HILBENCH_MCAP_CHECK
# is its run.sh and work folder, set by CMake for the in-process tests.
# MODE full|partial, then run folders.
mcap_check() {
    local mode=$1 out
    shift
    [[ -n ${HILBENCH_MCAP_CHECK:-} ]] || return 0
    if [[ ${run_args:-} == *"--log-format csv"* ]]; then
        echo "note: the runs keep no signals.mcap here (ACCEPT_RUN_ARGS=$run_args); the native stage reads every one back"
        return 0
    fi
    if out=$(bash $HILBENCH_MCAP_CHECK "$mode" "$@" 2>&1); then
        while read -r line; do ok "$line"; done <<<"$out"
    else
        bad "signals.mcap as @mcap/core reads it:"; sed 's/^/     /' <<<"$out"
    fi
}
nothing_lost() {  # out_dir name
    # bus.log holds every frame sent and received, and the error frames the
    # interface reported (a real or emulated adapter under load: RX
    # overruns).
    local out=$1 name=$2 lines tx rx err
    lines=$(wc -l <"$out/bus.log")
    tx=$(json "$out/summary.json" ".metrics.frames_tx")
    rx=$(json "$out/summary.json" ".metrics.frames_rx")
    err=$(json "$out/summary.json" ".metrics.error_frames")
    if [[ $lines == $((tx + rx + err)) ]]; then ok "$name: bus.log has all $lines frames (tx $tx + rx $rx + error frames $err)"
    else bad "$name: bus.log has $lines lines, summary says tx $tx + rx $rx + error frames $err"; fi
}

case $cmd in
scenarios)
    exe=$1 iface=$2
    shift 2
    run_args=${ACCEPT_RUN_ARGS:-}
    # In the emulated VM (TCG, no FPU of its own) gnuplot takes 4-6 s a run,
    # 0.3 s natively. The PNGs are drawn from signals.csv alone, whatever the
    # interface, and bench_scenarios_virtual checks them for every scenario,
    # these included; so runs over CAN in the VM skip them.
    if [[ ${HILBENCH_VCAN_PATH:-} == vm && $iface != virtual ]]; then
        run_args+=" --no-plots"
        echo "note: over $iface in the emulated VM the runs skip their plots (bench_scenarios_virtual checks every scenario's)"
    elif [[ $run_args == *--no-plots* ]]; then
        echo "note: the runs skip their plots (ACCEPT_RUN_ARGS=$run_args)"
    fi
    dirs=()
    for sc in "$@"; do
        name=$(basename "$sc" .yaml)
        expect=$(sed -n 's/^expect: *\([a-z]*\).*/\1/p' "$sc")
        expect=${expect:-pass}
        want=0; [[ $expect == fail ]] && want=1
        out=$work/$name
        "$exe" run "$sc" --iface "$iface" --out "$out" --quiet $run_args >"$work/$name.txt" 2>&1
        rc=$?
        verdict=$(json "$out/summary.json" ".verdict" 2>/dev/null)
        if [[ $rc == "$want" && $verdict == "$expect" ]]; then
            ok "$name on $iface: exit $rc, verdict $verdict as expected ($(grep -o 'MSE roll/pitch/attitude: [^;]*' "$work/$name.txt"))"
        else
            bad "$name on $iface: exit $rc verdict '$verdict', expected $expect"; sed 's/^/     /' "$work/$name.txt"
        fi
        nothing_lost "$out" "$name"
        # One motor and one rotor column per rotor of the airframe, and the
        # motor frames it needs on the wire (CTRL_MOTORS_C, 0x115, past six).
        rotors=$(json "$out/summary.json" ".airframe.rotors" 2>/dev/null)
        if [[ -f $out/signals.csv ]]; then
            cols=$(head -1 "$out/signals.csv" | tr ',' '\n' | grep -c '^motor[0-9]*_esc$')
            rcols=$(head -1 "$out/signals.csv" | tr ',' '\n' | grep -c '^rotor[0-9]*_radps$')
            [[ $cols == "$rotors" && $rcols == "$rotors" ]] \
                || bad "$name: signals.csv has $cols motor and $rcols rotor columns, the airframe $rotors rotors"
            # The bench protocol's motor frames (DroneCAN's RawCommand carries
            # every ESC's command in one transfer instead).
            if grep -q '^protocol: *dronecan' "$sc"; then :
            elif grep -q '^protocol: *fd' "$sc" && [[ $rotors -gt 6 && -f $out/bus.log ]]; then
                # CTRL_MOTORS_C in page 1 of the 0x117 container: its byte 42
                # (hex digits 85-86 of the data after "##" and the flags digit) is 1.
                pages=$(awk '$3 ~ /^117##/ { d = substr($3, 7); if (substr(d, 85, 2) == "01") n++ } END { print n + 0 }' "$out/bus.log")
                [[ $pages -gt 0 ]] && ok "$name: $rotors rotors over CAN FD: $pages answers in page 1 of 0x117" \
                    || bad "$name: $rotors rotors over CAN FD but no page-1 container (0x117, byte 42 = 1) in bus.log"
            elif [[ $rotors -gt 6 && -f $out/bus.log ]] && ! grep -q ' 115#' "$out/bus.log"; then
                bad "$name: $rotors rotors but no CTRL_MOTORS_C (0x115) in bus.log"
            elif [[ $rotors -gt 6 && -f $out/bus.log ]]; then
                ok "$name: $rotors rotors: CTRL_MOTORS_C on the wire $(grep -c ' 115#' "$out/bus.log") times"
            fi
        fi
        if [[ $run_args != *--no-plots* && -x /usr/bin/gnuplot ]]; then
            note=$(json "$out/summary.json" '.plots_note // ""' 2>/dev/null)
            missing=""
            for png in roll pitch yaw_rate rates motors disturbance; do [[ -s $out/plots/$png.png ]] || missing+=" $png"; done
            scn=$(json "$out/summary.json" ".scenario" 2>/dev/null)
            if [[ -z $note && -z $missing ]] && grep -qF "set title 'roll: $scn - " "$out/plots/plots.gp"; then :
            else bad "$name: plots: note '$note', missing:${missing:- none}"; fi
        fi
        if grep -q '^control: *relay_autotune' "$sc"; then
            model=$(pyjson "$out/autotune.json" "'Kp %.4f d %.4f s -> Kc %.3f tauI %.4f s tauD %.5f s' % (d['model']['Kp'], d['model']['delay_s'], d['gains_eq23']['Kc'], d['gains_eq23']['tauI_s'], d['gains_eq23']['tauD_s'])" 2>/dev/null)
            [[ -n $model ]] && ok "$name: autotune.json: $model" || bad "$name: no identified model in autotune.json"
        fi
        [[ $iface != virtual ]] && proof "BenchScenario.$name" "$iface"
        dirs+=("$out")
    done
    mcap_check full "${dirs[@]}"
    ;;
bad)
    exe=$1
    shift
    for sc in "$@"; do
        name=$(basename "$sc" .yaml)
        out=$work/$name
        msg=$("$exe" run "$sc" --iface virtual --out "$out" --quiet 2>&1)
        rc=$?
        if [[ $rc == 2 && $msg =~ \.yaml(:[0-9]+:[0-9]+)?:\ key\ \' && ! -e $out/summary.json ]]; then
            ok "$name: exit 2: $(grep -o 'bad scenario: .*' <<<"$msg" | head -c 160)"
        else
            bad "$name: exit $rc (want 2, a file:line:column message and no outputs): $msg"
        fi
    done
    ;;
rerun)
    exe=$1 iface=$2 sc=$3
    # No plots: this test compares the run's own outputs (gnuplot's PNGs are
    # checked by the scenario suites, and cost 4-6 s a run in the VM).
    for i in 1 2; do "$exe" run "$sc" --iface "$iface" --out "$work/run$i" --quiet --no-plots >/dev/null 2>&1 || true; done
    diff <(cut -d' ' -f2- "$work/run1/bus.log") <(cut -d' ' -f2- "$work/run2/bus.log") | head -n 6
    if cmp -s "$work/run1/signals.csv" "$work/run2/signals.csv"; then ok "signals.csv byte-identical on rerun ($(wc -l <"$work/run1/signals.csv") lines)"
    else bad "signals.csv differs between reruns"; fi
    if cmp -s <(cut -d' ' -f2- "$work/run1/bus.log") <(cut -d' ' -f2- "$work/run2/bus.log"); then
        ok "bus.log payloads identical on rerun ($(wc -l <"$work/run1/bus.log") frames)"
    else bad "bus.log payloads differ between reruns"; fi
    [[ $iface != virtual ]] && proof BenchRerun.identical "$iface"
    ;;
killed)
    exe=$1 node=$2 iface=$3 sc=$4 gains=$5
    "$node" --iface "$iface" --gains "$gains" >"$work/node.txt" 2>&1 &
    node_pid=$!
    # Kill the node once the run is under way (200 periods in), not on a
    # fixed timer: start-up time differs between machines and the VM.
    ( wait_rows "$work/k" 200; kill -KILL "$node_pid" ) &
    long_copy "$sc" "$work/long.yaml"
    "$exe" run "$work/long.yaml" --iface "$iface" --controller external --out "$work/k" --quiet --no-plots >"$work/k.txt" 2>&1
    rc=$?
    wait
    cause=$(json "$work/k/summary.json" ".cause" 2>/dev/null)
    rows=$(($(wc -l <"$work/k/signals.csv") - 1))
    if [[ $rc == 1 && $cause == *"controller silent"* && $rows -gt 0 ]]; then
        ok "controller SIGKILLed: exit 1, '$cause', $rows rows of signals kept"
    else
        bad "controller SIGKILLed: exit $rc, cause '$cause', $rows rows"; cat "$work/k.txt"
    fi
    nothing_lost "$work/k" killed
    proof BenchControllerKilled.detected "$iface"
    ;;
signal)
    exe=$1 iface=$2 sig=$3 sc=$4
    out=$work/sig
    # In process the 30 s run takes about 0.1 s: an hour-long copy.
    long_copy "$sc" "$work/long.yaml"
    "$exe" run "$work/long.yaml" --iface "$iface" --out "$out" --quiet --no-plots >"$work/sig.txt" 2>&1 &
    pid=$!
    wait_rows "$out" 100
    kill "-$sig" "$pid"
    wait "$pid"
    rc=$?
    verdict=$(json "$out/summary.json" ".verdict" 2>/dev/null)
    cause=$(json "$out/summary.json" ".cause" 2>/dev/null)
    if [[ $rc == 1 && $verdict == incomplete && $cause == interrupted* ]]; then
        ok "SIG$sig: exit 1, verdict incomplete, '$cause'"
    else
        bad "SIG$sig: exit $rc, verdict '$verdict', cause '$cause'"; cat "$work/sig.txt"
    fi
    grep -q 'name="run completed"><failure message="incomplete: ' "$out/junit.xml" && ok "junit.xml marks the run incomplete" \
        || bad "junit.xml does not say incomplete"
    nothing_lost "$out" "SIG$sig"
    mcap_check full "$out"  # the footer written on the signal, the run marked incomplete
    [[ $iface != virtual ]] && proof "BenchSignal.$sig" "$iface"
    ;;
bench-killed)
    exe=$1 iface=$2 sc=$3
    out=$work/bk
    long_copy "$sc" "$work/long.yaml"
    "$exe" run "$work/long.yaml" --iface "$iface" --out "$out" --quiet --no-plots >"$work/bk.txt" 2>&1 &
    pid=$!
    wait_rows "$out" 300
    kill -KILL "$pid"
    wait "$pid" 2>/dev/null
    verdict=$(json "$out/summary.json" ".verdict" 2>/dev/null)
    [[ $verdict == incomplete ]] && ok "bench SIGKILLed: summary.json reads incomplete" \
        || bad "bench SIGKILLed: summary.json verdict '$verdict'"
    # The node the bench spawned must not outlive it: an orphan would keep
    # answering on the bus and corrupt the next run there.
    if [[ $iface != virtual ]]; then
        gone=0
        for _ in $(seq 50); do
            pgrep -f "hilbench_controller_node --iface $iface " >/dev/null || { gone=1; break; }
            sleep 0.1
        done
        if ((gone)); then ok "bench SIGKILLed: its controller node exited too (PR_SET_PDEATHSIG)"
        else bad "bench SIGKILLed: its controller node is still running"; pkill -KILL -f "hilbench_controller_node --iface $iface "; fi
    fi
    # Every line of both files is whole: the CSV rows have the header's
    # field count, and python-can parses every bus.log line.
    if "$py" - "$out" <<'PY'
import sys, csv, can
out = sys.argv[1]
rows = list(csv.reader(open(out + "/signals.csv")))
assert len(rows) > 300, len(rows)
bad = [i for i, r in enumerate(rows) if len(r) != len(rows[0])]
assert not bad, f"rows with the wrong field count: {bad[:5]}"
n = sum(1 for _ in can.CanutilsLogReader(out + "/bus.log"))
lines = sum(1 for _ in open(out + "/bus.log"))
assert n == lines, (n, lines)
# Lockstep: at least the sensor set of every logged period is in bus.log.
assert n >= 4 * (len(rows) - 1), (n, len(rows))
print(f"{len(rows) - 1} whole rows, {n} whole frames")
PY
    then ok "bench SIGKILLed: signals.csv and bus.log whole up to the last flushed period"
    else bad "bench SIGKILLed: outputs damaged"; fi
    mcap_check partial "$out"  # no footer: recovered up to the last complete chunk
    [[ $iface != virtual ]] && proof BenchKilled.intact "$iface"
    ;;
sweep)
    exe=$1 ifaces=$2 workers=$3 runs=$4 sw=$5
    out=$work/sweep
    "$exe" sweep "$sw" --iface "$ifaces" --workers "$workers" --out "$out" --quiet >"$work/sweep.txt" 2>&1
    rc=$?
    cat "$work/sweep.txt"
    [[ $rc == 0 ]] && ok "sweep exit 0" || bad "sweep exit $rc"
    if "$py" - "$out" "$runs" "$workers" "$ifaces" <<'PY'
import sys, csv, json, os
out, runs, workers, ifaces = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
rows = list(csv.DictReader(open(out + "/sweep.csv")))
assert len(rows) == runs, f"{len(rows)} rows, want {runs}"
s = json.load(open(out + "/sweep_summary.json"))
assert s["runs"] == runs and s["passed"] + s["failed"] == runs, s
assert s["engine"] == "local" and s["missing_runs"] == [], s
assert abs(s["pass_rate"] - s["passed"] / runs) < 1e-12
worst = max(rows, key=lambda r: float(r["mse_attitude_deg2"]))
assert int(worst["run"]) == s["worst"]["run"], (worst["run"], s["worst"])
# Every run has its result; the runs' folders hold every failing run and,
# of the passing ones, only some of the ten worst (each chunk keeps its
# worst, the aggregate the campaign's ten worst of those): the worst at
# least. Each kept run has its own summary and logs.
for r in rows:
    d = json.load(open(f"{out}/results/{int(r['run']):04d}.json"))
    assert d["verdict"] == r["verdict"] and d["iface"] == r["iface"], (r["run"], d["verdict"], r["verdict"])
    assert abs(d["metrics"]["mse_attitude_deg2"] - float(r["mse_attitude_deg2"])) < 1e-6 * (1 + abs(d["metrics"]["mse_attitude_deg2"]))
kept = sorted(int(n) for n in os.listdir(out + "/runs"))
passing = sorted((r for r in rows if r["verdict"] == "pass"), key=lambda r: (-float(r["mse_attitude_deg2"]), int(r["run"])))
failing = {int(r["run"]) for r in rows if r["verdict"] != "pass"}
assert failing <= set(kept) <= failing | {int(r["run"]) for r in passing[:10]}, (kept, failing)
assert s["worst"]["run"] in kept, (s["worst"], kept)
for n in kept:
    d = json.load(open(f"{out}/runs/{n:04d}/summary.json"))
    r = rows[[int(x["run"]) for x in rows].index(n)]
    assert d["verdict"] == r["verdict"] and d["interface"] == r["iface"], (n, d["verdict"], r)
    assert abs(d["metrics"]["mse_deg2"]["attitude"] - float(r["mse_attitude_deg2"])) < 1e-6 * (1 + abs(d["metrics"]["mse_deg2"]["attitude"]))
    assert os.path.exists(f"{out}/runs/{n:04d}/signals.csv"), n
if ifaces != "virtual":
    used = {r["iface"] for r in rows}
    assert used == set(ifaces.split(",")[:workers]), f"interfaces used: {used}"
for name, per in s["per_parameter"].items():
    assert sum(p["runs"] for p in per) == runs, (name, per)
# The campaign's manifest: a plan.csv line per run; the log: a line per chunk.
plan = list(csv.DictReader(open(out + "/plan.csv")))
assert [int(p["run"]) for p in plan] == list(range(runs)), len(plan)
assert [p["seed"] for p in plan] == [r["seed"] for r in sorted(rows, key=lambda r: int(r["run"]))], "plan.csv seeds"
tasks = list(csv.DictReader(open(out + "/tasks.csv")))
assert sorted(int(t["chunk"]) for t in tasks) == list(range(s["chunks"])) and s["attempts"]["cut_short"] == [], tasks
print(f"{runs} rows agree with their results; {len(kept)} runs kept in full, worst run {s['worst']['run']}")
PY
    then ok "sweep.csv, sweep_summary.json and the runs agree"
    else bad "sweep outputs disagree"; fi
    if [[ $ifaces != virtual ]]; then for i in ${ifaces//,/ }; do proof "BenchSweep.$i" "$i"; done; fi
    ;;
sweep-pool)
    exe=$1 sw=$2
    # --keep-all: every run's logs, to compare.
    "$exe" sweep "$sw" --workers 2 --out "$work/pool" --quiet --keep-all >"$work/pool.txt" 2>&1
    rc1=$?
    "$exe" sweep "$sw" --workers 2 --out "$work/exec" --quiet --process-per-run --keep-all >"$work/exec.txt" 2>&1
    rc2=$?
    [[ $rc1 == 0 && $rc2 == 0 ]] && ok "both sweeps exit 0" || { bad "sweep exits $rc1 (pool) and $rc2 (process per run)"; cat "$work/pool.txt" "$work/exec.txt"; }
    if [[ $(json "$work/pool/sweep_summary.json" .workers_kind) == pool && \
          $(json "$work/exec/sweep_summary.json" .workers_kind) == "process per run" ]]; then
        ok "sweep_summary.json names the kind of workers"
    else bad "workers_kind: $(json "$work/pool/sweep_summary.json" .workers_kind) / $(json "$work/exec/sweep_summary.json" .workers_kind)"; fi
    # Every column but the wall time, and each run's logs: signals.csv byte
    # for byte, bus.log without its wall-clock timestamps.
    if "$py" - "$work/pool" "$work/exec" <<'PY'
import sys, csv
rows = [sorted(csv.DictReader(open(d + "/sweep.csv")), key=lambda r: int(r["run"])) for d in sys.argv[1:]]
assert len(rows[0]) == len(rows[1]) > 0, [len(r) for r in rows]
for a, b in zip(*rows):
    for k in a:
        assert k == "wall_s" or a[k] == b[k], (a["run"], k, a[k], b[k])
print(f"{len(rows[0])} rows agree")
PY
    then ok "sweep.csv: the same rows (wall time aside)"; else bad "sweep.csv differs between the two kinds of workers"; fi
    same=0 differ=0
    for d in "$work"/pool/runs/*/; do
        n=$(basename "$d")
        if cmp -s "$d/signals.csv" "$work/exec/runs/$n/signals.csv" &&
           cmp -s <(cut -d' ' -f2- "$d/bus.log") <(cut -d' ' -f2- "$work/exec/runs/$n/bus.log"); then
            same=$((same + 1))
        else differ=$((differ + 1)); echo "differs: run $n"; fi
    done
    [[ $same -gt 0 && $differ == 0 ]] && ok "each run's signals.csv and bus.log payloads identical ($same runs)" || bad "$differ of $((same + differ)) runs differ"
    ;;
sweep-crash)
    exe=$1 sw=$2
    # Chunks of 2: the pool's workers carry on from chunk to chunk.
    HILBENCH_TEST_SWEEP_WORKER_CRASH=/runs/0002/ "$exe" sweep "$sw" --workers 2 --chunk-size 2 --out "$work/crash" --quiet \
        >"$work/crash.txt" 2>&1
    rc=$?
    [[ $rc == 3 ]] && ok "sweep exit 3 (an infrastructure error)" || { bad "sweep exit $rc, want 3"; cat "$work/crash.txt"; }
    grep -q "ended without an answer" "$work/crash.txt" && ok "the sweep names the lost worker: $(grep -m1 'ended without' "$work/crash.txt")" \
        || bad "no message about the lost worker"
    if "$py" - "$work/crash" <<'PY'
import sys, csv, json
out = sys.argv[1]
rows = {int(r["run"]): r for r in csv.DictReader(open(out + "/sweep.csv"))}
s = json.load(open(out + "/sweep_summary.json"))
assert len(rows) == s["runs"], (len(rows), s["runs"])
assert rows[2]["exit_code"] == "3" and rows[2]["verdict"] == "incomplete", rows[2]
others = [r for i, r in rows.items() if i != 2]
assert all(r["exit_code"] == "0" and r["verdict"] == "pass" for r in others), [(r["run"], r["exit_code"]) for r in others]
assert s["infrastructure_errors"] == 1 and s["passed"] == s["runs"] - 1, s
print(f"run 2: exit 3, incomplete; the other {len(others)} passed")
PY
    then ok "the crashed run is an infrastructure error, every other run ran and passed"; else bad "crash outcome"; fi
    # A broken run (exit 3) is flown again by the next attempt at its chunk;
    # the finished ones are not.
    before=$(cd "$work/crash/results" && stat -c '%n %Y %i' 0*.json | grep -v '^0002' | sort)
    "$exe" sweep-run-chunk "$work/crash" --workers 2 >"$work/crash-resume.txt" 2>&1
    rc=$?
    "$exe" sweep-aggregate "$work/crash" >"$work/crash-agg.txt" 2>&1
    rc2=$?
    after=$(cd "$work/crash/results" && stat -c '%n %Y %i' 0*.json | grep -v '^0002' | sort)
    if [[ $rc == 0 && $rc2 == 0 && $before == "$after" && $(json "$work/crash/results/0002.json" .verdict) == pass &&
          $(json "$work/crash/sweep_summary.json" .passed) == $(json "$work/crash/sweep_summary.json" .runs) ]]; then
        ok "resumed: sweep-run-chunk flew run 2 again (now pass), the other results untouched; the aggregate passes"
    else bad "crash resume: exits $rc and $rc2"; cat "$work/crash-resume.txt" "$work/crash-agg.txt"; fi
    ;;
sweep-signal)
    exe=$1 sw=$2
    out=$work/sig
    "$exe" sweep "$sw" --workers 2 --out "$out" --quiet >"$work/sig.txt" 2>&1 &
    pid=$!
    # Both workers hold a run (its console.txt opens when it starts).
    for _ in $(seq 600); do
        [[ $(ls "$out"/runs/*/console.txt 2>/dev/null | wc -l) -ge 2 ]] && break
        sleep 0.1
    done
    kill -TERM "$pid"
    wait "$pid"
    rc=$?
    cat "$work/sig.txt"
    [[ $rc == 1 ]] && ok "interrupted sweep exit 1" || bad "interrupted sweep exit $rc, want 1"
    # The report of a stopped sweep plots what there is, without gnuplot's
    # warnings about empty data or ranges on the user's terminal.
    if grep -Eq '^Warning:|\.gp" line [0-9]+' "$work/sig.txt"; then bad "gnuplot warned while the report was written"
    else ok "the stopped sweep's report was written without gnuplot warnings"; fi
    # The runs in flight end incomplete, with their folders but without a
    # result; none started after the signal; every finished run has one.
    if "$py" - "$out" <<'PY'
import sys, csv, json, glob, os
out = sys.argv[1]
s = json.load(open(out + "/sweep_summary.json"))
assert s["verdict"] == "incomplete" and s["cause"] == "interrupted", s
rows = list(csv.DictReader(open(out + "/sweep.csv")))
assert len(rows) + s["not_run"] == s["runs"] and s["not_run"] >= 1, (len(rows), s)
assert sorted(s["missing_runs"]) == sorted(set(range(s["runs"])) - {int(r["run"]) for r in rows}), s["missing_runs"]
started = {int(os.path.basename(os.path.dirname(p))) for p in glob.glob(out + "/runs/*/console.txt")}
inflight = [i for i in started if not os.path.exists(f"{out}/results/{i:04d}.json")]
assert inflight, "no run was in flight"
for i in inflight:
    d = json.load(open(f"{out}/runs/{i:04d}/summary.json"))
    assert d["verdict"] == "incomplete" and d["cause"].startswith("interrupted") and i in s["missing_runs"], (i, d["cause"])
assert len(rows) <= len(started), (len(rows), started)
print(f"{len(inflight)} runs in flight ended incomplete without a result, {s['not_run']} without a result in all")
PY
    then ok "runs in flight ended incomplete without a result; none started after the signal"; else bad "interrupted sweep outputs"; fi
    # Resumed as any campaign is: every chunk's missing runs, then the
    # aggregate. Not under ASan (ACCEPT_SWEEP_RESUME=0: these runs' rest is
    # seconds there); the crash test resumes a sweep there too.
    if [[ ${ACCEPT_SWEEP_RESUME:-1} == 1 ]]; then
        before=$(cd "$out/results" && stat -c '%n %Y %i' 0*.json 2>/dev/null | sort)
        "$exe" sweep-run-chunk "$out" --workers 2 >"$work/resume.txt" 2>&1
        rc=$?
        "$exe" sweep-aggregate "$out" >"$work/agg.txt" 2>&1
        rc2=$?
        after=$(cd "$out/results" && stat -c '%n %Y %i' 0*.json | sort)
        kept=$(comm -12 <(echo "$before") <(echo "$after") | grep -c . ) had=$(echo "$before" | grep -c .)
        if [[ $rc == 0 && $rc2 == 0 && $(json "$out/sweep_summary.json" .verdict) == pass && $kept == "$had" ]] &&
           [[ $(($(wc -l <"$out/sweep.csv") - 1)) == $(json "$out/sweep_summary.json" .runs) ]]; then
            ok "resumed: sweep-run-chunk flew the missing runs, the aggregate passes, the $had earlier results untouched"
        else bad "resume: exits $rc and $rc2, $kept of $had results untouched"; cat "$work/resume.txt" "$work/agg.txt"; fi
    fi
    sleep 0.2
    left=$(pgrep -f "sweep-worker --for $out" | wc -l)
    [[ $left == 0 ]] && ok "no worker left running" || bad "$left workers left running"
    ;;
sweep-bad)
    exe=$1
    shift
    for sw in "$@"; do
        rm -rf "$work/sb"
        msg=$("$exe" sweep "$sw" --out "$work/sb" --quiet 2>&1)
        rc=$?
        # The message is located in the sweep file itself, nothing at all is
        # written (no runs/NNNN left behind), and no worker (or log keeper)
        # of it is left.
        # A file may name what the message must say ("# expect: TEXT") and
        # a pattern it must match ("# expect-match: ERE").
        expect=$(sed -n 's/^# expect: //p' "$sw")
        match=$(sed -n 's/^# expect-match: //p' "$sw")
        left=$(pgrep -f -- "--for $work/sb" || true)
        if [[ $rc == 2 && $msg =~ $(basename "$sw"):[0-9]+:[0-9]+:\ key\ \' && ! -e $work/sb && $msg == *"$expect"* \
              && $msg =~ $match && -z $left ]]; then
            ok "bad sweep $(basename "$sw"): exit 2, nothing written, no worker left: $msg"
        else
            bad "bad sweep $(basename "$sw"): exit $rc, $(ls "$work/sb" 2>/dev/null | tr '\n' ' '), left: ${left:-none}: $msg"
        fi
        msg=$("$exe" sweep "$sw" --validate-only 2>&1)
        [[ $? == 2 ]] && ok "bad sweep $(basename "$sw"): --validate-only exit 2" || bad "bad sweep $(basename "$sw"): --validate-only did not refuse it"
    done
    ;;
inputs)
    exe=$1 sc=$2
    # refuse NAME WANT_RC PATTERN -- ARGS...: exit WANT_RC within 10 s, the
    # message matches PATTERN, and $work/o was not created.
    refuse() {
        local name=$1 want=$2 pat=$3 msg rc
        shift 4
        rm -rf "$work/o"
        msg=$(timeout 10 "$exe" "$@" 2>&1)
        rc=$?
        if [[ $rc == "$want" && $msg =~ $pat && ! -e $work/o ]]; then ok "$name: exit $rc: $(tail -n 1 <<<"$msg" | head -c 150)"
        else bad "$name: exit $rc (want $want, /$pat/, nothing written): $msg"; fi
    }
    mkdir -p "$work/adir"
    refuse "scenario path is a directory" 2 "is a directory" -- run "$work/adir" --iface virtual --out "$work/o"
    mkfifo "$work/fifo"
    refuse "scenario path is a FIFO (no hang)" 2 "is a FIFO" -- run "$work/fifo" --iface virtual --out "$work/o"
    refuse "sweep path is a FIFO (no hang)" 2 "is a FIFO" -- sweep "$work/fifo" --out "$work/o"
    head -c 17000000 /dev/zero | tr '\0' '#' >"$work/huge.yaml"
    refuse "a 17 MB scenario" 2 "at most 16777216 bytes" -- run "$work/huge.yaml" --iface virtual --out "$work/o"
    refuse "--controller external on the in-process bus" 2 "needs a CAN interface" -- run "$sc" --iface virtual --controller external --out "$work/o"
    refuse "a missing interface" 3 "does not exist" -- run "$sc" --iface nosuchcan0 --out "$work/o" --quiet
    # A refused --out shows nothing of the run already there.
    "$exe" run "$sc" --iface virtual --out "$work/first" --quiet --no-plots >/dev/null 2>&1
    first=$(json "$work/first/summary.json" ".scenario")
    msg=$("$exe" run "$sc" --iface virtual --out "$work/first" --quiet --no-plots 2>&1)
    rc=$?
    if [[ $rc == 2 && $msg == *"already holds a run"* && $msg != *"check "* && $msg != *"MSE"* ]]; then
        ok "a refused --out prints nothing of the run there ($first): $(grep -o 'already holds a run.*' <<<"$msg" | head -c 80)"
    else bad "refused --out: exit $rc: $msg"; fi
    # 100 000 recorded reference points load (linear time; figures in docs/reliability.md).
    src=$(cd "$(dirname "$sc")/../.." && pwd)
    "$py" - "$src" "$work/long.yaml" <<'PY'
import sys
src, dst = sys.argv[1], sys.argv[2]
pts = "\n".join(f"    - [{i * 0.001:.3f}, {(i % 10) * 0.5}]" for i in range(100000))
open(dst, "w").write(f"""name: long_reference
vehicle: {src}/plant_model/vehicles/f550.yaml
controller: {{kind: smc_dob_pid, gains: {src}/controller_under_test/gains/paper_smc_dob_pid.yaml}}
duration_s: 100
references:
  roll_deg:
{pts}
checks:
  - {{kind: motor_limit, max: 1.0}}
""")
PY
    if "$exe" run "$work/long.yaml" --validate-only >/dev/null 2>&1; then ok "a recorded reference of 100 000 points loads ($(wc -c <"$work/long.yaml") bytes)"
    else bad "the 100 000-point scenario was refused: $("$exe" run "$work/long.yaml" --validate-only 2>&1)"; fi
    ;;
realtime)
    exe=$1 iface=$2 sc=$3
    out=$work/rt
    "$exe" run "$sc" --iface "$iface" --out "$out" --quiet --no-plots >"$work/rt.txt" 2>&1
    rc=$?
    [[ $rc == 0 ]] && ok "realtime on $iface: exit 0" || { bad "realtime on $iface: exit $rc"; cat "$work/rt.txt"; }
    # What the bench measured is reported and adds up, whatever the machine's speed.
    if "$py" - "$out/summary.json" "$sc" <<'PY'
import json, sys, re
d = json.load(open(sys.argv[1]))
m = d["metrics"]
text = open(sys.argv[2]).read()
dur = float(re.search(r"(?m)^duration_s: *([0-9.]+)", text).group(1))
dt = float((re.search(r"(?m)^control_period_s: *([0-9.]+)", text) or [0, 0.008])[1])
periods = round(dur / dt)
assert m["cycles"] == periods, (m["cycles"], periods)
answered = m["cycles"] - m["missing_answers"]
# Latency is measured for every answer that came: on time, or late (after
# its period; placed by its STATUS step echo). A late answer is for a step
# counted missing.
late = m["late_answers"]
assert 0 <= late <= m["missing_answers"], (late, m["missing_answers"])
assert sum(b["count"] for b in m["latency_histogram"]) == answered + late, (m["latency_histogram"], answered, late)
assert m["deadline_misses"] <= m["cycles"]
pl = m["period_lateness_us"]
assert pl["p50"] <= pl["p99"] <= pl["max"], pl
assert set(m["realtime_options"]) == {"sched_fifo", "mlockall", "cpu_affinity"}, m["realtime_options"]
assert answered > 0 and m["latency_us"]["p50"] > 0
print(f"{periods} periods recorded, {answered} answered on time and {late} late (histogram agrees), {m['deadline_misses']} overruns counted, "
      f"latency p50 {m['latency_us']['p50']:.0f} us, lateness p99 {pl['p99']:.0f} us")
PY
    then ok "realtime on $iface: every period recorded; latency, lateness and overruns reported and consistent"
    else bad "realtime on $iface: the reported counts do not add up"; fi
    nothing_lost "$out" realtime
    [[ $iface != virtual ]] && proof BenchRealtime.mechanism "$iface"
    ;;
netem)
    exe=$1 iface=$2 delay=$3 sc=$4
    command -v tc >/dev/null || { bad "tc (iproute2) not found"; exit 1; }
    if ! tc qdisc add dev "$iface" root netem delay "$delay"; then
        bad "tc qdisc add netem on $iface failed (needs CAP_NET_ADMIN and sch_netem)"; exit 1
    fi
    trap 'tc qdisc del dev "$iface" root 2>/dev/null; rm -rf "$work"' EXIT
    "$exe" run "$sc" --iface "$iface" --out "$work/netem" --quiet --no-plots >"$work/netem.txt" 2>&1
    rc=$?
    p50=$(json "$work/netem/summary.json" ".metrics.latency_us.p50" 2>/dev/null)
    if [[ $rc == 0 ]]; then ok "realtime under netem delay $delay: exit 0, latency p50 ${p50} us"
    else bad "realtime under netem delay $delay: exit $rc"; cat "$work/netem.txt"; fi
    nothing_lost "$work/netem" netem
    proof BenchRealtimeNetem.delay "$iface"
    ;;
node-stop|node-restart)
    exe=$1 node=$2 iface=$3 sc=$4 gains=$5
    out=$work/n
    # The node stops (SIGSTOP) or kills itself (SIGKILL) right after its
    # 200th reply (--raise-after), so the fault lands mid-run (the scenario
    # has 1000 steps) whatever the machine's speed. It used to be sent from
    # here once signals.csv had 200 rows; under load that poll once saw them
    # only after the run had ended, and the restart never happened.
    signal=STOP
    [[ $cmd == node-restart ]] && signal=KILL
    "$node" --iface "$iface" --gains "$gains" --raise-after 200 --raise-signal "$signal" >"$work/node1.txt" 2>&1 &
    node_pid=$!
    ( # Until the node is stopped (T) or dead (Z, or gone): /proc, read by
      # bash itself, starts no process.
      state=R
      for _ in $(seq 1200); do
          read -r _ _ state _ 2>/dev/null <"/proc/$node_pid/stat" || state=gone
          [[ $state == T || $state == Z || $state == gone ]] && break
          sleep 0.05
      done
      echo "$state" >"$work/node1.state"
      if [[ $cmd == node-stop ]]; then
          sleep 0.5; kill -CONT "$node_pid"
      else
          sleep 0.2
          exec "$node" --iface "$iface" --gains "$gains" >"$work/node2.txt" 2>&1
      fi ) &
    helper=$!
    "$exe" run "$sc" --iface "$iface" --controller external --out "$out" --quiet --no-plots >"$work/n.txt" 2>&1
    rc=$?
    [[ $cmd == node-restart ]] && pkill -TERM -f "hilbench_controller_node --iface $iface --gains $gains" 2>/dev/null
    kill -TERM "$node_pid" 2>/dev/null
    wait 2>/dev/null
    restarts=$(json "$out/summary.json" ".metrics.controller_restarts" 2>/dev/null)
    replayed=$(json "$out/summary.json" ".metrics.replayed_frames" 2>/dev/null)
    differed=$(json "$out/summary.json" ".metrics.replay_mismatches" 2>/dev/null)
    # Pure lockstep: the stopped controller only delays the run, and the
    # restarted one is given the run's history, so it holds the same state.
    # The same scenario, undisturbed, must give the same signals.csv byte for
    # byte.
    "$node" --iface "$iface" --gains "$gains" >"$work/node0.txt" 2>&1 &
    ref_pid=$!
    "$exe" run "$sc" --iface "$iface" --controller external --out "$work/ref" --quiet --no-plots >"$work/ref.txt" 2>&1
    kill -TERM "$ref_pid" 2>/dev/null
    wait "$ref_pid" 2>/dev/null
    wall=$(json "$out/summary.json" ".metrics.wall_s" 2>/dev/null)
    wall0=$(json "$work/ref/summary.json" ".metrics.wall_s" 2>/dev/null)
    if [[ $rc == 0 ]] && cmp -s "$out/signals.csv" "$work/ref/signals.csv"; then
        ok "$cmd: exit 0, signals.csv identical to the undisturbed run ($(wc -l <"$out/signals.csv") lines; wall $wall s against $wall0 s)"
    else
        bad "$cmd: exit $rc, signals.csv differs from the undisturbed run"; cat "$work/n.txt"
        diff <(head -c 2000 "$out/signals.csv") <(head -c 2000 "$work/ref/signals.csv") | head -5
    fi
    got_state=$(cat "$work/node1.state" 2>/dev/null)
    case $cmd:$got_state in
        node-stop:T | node-restart:Z | node-restart:gone)
            ok "$cmd: the node raised SIG$signal on itself after its 200th reply (state $got_state)" ;;
        *) bad "$cmd: the node was not stopped (node-stop: T) or dead (node-restart: Z or gone) after 60 s: state '$got_state'" ;;
    esac
    if [[ $cmd == node-stop && ${restarts:-x} == 0 && ${replayed:-x} == 0 ]]; then
        ok "node-stop: no restart seen, nothing replayed (a stopped node keeps its state)"
    elif [[ $cmd == node-restart && ${restarts:-x} == 1 && ${replayed:-0} -gt 0 && ${differed:-x} == 0 ]]; then
        ok "node-restart: 1 restart seen, $replayed bench frames replayed to the new node, every answer equal to its predecessor's"
    else
        bad "$cmd: controller_restarts '$restarts', replayed_frames '$replayed', replay_mismatches '$differed'"
    fi
    nothing_lost "$out" "$cmd"
    [[ $iface != virtual ]] && proof "BenchController.$cmd" "$iface"
    ;;
calibrate)
    exe=$1 sc=$2 vehicle=$3 pid=$4
    # What is asserted is the mechanism, on fits small enough to run here:
    # the runs happen, every fitted key gets its pinned interval, a key the
    # relay test cannot see is reported as not identified (the planted case
    # the profile must catch), the written vehicle loads, and bad input is
    # refused before any run.
    # The relay identification ends at 11 s of the scenario's 30 s (later
    # for the candidates with the most lag): the calibration's runs fly a
    # 20 s copy, the same fit (the written vehicle differs from the 30 s
    # run's only in the scenario it names) in two thirds of the time.
    root_dir=$(cd "$(dirname "$sc")/../.." && pwd)
    sed "s|^duration_s: .*|duration_s: 20|; s|\.\./\.\./|$root_dir/|g" "$sc" >"$work/relay20.yaml"
    # 1. The lag, which the relay test pins, beside esc_delay_s over a
    #    range too small to move anything. ACCEPT_CALIBRATE_PROFILE=0 (the
    #    ASan stage) leaves out this fit of 171 runs: the native stage made
    #    it, and the runs of parts 2 and 3 take calibrate's code through
    #    the same paths under the sanitizers.
    if [[ ${ACCEPT_CALIBRATE_PROFILE:-1} == 0 ]]; then
        echo "note: the identification profile's fit is the native stage's (ACCEPT_CALIBRATE_PROFILE=0)"
        cp "$vehicle" "$work/v.yaml"
    else
    "$exe" calibrate "$work/relay20.yaml" --vehicle "$vehicle" --fit attitude_path_lag_s=0:0.15 --fit esc_delay_s=0:0.0001 \
        --grid 3 --scan 3 --seeds 3 --out "$work/v.yaml" --work-dir "$work/cal" --quiet >"$work/cal.txt" 2>&1
    rc=$?
    lag=$(json "$work/cal/calibration.json" '.profile[] | select(.key == "attitude_path_lag_s") | .status' 2>/dev/null)
    esc=$(json "$work/cal/calibration.json" '.profile[] | select(.key == "esc_delay_s") | .status' 2>/dev/null)
    complete=$(json "$work/cal/calibration.json" '.complete' 2>/dev/null)
    evals=$(json "$work/cal/calibration.json" '.evaluations | length' 2>/dev/null)
    runs=$(ls -d "$work"/cal/eval_*/seed_* 2>/dev/null | wc -l)
    if [[ $rc == 0 && $complete == true && $lag == identified && $esc == "not identified" && $runs -ge $((3 * evals)) ]] \
        && grep -q '^#   esc_delay_s: not identified' "$work/v.yaml" && grep -q '^attitude_path_lag_s: ' "$work/v.yaml" \
        && grep -q 'warning: the target does not pin esc_delay_s' "$work/cal.txt" \
        && grep -q '^# target: G(jw1) = -0.1029 - 0.3324i at period 2.26 s' "$work/v.yaml"; then
        ok "calibrate: exit 0, $evals candidates of 3 seeds; attitude_path_lag_s $lag, esc_delay_s $esc, with the warning ($(grep '^#   attitude' "$work/v.yaml" | head -c 140))"
    else
        bad "calibrate: exit $rc, complete '$complete', lag '$lag', esc_delay_s '$esc', $evals candidates, $runs runs"; cat "$work/cal.txt"; tail -12 "$work/v.yaml" 2>/dev/null
    fi
    fi
    # The written vehicle must load: a run of the relay scenario validates it.
    sed "s|^vehicle: .*|vehicle: $work/v.yaml|" "$sc" >"$work/sc.yaml"
    sed -i "s|gains: \.\./\.\./|gains: $(cd "$(dirname "$sc")/../.." && pwd)/|" "$work/sc.yaml"
    if "$exe" run "$work/sc.yaml" --validate-only >"$work/val.txt" 2>&1; then ok "calibrate: the written vehicle loads"
    else bad "calibrate: the written vehicle does not load"; cat "$work/val.txt"; fi
    # 2. An MSE target: turbulence_sigma_Nm against Table 1's PID MSE.
    "$exe" calibrate "$pid" --vehicle "$vehicle" --target-mse 21.42 --fit turbulence_sigma_Nm=0.005:0.04 --grid 3 --scan 2 \
        --seeds 2 --max-evaluations 8 --out "$work/m.yaml" --work-dir "$work/mcal" --quiet >"$work/m.txt" 2>&1
    rc=$?
    kind=$(json "$work/mcal/calibration.json" '.target_kind' 2>/dev/null)
    if [[ $rc == 0 && $kind == mse ]] && grep -q '^turbulence_sigma_Nm: ' "$work/m.yaml" && grep -q '^# target: attitude MSE 21.42 deg^2' "$work/m.yaml"; then
        ok "calibrate --target-mse: exit 0, $(grep '^turbulence_sigma_Nm' "$work/m.yaml")"
    else bad "calibrate --target-mse: exit $rc, target kind '$kind'"; cat "$work/m.txt"; fi
    # sigma_Nm: vehicle flies the vehicle's turbulence_sigma_Nm: the same
    # run as the number written out.
    sigma=$(sed -n 's/^turbulence_sigma_Nm: *\([0-9.eE+-]*\).*/\1/p' "$work/m.yaml")
    sed "s|^vehicle: .*|vehicle: $work/m.yaml|; s|gains: \.\./\.\./\.\./|gains: $(cd "$(dirname "$pid")/../../.." && pwd)/|" "$pid" >"$work/pv.yaml"
    sed "s|sigma_Nm: vehicle|sigma_Nm: $sigma|" "$work/pv.yaml" >"$work/pn.yaml"
    for v in pv pn; do "$exe" run "$work/$v.yaml" --iface virtual --out "$work/run_$v" --quiet --no-plots >/dev/null 2>&1; done
    if [[ -n $sigma ]] && grep -q 'sigma_Nm: vehicle' "$work/pv.yaml" && ! grep -q 'sigma_Nm: vehicle' "$work/pn.yaml" \
        && [[ -s $work/run_pv/signals.csv ]] && cmp -s "$work/run_pv/signals.csv" "$work/run_pn/signals.csv"; then
        ok "sigma_Nm: vehicle flies the vehicle's turbulence_sigma_Nm ($sigma N*m): signals.csv identical to the number's"
    else bad "sigma_Nm: vehicle and the number $sigma differ"; fi
    # 3. A candidate that cannot complete says why, and keeps its run: the
    #    relay test cut to 5 s never finishes.
    sed "s|^duration_s: .*|duration_s: 5|" "$work/sc.yaml" >"$work/short.yaml"
    sed -i '/kind: autotune_/d' "$work/short.yaml"
    "$exe" calibrate "$work/short.yaml" --vehicle "$vehicle" --grid 2 --scan 2 --seeds 2 --out "$work/s.yaml" \
        --work-dir "$work/scal" --quiet >"$work/s.txt" 2>&1
    rc=$?
    why=$(cat "$work"/scal/eval_0/console.txt 2>/dev/null)
    complete=$(json "$work/scal/calibration.json" '.complete' 2>/dev/null)
    if [[ $rc == 1 && ! -e $work/s.yaml && $complete == false && $why == *"relay test is running"* && -f $work/scal/eval_0/seed_1/summary.json ]]; then
        ok "calibrate: a relay test that cannot finish: exit 1, nothing written, the trace marked incomplete, console.txt says '$(head -c 100 <<<"$why")'"
    else bad "calibrate: short relay: exit $rc, complete '$complete', console.txt '$why'"; cat "$work/s.txt"; fi
    # 4. Bad input: exit 2 before any run, nothing written.
    echo "# a hand-written vehicle" >"$work/keep.yaml"
    f550=$(dirname "$vehicle")/f550.yaml
    for bad_args in "--fit mass_kg" "--fit sensor_delay_samples=0:4" "--fit nonsense_key=0:1" "--fit attitude_path_lag_s=0.2:0.1" \
        "--fit gyro_lpf_cutoff_hz=0:1e9" "--vehicle $f550 --fit gyro_lpf_cutoff_hz=10:50" "--fit turbulence_sigma_Nm=0.01:0.02" \
        "--seeds 1" "--fit attitude_path_lag_s=0:0.1 --fit attitude_path_lag_s=0:0.1" "--target-mse 21.42" \
        "--grid 50 --fit attitude_path_lag_s=0:0.1 --fit motor_time_constant_s=0.02:0.04" \
        "--out $work/keep.yaml" "--out $work/no/such/folder/v.yaml" "--out $work"; do
        out=$work/x.yaml base=$vehicle
        [[ $bad_args == *--out* ]] && out=
        [[ $bad_args == *--vehicle* ]] && base=
        "$exe" calibrate "$sc" ${base:+--vehicle "$base"} $bad_args ${out:+--out "$out"} --work-dir "$work/x" --quiet >"$work/b.txt" 2>&1
        rc=$?
        if [[ $rc == 2 && ! -e $work/x && ! -e $work/x.yaml && $(cat "$work/keep.yaml") == "# a hand-written vehicle" ]]; then
            ok "calibrate $bad_args: exit 2 before any run ($(head -c 150 "$work/b.txt"))"
        else bad "calibrate $bad_args: exit $rc"; cat "$work/b.txt"; fi
    done
    # An existing --out is replaced when asked.
    "$exe" calibrate "$sc" --vehicle "$vehicle" --fit attitude_path_lag_s=0.06:0.08 --grid 2 --scan 2 --seeds 2 --max-evaluations 4 \
        --out "$work/keep.yaml" --force --work-dir "$work/fcal" --quiet >"$work/f.txt" 2>&1
    rc=$?
    if [[ $rc == 0 ]] && grep -q '^attitude_path_lag_s: ' "$work/keep.yaml"; then ok "calibrate --force: exit 0, the existing --out replaced"
    else bad "calibrate --force: exit $rc"; cat "$work/f.txt"; fi
    "$exe" calibrate "$(dirname "$sc")/table1_proposed.yaml" --out "$work/x.yaml" --work-dir "$work/x" --quiet >"$work/b.txt" 2>&1
    rc=$?
    if [[ $rc == 2 && ! -e $work/x ]] && grep -q relay_autotune "$work/b.txt"; then ok "calibrate on a scenario without the relay test: exit 2"
    else bad "calibrate on a non-relay scenario: exit $rc"; cat "$work/b.txt"; fi
    ;;
order)
    exe=$1 better=$2 worse=$3
    for sc in "$better" "$worse"; do
        "$exe" run "$sc" --iface virtual --out "$work/$(basename "$sc" .yaml)" --quiet --no-plots >"$work/$(basename "$sc" .yaml).txt" 2>&1
    done
    a=$(json "$work/$(basename "$better" .yaml)/summary.json" ".metrics.mse_deg2.attitude" 2>/dev/null)
    b=$(json "$work/$(basename "$worse" .yaml)/summary.json" ".metrics.mse_deg2.attitude" 2>/dev/null)
    if [[ -n $a && -n $b ]] && awk -v a="$a" -v b="$b" 'BEGIN{exit !(a < b)}'; then
        ok "order: $(basename "$better" .yaml) attitude MSE $a deg^2 < $(basename "$worse" .yaml) $b deg^2 (Table 1: 9.17 < 21.42)"
    else
        bad "order: $(basename "$better" .yaml) MSE '$a' is not below $(basename "$worse" .yaml) '$b'"
    fi
    ;;
realtime-stop)
    exe=$1 node=$2 iface=$3 sc=$4 gains=$5
    out=$work/rs
    "$node" --iface "$iface" --gains "$gains" >"$work/node.txt" 2>&1 &
    node_pid=$!
    # When the signals went out (bash's clock, no process started), so that a
    # failure shows whether the machine delayed the SIGCONT.
    ( wait_rows "$out" 200; kill -STOP "$node_pid"; echo "$EPOCHREALTIME" >"$work/stop_at"; sleep 0.5
      kill -CONT "$node_pid"; echo "$EPOCHREALTIME" >"$work/cont_at" ) &
    "$exe" run "$sc" --iface "$iface" --controller external --out "$out" --quiet --no-plots >"$work/rs.txt" 2>&1
    rc=$?
    kill -TERM "$node_pid" 2>/dev/null
    wait 2>/dev/null
    missing=$(json "$out/summary.json" ".metrics.missing_answers" 2>/dev/null)
    run=$(json "$out/summary.json" ".metrics.max_consecutive_lost" 2>/dev/null)
    # 0.5 s at 8 ms is 62 periods; at least half of them must be counted (the
    # stop's edges fall inside periods, and a loaded machine stretches it).
    if [[ $rc == 0 && ${missing:-0} -ge 31 && ${run:-0} -ge 31 ]]; then
        ok "realtime, node stopped 0.5 s: exit 0, $missing missing answers counted, $run in a row (SIGCONT $(awk '{printf "%.2f", $1}' <(paste "$work/cont_at" "$work/stop_at" | awk '{print $1 - $2}')) s after SIGSTOP)"
    else
        bad "realtime, node stopped 0.5 s: exit $rc, missing_answers '$missing', longest run '$run' (want >= 31)"; cat "$work/rs.txt" "$work/node.txt"
        echo "     SIGSTOP at $(cat "$work/stop_at" 2>/dev/null), SIGCONT at $(cat "$work/cont_at" 2>/dev/null || echo 'never')"
    fi
    nothing_lost "$out" realtime-stop
    proof BenchRealtime.stopped "$iface"
    ;;
iface-down)
    exe=$1 iface=$2 sc=$3
    out=$work/down
    long_copy "$sc" "$work/long.yaml"
    "$exe" run "$work/long.yaml" --iface "$iface" --out "$out" --quiet --no-plots >"$work/down.txt" 2>&1 &
    pid=$!
    wait_rows "$out" 200
    ip link set "$iface" down
    wait "$pid"
    rc=$?
    ip link set "$iface" up
    verdict=$(json "$out/summary.json" ".verdict" 2>/dev/null)
    cause=$(json "$out/summary.json" ".cause" 2>/dev/null)
    if [[ $rc == 3 && $verdict == incomplete && $cause == *"down"* ]]; then
        ok "$iface down mid-run: exit 3, incomplete, '$cause'"
    else
        bad "$iface down mid-run: exit $rc, verdict '$verdict', cause '$cause'"; cat "$work/down.txt"
    fi
    # The summary keeps the link's end state: taken when the bench stopped,
    # while the interface was still down.
    end_up=$(json "$out/summary.json" ".link.end.up" 2>/dev/null)
    [[ $end_up == false ]] && ok "summary.json's link.end says $iface was down" \
        || bad "link.end.up is '$end_up' after $iface went down (want false)"
    nothing_lost "$out" iface-down
    proof BenchInterfaceDown.detected "$iface"
    ;;
unprivileged)
    exe=$1 iface=$2 sc=$3
    command -v setpriv >/dev/null || { bad "setpriv (util-linux) not found"; exit 1; }
    if [[ $(id -u) != 0 ]]; then
        echo "SKIPPED: this test drops root to nobody, so it must start as root (CI and the VM do)"
        exit 77
    fi
    chmod 0777 "$work"
    # The checkout may sit where nobody cannot read (e.g. under /root): run
    # copies of the programs and of the files the scenario names.
    node=$(dirname "$exe")/../controller_under_test/hilbench_controller_node
    src=$(cd "$(dirname "$sc")/../.." && pwd)
    mkdir -p "$work/tree/bin" "$work/tree/scenarios" "$work/tree/plant_model" "$work/tree/controller_under_test"
    cp "$exe" "$node" "$work/tree/bin/"
    cp -r "$src/plant_model/vehicles" "$work/tree/plant_model/"
    cp -r "$src/controller_under_test/gains" "$work/tree/controller_under_test/"
    cp -r "$(dirname "$sc")" "$work/tree/scenarios/"
    chmod -R a+rX "$work/tree"
    sc=$work/tree/scenarios/$(basename "$(dirname "$sc")")/$(basename "$sc")
    # No user, group or capability the run could lean on: uid/gid nobody,
    # no supplementary groups, empty inheritable, ambient and bounding sets.
    setpriv --reuid=nobody --regid=nogroup --clear-groups --inh-caps=-all --ambient-caps=-all --bounding-set=-all \
        "$work/tree/bin/hilbench" run "$sc" --iface "$iface" --out "$work/unpriv" --quiet --no-plots \
        --node-exe "$work/tree/bin/hilbench_controller_node" >"$work/unpriv.txt" 2>&1
    rc=$?
    owner=$(stat -c %U "$work/unpriv/summary.json" 2>/dev/null)
    if [[ $rc == 0 && $owner == nobody ]]; then ok "run as nobody without capabilities on $iface: exit 0, outputs owned by $owner"
    else bad "run as nobody on $iface: exit $rc, summary owner '$owner'"; cat "$work/unpriv.txt"; fi
    [[ $iface != virtual ]] && proof BenchUnprivileged.run "$iface"
    ;;
perf)
    exe=$1 iface=$2
    # In process the sweep-scaling section too, unless ACCEPT_PERF_SWEEPS=0
    # (the ASan stage: its pool is bench_sweep_pool_virtual's there).
    sweeps=0
    [[ $iface == virtual && ${ACCEPT_PERF_SWEEPS:-1} == 1 ]] && sweeps=1
    extra=(--no-sweeps)
    ((sweeps)) && extra=()
    # A smoke test of the mechanism: 250 periods per lockstep run are enough
    # to check that every section is measured (CI time; in the VM
    # the scenarios' 2000 periods took a minute).
    "$exe" perf --iface "$iface" --out "$work/perf" --realtime-s 1 --floor-periods 200 --lockstep-periods 250 --sweep-rounds 1 \
        --telemetry-runs 2 "${extra[@]}" >"$work/perf.txt" 2>&1
    rc=$?
    if [[ $rc == 0 ]] && "$py" - "$work/perf/perf.json" "$iface" "$sweeps" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
iface = sys.argv[2]
sweeps = sys.argv[3] == "1"
loops = d["floor_vs_loop"]
assert [r["rate"] for r in loops] == ["125 Hz", "1 kHz"], loops
for r in loops:
    assert r["inprocess_period_us"] > 0 and r["realtime_factor_inprocess"] > 0, r
    assert r["lockstep_periods"] == 250 and r["cycles_inprocess"] == 250, r
    # Each older path measured beside the default by the same binary.
    for k in ("rate_split", "restart"):
        assert r[f"realtime_factor_inprocess_{k}"] > 0 and r["verdicts"][f"inprocess_{k}"] != "error", (k, r)
    assert r["speedup_over_rate_split"] > 0 and r["speedup_over_restart"] > 0, r
    if iface != "virtual":
        assert r["floor_period_us"]["periods"] == 200 and r["floor_period_us"]["mean"] > 0, r
        assert r["loop_period_us"] > 0 and r["ratio_loop_to_floor"] > 0, r
for r in d["realtime"]:
    assert r["cycles"] > 0 and "p999" in r["latency_us"] and r["latency_histogram"], r
    assert set(r["realtime_options"]) == {"sched_fifo", "mlockall", "cpu_affinity"}, r
assert len(d["bus_load"]["rows"]) == 8 and d["bus_load"]["can_fd"]["frames_per_period"] == 2
if iface == "virtual":
    # signals.mcap's cost: the runs with and without it, and the files' sizes.
    t = d["telemetry"]
    assert t["runs"] == 2 and "error" not in t, t
    for k in ("realtime_factor_csv", "realtime_factor_both"):
        assert 0 < t[k]["min"] <= t[k]["median"] <= t[k]["max"], (k, t)
    assert t["bytes"]["signals.mcap"] > t["bytes"]["signals.csv"] > 0 and t["bytes"]["bus.log"] > 0, t
    assert "signals.mcap's cost" in open(sys.argv[1].replace("perf.json", "perf.md")).read()
else:
    assert "telemetry" not in d, "the telemetry section is in process only"
assert ("sweep_scaling" in d) == sweeps, "the sweep section measured where --no-sweeps was given, or missing"
if sweeps:
    sw = d["sweep_scaling"]
    for k in ("speedup", "speedup_runs_phase", "speedup_process_per_run", "pool_over_process_per_run_1_worker",
              "pool_over_process_per_run_2_workers", "speedup_per_cpu", "speedup_per_cpu_runs_phase"):
        assert sw[k] > 0, (k, sw)
    assert not any(k.startswith("exit_") for k in sw), sw
    assert sw["rounds"] == 1, sw  # --sweep-rounds 1
    # One-CPU sweeps on each of the first two CPUs (where there are two),
    # and what they give: the pool's share of their summed throughput.
    import os
    if len(os.sched_getaffinity(0)) >= 2:
        assert not any(k.startswith("one_cpu_error") for k in sw), sw
        assert sw["wall_s_1_workers_cpu0"] > 0 and sw["wall_s_1_workers_cpu1"] > 0, sw
        assert sw["cpu_speed_spread"] >= 1 and 0 < sw["pool_ideal_s"] < min(sw["wall_s_1_workers_cpu0"], sw["wall_s_1_workers_cpu1"]), sw
        assert abs(sw["pool_efficiency"] - sw["pool_ideal_s"] / sw["wall_s_2_workers"]) < 1e-9, sw
print("perf.json complete: " + ", ".join(f"{r['rate']} ratio {r.get('ratio_loop_to_floor', 0):.2f}, in process {r['realtime_factor_inprocess']:.0f}x" for r in loops))
PY
    then ok "hilbench perf on $iface: every section measured; perf.md has $(wc -l <"$work/perf/perf.md") lines"
    else bad "hilbench perf on $iface: exit $rc"; cat "$work/perf.txt"; fi
    [[ $iface != virtual ]] && proof BenchPerf.runs "$iface"
    ;;
inproc-paths)
    exe=$1 sc=$2
    for p in inline threaded; do
        "$exe" run "$sc" --iface virtual --inproc "$p" --out "$work/$p" --quiet --no-plots >"$work/$p.txt" 2>&1 \
            || { [[ $? == 1 ]] || { bad "$p: exit code"; cat "$work/$p.txt"; }; }
    done
    if cmp -s "$work/inline/signals.csv" "$work/threaded/signals.csv" \
        && cmp -s <(cut -d' ' -f2- "$work/inline/bus.log") <(cut -d' ' -f2- "$work/threaded/bus.log"); then
        ok "inline and node-thread paths: signals.csv and bus.log identical ($(wc -l <"$work/inline/bus.log") frames)"
    else bad "the in-process paths differ"; fi
    d1=$(json "$work/inline/summary.json" ".link.driver")
    d2=$(json "$work/threaded/summary.json" ".link.driver")
    [[ $d1 == "in-process, inline" && $d2 == "in-process, node thread" ]] && ok "summary.json names the path ($d1 / $d2)" \
        || bad "link.driver: '$d1' / '$d2'"
    ;;
fd)
    # protocol: fd: every period is one CAN FD container each way.
    exe=$1 iface=$2 sc=$3 rt=$4 classic=$5
    # The lockstep run is the 1 kHz scenario with its timing checks; the
    # realtime one a 125 Hz scenario without them (a realtime loop's timing
    # is the machine's, not the protocol's: ./hil perf).
    fd_checked=()
    for mode in lockstep realtime; do
        out=$work/fd_$mode
        run_sc=$sc; [[ $mode == realtime ]] && run_sc=$rt
        "$exe" run "$run_sc" --iface "$iface" --out "$out" --quiet --no-plots >"$work/fd_$mode.txt" 2>&1
        rc=$?
        if [[ $rc == 0 ]]; then ok "fd $mode on $iface: exit 0 ($(grep -o 'MSE roll/pitch/attitude: [^;]*' "$work/fd_$mode.txt"))"
        else bad "fd $mode on $iface: exit $rc"; sed 's/^/     /' "$work/fd_$mode.txt"; continue; fi
        nothing_lost "$out" "fd $mode"
        fd_checked+=("$out" "$mode")
    done
    # Both runs' frames in one Python (importing python-can takes
    # seconds in the VM): one line per run, "ok|bad MODE: what".
    if ((${#fd_checked[@]})); then
        take_verdicts < <("$py" - "${fd_checked[@]}" <<'PY' 2>&1
import json, sys, can
def check(out, mode):
    p = json.load(open(out + "/summary.json"))["protocol"]
    m = json.load(open(out + "/summary.json"))["metrics"]
    assert p["kind"] == "fd", p
    assert p["fd_frames"] == p["frames"] == m["frames_tx"] + m["frames_rx"], p
    frames = list(can.CanutilsLogReader(out + "/bus.log"))
    fd = [f for f in frames if f.is_fd and f.bitrate_switch and f.dlc == 48]
    assert len(fd) == len(frames) == p["frames"], (len(fd), len(frames))
    ids = {f.arbitration_id for f in frames}
    assert ids == {0x107, 0x117}, sorted(hex(i) for i in ids)
    # Lockstep: exactly one container each way per period. Realtime: the same
    # on an idle bus; allow for nothing more than the frames the summary counted.
    if mode == "lockstep":
        assert abs(p["frames_per_period"] - 2.0) < 1e-9, p
    assert p["bus_load_percent"] < 70, p
    return (f"{len(frames)} CAN FD frames (BRS, 48 bytes) read by python-can, {p['frames_per_period']:.3f} a period, "
            f"bus load {p['bus_load_percent']:.1f} % at {p['bitrate_bps']/1e6:g}/{p['data_bitrate_bps']/1e6:g} Mbit/s")
args = sys.argv[1:]
for out, mode in zip(args[0::2], args[1::2]):
    try:
        print(f"ok fd {mode}: containers on the wire and the bus load in summary.json ({check(out, mode)})")
    except Exception as e:  # any failure of the check is this run's verdict
        print(f"bad fd {mode}: protocol block or bus.log wrong: {e!r}")
PY
        )
        # A Python that died before its verdicts (an import error) fails too.
        ((verdicts == ${#fd_checked[@]} / 2)) || bad "fd: the frame check gave $verdicts verdicts for $((${#fd_checked[@]} / 2)) runs (its output is above)"
    fi
    # The classic counterpart's bus load is computed from its frames, which
    # are the same in process: it runs there (CI time).
    out=$work/classic
    "$exe" run "$classic" --iface virtual --out "$out" --quiet --no-plots >"$work/classic.txt" 2>&1
    rc=$?
    load=$(json "$out/summary.json" '.protocol.bus_load_percent * 10 | round / 10' 2>/dev/null)
    if [[ $rc == 1 ]] && grep -q "check 'bus load under 70 %' failed" "$work/classic.txt"; then
        ok "classic at 1 kHz: the bus-load check fails as it must ($load % of 1 Mbit/s)"
    else bad "classic at 1 kHz: exit $rc, bus load '$load' (expected the bus-load check to fail)"; fi
    [[ $iface != virtual ]] && proof BenchFd.containers "$iface"
    ;;
dronecan)
    # protocol: dronecan: the bench as the vehicle's ESCs and sensors, the
    # node as a DroneCAN flight controller.
    exe=$1 iface=$2 lock=$3 rt=$4 timeout_sc=$5 bench_sc=$6
    dc_checked=()
    for mode in lockstep realtime timeout; do
        out=$work/dc_$mode
        run_sc=$lock; [[ $mode == realtime ]] && run_sc=$rt; [[ $mode == timeout ]] && run_sc=$timeout_sc
        "$exe" run "$run_sc" --iface "$iface" --out "$out" --quiet --no-plots >"$work/dc_$mode.txt" 2>&1
        rc=$?
        if [[ $rc == 0 ]]; then ok "dronecan $mode on $iface: exit 0 ($(grep -o 'MSE roll/pitch/attitude: [^;]*' "$work/dc_$mode.txt"))"
        else bad "dronecan $mode on $iface: exit $rc"; sed 's/^/     /' "$work/dc_$mode.txt"; continue; fi
        nothing_lost "$out" "dronecan $mode"
        dc_checked+=("$out" "$mode")
    done
    # The bench protocol's run of the same scenario, in process (its frames
    # are those of any interface in lockstep).
    "$exe" run "$bench_sc" --iface virtual --out "$work/dc_bench" --quiet --no-plots >"$work/dc_bench.txt" 2>&1 ||
        bad "the bench-protocol counterpart $bench_sc: exit $?"
    if ((${#dc_checked[@]})); then
        take_verdicts < <("$py" - "$work/dc_bench" "${dc_checked[@]}" <<'PY' 2>&1
import csv, json, sys, can
RAW_IMU, RAW_COMMAND, ESC_STATUS, NODE_STATUS, ARMING = 1003, 1030, 1034, 341, 1100
# A classic frame's bits with worst-case stuffing (ISO 11898-1: 29-bit id
# frame 67 + 8n bits before stuffing, of which 54 + 8n are stuffable), as
# the bench's bus_load.cpp assumes; worked out here from the standard, not
# from the bench's code.
def bits(f):
    n = f.dlc
    if f.is_extended_id:
        return 67 + 8 * n + (54 + 8 * n - 1) // 4
    return 47 + 8 * n + (34 + 8 * n - 1) // 4
def summary(out):
    return json.load(open(out + "/summary.json"))
def check(out, mode):
    s = summary(out)
    p, m, d = s["protocol"], s["metrics"], s["protocol"]["dronecan"]
    assert p["kind"] == "dronecan", p["kind"]
    frames = list(can.CanutilsLogReader(out + "/bus.log"))
    assert len(frames) == p["frames"], (len(frames), p["frames"])
    ext = [f for f in frames if f.is_extended_id]
    types = {}
    services = 0
    for f in ext:
        if f.arbitration_id & 0x80:  # a service frame (GetNodeInfo)
            services += 1
            continue
        t = (f.arbitration_id >> 8) & 0xFFFF
        types[t] = types.get(t, 0) + 1
    cycles = m["cycles"]
    sim_s = m["sim_s"]
    load = 100.0 * sum(bits(f) for f in frames) / 1e6 / sim_s
    assert abs(load - p["bus_load_percent"]) < 1e-6 * max(1.0, load), (load, p["bus_load_percent"])
    assert types.get(RAW_IMU, 0) == 7 * d["imu_transfers_sent"], (types.get(RAW_IMU), d)
    if mode == "timeout":
        assert d["command_timeouts"] >= 6 and abs(d["timed_out_s"] - 0.8) < 0.0081, d
        rows = list(csv.DictReader(open(out + "/signals.csv")))
        low = min(min(float(r[f"rotor{i}_radps"]) for i in range(1, 7)) for r in rows if 3.3 <= float(r["t_s"]) <= 4.0)
        before = min(float(r["rotor1_radps"]) for r in rows if 1.0 <= float(r["t_s"]) <= 3.0)
        assert low < 0.1 * before, (low, before)
        return f"{d['command_timeouts']} ESC timeouts, {d['timed_out_s']:.3f} s timed out, rotors down to {low:.3g} rad/s from {before:.0f}"
    # Every RawIMU answered: 2 RawCommand frames each (6 commands of 14 bits
    # and the CRC), esc.Status from six nodes, NodeStatus and ArmingStatus.
    assert types.get(RAW_COMMAND, 0) >= 2 * d["commands"] > 0, (types.get(RAW_COMMAND), d)
    # Lockstep: one answer a period, none timed out. Realtime (mechanism):
    # answers came, and every one the ESCs took is on the wire.
    if mode == "lockstep":
        assert d["commands"] == cycles and d["command_timeouts"] == 0, (d, cycles)
    else:
        assert 0.4 * cycles <= d["commands"] <= cycles + 1, (d["commands"], cycles)
    assert types.get(ESC_STATUS, 0) > 0 and types.get(NODE_STATUS, 0) > 0 and types.get(ARMING, 0) > 0, types
    assert d["armed_last"] == 255 and d["node_health_worst"] == 0, d
    # The controller asks each of the ten simulated nodes for its GetNodeInfo once.
    assert d["node_info_answered"] == 10, d
    # The reference channel: BENCH_SYNC (0x100) and SETPOINT (0x103) or RATE_SETPOINT (0x104), hilbench.dbc.
    std_ids = {f.arbitration_id for f in frames if not f.is_extended_id}
    assert std_ids <= {0x100, 0x103, 0x104} and 0x100 in std_ids, sorted(hex(i) for i in std_ids)
    assert services > 0, "no GetNodeInfo frame on the bus"
    return (f"{len(ext)} DroneCAN frames read by python-can ({len(types)} message types, {services} service frames), "
            f"{d['commands']} RawCommand for "
            f"{cycles} periods, bus load {p['bus_load_percent']:.1f} % (recomputed from bus.log: {load:.1f} %)")
args = sys.argv[1:]
bench = summary(args[0])
runs = list(zip(args[1::2], args[2::2]))
for out, mode in runs:
    try:
        print(f"ok dronecan {mode}: {check(out, mode)}")
    except Exception as e:  # any failure of the check is this run's verdict
        print(f"bad dronecan {mode}: transfers, bus load or counts wrong: {e!r}")
# Against the bench protocol: the same scenario, but the controller's
# attitude is its own estimate from RawIMU (docs/dronecan.md), so the
# tracking differs; the DroneCAN run must track within a factor of two of
# the bench protocol's (a broken estimate or mapping is far outside it).
for out, mode in runs:
    if mode != "lockstep":
        continue
    a, b = summary(out)["metrics"]["mse_deg2"]["attitude"], bench["metrics"]["mse_deg2"]["attitude"]
    if 0.5 * b <= a <= 2.0 * b:
        print(f"ok dronecan lockstep: attitude MSE {a:.3f} deg^2 against the bench protocol's {b:.3f} (ratio {a / b:.3f})")
    else:
        print(f"bad dronecan lockstep: attitude MSE {a:.3f} deg^2 against the bench protocol's {b:.3f}: outside [0.5, 2]x")
PY
        )
        want=$(( ${#dc_checked[@]} / 2 ))
        for ((i = 0; i < ${#dc_checked[@]}; i += 2)); do [[ ${dc_checked[i+1]} == lockstep ]] && want=$((want + 1)); done
        ((verdicts == want)) || bad "dronecan: the frame check gave $verdicts verdicts for $want (its output is above)"
    fi
    [[ $iface != virtual ]] && proof BenchDroneCan.vehicle "$iface"
    ;;
firmware)
    # Float (firmware, emulated STM32F405) against double (the Linux node's
    # binding in process): the same scenario, the same plant and seeds.
    exe=$1 sc=$2
    # Measured 0.83 deg (roll) on table1_proposed_short (docs/controller.md):
    # the switching law amplifies float rounding near the sliding surface.
    max_diff=${FW_MAX_DIFF_DEG:-1.5}
    # The rerun flies the first 2 s only (CI time): in lockstep its
    # 250 periods must equal the first 250 of the full run, to the byte.
    dir=$(cd "$(dirname "$sc")" && pwd)
    sed "s/^duration_s: .*/duration_s: 2/; s/\[1, 7\]/[1, 2]/g; s#\.\./\.\./#$dir/../../#g" "$sc" >"$work/short2.yaml"
    for i in 1 2; do
        run_sc=$sc; [[ $i == 2 ]] && run_sc=$work/short2.yaml
        "$exe" run "$run_sc" --controller firmware --out "$work/fw$i" --quiet --no-plots >"$work/fw$i.txt" 2>&1
        rc=$?
        if [[ $rc == 0 ]]; then ok "firmware run $i: exit 0 ($(grep -o 'MSE roll/pitch/attitude: [^;]*' "$work/fw$i.txt"))"
        else bad "firmware run $i: exit $rc"; sed 's/^/     /' "$work/fw$i.txt"; fi
        nothing_lost "$work/fw$i" "firmware run $i"
    done
    "$exe" run "$sc" --iface virtual --out "$work/dbl" --quiet --no-plots >"$work/dbl.txt" 2>&1 \
        || { bad "double-precision run in process: exit $?"; cat "$work/dbl.txt"; }
    # One Python for the rerun and the float-against-double checks (each start
    # of the interpreter costs about a second in the VM): one line per check,
    # "ok|bad what", and a last "link IFACE ARPHRD" line for the proof.
    verdicts=0 link=
    while IFS= read -r line; do
        case $line in
            ok\ *) ok "${line#ok }"; verdicts=$((verdicts + 1)) ;;
            bad\ *) bad "${line#bad }"; verdicts=$((verdicts + 1)) ;;
            link\ *) link=${line#link } ;;
            *) echo "     $line" ;;
        esac
    done < <("$py" - "$work/fw1" "$work/fw2" "$work/dbl" "$max_diff" <<'PY' 2>&1
import csv, json, sys
fw1, fw2, dbl, bound = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])

# The rerun flies the first 250 periods again: its outputs must equal the
# first run's, to the byte. The board's compute time rides in STATUS; under
# -icount it depends only on the instructions run, so even it repeats. Frames
# only: each run's board link has its own interface name. Within one answer
# (the controller's frames between two of the bench's), the order bus.log
# shows is the kernel's: slcan hands each chunk of the UART's input to the
# network stack from a workqueue that may run on either CPU, so on a
# multi-core host two frames of one answer can reach the socket swapped
# (their kernel timestamps show it; seen once in 7000 frames with the board
# on the host). So the answers are compared as sets, and the swaps counted.
def canon(path, n):
    out, run, swaps = [], [], 0
    def flush():
        nonlocal run, swaps
        swaps += run != sorted(run, key=lambda x: x.split("#")[0])
        out.extend(sorted(run))
        run = []
    for line in open(path).read().splitlines()[:n]:
        frame = line.split(" ", 2)[2]
        if frame.startswith("11"):
            run.append(frame)
        else:
            flush()
            out.append(frame)
    flush()
    return out, swaps

try:
    n2 = len(open(fw2 + "/bus.log").read().splitlines())
    rows2 = open(fw2 + "/signals.csv").read().splitlines()
    rows1 = open(fw1 + "/signals.csv").read().splitlines()[:len(rows2)]
    (c1, s1), (c2, s2) = canon(fw1 + "/bus.log", n2), canon(fw2 + "/bus.log", n2)
    if n2 > 1000 and c1 == c2 and rows1 == rows2:
        print(f"ok firmware rerun identical over its {len(rows2) - 1} periods: signals.csv and {n2} bus.log payloads, "
              f"STATUS compute times included ({s1} and {s2} answers arrived reordered by the kernel)")
    else:
        first = next((i for i, (x, y) in enumerate(zip(c1, c2)) if x != y), None)
        print(f"bad firmware rerun differs from the first run's first {len(rows2) - 1} periods "
              f"({n2} frames; first payload difference at {first}: "
              f"{c1[first] if first is not None else '-'} against {c2[first] if first is not None else '-'}; "
              f"signals.csv {'equal' if rows1 == rows2 else 'differs'})")
except Exception as e:  # a missing or damaged output is this check's verdict
    print(f"bad firmware rerun: outputs unreadable: {e!r}")

try:
    def rows(d):
        return list(csv.DictReader(open(d + "/signals.csv")))
    a, b = rows(fw1), rows(dbl)
    assert len(a) == len(b) and len(a) > 0, (len(a), len(b))
    diff = {k: max(abs(float(x[k]) - float(y[k])) for x, y in zip(a, b)) for k in ("roll_deg", "pitch_deg")}
    sf, sd = (json.load(open(d + "/summary.json")) for d in (fw1, dbl))
    mf, md = sf["metrics"]["mse_deg2"], sd["metrics"]["mse_deg2"]
    link = sf["link"]
    eb = link["emulated_board"]
    assert sf["controller"]["process"] == "firmware", sf["controller"]
    assert link["driver"] == "slcan" and link["kind"] == "can" and link["arphrd"] == 280, link
    assert link["start"]["state"] == "error-active" and link["end"]["state"] == "error-active", link
    assert eb["icount_shift"] == 3 and eb["virtual_ns_per_instruction"] == 8, eb
    assert 0 < eb["compute_us_mean"] <= eb["compute_us_max"], eb
    assert eb["instructions_per_update_mean"] == eb["compute_us_mean"] * 125, eb
    assert sd["metrics"]["controller_compute_us_max"] == 0  # the Linux node reports none in lockstep
    worst = max(diff.values())
    print(f"float vs double: max |roll diff| {diff['roll_deg']:.3f} deg, max |pitch diff| {diff['pitch_deg']:.3f} deg; "
          f"attitude MSE firmware {mf['attitude']:.3f}, node {md['attitude']:.3f} deg^2; "
          f"emulated compute {eb['compute_us_mean']:.2f} us mean, {eb['compute_us_max']} us max "
          f"({eb['instructions_per_update_mean']:.0f} / {eb['instructions_per_update_max']:.0f} instructions)")
    assert worst <= bound, f"float and double differ by {worst:.3f} deg > {bound}"
    rel = abs(mf["attitude"] - md["attitude"]) / md["attitude"]
    assert rel <= 0.05, f"attitude MSEs differ by {100 * rel:.1f} % (> 5 %)"
    print(f"ok firmware (float) against the node (double): within {bound} deg over the run; link and emulated compute reported")
    print(f"link {link['interface']} {link['arphrd']}")
except Exception as e:
    print(f"bad firmware against the node: {e!r}")
PY
)
    # A Python that died before its verdicts (an import error) fails too.
    ((verdicts == 2)) || bad "firmware: the output checks gave $verdicts verdicts, not 2 (their output is above)"
    # The port-matching tool (docs/real_board.md): the reference against itself
    # is identical; against the double build it finds the first difference.
    cmpr=$(cd "$(dirname "$0")/../.." && pwd)/controller_under_test/firmware/compare-runs
    "$exe" run "$sc" --iface virtual --out "$work/dbl2" --quiet --no-plots >/dev/null 2>&1
    if "$cmpr" "$work/dbl" "$work/dbl2" >"$work/cmp1.txt" && ! "$cmpr" "$work/fw1" "$work/dbl" >"$work/cmp2.txt"; then
        ok "compare-runs: $(cat "$work/cmp1.txt"); against the double build: $(tail -n 1 "$work/cmp2.txt")"
    else bad "compare-runs: $(cat "$work/cmp1.txt" "$work/cmp2.txt")"; fi
    # The firmware's cycle counter, checked against a loop of known length.
    selfcheck=$(grep -ho 'cycle counter self-check: [0-9]* cycles' "$work/fw1.txt" | head -n 1)
    if [[ $selfcheck == *" 26880 cycles" || $selfcheck =~ \ 269[0-9][0-9]\ cycles ]]; then
        ok "firmware $selfcheck for 20000 instructions (168 MHz, 8 ns per instruction: 26880 + the loop's set-up)"
    else bad "firmware cycle-counter self-check: '$selfcheck' (expected about 26880 cycles)"; fi
    read -r iface arphrd <<<"$link"
    [[ -n ${HILBENCH_VCAN_PROOF:-} && ${arphrd:-} == 280 ]] \
        && echo "BenchFirmware.emulated_board iface=$iface arphrd=280 path=${HILBENCH_VCAN_PATH:-unknown}" >>"$HILBENCH_VCAN_PROOF"
    # Other airframes (the scenarios after the first): the firmware reads
    # the airframe from its parameter image and flies it, within the same
    # bound of the node in double.
    for asc in "${@:3}"; do
        an=$(basename "$asc" .yaml)
        "$exe" run "$asc" --controller firmware --out "$work/fw_$an" --quiet --no-plots >"$work/fw_$an.txt" 2>&1
        rc=$?
        "$exe" run "$asc" --iface virtual --out "$work/dbl_$an" --quiet --no-plots >/dev/null 2>&1
        res=$("$py" - "$work/fw_$an" "$work/dbl_$an" "$max_diff" <<'PY' 2>&1
import csv, json, sys
fw, dbl, bound = sys.argv[1], sys.argv[2], float(sys.argv[3])
try:
    a, b = (list(csv.DictReader(open(d + "/signals.csv"))) for d in (fw, dbl))
    sf = json.load(open(fw + "/summary.json"))
    assert len(a) == len(b) > 0, (len(a), len(b))
    worst = max(abs(float(x[k]) - float(y[k])) for x, y in zip(a, b) for k in ("roll_deg", "pitch_deg"))
    n = sf["airframe"]["rotors"]
    assert sf["controller"]["process"] == "firmware" and sf["verdict"] == "pass", (sf["controller"], sf["verdict"])
    assert sum(1 for c in a[0] if c.startswith("motor")) == n
    assert worst <= bound, f"float and double differ by {worst:.3f} deg > {bound}"
    print(f"ok {n} rotors, verdict pass, max |roll/pitch diff| {worst:.3f} deg against the node in double")
except Exception as e:
    print(f"bad {e!r}")
PY
)
        if [[ $rc == 0 && $res == ok\ * ]]; then ok "firmware flies $an: ${res#ok }"
        else bad "firmware on $an: exit $rc: $res"; sed 's/^/     /' "$work/fw_$an.txt"; fi
    done
    ;;
adapters)
    exe=$1 a=$4 b=$5
    declare -A scs=([lockstep]=$2 [realtime]=$3)
    for mode in lockstep realtime; do
        out=$work/ad-$mode
        "$exe" run "${scs[$mode]}" --iface "$a" --node-iface "$b" --mode "$mode" --out "$out" --quiet --no-plots \
            >"$work/ad-$mode.txt" 2>&1
        rc=$?
        if [[ $rc == 0 ]]; then ok "$mode, bench on $a, node on $b: exit 0 ($(grep -o 'MSE roll/pitch/attitude: [^;]*' "$work/ad-$mode.txt"))"
        else bad "$mode on $a/$b: exit $rc"; sed 's/^/     /' "$work/ad-$mode.txt"; fi
        nothing_lost "$out" "$mode on $a/$b"
        if "$py" - "$out/summary.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
l = d["link"]
assert l["kind"] == "can" and l["arphrd"] == 280 and l["driver"] == "kvaser_pci", l
for phase in ("start", "end"):
    p = l[phase]
    assert p["state"] in ("error-active", "error-warning"), p
    for k in ("tx_error_counter", "rx_error_counter", "bitrate_bps", "restart_ms", "bus_off", "restarts"):
        assert k in p, (phase, k)
    assert p["tx_queue_len"] == 10 and p["bitrate_bps"] == 1000000, p
t = l["bench_tx"]
# frames_sent counts from the socket's opening, so it includes the readiness probes.
assert t["frames_refused"] == 0 and t["frames_sent"] >= d["metrics"]["frames_tx"], (t, d["metrics"]["frames_tx"])
print(f"driver {l['driver']} ({l.get('bus_info', '')}), {l['end']['state']}, error counters tx {l['end']['tx_error_counter']} "
      f"rx {l['end']['rx_error_counter']}, bus-off {l['end']['bus_off']}; bench TX waited {t['full_queue_waits']} times "
      f"for a full queue ({t['frames_delayed_by_full_queue']} frames delayed, max {t['max_wait_us']} us)")
PY
        then ok "$mode: summary.json names the driver, the bus state and the error counters"
        else bad "$mode: link block incomplete"; fi
    done
    proof BenchAdapters.sja1000 "$a"
    ;;
statistical_threads)
    # A few seeds of a statistical scenario on two threads and on one: the
    # same decisions and values (and, in the tsan tree, no data race between
    # the runs flown at once).
    #   statistical_threads EXE SCENARIO
    exe=$1 sc=$2
    for j in 1 2; do
        "$exe" run "$sc" --iface virtual --out "$work/st-j$j" --fixed-runs 8 --jobs "$j" --quiet --no-plots >"$work/st-j$j.txt" 2>&1
        rc=$?
        if [[ $rc == 1 && $(json "$work/st-j$j/summary.json" .statistics.runs) == 8 ]]; then ok "--jobs $j: 8 runs, exit 1 (undecided)"
        else bad "--jobs $j: exit $rc"; sed 's/^/     /' "$work/st-j$j.txt"; fi
    done
    strip() { jq -S 'del(.statistics.wall_s, .statistics.run_realtime_factor_p50)' "$1"; }
    if cmp -s <(strip "$work/st-j1/summary.json") <(strip "$work/st-j2/summary.json"); then ok "one thread and two give the same summary"
    else bad "one thread and two differ"; diff <(strip "$work/st-j1/summary.json") <(strip "$work/st-j2/summary.json") | head; fi
    ;;
statistical)
    # A statistical verdict (statistics: block): the decision of each check
    # from its counts, the bound re-computed here from them (an exact
    # Clopper-Pearson bound by bisection on the binomial tail, in Python,
    # independent of the bench's), the early stop, the undecided outcome, the
    # outputs kept, and the same decisions whatever the number of threads.
    #   statistical EXE IFACE SHOWN.yaml NEAR_LIMIT.yaml [IDENTICAL.yaml]
    exe=$1 iface=$2 shown=$3 near=$4 identical=${5:-}
    check_block() {  # summary.json label: each check's bounds recomputed
        "$py" - "$1" <<'PY'
import json, math, sys
d = json.load(open(sys.argv[1]))
st = d["statistics"]
assert abs(st["look_confidence"] - (1 - (1 - st["confidence"]) / st["looks"])) < 1e-15, st["look_confidence"]
assert st["looks"] == math.ceil(st["max_runs"] / st["batch"])
def tail_ge(k, n, p):  # P(X >= k), X ~ Binomial(n, p)
    return sum(math.comb(n, i) * p**i * (1 - p)**(n - i) for i in range(k, n + 1))
def lower(k, n, c):
    if k == 0: return 0.0
    lo, hi = 0.0, 1.0
    for _ in range(80):
        mid = (lo + hi) / 2
        if tail_ge(k, n, mid) < 1 - c: lo = mid
        else: hi = mid
    return lo
def upper(k, n, c):
    if k == n: return 1.0
    return 1 - lower(n - k, n, c)
c, p0 = st["look_confidence"], st["pass_probability"]
for ch in st["checks"]:
    k, n = ch["passes"], ch["runs"]
    lb, ub = lower(k, n, c), upper(k, n, c)
    assert abs(lb - ch["lower_bound"]) < 1e-7 and abs(ub - ch["upper_bound"]) < 1e-7, (ch["name"], lb, ub, ch)
    want = "pass" if lb >= p0 else "fail" if ub < p0 else "undecided"
    assert ch["decision"] == want, (ch["name"], want, ch["decision"])
    assert (ch["decided_at_run"] == n) == (want != "undecided") and (want != "undecided" or n == st["runs"]), ch
    assert len(ch["values"]) == st["runs"], ch["name"]
    print(f"     {ch['name']}: {k} of {n}, lower {lb:.6f} upper {ub:.6f} (bench {ch['lower_bound']:.6f} {ch['upper_bound']:.6f}) -> {want}")
PY
    }
    kept_ok() {  # out label: runs/ holds exactly the kept runs, each a full run agreeing with runs.csv
        "$py" - "$1" <<'PY'
import csv, json, os, sys
out = sys.argv[1]
d = json.load(open(out + "/summary.json"))
st = d["statistics"]
rows = list(csv.DictReader(open(out + "/runs.csv")))
assert len(rows) == st["runs"], (len(rows), st["runs"])
dirs = sorted(os.listdir(out + "/runs"))
assert dirs == [f"{i:04d}" for i in st["kept_runs"]], (dirs, st["kept_runs"])
worst = {c["worst_run"] for c in st["checks"]}
assert worst <= set(st["kept_runs"]), (worst, st["kept_runs"])
assert not d.get("warnings"), d.get("warnings")
for i in st["kept_runs"]:
    r = json.load(open(f"{out}/runs/{i:04d}/summary.json"))
    for f in ("signals.csv", "bus.log", "junit.xml"):
        assert os.path.getsize(f"{out}/runs/{i:04d}/{f}") > 0, (i, f)
    for c in r["checks"]:
        assert float(rows[i][c["name"] + "_value"]) == float(f"{c['value']:.10g}"), (i, c["name"])
print(f"     runs/ holds runs {st['kept_runs']} (worst {sorted(worst)}, {st['failing_runs']} failing), each with its outputs")
PY
    }
    strip_machine() { jq -S 'del(.statistics.wall_s, .statistics.run_realtime_factor_p50)' "$1"; }
    if [[ $iface != virtual ]]; then
        # Over CAN the runs are flown one after another on the interface,
        # each with its outputs; the folders of the runs not kept go.
        out=$work/stat-can
        "$exe" run "$near" --iface "$iface" --out "$out" --fixed-runs 3 --quiet --no-plots >"$work/stat-can.txt" 2>&1
        rc=$?
        got=$(jq -c '[.verdict, .statistics.runs, .controller.process, [.statistics.checks[].decision]]' "$out/summary.json" 2>/dev/null)
        if [[ $rc == 1 && $got == '["undecided",3,"spawn",["undecided","fail","undecided"]]' ]]; then ok "$(basename "$near") on $iface, 3 runs: exit 1, $got"
        else bad "$(basename "$near") on $iface: exit $rc, $got"; sed 's/^/     /' "$work/stat-can.txt"; fi
        if check_block "$out/summary.json"; then ok "on $iface: bounds and decisions follow from the counts"; else bad "on $iface: bounds"; fi
        if kept_ok "$out"; then ok "on $iface: runs/ holds the kept runs only"; else bad "on $iface: kept runs"; fi
        first=$(jq -r '.statistics.kept_runs[0]' "$out/summary.json")
        if grep -q " $iface " "$(printf '%s/runs/%04d/bus.log' "$out" "$first")"; then ok "on $iface: a kept run's bus.log holds its frames on $iface"
        else bad "on $iface: kept run $first has no frames on $iface"; fi
    else
    out=$work/stat-shown
    "$exe" run "$shown" --iface "$iface" --out "$out" --quiet >"$work/stat-shown.txt" 2>&1
    rc=$?
    if [[ $rc == 0 && $(json "$out/summary.json" .verdict) == pass ]]; then ok "$(basename "$shown"): exit 0, verdict pass"
    else bad "$(basename "$shown"): exit $rc"; sed 's/^/     /' "$work/stat-shown.txt"; fi
    if check_block "$out/summary.json"; then ok "$(basename "$shown"): each check's bounds and decision follow from its counts"
    else bad "$(basename "$shown"): bounds or decisions"; fi
    runs=$(json "$out/summary.json" .statistics.runs) max=$(json "$out/summary.json" .statistics.max_runs)
    if ((runs < max)); then ok "$(basename "$shown"): stopped early, every check decided at run $runs of at most $max"
    else bad "$(basename "$shown"): flew $runs of $max runs"; fi
    if kept_ok "$out"; then ok "$(basename "$shown"): kept runs"; else bad "$(basename "$shown"): kept runs"; fi
    # The recomputation catches a bound off by 0.001, and a decision its counts do not give.
    jq '.statistics.checks[1].lower_bound += 0.001' "$out/summary.json" >"$work/planted-bound.json"
    jq '.statistics.checks[1].decision = "undecided"' "$out/summary.json" >"$work/planted-decision.json"
    if ! check_block "$work/planted-bound.json" >/dev/null 2>&1 && ! check_block "$work/planted-decision.json" >/dev/null 2>&1; then
        ok "the recomputation refuses a planted bound and a planted decision"
    else bad "the recomputation accepts a planted bound or decision"; fi

    out=$work/stat-near
    "$exe" run "$near" --iface "$iface" --out "$out" --quiet >"$work/stat-near.txt" 2>&1
    rc=$?
    got=$(jq -c '[.verdict, [.statistics.checks[] | [.decision, .decided_at_run, .as_expected]]]' "$out/summary.json" 2>/dev/null)
    want='["undecided",[["pass",80,true],["fail",20,true],["undecided",-1,false]]]'
    if [[ $rc == 1 && $got == "$want" ]]; then ok "$(basename "$near"): exit 1, $got"
    else bad "$(basename "$near"): exit $rc, $got, expected $want"; sed 's/^/     /' "$work/stat-near.txt"; fi
    if check_block "$out/summary.json"; then ok "$(basename "$near"): bounds and decisions follow from the counts"
    else bad "$(basename "$near"): bounds or decisions"; fi
    if kept_ok "$out"; then ok "$(basename "$near"): kept runs"; else bad "$(basename "$near"): kept runs"; fi
    cases=$(grep -c '<testcase' "$out/junit.xml") failures=$(grep -c '<failure' "$out/junit.xml")
    if [[ $cases == 4 && $failures == 1 ]] && grep -q 'undecided; 9[0-9] of 100 runs passed' "$out/junit.xml"; then
        ok "junit.xml: a test case per check, the undecided one failing with its claim"
    else bad "junit.xml: $cases test cases, $failures failures"; fi
    if grep -q '<svg' "$out/report.html" && [[ $(grep -c 'class="ecdf"' "$out/report.html") == 3 ]]; then
        ok "report.html: each check's distribution"
    else bad "report.html: no distribution per check"; fi
    # The same decisions and stop points on one thread.
    "$exe" run "$near" --iface "$iface" --out "$work/stat-near-1" --jobs 1 --quiet --no-plots >/dev/null 2>&1
    if cmp -s <(strip_machine "$out/summary.json") <(strip_machine "$work/stat-near-1/summary.json") &&
        cmp -s <(cut -d, -f1-12 "$out/runs.csv") <(cut -d, -f1-12 "$work/stat-near-1/runs.csv"); then
        ok "--jobs 1 gives the same decisions, stop points and values as every CPU"
    else bad "--jobs 1 differs"; diff <(strip_machine "$out/summary.json") <(strip_machine "$work/stat-near-1/summary.json") | head; fi
    # One run of the seeds, flown alone, is that row of runs.csv.
    "$exe" run "$near" --iface "$iface" --out "$work/stat-seed31" --seed-run 31 --quiet --no-plots >/dev/null 2>&1
    alone=$(jq -r '.checks[2].value' "$work/stat-seed31/summary.json")
    row=$("$py" -c "import csv,sys; r=list(csv.DictReader(open(sys.argv[1])))[31]; print(r['attitude MSE near its 95th percentile_value'])" "$out/runs.csv")
    if [[ -n $row ]] && "$py" -c "import sys; sys.exit(0 if float(sys.argv[1]) == float(f'{float(sys.argv[2]):.10g}') else 1)" "$row" "$alone"; then
        ok "--seed-run 31 flies run 31 alone: MSE $alone, as in runs.csv"
    else bad "--seed-run 31: $alone against runs.csv's $row"; fi
    "$exe" run "$near" --iface "$iface" --out "$out" --quiet >"$work/stat-again.txt" 2>&1
    rc=$?
    if [[ $rc == 2 ]] && grep -q 'already holds a run' "$work/stat-again.txt"; then ok "an existing output is refused (exit 2)"
    else bad "an existing output: exit $rc"; fi
    # Seeds that vary nothing: every run identical, every claim withheld.
    # The runs' check values are compared here from runs.csv, independently
    # of the bench's own comparison; near_limit's runs are not identical.
    if [[ -n $identical ]]; then
        out=$work/stat-identical
        "$exe" run "$identical" --iface "$iface" --out "$out" --quiet --no-plots >"$work/stat-identical.txt" 2>&1
        rc=$?
        if [[ $rc == 1 ]] && "$py" - "$out" "$work/stat-near/summary.json" <<'PY'
import csv, json, sys
d = json.load(open(sys.argv[1] + "/summary.json"))
st = d["statistics"]
rows = list(csv.DictReader(open(sys.argv[1] + "/runs.csv")))
cols = [c for c in rows[0] if c.endswith("_value")] + ["mse_attitude_deg2", "max_motor_cmd", "cycles"]
assert len(rows) == st["runs"] >= 2 and all(r[c] == rows[0][c] for r in rows for c in cols), "runs.csv rows differ"
assert st["identical_runs"] is True and d["verdict"] == "undecided", (st["identical_runs"], d["verdict"])
assert all(c["decision"] == "withheld" and "withheld" in c["claim"] for c in st["checks"]), st["checks"]
assert "identical" in d["cause"], d["cause"]
near = json.load(open(sys.argv[2]))
assert near["statistics"]["identical_runs"] is False, "near_limit's varied runs reported identical"
print(f"     {st['runs']} runs, every one the same: {d['cause'][:90]}...")
PY
        then ok "$(basename "$identical"): exit 1, the runs identical and every claim withheld"
        else bad "$(basename "$identical"): exit $rc"; sed 's/^/     /' "$work/stat-identical.txt" | head -20; fi
    fi
    fi
    ;;
*) echo "unknown subcommand $cmd"; exit 2 ;;
esac
echo "$passes passed, $fails failed"
((fails == 0 && passes > 0))
