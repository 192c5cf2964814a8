#!/usr/bin/env python3
"""Table 1 proposed over seeds at two plant tolerances: is the distribution
of the attitude MSE converged at the default rtol, where no single
trajectory is? Prints each tolerance's mean ± sd and the paired difference
(mean ± its standard error).

  tolerance_seeds.py HILBENCH [--seeds N] [--first-seed S] [--rtol A B]

Seeds follow a sweep's monte_carlo convention: the k-th run's seed key j
gets first + k + 1000003 j (the three Dryden disturbances, then the sensors).
"""
import argparse, json, os, re, statistics, subprocess, sys, tempfile

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
ap = argparse.ArgumentParser()
ap.add_argument("hilbench")
ap.add_argument("--seeds", type=int, default=16)
ap.add_argument("--first-seed", type=int, default=2000)
ap.add_argument("--rtol", nargs=2, default=["1e-6", "1e-12"])
a = ap.parse_args()
if a.seeds < 2:
    sys.exit("tolerance_seeds.py: --seeds must be at least 2")
src_path = os.path.join(root, "scenarios/paper/table1_proposed.yaml")
src = open(src_path).read().replace("../../", root + "/")
keys = [r"(dryden.*?seed: )1350", r"(dryden.*?seed: )1351", r"(dryden.*?seed: )1352", r"(sensors:.*?seed: )11"]
work = tempfile.mkdtemp(prefix="hil-tolseeds.")
res = {r: [] for r in a.rtol}
for k in range(a.seeds):
    s = src
    for j, pat in enumerate(keys):
        s, n = re.subn(pat, lambda m: m.group(1) + str(a.first_seed + k + 1000003 * j), s, count=1)
        if n != 1:
            sys.exit(f"tolerance_seeds.py: {src_path} no longer has seed key {j} where this script expects it")
    p = os.path.join(work, f"seed{k}.yaml")
    open(p, "w").write(s)
    for r in a.rtol:
        out = os.path.join(work, f"out_{r}_{k}")
        rc = subprocess.run([a.hilbench, "run", p, "--iface", "virtual", "--plant-rtol", r, "--out", out, "--quiet",
                             "--no-plots"], stdout=subprocess.DEVNULL).returncode
        if rc > 1:
            sys.exit(f"tolerance_seeds.py: run {k} at rtol {r} failed (exit {rc}), outputs in {out}")
        res[r].append(json.load(open(os.path.join(out, "summary.json")))["metrics"]["mse_deg2"]["attitude"])
for r, v in res.items():
    print(f"rtol {r}: attitude MSE {statistics.mean(v):.3f} ± {statistics.stdev(v):.3f} deg^2 over {len(v)} seeds")
d = [x - y for x, y in zip(res[a.rtol[0]], res[a.rtol[1]])]
print(f"paired difference {a.rtol[0]} - {a.rtol[1]}: {statistics.mean(d):.3f} ± {statistics.stdev(d) / len(d) ** 0.5:.3f} "
      f"deg^2 (mean ± standard error; sd {statistics.stdev(d):.3f})")
subprocess.run(["rm", "-rf", work])
