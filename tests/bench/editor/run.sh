#!/usr/bin/env bash
# What an editor shows while a scenario is typed: the pinned
# yaml-language-server (installed into WORKDIR from npm, no lock file
# committed) reads each file's `# yaml-language-server: $schema=` line.
# Every shipped scenario must show no diagnostics, and a planted file with
# four typos must show each of them at its line and column.
#   run.sh ROOT WORKDIR
set -uo pipefail
root=$1 work=$2
here=$(cd "$(dirname "$0")" && pwd)
version=1.25.0
py=/usr/bin/python3
[[ -x $py ]] || py=python3
command -v node >/dev/null && command -v npm >/dev/null \
    || { echo "FAIL: node and npm are needed (./hil setup installs them)"; exit 1; }
mkdir -p "$work"
server=$work/node_modules/.bin/yaml-language-server
if [[ $(grep -o '"version": *"[^"]*"' "$work/node_modules/yaml-language-server/package.json" 2>/dev/null | grep -o '[0-9.]*') != "$version" ]]; then
    (cd "$work" && { [[ -f package.json ]] || echo '{"name":"hilbench-editor-check","private":true}' >package.json; } &&
     npm install --no-audit --no-fund --no-package-lock --loglevel=error "yaml-language-server@$version" >/dev/null) \
        || { echo "FAIL: npm install yaml-language-server@$version failed"; exit 1; }
fi
# The planted file names the schema relative to itself, as the shipped ones do.
mkdir -p "$work/typed"
{ echo "# yaml-language-server: \$schema=$(realpath --relative-to="$work/typed" "$root/bench/schema/scenario.schema.json")"
  echo "name: typo_demo"
  echo "vehicle: $root/plant_model/vehicles/f550.yaml"
  echo "controller: {kind: smc_dob_pid, gains: $root/controller_under_test/gains/paper_smc_dob_pid.yaml}"
  echo "mode: lockstp"
  echo "duration_s: 0"
  echo "disturbances:"
  echo "  - {axis: roll, kind: dryden, sigma_Nm: vehicles, length_scale_m: 2.0, airspeed_mps: 6.0}"
  echo "checks:"
  echo "  - {kind: mse, max: 25, axs: roll}"; } >"$work/typed/typo_demo.yaml"
mapfile -t shipped < <(find "$root/scenarios" -name '*.yaml' ! -path '*/bad/*' -print0 | xargs -0 grep -L '^sweep:' | sort)
timeout 120 "$py" "$here/diagnostics.py" "$server" "$work/typed/typo_demo.yaml" "${shipped[@]}" >"$work/diagnostics.txt"
rc=$?
sed "s|$root/||; s|$work/||" "$work/diagnostics.txt"
fails=0
((rc == 0)) || { echo "FAIL: the diagnostics run failed (exit $rc)"; fails=$((fails + 1)); }
clean=$(grep -c ': no diagnostics$' "$work/diagnostics.txt")
if ((clean == ${#shipped[@]})); then echo "ok   all ${#shipped[@]} shipped scenarios show no diagnostics"
else echo "FAIL: $clean of ${#shipped[@]} shipped scenarios show no diagnostics"; fails=$((fails + 1)); fi
for want in 'typo_demo.yaml:5:7: Value is not accepted. Valid values: "lockstep", "realtime".' \
            'typo_demo.yaml:6:13: Value is below the minimum of 0.01.' \
            'typo_demo.yaml:8:42: Incorrect type. Expected "number".' \
            'typo_demo.yaml:10:26: Property axs is not allowed.'; do
    if grep -qF "$want" "$work/diagnostics.txt"; then echo "ok   the editor shows $want"
    else echo "FAIL: the editor does not show $want"; fails=$((fails + 1)); fi
done
((fails == 0))
