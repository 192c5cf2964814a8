#!/usr/bin/env bash
# Bounded libFuzzer runs of every harness (./hil test runs this in CI).
#   run-fuzzers.sh BUILD_DIR SECONDS_EACH PARALLEL REPORT_DIR
# Each harness fuzzes for SECONDS_EACH from a copy of its seed corpus (the
# repository's corpus is never modified), PARALLEL at a time. The report
# (REPORT_DIR/fuzz-report.md and .json) lists executions, corpus growth and
# findings per harness. A crash, leak or timeout fails the run; its input is
# kept in REPORT_DIR/<harness>/ to be added to tests/fuzz/regressions/<harness>/
# with the fix.
set -u
build=${1:?usage: run-fuzzers.sh BUILD_DIR SECONDS PARALLEL REPORT_DIR}
secs=${2:-60}
par=${3:-2}
report=${4:?report dir}
here=$(cd "$(dirname "$0")" && pwd)
harnesses=(${HIL_FUZZ_ONLY:-frame_decoder candump_reader vehicle_loader gains_loader scenario_loader})
mkdir -p "$report"

run_one() {
    local name=$1 exe=$build/tests/fuzz/fuzz_$1 dir=$report/$1
    mkdir -p "$dir/corpus" "$dir/artifacts"
    cp -r "$here/corpus/$name/." "$dir/corpus/"
    local seeds
    seeds=$(find "$dir/corpus" -type f | wc -l)
    # -timeout: one input taking > 10 s is a hang; -rss_limit_mb: a blow-up.
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
        "$exe" "$dir/corpus" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
        -print_final_stats=1 -artifact_prefix="$dir/artifacts/" >"$dir/log.txt" 2>&1
    local rc=$? execs findings
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$dir/log.txt" | grep -o '[0-9]*$' | tail -n 1)
    findings=$(find "$dir/artifacts" -type f | wc -l)
    echo "$name $rc ${execs:-0} $seeds $(find "$dir/corpus" -type f | wc -l) $findings" >"$dir/result"
}

pids=()
for h in "${harnesses[@]}"; do
    [[ -x $build/tests/fuzz/fuzz_$h ]] || { echo "run-fuzzers: $build/tests/fuzz/fuzz_$h not built (preset asan)"; exit 2; }
    run_one "$h" &
    pids+=($!)
    if ((${#pids[@]} >= par)); then wait "${pids[0]}"; pids=("${pids[@]:1}"); fi
done
wait

fail=0
{
    echo "| harness | seconds | executions | seed inputs | corpus after | findings | result |"
    echo "|---|---|---|---|---|---|---|"
} >"$report/fuzz-report.md"
echo "[" >"$report/fuzz-report.json"
first=1
for h in "${harnesses[@]}"; do
    read -r name rc execs seeds after findings <"$report/$h/result"
    verdict=clean
    if [[ $rc != 0 || $findings != 0 ]]; then
        verdict="FAILED (exit $rc; see $report/$h/log.txt)"
        fail=1
    fi
    echo "| $name | $secs | $execs | $seeds | $after | $findings | $verdict |" >>"$report/fuzz-report.md"
    ((first)) || echo "," >>"$report/fuzz-report.json"
    first=0
    printf '{"harness":"%s","seconds":%s,"executions":%s,"seed_inputs":%s,"corpus_after":%s,"findings":%s,"exit":%s}' \
        "$name" "$secs" "$execs" "$seeds" "$after" "$findings" "$rc" >>"$report/fuzz-report.json"
done
echo "]" >>"$report/fuzz-report.json"
cat "$report/fuzz-report.md"
if ((fail)); then
    for h in "${harnesses[@]}"; do
        if [[ -n $(find "$report/$h/artifacts" -type f) ]]; then
            echo "--- $h: last lines of its log"
            tail -n 30 "$report/$h/log.txt"
        fi
    done
fi
exit "$fail"
