# The sanitizers' run-time settings, sourced by ./hil (its ASan+UBSan stage)
# and tests/fuzz/run-fuzzers.sh (each campaign, and each input run again):
# leaks are errors, the first report ends the process, UBSan prints where.
# shellcheck disable=SC2034 # used by the scripts that source this file
hilbench_sanitizer_env=(ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1)
