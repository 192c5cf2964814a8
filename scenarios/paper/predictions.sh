#!/usr/bin/env bash
# The paper-reproduction table of docs/paper_reproduction.md ("Calibrated
# plant: held-out predictions"), regenerated: every sweep in
# scenarios/paper/before/ (f550.yaml) and scenarios/paper/calibrated/
# (paper_calibrated.yaml), 8 turbulence/sensor seeds each, in process.
# Prints the markdown table and writes the plots to docs/img.
#
#   scenarios/paper/predictions.sh [HILBENCH] [OUT_DIR]
#
# Nothing here is fitted: the vehicle was fitted to the relay test alone
# (hilbench calibrate), and these runs only read what comes out.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
exe=${1:-$root/build/default/bench/hilbench}
out=${2:-$(mktemp -d /tmp/hil-predictions.XXXXXX)}
mkdir -p "$out"
sweeps=(before/table1_proposed_seeds before/table1_pid_seeds before/table3_k1_sweep
        calibrated/table1_proposed_seeds calibrated/table1_pid_seeds calibrated/table3_k1_sweep
        calibrated/rate_steps_seeds calibrated/table1_turbulence_fit
        before/table1_proposed_seeds_normalised before/table1_pid_seeds_normalised
        calibrated/table1_proposed_seeds_normalised calibrated/table1_pid_seeds_normalised
        calibrated/relay_seeds)
for s in "${sweeps[@]}"; do
    d=$out/${s//\//_}
    [[ -f $d/sweep_summary.json ]] && continue
    # A sweep whose runs fail their guard checks still measured them: exit 1 is fine.
    "$exe" sweep "$root/scenarios/paper/$s.yaml" --workers "${HIL_JOBS:-2}" --out "$d" --quiet >"$d.txt" 2>&1 || [[ $? == 1 ]]
done
[[ -f $out/rate_before/summary.json ]] || "$exe" run "$root/scenarios/paper/rate_steps.yaml" --iface virtual \
    --out "$out/rate_before" --quiet --no-plots >/dev/null || true
python3 - "$out" "$root/docs/img" <<'PY'
import csv, json, math, os, statistics as st, subprocess, sys
out, img = sys.argv[1], sys.argv[2]
def summ(name): return json.load(open(f"{out}/{name}/sweep_summary.json"))
def runs(name):
    rows = list(csv.DictReader(open(f"{out}/{name}/sweep.csv")))
    return [r for r in rows if r["mse_attitude_deg2"] != ""]
def ms(xs):
    xs = [float(x) for x in xs]
    return (st.mean(xs), st.stdev(xs) if len(xs) > 1 else 0.0, len(xs))
def fmt(m): return f"{m[0]:.2f} ± {m[1]:.2f}"
def fmt3(m): return f"{m[0]:.4f} ± {m[1]:.4f}"
def mse(name): return ms(r["mse_attitude_deg2"] for r in runs(name))
def col(name, key): return ms(r[key] for r in runs(name))
# Limit cycle of the rate steps: half the peak-to-peak roll rate over the
# held +30 deg/s (t = 1.2-1.5 s), per run.
def limit_cycle(dirs):
    amps = []
    for d in dirs:
        p = [float(r["p_dps"]) for r in csv.DictReader(open(f"{d}/signals.csv")) if 1.2 <= float(r["t_s"]) <= 1.5]
        amps.append((max(p) - min(p)) / 2)
    return ms(amps)
rate_dirs = sorted(f"{out}/calibrated_rate_steps_seeds/runs/{d}" for d in os.listdir(f"{out}/calibrated_rate_steps_seeds/runs"))
lc_cal, lc_before = limit_cycle(rate_dirs), limit_cycle([f"{out}/rate_before"])
pb, pc = mse("before_table1_proposed_seeds"), mse("calibrated_table1_proposed_seeds")
qb, qc = mse("before_table1_pid_seeds"), mse("calibrated_table1_pid_seeds")
def k1(name):
    res = {}
    for r in runs(name): res.setdefault(float(r["K1"]), []).append(r["mse_attitude_deg2"])
    return {k: ms(v) for k, v in sorted(res.items())}
kb, kc = k1("before_table3_k1_sweep"), k1("calibrated_table3_k1_sweep")
argmin = lambda d: min(d, key=lambda k: d[k][0])
paper_k1 = {0.2: 10.0205, 0.4: 9.9129, 0.5: 9.1661, 0.6: 9.3796, 0.8: 9.7441}
print("| quantity | paper | bench before calibration (f550.yaml) | bench after (paper_calibrated.yaml) |")
print("|---|---|---|---|")
print(f"| Table 1 MSE, proposed (deg², t = 1–30 s) | 9.17 | {fmt(pb)} | {fmt(pc)} |")
print(f"| Table 1 MSE, PID (deg²) | 21.42 | {fmt(qb)} | {fmt(qc)} |")
print(f"| Table 1 ratio PID / proposed (of the means) | 2.34 | {qb[0]/pb[0]:.2f} | {qc[0]/pc[0]:.2f} |")
for k in sorted(kc):
    print(f"| Table 3 MSE at K1 = {k} (deg²) | {paper_k1[k]} | {fmt(kb[k])} | {fmt(kc[k])} |")
print(f"| Table 3 minimum at K1 | 0.5 | {argmin(kb)} | {argmin(kc)} |")
print(f"| Figs. 3–5 roll-rate limit cycle, half peak-to-peak (deg/s) | \"perfectly tracking\" | {lc_before[0]:.1f} (deterministic, 1 run) | {fmt(lc_cal)} |")
print(f"| motor ripple RMS, proposed (ESC units per period) | – | {fmt3(col('before_table1_proposed_seeds','motor_ripple_rms'))} | {fmt3(col('calibrated_table1_proposed_seeds','motor_ripple_rms'))} |")
print(f"| motor samples at the band's edges, proposed | – | {fmt3(col('before_table1_proposed_seeds','motor_band_edge_fraction'))} | {fmt3(col('calibrated_table1_proposed_seeds','motor_band_edge_fraction'))} |")
print(f"| motor ripple RMS, PID | – | {fmt3(col('before_table1_pid_seeds','motor_ripple_rms'))} | {fmt3(col('calibrated_table1_pid_seeds','motor_ripple_rms'))} |")
print("")
print("Stage 2 (turbulence sigma on roll and pitch against Table 1's proposed MSE, 8 seeds each):")
t = {}
for r in runs("calibrated_table1_turbulence_fit"): t.setdefault(float(r["sigma_Nm"]), []).append(r["mse_attitude_deg2"])
for s_, v in sorted(t.items()): print(f"- sigma {s_} N·m: {fmt(ms(v))} deg²")
print("")
rel = []
for d in sorted(os.listdir(f"{out}/calibrated_relay_seeds/runs")):
    a = json.load(open(f"{out}/calibrated_relay_seeds/runs/{d}/summary.json"))["metrics"].get("autotune", {})
    if a.get("state") == "done": rel.append((a["Kp"], a["delay_s"], a["period_s"]))
kp, dl, pr = ms(r[0] for r in rel), ms(r[1] for r in rel), ms(r[2] for r in rel)
inside = sum(1 for r in rel if abs(r[0] / 0.9675 - 1) <= 0.05 and abs(r[1] / 0.108 - 1) <= 0.15)
print(f"The fitted relay test over {len(rel)} vibration seeds (the fit used seed 1): Kp {kp[0]:.4f} ± {kp[1]:.4f}, "
      f"d {dl[0]:.4f} ± {dl[1]:.4f} s, period {pr[0]:.3f} ± {pr[1]:.3f} s; {inside} of {len(rel)} within 5 % / 15 % of the paper's.")
print("")
print("Both readings of Table 2's gains (gain_units: si | normalised), Table 1 over 8 seeds:")
print("")
print("| | paper | before, SI | before, normalised | calibrated, SI | calibrated, normalised |")
print("|---|---|---|---|---|---|")
pbn, qbn = mse("before_table1_proposed_seeds_normalised"), mse("before_table1_pid_seeds_normalised")
pcn, qcn = mse("calibrated_table1_proposed_seeds_normalised"), mse("calibrated_table1_pid_seeds_normalised")
print(f"| proposed MSE (deg²) | 9.17 | {fmt(pb)} | {fmt(pbn)} | {fmt(pc)} | {fmt(pcn)} |")
print(f"| PID MSE (deg²) | 21.42 | {fmt(qb)} | {fmt(qbn)} | {fmt(qc)} | {fmt(qcn)} |")
print(f"| ratio PID / proposed | 2.34 | {qb[0]/pb[0]:.2f} | {qbn[0]/pbn[0]:.2f} | {qc[0]/pc[0]:.2f} | {qcn[0]/pcn[0]:.2f} |")
rip = lambda n: fmt3(col(n, 'motor_ripple_rms'))
edge = lambda n: fmt3(col(n, 'motor_band_edge_fraction'))
print(f"| proposed motor ripple RMS (ESC units) | – | {rip('before_table1_proposed_seeds')} | {rip('before_table1_proposed_seeds_normalised')} | {rip('calibrated_table1_proposed_seeds')} | {rip('calibrated_table1_proposed_seeds_normalised')} |")
print(f"| proposed samples at the band's edges | – | {edge('before_table1_proposed_seeds')} | {edge('before_table1_proposed_seeds_normalised')} | {edge('calibrated_table1_proposed_seeds')} | {edge('calibrated_table1_proposed_seeds_normalised')} |")
print(f"| PID motor ripple RMS (ESC units) | – | {rip('before_table1_pid_seeds')} | {rip('before_table1_pid_seeds_normalised')} | {rip('calibrated_table1_pid_seeds')} | {rip('calibrated_table1_pid_seeds_normalised')} |")
print(f"| PID samples at the band's edges | – | {edge('before_table1_pid_seeds')} | {edge('before_table1_pid_seeds_normalised')} | {edge('calibrated_table1_pid_seeds')} | {edge('calibrated_table1_pid_seeds_normalised')} |")
# K1 plot with +-sd bars, both vehicles and the paper.
with open(f"{out}/k1.dat", "w") as f:
    for k in sorted(kc): f.write(f"{k} {paper_k1[k]} {kb[k][0]} {kb[k][1]} {kc[k][0]} {kc[k][1]}\n")
gp = f"""set terminal pngcairo size 800,500
set output '{img}/table3_k1_calibrated.png'
set title 'Table 3: attitude MSE against K1 (mean ± sd over 8 seeds)'
set xlabel 'K1 (N·m)'; set ylabel 'attitude MSE (deg^2), t = 1-30 s'; set grid; set key top left
set xrange [0.1:0.9]
plot '{out}/k1.dat' u 1:2 w lp pt 7 t 'paper (flight)', \\
     '' u ($1-0.01):3:4 w yerrorlines pt 5 t 'bench before calibration', \\
     '' u ($1+0.01):5:6 w yerrorlines pt 9 t 'bench, calibrated vehicle'
"""
subprocess.run(["gnuplot"], input=gp.encode(), check=True)
d0 = rate_dirs[0]
gp = f"""set terminal pngcairo size 900,500
set output '{img}/rate_steps_calibrated.png'
set title 'Figs. 3-5 on the calibrated vehicle: body-rate steps (seed {os.path.basename(d0)})'
set xlabel 't (s)'; set ylabel 'deg/s'; set grid; set datafile separator ','
plot '{d0}/signals.csv' u 1:'roll_rate_ref_dps' w l lw 2 t 'p*', '' u 1:'p_dps' w l t 'p', \\
     '' u 1:'pitch_rate_ref_dps' w l lw 2 t 'q*', '' u 1:'q_dps' w l t 'q', \\
     '' u 1:'yaw_rate_ref_dps' w l lw 2 t 'r*', '' u 1:'r_dps' w l t 'r'
"""
subprocess.run(["gnuplot"], input=gp.encode(), check=True)
print(f"\n(plots: {img}/table3_k1_calibrated.png, {img}/rate_steps_calibrated.png; runs in {out})")
PY
