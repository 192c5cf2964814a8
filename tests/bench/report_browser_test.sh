#!/usr/bin/env bash
# report.html in a real browser: headless Chromium loads a run's
# report from disk, its DOM must hold the verdict table (one row per check
# in summary.json), every plot as an embedded image, the fault timeline (one
# bar per injected fault), the bus statistics and the latency histogram, and
# the screenshot must not be blank. A --no-plots run's report must still
# have the tables and say why it has no plots. A sweep's sweep_report.html
# must hold a row per run, the per-value table of each parameter, and its
# MSE plot.
#
# A DroneCAN run's report must show summary.json's dronecan block and head
# its latency histogram with what DroneCAN measures; at 1280 px the run
# report (its fault timeline included) must fit the page's width.
#
#   report_browser_test.sh HILBENCH SCENARIO SWEEP DRONECAN_SCENARIO [SCREENSHOT_COPY]
#
# REPORT_BROWSER_RENDER=0 (./hil test's ASan stage): the same DOM checks on
# the files themselves, without Chromium and its screenshots. The reports
# carry no scripts (checked below), so the DOM Chromium renders is the
# file's; what that stage is for is the bench's report and plot code under
# the sanitizers, and the native stage renders the same HTML in Chromium.
set -uo pipefail
exe=$1 sc=$2 sweep=$3 dc=$4 copy=${5:-}
py=/usr/bin/python3
work=$(mktemp -d /tmp/hil-report.XXXXXX)
trap 'rm -rf "$work"' EXIT
fails=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fails=$((fails + 1)); }

render=${REPORT_BROWSER_RENDER:-1}
browser=$(command -v chromium || true)
[[ $render == 0 || -n $browser ]] || { bad "chromium is not installed (Debian package chromium; ./hil setup installs it)"; exit 1; }
# Chromium wants a writable home and no sandbox as root; nothing here reaches the network.
export HOME=$work/home
mkdir -p "$HOME"
chrome() { "$browser" --headless=new --no-sandbox --disable-gpu --hide-scrollbars --no-first-run \
    --user-data-dir="$work/profile" "$@" 2>>"$work/chromium.log"; }

"$exe" run "$sc" --iface virtual --out "$work/run" --quiet >"$work/run.txt" 2>&1
"$exe" run "$sc" --iface virtual --out "$work/noplots" --quiet --no-plots >"$work/noplots.txt" 2>&1
"$exe" sweep "$sweep" --iface virtual --workers 2 --out "$work/sweep" --quiet >"$work/sweep.txt" 2>&1
"$exe" run "$dc" --iface virtual --out "$work/dronecan" --quiet --no-plots >"$work/dronecan.txt" 2>&1
[[ -s $work/sweep/sweep_report.html ]] && ok "sweep: sweep_report.html written" || bad "sweep: no sweep_report.html"
for d in run noplots; do
    [[ -s $work/$d/report.html ]] && ok "$d: report.html written ($(stat -c %s "$work/$d/report.html") bytes)" \
        || bad "$d: no report.html"
done
# Self-contained, and so the DOM a browser builds is the file's own (which
# REPORT_BROWSER_RENDER=0 relies on).
for f in run/report.html noplots/report.html sweep/sweep_report.html; do
    if grep -Eiq '<script|src="https?:|href="https?:|@import' "$work/$f"; then
        bad "$f refers to the network or runs scripts"
    else ok "$f is self-contained: no scripts, no http(s) references"; fi
done

if [[ $render == 0 ]]; then
    cp "$work/run/report.html" "$work/dom.html"
    cp "$work/noplots/report.html" "$work/dom_noplots.html"
    cp "$work/sweep/sweep_report.html" "$work/dom_sweep.html"
    cp "$work/dronecan/report.html" "$work/dom_dronecan.html"
    ok "REPORT_BROWSER_RENDER=0: the DOM checks read the files; no Chromium, no screenshots"
else
    chrome --dump-dom "file://$work/run/report.html" >"$work/dom.html"
    chrome --dump-dom "file://$work/noplots/report.html" >"$work/dom_noplots.html"
    chrome --window-size=1200,4000 --screenshot="$work/shot.png" "file://$work/run/report.html" >/dev/null
    chrome --dump-dom "file://$work/sweep/sweep_report.html" >"$work/dom_sweep.html"
    # The report in a 1280 px frame: the page must not be wider than it.
    # The report has no scripts; this wrapper page measures it.
    cat >"$work/measure.html" <<HTML
<html><body style="margin:0"><iframe id="f" src="file://$work/run/report.html" style="width:1280px;height:900px;border:0"></iframe>
<script>document.getElementById('f').onload = function () {
  var d = document.getElementById('f').contentDocument, t = d.getElementById('fault-timeline').getBoundingClientRect();
  document.body.setAttribute('data-widths', d.documentElement.scrollWidth + ' ' + d.documentElement.clientWidth + ' ' + Math.ceil(t.right));
};</script></body></html>
HTML
    chrome --allow-file-access-from-files --virtual-time-budget=5000 --dump-dom "file://$work/measure.html" >"$work/measure.txt"
    read -r sw cw tr < <(grep -o 'data-widths="[^"]*"' "$work/measure.txt" | grep -o '[0-9 ]*' | tr -s ' ')
    if [[ -n ${sw:-} && $sw -le $cw && $tr -le $cw ]]; then
        ok "at 1280 px the report is $sw px wide and its fault timeline ends at $tr px: within the page"
    else bad "at 1280 px the report is ${sw:-?} px wide (page ${cw:-?} px), the fault timeline ends at ${tr:-?} px"; fi
    chrome --window-size=1100,1400 --screenshot="$work/shot_sweep.png" "file://$work/sweep/sweep_report.html" >/dev/null
    chrome --dump-dom "file://$work/dronecan/report.html" >"$work/dom_dronecan.html"
fi

"$py" - "$work" "$render" <<'PY'
import json, sys
from html.parser import HTMLParser
work = sys.argv[1]
render = sys.argv[2] != "0"
fails = 0
def check(cond, what):
    global fails
    print(("ok   " if cond else "FAIL ") + what)
    fails += 0 if cond else 1

class Dom(HTMLParser):
    """The elements of the DOM Chromium rendered: by id, and the table rows of each table."""
    def __init__(self):
        super().__init__()
        self.ids, self.rows, self.stack, self.fault_bars, self.imgs = {}, {}, [], 0, {}
    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids[a["id"]] = tag
        if tag == "table":
            self.stack.append(a.get("id", ""))
        if tag == "tr" and self.stack:
            self.rows[self.stack[-1]] = self.rows.get(self.stack[-1], 0) + 1
        if tag == "rect" and a.get("class") == "fault":
            self.fault_bars += 1
        if tag == "img" and "id" in a:
            self.imgs[a["id"]] = a.get("src", "")
    def handle_endtag(self, tag):
        if tag == "table" and self.stack:
            self.stack.pop()

for name, dom_file, plots in (("with plots", "dom.html", True), ("--no-plots", "dom_noplots.html", False)):
    summary = json.load(open(f"{work}/{'run' if plots else 'noplots'}/summary.json"))
    d = Dom()
    d.feed(open(f"{work}/{dom_file}").read())
    checks = len(summary["checks"])
    check(d.ids.get("verdict-table") == "table" and d.rows.get("verdict-table", 0) == checks + 1,
          f"{name}: verdict table with a row for each of the {checks} checks ({d.rows.get('verdict-table', 0) - 1} rows)")
    for el in ("verdict", "metrics", "bus-stats", "latency-histogram", "fault-timeline", "plots", "plant-solver"):
        check(el in d.ids, f"{name}: #{el} is in the DOM ({d.ids.get(el, 'missing')})")
    faults = len(summary.get("injected_faults", []))
    check(d.fault_bars == faults, f"{name}: the fault timeline has {d.fault_bars} bars for {faults} injected faults")
    bins = len(summary["metrics"]["latency_histogram"])
    check(d.rows.get("latency-histogram", 0) == bins + 1, f"{name}: latency histogram with {bins} bins")
    names = ["roll", "pitch", "yaw_rate", "rates", "motors", "disturbance"]
    if plots:
        for p in names:
            src = d.imgs.get("plot-" + p, "")
            check(src.startswith("data:image/png;base64,") and len(src) > 5000, f"{name}: plot-{p} embedded ({len(src)} characters)")
    else:
        check(not d.imgs and "plots-note" in d.ids, f"{name}: no plot images, and the note says why")

dc = json.load(open(f"{work}/dronecan/summary.json"))["protocol"]["dronecan"]
d = Dom()
text = open(f"{work}/dom_dronecan.html").read()
d.feed(text)
check(d.rows.get("dronecan", 0) == len(dc), f"DroneCAN run: the dronecan table has a row for each of summary.json's {len(dc)} fields ({d.rows.get('dronecan', 0)})")
for key in ("imu_transfers_lost", "command_rate_hz", "command_timeouts", "timed_out_s", "frames_refused", "node_health_worst", "node_info_answered"):
    check(key not in dc or f"({key})" in text, f"DroneCAN run: {key} shown")
check("RawIMU sent to the esc.RawCommand back" in text and "SYNC sent" not in text,
      "DroneCAN run: the latency histogram is headed by what DroneCAN measures")

sw = json.load(open(f"{work}/sweep/sweep_summary.json"))
d = Dom()
d.feed(open(f"{work}/dom_sweep.html").read())
check(d.rows.get("runs-table", 0) == sw["runs"] + 1, f"sweep: a row for each of its {sw['runs']} runs")
for name, rows in sw["per_parameter"].items():
    check(d.rows.get("parameter-" + name, 0) == len(rows) + 1, f"sweep: {name} table with its {len(rows)} values")
    src = d.imgs.get("plot-sweep-" + name, "")
    check(src.startswith("data:image/png;base64,") and len(src) > 5000, f"sweep: MSE against {name} plotted and embedded")

from PIL import Image
for shot in ("shot.png", "shot_sweep.png") if render else ():
    img = Image.open(f"{work}/{shot}").convert("RGB")
    w, h = img.size
    small = img.resize((w // 4, h // 4))
    px = list(small.getdata())
    nonwhite = sum(1 for r, g, b in px if r + g + b < 720) / len(px)
    colours = len(set(px))
    check(nonwhite > 0.05 and colours > 50,
          f"{shot} {w}x{h} is not blank: {100 * nonwhite:.1f} % of it not white, {colours} distinct colours")
sys.exit(1 if fails else 0)
PY
rc=$?
((rc == 0)) || fails=$((fails + 1))
if [[ -n $copy && $fails == 0 && $render != 0 ]]; then cp "$work/shot.png" "$copy" && ok "screenshot copied to $copy"; fi
if ((fails)); then
    echo "report browser test: $fails failure(s)"
    [[ -f $work/chromium.log ]] && sed 's/^/  chromium: /' "$work/chromium.log" | grep -v dbus | tail -5
    exit 1
fi
echo "report browser test: all passed"
