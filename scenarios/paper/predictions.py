#!/usr/bin/env python3
"""The paper-reproduction tables and plots of docs/paper_reproduction.md.

  scenarios/paper/predictions.py [--hilbench EXE] [--work DIR] [--img DIR] [--jobs N] [--no-family]

Every figure is a prediction: the shipped vehicle (paper_calibrated.yaml) was
fitted by scenarios/paper/calibrate.sh to the relay test (stage 1) and to
Table 1's PID MSE (stage 2) on seeds 1-64, and everything here flies seeds
from 1350 on. Each figure is the mean +- sample sd over those seeds, and
beside it the range of the means over a model-form family: the keys that
the relay test cannot pin, set to the other ends of their plausible ranges
(docs/plant_model.md), each member re-fitted by both stages, plus the ends
of stage 1's own interval for the lag. The script also re-runs the
calibration of the shipped vehicle and says whether it gives the same file.

Prints the markdown tables; writes docs/img/table3_k1_calibrated.png and
docs/img/rate_steps_calibrated.png (or into --img). Stdlib only. Exit codes:
0 done, 2 bad input (nothing run), 3 a run or a calibration failed (its log
named).
"""
import argparse
import csv
import json
import math
import os
import re
import statistics as st
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PAPER = os.path.join(ROOT, "scenarios", "paper")
BASE = os.path.join(ROOT, "plant_model", "vehicles", "f550_sensor_path.yaml")
SHIPPED = os.path.join(ROOT, "plant_model", "vehicles", "paper_calibrated.yaml")
PAPER_K1 = {0.2: 10.0205, 0.4: 9.9129, 0.5: 9.1661, 0.6: 9.3796, 0.8: 9.7441}
PAPER_KP, PAPER_D = 0.9675, 0.108
# The model-form family: the other ends of the ranges of docs/plant_model.md.
FAMILY = [
    ("motor 15/22.5 ms", {"motor_time_constant_s": 0.015, "motor_time_constant_down_s": 0.0225}),
    ("motor 40/60 ms", {"motor_time_constant_s": 0.04, "motor_time_constant_down_s": 0.06}),
    ("gyro low-pass 80 Hz", {"gyro_lpf_cutoff_hz": 80.0}),
    ("vibration off", {"vibration_gyro_radps": 0.0, "vibration_ripple_radps_per_cmd": 0.0}),
]


def fail(msg, code=3):
    """Exit 2 for bad input, 3 when a run or a calibration failed."""
    print(f"predictions.py: {msg}", file=sys.stderr)
    sys.exit(code)


def set_keys(text, values):
    """A vehicle file's text with `values` replacing their keys' lines (or appended)."""
    out, seen = [], set()
    for line in text.splitlines():
        key = line.split(":", 1)[0] if ":" in line and not line.startswith((" ", "#")) else None
        if key in values:
            out.append(f"{key}: {values[key]!r}    # model-form family member")
            seen.add(key)
        else:
            out.append(line)
    out += [f"{k}: {v!r}    # model-form family member" for k, v in values.items() if k not in seen]
    return "\n".join(out) + "\n"


def resolve(path, rel_to):
    return path if os.path.isabs(path) else os.path.normpath(os.path.join(os.path.dirname(rel_to), path))


def retarget_scenario(src, dst, vehicle=None, gains=None, scale=None):
    """src with absolute vehicle and gains paths (or the given ones), and its
    angle and rate references scaled by `scale`, written to dst."""
    text = open(src).read()
    v = re.search(r"^vehicle: *(\S+)", text, re.M)
    g = re.search(r"gains: *([^\s,}]+)", text)
    if not v or not g:
        fail(f"{src}: no vehicle or gains line to retarget", 2)
    text = text.replace(v.group(0), "vehicle: " + (vehicle or resolve(v.group(1), src)), 1)
    text = text.replace(g.group(0), "gains: " + (gains or resolve(g.group(1), src)), 1)
    if scale is not None:
        def scaled(m):
            pairs = re.findall(r"\[\s*([-\d.eE+]+)\s*,\s*([-\d.eE+]+)\s*\]", m.group(2))
            return m.group(1) + "[" + ", ".join(f"[{t}, {float(x) * scale:g}]" for t, x in pairs) + "]"
        text = re.sub(r"^(\s+(?:roll_deg|pitch_deg|yaw_rate_dps):\s*)(\[.*\])\s*$", scaled, text, flags=re.M)
    with open(dst, "w") as f:
        f.write(text)


def retarget_sweep(sweep, dst_dir, tag, **kw):
    src = os.path.join(PAPER, sweep + ".yaml")
    text = open(src).read()
    m = re.search(r"^scenario: *(\S+)", text, re.M)
    scen = os.path.join(dst_dir, f"{tag}_scenario.yaml")
    retarget_scenario(resolve(m.group(1), src), scen, **kw)
    out = os.path.join(dst_dir, f"{tag}_sweep.yaml")
    with open(out, "w") as f:
        f.write(text.replace(m.group(0), "scenario: " + scen, 1))
    return out


class Bench:
    def __init__(self, exe, work, jobs):
        self.exe, self.work, self.jobs = exe, work, jobs

    def sweep(self, sweep_file, out, workers):
        if not os.path.exists(os.path.join(out, "sweep_summary.json")):
            with open(out + ".txt", "w") as log:
                rc = subprocess.run([self.exe, "sweep", sweep_file, "--workers", str(workers), "--out", out, "--quiet"],
                                    stdout=log, stderr=subprocess.STDOUT).returncode
            # A sweep whose runs fail their guard checks still measured them.
            if rc not in (0, 1):
                fail(f"hilbench sweep {sweep_file} exited {rc}: {out}.txt")
            # Nothing here reads the bus logs, the bulk of a run's outputs.
            for rd in run_dirs(out):
                if os.path.exists(os.path.join(rd, "bus.log")):
                    os.remove(os.path.join(rd, "bus.log"))
        return out

    def calibrate(self, base, out, work, lag=None):
        if os.path.exists(out):
            return out
        cmd = [os.path.join(PAPER, "calibrate.sh"), "--hilbench", self.exe, "--base", base, "--out", out, "--work", work]
        if lag is not None:
            cmd += ["--lag", repr(lag)]
        with open(out + ".txt", "w") as log:
            if subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode != 0:
                fail(f"calibrate.sh for {base} failed: {out}.txt")
        return out

    def tune(self, kp, d, kc=None, taui=None, taud=None):
        cmd = [self.exe, "tune", "--kp", repr(kp), "--delay", repr(d)]
        if kc is not None:
            cmd += ["--kc", repr(kc), "--taui", repr(taui), "--taud", repr(taud)]
        return json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)


def ms(xs):
    xs = [float(x) for x in xs]
    return (st.mean(xs), st.stdev(xs) if len(xs) > 1 else 0.0, len(xs))


def rows(out):
    return [r for r in csv.DictReader(open(os.path.join(out, "sweep.csv"))) if r["mse_attitude_deg2"] != ""]


def run_dirs(out):
    d = os.path.join(out, "runs")
    return sorted(os.path.join(d, x) for x in os.listdir(d))


def limit_cycle(dirs):
    """Half the peak-to-peak roll rate over the held +30 deg/s (t = 1.2-1.5 s), per run."""
    amps = []
    for d in dirs:
        p = [float(r["p_dps"]) for r in csv.DictReader(open(os.path.join(d, "signals.csv"))) if 1.2 <= float(r["t_s"]) <= 1.5]
        amps.append((max(p) - min(p)) / 2)
    return ms(amps)


def predict(bench, vehicle, d, workers):
    """The held-out figures of one vehicle."""
    os.makedirs(d, exist_ok=True)
    got = {}
    for tag in ["table1_proposed_seeds", "table1_pid_seeds", "table3_k1_sweep", "rate_steps_seeds", "relay_seeds"]:
        sw = retarget_sweep("calibrated/" + tag, d, tag, vehicle=vehicle)
        got[tag] = bench.sweep(sw, os.path.join(d, tag), workers)
    f = {}
    f["proposed"] = ms(r["mse_attitude_deg2"] for r in rows(got["table1_proposed_seeds"]))
    f["pid"] = ms(r["mse_attitude_deg2"] for r in rows(got["table1_pid_seeds"]))
    f["ratio"] = f["pid"][0] / f["proposed"][0]
    f["ripple"] = ms(r["motor_ripple_rms"] for r in rows(got["table1_proposed_seeds"]))
    f["edge"] = ms(r["motor_band_edge_fraction"] for r in rows(got["table1_proposed_seeds"]))
    f["ripple_pid"] = ms(r["motor_ripple_rms"] for r in rows(got["table1_pid_seeds"]))
    k1 = {}
    for r in rows(got["table3_k1_sweep"]):
        k1.setdefault(float(r["K1"]), []).append(r["mse_attitude_deg2"])
    f["k1"] = {k: ms(v) for k, v in sorted(k1.items())}
    f["k1_min"] = min(f["k1"], key=lambda k: f["k1"][k][0])
    f["lc"] = limit_cycle(run_dirs(got["rate_steps_seeds"]))
    f["rate_dir"] = run_dirs(got["rate_steps_seeds"])[0]
    rel = []
    for rd in run_dirs(got["relay_seeds"]):
        a = json.load(open(os.path.join(rd, "summary.json")))["metrics"].get("autotune", {})
        if a.get("state") == "done":
            rel.append((a["Kp"], a["delay_s"], a["period_s"]))
    f["relay_n"] = (len(rel), len(run_dirs(got["relay_seeds"])))
    f["Kp"], f["d"], f["T"] = ms(r[0] for r in rel), ms(r[1] for r in rel), ms(r[2] for r in rel)
    f["relay_inside"] = sum(1 for r in rel if abs(r[0] / PAPER_KP - 1) <= 0.05 and abs(r[1] / PAPER_D - 1) <= 0.15)
    text = open(vehicle).read()
    for key in ["attitude_path_lag_s", "turbulence_sigma_Nm", "motor_time_constant_s", "motor_time_constant_down_s",
                "gyro_lpf_cutoff_hz", "vibration_gyro_radps", "vibration_ripple_radps_per_cmd"]:
        m = re.search(rf"^{key}: *([-\d.eE+]+)", text, re.M)
        f[key] = float(m.group(1)) if m else 0.0
    m = re.search(r"attitude_path_lag_s: identified, within the seed noise over \[([\d.eE+-]+), ([\d.eE+-]+)\]", text)
    f["lag_interval"] = (float(m.group(1)), float(m.group(2))) if m else None
    return f


def fmt(m, p=2):
    return f"{m[0]:.{p}f} ± {m[1]:.{p}f}"


def span(vals, p=2):
    return f"{min(vals):.{p}f} – {max(vals):.{p}f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--hilbench", default=os.path.join(ROOT, "build", "default", "bench", "hilbench"))
    ap.add_argument("--work", help="folder for every run (reused when it holds them); default a new one under /tmp")
    ap.add_argument("--img", default=os.path.join(ROOT, "docs", "img"), help="where the two plots go")
    ap.add_argument("--jobs", type=int, default=2, help="calibrations and sweeps at once (default 2)")
    ap.add_argument("--no-family", action="store_true", help="the shipped vehicle only")
    a = ap.parse_args()
    if not os.access(a.hilbench, os.X_OK):
        fail(f"{a.hilbench} is not an executable (build first: ./hil setup)", 2)
    if not os.path.isdir(a.img):
        fail(f"--img {a.img}: no such folder", 2)
    if a.jobs < 1:
        fail("--jobs must be at least 1", 2)
    work = a.work or subprocess.run(["mktemp", "-d", "/tmp/hil-predictions.XXXXXX"], capture_output=True, text=True,
                                     check=True).stdout.strip()
    os.makedirs(work, exist_ok=True)
    bench = Bench(a.hilbench, work, a.jobs)

    # The shipped vehicle, and whether calibrate.sh still writes it.
    nominal_dir = os.path.join(work, "nominal")
    os.makedirs(nominal_dir, exist_ok=True)
    refit = bench.calibrate(BASE, os.path.join(nominal_dir, "refit.yaml"), os.path.join(nominal_dir, "refit_cal"))
    same = open(refit).read() == open(SHIPPED).read()

    def member(item):
        name, values = item
        d = os.path.join(work, re.sub(r"[^a-z0-9]+", "_", name.lower()).strip("_"))
        os.makedirs(d, exist_ok=True)
        if "lag" in values:
            base, lag = BASE, values["lag"]
        else:
            base, lag = os.path.join(d, "base.yaml"), None
            with open(base, "w") as fb:
                fb.write(set_keys(open(BASE).read(), values))
        vehicle = bench.calibrate(base, os.path.join(d, "vehicle.yaml"), os.path.join(d, "cal"), lag)
        return name, predict(bench, vehicle, os.path.join(d, "predict"), 1)

    nominal = predict(bench, SHIPPED, os.path.join(nominal_dir, "predict"), a.jobs)
    family = []
    if not a.no_family:
        items = list(FAMILY)
        if nominal["lag_interval"]:
            lo, hi = nominal["lag_interval"]
            items += [(f"lag {lo * 1e3:.1f} ms (its interval's low end)", {"lag": lo}),
                      (f"lag {hi * 1e3:.1f} ms (its interval's high end)", {"lag": hi})]
        with ThreadPoolExecutor(max_workers=a.jobs) as pool:
            family = list(pool.map(member, items))

    # Before calibration (f550.yaml, no sensor path) and the other readings.
    extra = {}
    for tag in ["before/table1_proposed_seeds", "before/table1_pid_seeds", "before/table3_k1_sweep",
                "before/table1_proposed_seeds_normalised", "before/table1_pid_seeds_normalised",
                "calibrated/table1_proposed_seeds_normalised", "calibrated/table1_pid_seeds_normalised"]:
        sw = retarget_sweep(tag, nominal_dir, tag.replace("/", "_"))
        extra[tag] = bench.sweep(sw, os.path.join(nominal_dir, tag.replace("/", "_")), a.jobs)
    eq23 = bench.sweep(retarget_sweep("calibrated/table1_proposed_seeds", nominal_dir, "eq23",
                                      gains=os.path.join(ROOT, "controller_under_test", "gains", "eq23_smc_dob_pid.yaml")),
                       os.path.join(nominal_dir, "eq23"), a.jobs)
    scaled = {}
    for k in [0.5, 1.5]:
        sw = retarget_sweep("calibrated/table1_proposed_seeds", nominal_dir, f"scale_{k}", scale=k)
        scaled[k] = ms(r["mse_attitude_deg2"] for r in rows(bench.sweep(sw, os.path.join(nominal_dir, f"scale_{k}"), a.jobs)))
    scaled[1.0] = nominal["proposed"]
    scaled_pid = {}
    for k in [0.5, 1.5]:
        sw = retarget_sweep("calibrated/table1_pid_seeds", nominal_dir, f"scale_pid_{k}", scale=k)
        scaled_pid[k] = ms(r["mse_attitude_deg2"] for r in rows(bench.sweep(sw, os.path.join(nominal_dir, f"scale_pid_{k}"), a.jobs)))
    scaled_pid[1.0] = nominal["pid"]
    mse = lambda tag: ms(r["mse_attitude_deg2"] for r in rows(extra[tag]))
    bk1 = {}
    for r in rows(extra["before/table3_k1_sweep"]):
        bk1.setdefault(float(r["K1"]), []).append(r["mse_attitude_deg2"])
    bk1 = {k: ms(v) for k, v in sorted(bk1.items())}

    fam = [f for _, f in family]
    allf = [nominal] + fam
    rng = lambda key, p=2: span([f[key][0] for f in allf], p) if fam else "–"
    n_seeds = nominal["proposed"][2]

    print(f"The shipped vehicle, re-calibrated by scenarios/paper/calibrate.sh now: "
          f"{'the same file, byte for byte' if same else 'A DIFFERENT FILE: ' + refit}.")
    print()
    print(f"| quantity | paper | before calibration (f550.yaml) | calibrated, {n_seeds} unseen seeds (mean ± sd) | "
          f"model-form family ({len(allf)} members): range of the means |")
    print("|---|---|---|---|---|")
    pb, qb = mse("before/table1_proposed_seeds"), mse("before/table1_pid_seeds")
    print(f"| Table 1 MSE, proposed (deg², t = 1–30 s) | 9.17 | {fmt(pb)} | {fmt(nominal['proposed'])} | {rng('proposed')} |")
    print(f"| Table 1 MSE, PID (deg²) — stage 2's target, on other seeds | 21.42 | {fmt(qb)} | {fmt(nominal['pid'])} | {rng('pid')} |")
    ratios = [f["ratio"] for f in allf]
    print(f"| Table 1 ratio PID / proposed (of the means) | 2.34 | {qb[0] / pb[0]:.2f} | {nominal['ratio']:.2f} | "
          f"{span(ratios) if fam else '–'} |")
    for k in sorted(nominal["k1"]):
        vals = [f["k1"][k][0] for f in allf]
        print(f"| Table 3 MSE at K1 = {k} (deg²) | {PAPER_K1[k]} | {fmt(bk1[k])} | {fmt(nominal['k1'][k])} | "
              f"{span(vals) if fam else '–'} |")
    mins = sorted({f["k1_min"] for f in allf})
    print(f"| Table 3 minimum at K1 | 0.5 | {min(bk1, key=lambda k: bk1[k][0])} | {nominal['k1_min']} | "
          f"{', '.join(str(m) for m in mins) if fam else '–'} |")
    print(f"| Figs. 3–5 roll-rate limit cycle, half peak-to-peak (deg/s) | \"perfectly tracking\" | – | {fmt(nominal['lc'], 1)} | "
          f"{rng('lc', 1)} |")
    print(f"| motor ripple RMS, proposed (ESC units per period) | – | – | {fmt(nominal['ripple'], 4)} | {rng('ripple', 4)} |")
    print(f"| motor samples at the band's edges, proposed | – | – | {fmt(nominal['edge'], 3)} | {rng('edge', 3)} |")
    print(f"| motor ripple RMS, PID | – | – | {fmt(nominal['ripple_pid'], 4)} | {rng('ripple_pid', 4)} |")
    n, total = nominal["relay_n"]
    print(f"| relay test Kp ({total} unseen seeds; {n} completed) | 0.9675 | – | {fmt(nominal['Kp'], 4)} | {rng('Kp', 4)} |")
    print(f"| relay test d (s) | 0.108 | – | {fmt(nominal['d'], 4)} | {rng('d', 4)} |")
    print(f"| relay test period (s) | 2.26 (implied) | – | {fmt(nominal['T'], 3)} | {rng('T', 3)} |")
    print()
    print(f"{nominal['relay_inside']} of {total} relay runs fall within 5 % (Kp) and 15 % (d) of the paper's.")
    print()
    print("The family, member by member (each re-fitted by both stages; the lag's interval ends by stage 2 alone):")
    print()
    print("| member | motor up/down (ms) | gyro LPF (Hz) | vibration (rad/s, per cmd) | lag (ms) | sigma (N·m) | "
          "proposed | PID | ratio | Table 3 min | limit cycle (deg/s) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, f in [("shipped (nominal)", nominal)] + family:
        print(f"| {name} | {f['motor_time_constant_s'] * 1e3:g}/{f['motor_time_constant_down_s'] * 1e3:g} | "
              f"{f['gyro_lpf_cutoff_hz']:g} | {f['vibration_gyro_radps']:g}, {f['vibration_ripple_radps_per_cmd']:g} | "
              f"{f['attitude_path_lag_s'] * 1e3:.1f} | {f['turbulence_sigma_Nm']:.4f} | {fmt(f['proposed'])} | {fmt(f['pid'])} | "
              f"{f['ratio']:.2f} | {f['k1_min']} | {fmt(f['lc'], 1)} |")
    print()
    print("The reference profile (the paper gives no step sizes): every angle and rate reference scaled, "
          f"calibrated vehicle, {n_seeds} unseen seeds:")
    print()
    print("| reference scale | proposed MSE (deg²) | PID MSE (deg²) |")
    print("|---|---|---|")
    for k in sorted(scaled):
        print(f"| {k:g}× | {fmt(scaled[k])} | {fmt(scaled_pid[k])} |")
    print()
    m_paper = bench.tune(PAPER_KP, PAPER_D, 3.61, 0.2, 0.0019)
    m_bench = bench.tune(nominal["Kp"][0], nominal["d"][0], 3.61, 0.2, 0.0019)
    e23 = ms(r["mse_attitude_deg2"] for r in rows(eq23))
    print("The outer loop (ideal PID on G(s) = Kp e^(-ds)/s; `hilbench tune`):")
    print()
    print("| outer PID | Kc | tauI (s) | tauD (s) | phase margin on the paper's model | on the bench's identified model | "
          f"Table 1 proposed MSE, calibrated ({n_seeds} seeds) |")
    print("|---|---|---|---|---|---|---|")
    g = m_paper["given"]
    print(f"| Table 2 as printed | {g['Kc']:g} | {g['tauI_s']:g} | {g['tauD_s']:g} | {g['phase_margin_deg']:.1f}° | "
          f"{m_bench['given']['phase_margin_deg']:.1f}° | {fmt(nominal['proposed'])} |")
    print(f"| eq. (23), beta 4, paper's model (eq23_smc_dob_pid.yaml) | {m_paper['Kc']:.4g} | {m_paper['tauI_s']:.4g} | "
          f"{m_paper['tauD_s']:.4g} | {m_paper['phase_margin_deg']:.1f}° | "
          f"{bench.tune(nominal['Kp'][0], nominal['d'][0], m_paper['Kc'], m_paper['tauI_s'], m_paper['tauD_s'])['given']['phase_margin_deg']:.1f}° | "
          f"{fmt(e23)} |")
    print()
    print("Both readings of Table 2's gains (gain_units: si | normalised), Table 1:")
    print()
    print("| | paper | before, SI | before, normalised | calibrated, SI | calibrated, normalised |")
    print("|---|---|---|---|---|---|")
    pbn, qbn = mse("before/table1_proposed_seeds_normalised"), mse("before/table1_pid_seeds_normalised")
    pcn, qcn = mse("calibrated/table1_proposed_seeds_normalised"), mse("calibrated/table1_pid_seeds_normalised")
    pc, qc = nominal["proposed"], nominal["pid"]
    print(f"| proposed MSE (deg²) | 9.17 | {fmt(pb)} | {fmt(pbn)} | {fmt(pc)} | {fmt(pcn)} |")
    print(f"| PID MSE (deg²) | 21.42 | {fmt(qb)} | {fmt(qbn)} | {fmt(qc)} | {fmt(qcn)} |")
    print(f"| ratio PID / proposed | 2.34 | {qb[0] / pb[0]:.2f} | {qbn[0] / pbn[0]:.2f} | {qc[0] / pc[0]:.2f} | {qcn[0] / pcn[0]:.2f} |")

    # Table 3: the calibrated mean +- sd, the family's band, the paper.
    dat = os.path.join(work, "k1.dat")
    with open(dat, "w") as fd:
        for k in sorted(nominal["k1"]):
            vals = [f["k1"][k][0] for f in allf]
            fd.write(f"{k} {PAPER_K1[k]} {nominal['k1'][k][0]} {nominal['k1'][k][1]} {min(vals)} {max(vals)}\n")
    gp = f"""set terminal pngcairo size 800,500
set output '{a.img}/table3_k1_calibrated.png'
set title 'Table 3: attitude MSE against K1, calibrated vehicle ({n_seeds} unseen seeds)'
set xlabel 'K1 (N·m)'; set ylabel 'attitude MSE (deg^2), t = 1-30 s'; set grid; set key top left
set xrange [0.1:0.9]
plot '{dat}' u 1:5:6 w filledcurves fc rgb '#dde6f5' t 'model-form family: range of the means', \\
     '' u 1:2 w lp pt 7 lc rgb 'black' t 'paper (flight)', \\
     '' u 1:3:4 w yerrorlines pt 9 lc rgb '#1f4e9c' t 'calibrated vehicle, mean ± sd'
"""
    subprocess.run(["gnuplot"], input=gp.encode(), check=True)
    d0 = nominal["rate_dir"]
    gp = f"""set terminal pngcairo size 900,500
set output '{a.img}/rate_steps_calibrated.png'
set title 'Figs. 3-5 on the calibrated vehicle: body-rate steps ({os.path.basename(d0)})'
set xlabel 't (s)'; set ylabel 'deg/s'; set grid; set datafile separator ','
plot '{d0}/signals.csv' u 1:'roll_rate_ref_dps' w l lw 2 t 'p*', '' u 1:'p_dps' w l t 'p', \\
     '' u 1:'pitch_rate_ref_dps' w l lw 2 t 'q*', '' u 1:'q_dps' w l t 'q', \\
     '' u 1:'yaw_rate_ref_dps' w l lw 2 t 'r*', '' u 1:'r_dps' w l t 'r'
"""
    subprocess.run(["gnuplot"], input=gp.encode(), check=True)
    print(f"\n(plots: {a.img}/table3_k1_calibrated.png, {a.img}/rate_steps_calibrated.png; runs in {work})")


if __name__ == "__main__":
    main()
