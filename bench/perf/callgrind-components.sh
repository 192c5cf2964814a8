#!/usr/bin/env bash
# Instruction counts of a fixed 30 s in-process run (scenarios/paper/
# table1_proposed.yaml, 3750 periods, --iface virtual), split by component,
# from valgrind --tool=callgrind. Self cost of every function, grouped by
# what it belongs to. Run twice to show the counts repeat.
#   bench/perf/callgrind-components.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
build=${1:-build/default}
out=${2:-$(mktemp -d /tmp/hil-callgrind.XXXXXX)}
root=$(cd "$(dirname "$0")/../.." && pwd)
command -v valgrind >/dev/null || { echo "valgrind is not installed (Debian: valgrind)"; exit 2; }
mkdir -p "$out"
for run in 1 2; do
    rm -rf "$out/run$run"
    # One file per process (%p): the bench forks its log keeper
    # (common/mapped_log.hpp), whose profile would otherwise overwrite the
    # bench's. The bench's is the largest.
    rm -f "$out"/callgrind."$run".*.out
    valgrind --tool=callgrind --callgrind-out-file="$out/callgrind.$run.%p.out" \
        "$build/bench/hilbench" run "$root/scenarios/paper/table1_proposed.yaml" --iface virtual \
        --out "$out/run$run" --quiet --no-plots >/dev/null 2>"$out/valgrind.$run.txt"
    mv "$(ls -S "$out"/callgrind."$run".*.out | head -n 1)" "$out/callgrind.$run.out"
    rm -f "$out"/callgrind."$run".*.out
    callgrind_annotate --inclusive=no --auto=no --threshold=100 "$out/callgrind.$run.out" >"$out/annotate.$run.txt"
done
/usr/bin/python3 - "$out" <<'PY'
import re, sys, json
out = sys.argv[1]
groups = [
    # plant::detail:: is the fixed-length N_Vector (plant_model/src/fixed_nvector.hpp), which does SUNDIALS' vector work.
    ("plant model: CVODE and SUNDIALS", r"libsundials|hilbench::plant::detail::"),
    ("plant model: dynamics, ESC, sensors, disturbances", r"hilbench::plant::"),
    ("controller core (SMC-DOB, PID, mixer)", r"hilbench::controller::"),
    ("controller node (framing, E2E, failsafe glue)", r"hilbench::node::"),
    ("protocol codec and E2E", r"hilbench::can::(encode|decode|e2e|crc|E2E|message|find_message|counter|.*crc8)"),
    ("transport: virtual bus, candump writer", r"hilbench::can::"),
    # exact_format.cpp (signals.csv's numbers) counts as formatting, as to_chars did before it.
    ("bench: runner, faults, report", r"hilbench::bench::(?!format_g9|format_fixed6|\(anonymous namespace\)::(scaled_round|put_digits|digit_count))"),
    ("number formatting and stdio (CSV, bus.log)", r"format_g9|format_fixed6|scaled_round|printf|vfprintf|__printf_fp|_IO_|__mpn|hack_digit|to_chars|__strchrnul|fwrite|fflush|^[?]+:0x[0-9a-f]+ .*libstdc"),
    ("threads and synchronisation", r"pthread|futex|__lll|condition_variable|mutex"),
    ("YAML and JSON (loading, summary)", r"YAML::|nlohmann|yaml"),
    ("Eigen", r"Eigen::"),
    ("libm", r"libm|__sin|__cos|__ieee754|sincos|exp|log|sqrt|pow"),
    ("memory allocation", r"malloc|free|operator new|operator delete|_int_malloc|_int_free|memcpy|memset|memmove"),
]
res = []
for run in (1, 2):
    tot = 0
    sums = {g: 0 for g, _ in groups}
    sums["other"] = 0
    for line in open(f"{out}/annotate.{run}.txt"):
        m = re.match(r"\s*([\d,]+)\s+\(\s*[\d.]+%\)\s+(.*)$", line) or re.match(r"\s*([\d,]+)\s+(\S.*)$", line)
        if not m or "PROGRAM TOTALS" in line:
            continue
        ir = int(m.group(1).replace(",", ""))
        fn = m.group(2)
        if "file:function" in fn:
            continue
        tot += ir
        for g, pat in groups:
            if re.search(pat, fn):
                sums[g] += ir
                break
        else:
            sums["other"] += ir
    total_line = [l for l in open(f"{out}/annotate.{run}.txt") if "PROGRAM TOTALS" in l]
    program = int(re.search(r"([\d,]+)", total_line[0]).group(1).replace(",", "")) if total_line else tot
    res.append((program, sums))
(p1, s1), (p2, s2) = res
print(f"| component | instructions, run 1 | share | run 2 | per period |")
print("|---|---|---|---|---|")
for g in list(s1):
    if s1[g] == 0 and s2[g] == 0:
        continue
    print(f"| {g} | {s1[g]:,} | {100*s1[g]/p1:.1f} % | {s2[g]:,} | {s1[g]/3750:,.0f} |")
print(f"| **total** (program) | {p1:,} | 100 % | {p2:,} | {p1/3750:,.0f} |")
print(f"\nrun-to-run difference of the total: {abs(p1-p2):,} instructions ({100*abs(p1-p2)/p1:.3f} %)")
json.dump({"runs": [{"total": p1, "groups": s1}, {"total": p2, "groups": s2}], "periods": 3750},
          open(f"{out}/callgrind-components.json", "w"), indent=2)
PY
echo "raw: $out/annotate.{1,2}.txt, $out/callgrind-components.json"
