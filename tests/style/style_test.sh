#!/usr/bin/env bash
# The structure rules: no function in bench/src, can_protocol/src or
# controller_under_test/node/src longer than 80 lines, no include cycle
# inside a folder. First the checker is shown to fail on a tree that breaks
# each rule, and on a long function whose digit separators (1'000) once hid
# its braces from it.
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/long" "$tmp/cycle" "$tmp/sep"
{ echo "int f(int x) {"; for i in $(seq 90); do echo "    x += $i;"; done; echo "    return x;"; echo "}"; } >"$tmp/long/a.cpp"
{ echo "long f(long x) {"; echo "    if (x > 999'999'999LL) { x = 0x7F'FF; }"; for i in $(seq 90); do echo "    x += $i;"; done
  echo "    return x + u8'a' + L'b';"; echo "}"; echo "int g() { return 1; }"; } >"$tmp/sep/a.cpp"
printf '#include "b.hpp"\n' >"$tmp/cycle/a.hpp"
printf '#include "a.hpp"\n' >"$tmp/cycle/b.hpp"
fails=0
# Debian's interpreter: a python3 earlier in PATH may be a wrapper (pyenv's
# shims cost 0.45 s a start here).
py=/usr/bin/python3
[[ -x $py ]] || py=python3
if "$py" "$here/function_length.py" 80 "$tmp/long" >/dev/null; then echo "FAIL checker accepted a 92-line function"; fails=1
else echo "ok   checker refuses a 92-line function"; fi
if "$py" "$here/function_length.py" 80 "$tmp/sep" | grep -q 'a.cpp:1: function of 94 lines'; then
    echo "ok   checker counts a function with digit separators and prefixed char literals (94 lines)"
else echo "FAIL checker lost a function with digit separators: $("$py" "$here/function_length.py" 80 "$tmp/sep" 2>&1 | head -3)"; fails=1; fi
if "$py" "$here/function_length.py" 80 "$tmp/cycle" >/dev/null; then echo "FAIL checker accepted an include cycle"; fails=1
else echo "ok   checker refuses an include cycle"; fi
"$py" "$here/function_length.py" 80 "$root/bench/src" "$root/can_protocol/src" "$root/controller_under_test/node/src" || fails=1
# Layering: the runner's entry point (runner.hpp) sits above the loop and the
# link report; no header of bench/src includes it (they take RunOptions from
# run_options.hpp). Shown to catch a planted header first.
up_includes() { grep -l '#include "hilbench/bench/runner.hpp"' "$1"/*.hpp 2>/dev/null; }
mkdir -p "$tmp/up"; printf '#include "hilbench/bench/runner.hpp"\n' >"$tmp/up/loop.hpp"
if [[ -n $(up_includes "$tmp/up") ]]; then echo "ok   checker finds a header that includes runner.hpp"
else echo "FAIL checker missed a header that includes runner.hpp"; fails=1; fi
if [[ -n $(up_includes "$root/bench/src") ]]; then echo "FAIL headers of bench/src include runner.hpp: $(up_includes "$root/bench/src" | tr '\n' ' ')"; fails=1
else echo "ok   no header of bench/src includes runner.hpp"; fi
exit $fails
