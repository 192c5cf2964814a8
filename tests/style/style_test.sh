#!/usr/bin/env bash
# The structure rules: no function in the project's C++ (every library
# folder and the tests) longer than 80 lines, no include cycle between the
# units (a .cpp and its header) of a folder. First the checker is shown to
# fail on a tree that breaks each rule, on a 92-line function whose digit
# separators (1'000) once hid its braces from it, and on one whose raw
# string holds unbalanced braces.
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/long" "$tmp/cycle" "$tmp/sep"
{ echo "int f(int x) {"; for i in $(seq 90); do echo "    x += $i;"; done; echo "    return x;"; echo "}"; } >"$tmp/long/a.cpp"
{ echo "long f(long x) {"; echo "    if (x > 999'999'999LL) { x = 0x7F'FF; }"; for i in $(seq 88); do echo "    x += $i;"; done
  echo "    return x + u8'a' + L'b';"; echo "}"; echo "int g() { return 1; }"; } >"$tmp/sep/a.cpp"
mkdir -p "$tmp/raw"
{ echo "const char* f() {"; echo '    const char* j = R"({"a": {"b": [)";'; echo '    const char* k = R"x(}}) )" {)x";'
  for i in $(seq 87); do echo "    (void)$i;"; done; echo "    return j;"; echo "}"; echo "int g() { return 1; }"; } >"$tmp/raw/a.cpp"
printf '#include "b.hpp"\n' >"$tmp/cycle/a.hpp"
printf '#include "a.hpp"\n' >"$tmp/cycle/b.hpp"
fails=0
# Debian's interpreter: a python3 earlier in PATH may be a wrapper (pyenv's
# shims cost 0.45 s a start here).
py=/usr/bin/python3
[[ -x $py ]] || py=python3
if "$py" "$here/function_length.py" 80 "$tmp/long" >/dev/null; then echo "FAIL checker accepted a 92-line function"; fails=1
else echo "ok   checker refuses a 92-line function"; fi
if "$py" "$here/function_length.py" 80 "$tmp/sep" | grep -q 'a.cpp:1: function of 92 lines'; then
    echo "ok   checker counts a function with digit separators and prefixed char literals (92 lines)"
else echo "FAIL checker lost a function with digit separators: $("$py" "$here/function_length.py" 80 "$tmp/sep" 2>&1 | head -3)"; fails=1; fi
if "$py" "$here/function_length.py" 80 "$tmp/raw" | grep -q 'a.cpp:1: function of 92 lines'; then
    echo "ok   checker counts a function whose raw strings hold unbalanced braces (92 lines)"
else echo "FAIL checker lost a function with raw strings: $("$py" "$here/function_length.py" 80 "$tmp/raw" 2>&1 | head -3)"; fails=1; fi
if "$py" "$here/function_length.py" 80 "$tmp/cycle" >/dev/null; then echo "FAIL checker accepted an include cycle"; fails=1
else echo "ok   checker refuses an include cycle"; fi
# Every C++ folder of the project (each is one library target, or the tests).
"$py" "$here/function_length.py" 80 "$root/bench" "$root/can_protocol" "$root/common" "$root/plant_model" \
    "$root/controller_under_test" "$root/tests" || fails=1
# Layering: the runner's entry point (runner.hpp) sits above the loop and the
# link report; no header of bench/src includes it (they take RunOptions from
# run_options.hpp). Shown to catch a planted header first.
up_includes() { grep -rl --include='*.hpp' '#include "hilbench/bench/runner.hpp"' "$1" 2>/dev/null; }
mkdir -p "$tmp/up"; printf '#include "hilbench/bench/runner.hpp"\n' >"$tmp/up/loop.hpp"
if [[ -n $(up_includes "$tmp/up") ]]; then echo "ok   checker finds a header that includes runner.hpp"
else echo "FAIL checker missed a header that includes runner.hpp"; fails=1; fi
if [[ -n $(up_includes "$root/bench/src") ]]; then echo "FAIL headers of bench/src include runner.hpp: $(up_includes "$root/bench/src" | tr '\n' ' ')"; fails=1
else echo "ok   no header of bench/src includes runner.hpp"; fi
# bench/src in rooms, in layers: the top (scenario, run record, fields, the
# CLI) includes no room; a room includes the top and the rooms before it in
# report < run < sweep < tools. Shown to catch a planted upward include first.
rooms_up() {  # bench/src-like folder -> the includes that point up, one a line
    local order=(report run sweep tools) i j f
    for f in "$1"/*.cpp "$1"/*.hpp; do
        [[ -f $f ]] && grep -Ho '#include "\(report\|run\|sweep\|tools\)/[^"]*"' "$f"
    done
    for ((i = 0; i < ${#order[@]}; i++)); do
        for ((j = i + 1; j < ${#order[@]}; j++)); do
            for f in "$1/${order[i]}"/*; do
                [[ -f $f ]] && grep -Ho "#include \"${order[j]}/[^\"]*\"" "$f"
            done
        done
    done
}
mkdir -p "$tmp/rooms/report" "$tmp/rooms/run"
printf '#include "run/run_loop.hpp"\n' >"$tmp/rooms/report/summary.hpp"
printf '#include "report/summary.hpp"\n' >"$tmp/rooms/run/run_loop.hpp"
if [[ $(rooms_up "$tmp/rooms") == *report/summary.hpp:*run/run_loop.hpp* && $(rooms_up "$tmp/rooms" | wc -l) == 1 ]]; then
    echo "ok   checker finds a room that includes a later one (and passes one that includes an earlier one)"
else echo "FAIL checker missed or misjudged a room include: $(rooms_up "$tmp/rooms" | tr '\n' ' ')"; fails=1; fi
if [[ -n $(rooms_up "$root/bench/src") ]]; then echo "FAIL includes of bench/src point up a layer: $(rooms_up "$root/bench/src" | tr '\n' ' ')"; fails=1
else echo "ok   no include of bench/src points up a layer (top < report < run < sweep < tools)"; fi
exit $fails
