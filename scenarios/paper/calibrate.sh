#!/usr/bin/env bash
# The staged calibration of the paper's vehicle (docs/paper_reproduction.md):
#
#   stage 1: attitude_path_lag_s, the one key the relay test pins, fitted to
#            the relay test's G(jw1) and period (paper section 4.2) over 32
#            vibration seeds; Kp and d are what it gives, checked afterwards.
#   stage 2: turbulence_sigma_Nm fitted to Table 1's PID MSE (21.42 deg^2),
#            which turbulence sets (the proposed controller's MSE is mostly
#            its step transients and does not pin it), over 16 seeds.
#
# Nothing else is fitted: every other key comes from the base vehicle, where
# each has its source (docs/plant_model.md). The fits use seeds 1-32; every
# prediction flies seeds from 1350 on, which no fit saw.
#
#   scenarios/paper/calibrate.sh [--base BASE] [--out OUT] [--work DIR] [--force] [--hilbench EXE] [--lag SECONDS]
#
# --lag fixes attitude_path_lag_s instead of fitting it, and runs stage 2
# alone (scenarios/paper/predictions.py: the ends of stage 1's interval).
#
# Defaults: BASE plant_model/vehicles/f550_sensor_path.yaml, OUT
# plant_model/vehicles/paper_calibrated.yaml (refused if it exists, unless
# --force), DIR a new folder under /tmp. About a minute here.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
base=plant_model/vehicles/f550_sensor_path.yaml
out=plant_model/vehicles/paper_calibrated.yaml
work=
force=
lag=
exe=$root/build/default/bench/hilbench
usage() { sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; }
while (($#)); do
    case $1 in
        --base) base=${2:?--base needs a vehicle file}; shift 2 ;;
        --out) out=${2:?--out needs a path}; shift 2 ;;
        --work) work=${2:?--work needs a folder}; shift 2 ;;
        --hilbench) exe=${2:?--hilbench needs an executable}; shift 2 ;;
        --force) force=--force; shift ;;
        --lag) lag=${2:?--lag needs seconds}; shift 2 ;;
        -h|--help) usage; exit 0 ;;
        *) echo "calibrate.sh: unknown argument '$1' (expected --base, --out, --work, --force, --hilbench or --lag)" >&2; exit 2 ;;
    esac
done
if [[ -n $lag ]] && ! awk -v x="$lag" 'BEGIN{exit !(x ~ /^[0-9.eE+-]+$/ && x + 0 >= 0 && x + 0 <= 1)}'; then
    echo "calibrate.sh: --lag $lag: expected seconds in [0, 1]" >&2; exit 2
fi
[[ -x $exe ]] || { echo "calibrate.sh: $exe is not an executable (build first: ./hil setup)" >&2; exit 2; }
[[ -f $base ]] || { echo "calibrate.sh: --base $base: no such file" >&2; exit 2; }
[[ -d $(dirname "$out") ]] || { echo "calibrate.sh: --out $out: no such folder $(dirname "$out")" >&2; exit 2; }
if [[ -e $out && -z $force ]]; then echo "calibrate.sh: $out exists; give --force to replace it" >&2; exit 2; fi
if [[ -z $work ]]; then work=$(mktemp -d /tmp/hil-calibrate.XXXXXX); rmdir "$work"; fi
[[ -e $work ]] && { echo "calibrate.sh: --work $work exists; give a new folder" >&2; exit 2; }
mkdir -p "$work"
name="$(sed -n 's/^name: //p' "$base"), calibrated to the paper's relay test and Table 1 PID MSE"

if [[ -z $lag ]]; then
    "$exe" calibrate scenarios/paper/relay_autotune.yaml --vehicle "$base" \
        --fit attitude_path_lag_s=0:0.15 --seeds 32 --first-seed 1 \
        --out "$work/stage1.yaml" --name "$name" --work-dir "$work/stage1" --quiet \
        --provenance "stage 1 of scenarios/paper/calibrate.sh: scenarios/paper/relay_autotune.yaml, attitude_path_lag_s over [0, 0.15] s, 32 seeds"
else
    { sed "/^attitude_path_lag_s:/d; s/^name: .*/name: $name/" "$base"
      printf '\n# Set by scenarios/paper/calibrate.sh --lag (not fitted):\nattitude_path_lag_s: %s\n' "$lag"; } >"$work/stage1.yaml"
fi
"$exe" calibrate scenarios/paper/calibrated/table1_pid.yaml --vehicle "$work/stage1.yaml" \
    --target-mse 21.42 --fit turbulence_sigma_Nm=0.002:0.08 --seeds 16 --first-seed 1 \
    --out "$out" $force --work-dir "$work/stage2" --quiet \
    --provenance "stage 2 of scenarios/paper/calibrate.sh: scenarios/paper/calibrated/table1_pid.yaml against Table 1's PID MSE, turbulence_sigma_Nm over [0.002, 0.08] N*m, 16 seeds"
echo "calibrate.sh: wrote $out (stages: $work/stage1, $work/stage2)"
