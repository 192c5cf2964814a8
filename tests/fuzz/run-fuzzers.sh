#!/usr/bin/env bash
# Bounded libFuzzer runs of every harness.
#   run-fuzzers.sh BUILD_DIR BUDGET PARALLEL REPORT_DIR
# BUDGET is either "seed:S" -- the reproducible campaign ./hil test runs in
# CI: libFuzzer's -seed=S and a fixed number of executions per harness
# (-runs, the table below), so a CI verdict depends only on the code under
# test, never on how fast the machine was -- or a number of seconds per
# harness with a fresh random seed (./hil fuzz SECONDS, open-ended).
# Each harness starts from a copy of its seed corpus (the repository's
# corpus is never modified), PARALLEL at a time. The report
# (REPORT_DIR/fuzz-report.md and .json) lists executions, corpus growth and
# findings per harness. A crash, leak or timeout fails the run; its input is
# kept in REPORT_DIR/<harness>/ to be added to tests/fuzz/regressions/<harness>/
# with the fix. A slow unit or a timeout is a statement about time, which a
# busy machine can make alone (a 92-byte input has "taken" 16 s in the
# campaign and 0.13 s when run again), so each is run again once, alone,
# with the same 10 s limit: only one that fails or is slow again is a
# finding; the others are listed as not reproduced, in
# REPORT_DIR/<harness>/not-reproduced/.
set -u
build=${1:?usage: run-fuzzers.sh BUILD_DIR SECONDS PARALLEL REPORT_DIR}
budget=${2:-seed:1}
par=${3:-2}
report=${4:?report dir}
here=$(cd "$(dirname "$0")" && pwd)
harnesses=(${HIL_FUZZ_ONLY:-frame_decoder dronecan board_input candump_reader vehicle_loader gains_loader scenario_loader})
mkdir -p "$report"

# Executions per harness for the reproducible campaign: 2-10 s each under
# ASan on a 2-core machine, the campaign about 30 s two at a time
# (docs/reliability.md); depth is ./hil fuzz's.
declare -A ci_runs=([frame_decoder]=400000 [dronecan]=300000 [board_input]=100000 [candump_reader]=30000 [vehicle_loader]=40000 [gains_loader]=40000
                    [scenario_loader]=15000)
if [[ $budget == seed:* ]]; then
    seed=${budget#seed:}
    secs=reproducible
else
    secs=$budget
fi

# The sanitizers' settings for the campaign and for each input run again
# (shared with ./hil's ASan stage).
# shellcheck source=../sanitizer-options.sh
source "$(dirname "$(readlink -f "$0")")/../sanitizer-options.sh"
sanitizer_env=("${hilbench_sanitizer_env[@]}")

# One campaign of harness $1 in $2 (a fresh copy of the seed corpus); sets
# rc and execs. Slow units and timeouts are then run again alone (see the top):
# those that pass within the limit move to not-reproduced/; not_repro_timeout
# says whether a timeout was among them (the campaign stopped there).
campaign() {
    local name=$1 dir=$2 exe=$build/tests/fuzz/fuzz_$1 limit art t0 t rrc
    rm -rf "$dir/corpus" "$dir/artifacts"
    mkdir -p "$dir/corpus" "$dir/artifacts"
    cp -r "$here/corpus/$name/." "$dir/corpus/"
    if [[ $secs == reproducible ]]; then
        # One process, a fixed seed and a fixed count: the same inputs in the
        # same order on every machine. -max_total_time is only a backstop.
        limit=(-seed="$seed" -runs="${ci_runs[$name]}" -max_total_time=600)
    else
        limit=(-max_total_time="$secs")
    fi
    # -timeout: one input taking > 10 s is a hang; -rss_limit_mb: a blow-up.
    env "${sanitizer_env[@]}" "$exe" "$dir/corpus" "${limit[@]}" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
        -print_final_stats=1 -artifact_prefix="$dir/artifacts/" >"$dir/log.txt" 2>&1
    rc=$?
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$dir/log.txt" | grep -o '[0-9]*$' | tail -n 1)
    not_repro_timeout=0
    for art in "$dir/artifacts"/slow-unit-* "$dir/artifacts"/timeout-*; do
        [[ -f $art ]] || continue
        t0=$EPOCHREALTIME
        env "${sanitizer_env[@]}" "$exe" -timeout=10 -rss_limit_mb=2048 "$art" >"$art.rerun.txt" 2>&1
        rrc=$?
        t=$(awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN{printf "%.2f", b - a}')
        if ((rrc == 0)) && awk -v t="$t" 'BEGIN{exit !(t < 10)}'; then
            mkdir -p "$dir/not-reproduced"
            mv "$art" "$art.rerun.txt" "$dir/not-reproduced/"
            echo "${art##*/} ran again in $t s" >>"$dir/not-reproduced/summary.txt"
            [[ ${art##*/} == timeout-* ]] && not_repro_timeout=1
        else
            echo "${art##*/} again: exit $rrc after $t s" >>"$dir/log.txt"
        fi
    done
}

run_one() {
    local name=$1 dir=$report/$1 seeds findings rc execs not_repro_timeout
    rm -rf "$dir/not-reproduced"
    campaign "$name" "$dir"
    # A timeout that does not happen again ended the campaign early for a
    # reason that was not the code's: the same campaign once more (the same
    # inputs in the same order); its verdict is the harness's.
    if ((not_repro_timeout)) && [[ -z $(find "$dir/artifacts" -type f ! -name '*.rerun.txt') ]]; then
        echo "campaign run again: a timeout in the first did not reproduce" >>"$dir/not-reproduced/summary.txt"
        mv "$dir/log.txt" "$dir/not-reproduced/first-campaign-log.txt"
        campaign "$name" "$dir"
    fi
    seeds=$(find "$here/corpus/$name" -type f | wc -l)
    findings=$(find "$dir/artifacts" -type f ! -name '*.rerun.txt' | wc -l)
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
    echo "| harness | budget | executions | seed inputs | corpus after | findings | result |"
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
    elif [[ -f $report/$h/not-reproduced/summary.txt ]]; then
        verdict="clean ($(grep -c ' ran again in ' "$report/$h/not-reproduced/summary.txt") input(s) slow or timed out in the campaign, not when run alone: $(tr '\n' ';' <"$report/$h/not-reproduced/summary.txt" | sed 's/;$//; s/;/; /g'))"
    fi
    b=$secs
    [[ $secs == reproducible ]] && b="seed $seed, ${ci_runs[$name]} runs"
    echo "| $name | $b | $execs | $seeds | $after | $findings | $verdict |" >>"$report/fuzz-report.md"
    ((first)) || echo "," >>"$report/fuzz-report.json"
    first=0
    printf '{"harness":"%s","budget":"%s","executions":%s,"seed_inputs":%s,"corpus_after":%s,"findings":%s,"exit":%s}' \
        "$name" "$b" "$execs" "$seeds" "$after" "$findings" "$rc" >>"$report/fuzz-report.json"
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
