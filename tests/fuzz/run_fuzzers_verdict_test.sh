#!/usr/bin/env bash
# tests/fuzz/run-fuzzers.sh's verdicts, with stand-in harnesses that act as
# libFuzzer does (an artifact in -artifact_prefix, its exit status), so each
# case is exact and fast: a slow unit or a timeout that does not happen
# again when run alone is not a finding (a stalled machine, not the code);
# one that does, and any crash, is.
set -u
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fails=$((fails + 1)); }

# fake BEHAVIOUR: a harness that, as a campaign (first argument a corpus
# directory), leaves the artifact BEHAVIOUR names and exits as libFuzzer
# would; run on one input, it exits with $RERUN_RC.
fake() {
    local dir=$tmp/$1/tests/fuzz
    mkdir -p "$dir"
    cat >"$dir/fuzz_candump_reader" <<SH
#!/usr/bin/env bash
if [[ -d \$1 ]]; then
    prefix=; for a in "\$@"; do [[ \$a == -artifact_prefix=* ]] && prefix=\${a#-artifact_prefix=}; done
    n=\$(cat "$tmp/$1.count" 2>/dev/null || echo 0); echo \$((n + 1)) >"$tmp/$1.count"
    echo "stat::number_of_executed_units: 30000"
    case $1 in
        slow) echo x >"\${prefix}slow-unit-1"; exit 0 ;;
        timeout) if ((n == 0)); then echo x >"\${prefix}timeout-1"; exit 70; fi; exit 0 ;;
        crash) echo x >"\${prefix}crash-1"; exit 1 ;;
        clean) exit 0 ;;
    esac
fi
exit \${RERUN_RC:-0}
SH
    chmod +x "$dir/fuzz_candump_reader"
    echo "$tmp/$1"
}

verdict() {  # build_dir: the candump_reader row's result column
    HIL_FUZZ_ONLY=candump_reader bash "$here/run-fuzzers.sh" "$1" seed:1 1 "$1/report" >"$1/out.txt" 2>&1
    echo "exit $? $(grep '^| candump_reader' "$1/report/fuzz-report.md" | awk -F'|' '{print $7 "|" $8}')"
}

r=$(verdict "$(fake clean)")
[[ $r == "exit 0  0 | clean " ]] && ok "clean campaign: $r" || bad "clean campaign: $r"

r=$(verdict "$(fake slow)")
[[ $r == "exit 0  0 | clean (1 input(s) slow or timed out in the campaign, not when run alone: slow-unit-1 ran again in "* ]] \
    && ok "slow unit that does not happen again: $r" || bad "slow unit not reproduced: $r"

r=$(RERUN_RC=1 verdict "$(fake slow)")
[[ $r == "exit 1  1 | FAILED"* ]] && ok "slow unit that fails again: $r" || bad "slow unit reproduced: $r"

r=$(verdict "$(fake timeout)")
runs=$(cat "$tmp/timeout.count")
[[ $r == "exit 0  0 | clean (1 input(s) "*"timeout-1 ran again in "*"; campaign run again"* && $runs == 2 ]] \
    && ok "timeout that does not happen again: the campaign run once more ($runs campaigns): $r" \
    || bad "timeout not reproduced: $r ($runs campaigns)"

rm -f "$tmp/timeout.count"
r=$(RERUN_RC=70 verdict "$(fake timeout)")
runs=$(cat "$tmp/timeout.count")
[[ $r == "exit 1  1 | FAILED"* && $runs == 1 ]] && ok "timeout that happens again: $r" || bad "timeout reproduced: $r ($runs campaigns)"

r=$(verdict "$(fake crash)")
[[ $r == "exit 1  1 | FAILED"* ]] && ok "crash: $r" || bad "crash: $r"

exit $((fails > 0))
