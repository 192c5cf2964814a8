#!/usr/bin/env bash
# The input files' published schemas (scenario, vehicle, gains, sweep): each is what its
# loader's key table generates; every shipped file names it (for
# yaml-language-server) and validates under an independent validator
# (python3-jsonschema over python3-yaml). Every file of scenarios/bad/ that
# is bad by schema is refused by the schema and by the loader, and every
# other bad file by the loader (the checks a schema cannot say); vehicle
# gains and sweep files planted with what a schema can say are refused by both,
# the loader naming the planted key.
#   input_schema_test.sh HILBENCH ROOT
set -uo pipefail
exe=$1 root=$2
py=/usr/bin/python3
[[ -x $py ]] || py=python3
work=$(mktemp -d /tmp/hil-inschema.XXXXXX)
trap '[[ -n ${KEEP:-} ]] || rm -rf "$work"' EXIT
fails=0
shipped=$root/bench/schema/scenario.schema.json
for kind in scenario vehicle gains sweep; do
    if "$exe" schema $kind >"$work/gen.json" && cmp -s "$work/gen.json" "$root/bench/schema/$kind.schema.json"; then
        echo "ok   the shipped $kind schema is what 'hilbench schema $kind' generates"
    else
        echo "FAIL bench/schema/$kind.schema.json differs from 'hilbench schema $kind' (regenerate: hilbench schema $kind > bench/schema/$kind.schema.json)"
        fails=$((fails + 1))
    fi
done
# Vehicle files planted with what a schema can say, each flown by a scenario
# that names it: the loader's verdict.
f550=$root/plant_model/vehicles/f550.yaml
mkdir -p "$work/vehicles"
sed 's/^mass_kg:.*/mass_kg: 900/' "$f550" >"$work/vehicles/out_of_range.yaml"
sed '/^mass_kg:/d' "$f550" >"$work/vehicles/missing_key.yaml"
{ cat "$f550"; echo "mass_g: 2400"; } >"$work/vehicles/unknown_key.yaml"
{ cat "$f550"; echo "gyro_lpf_order: 1.5"; } >"$work/vehicles/fractional_integer.yaml"
{ cat "$f550"; echo "arm_length_m: [0.275]"; } | sed '0,/^arm_length_m:/{/^arm_length_m:/d}' >"$work/vehicles/wrong_type.yaml"
# Gains files likewise, flown by the same scenario (smc_dob_pid).
g0=$root/controller_under_test/gains/paper_smc_dob_pid.yaml
mkdir -p "$work/gains"
sed 's/^\(\s*roll:\s*{K1: \)[0-9.]*/\1900/' "$g0" >"$work/gains/out_of_range.yaml"
{ cat "$g0"; echo "gain_unit: si"; } >"$work/gains/unknown_key.yaml"
{ cat "$g0"; echo "failsafe: {hold_periods: 2.5}"; } | awk '!/^failsafe:/ || ++n == 2' >"$work/gains/fractional_integer.yaml"
sed '/^outer_pid:/d' "$g0" >"$work/gains/missing_key.yaml"
{ cat "$g0"; echo "estimator: {tilt_time_constant_s: 0}"; } >"$work/gains/estimator_out_of_range.yaml"
# Sweep files likewise, checked by `hilbench sweep --validate-only`.
s0=$root/scenarios/sweeps/gust_seeds_20.yaml
mkdir -p "$work/sweeps"
sed "s|^scenario: \(.*\)|scenario: $root/scenarios/sweeps/\1|" "$s0" >"$work/sweeps/base.yaml"
sed 's/runs: [0-9]*/runs: 0/' "$work/sweeps/base.yaml" >"$work/sweeps/out_of_range.yaml"
{ cat "$work/sweeps/base.yaml"; echo "parameter: []"; } >"$work/sweeps/unknown_key.yaml"
sed '/^scenario:/d' "$work/sweeps/base.yaml" >"$work/sweeps/missing_key.yaml"
rm "$work/sweeps/base.yaml"
# The loader's verdict on each planted file: KIND/NAME.err and KIND.codes.
# A vehicle or gains file is flown by a scenario that names it.
verdict() {  # kind file
    local kind=$1 f=$2 name sc rc=0
    name=$(basename "$f" .yaml)
    case $kind in
    sweeps) "$exe" sweep "$f" --validate-only >"$work/$kind/$name.err" 2>&1 || rc=$? ;;
    *)
        sc=$work/fly_${kind}_$name.yaml
        sed -e "s|^vehicle: .*|vehicle: $([[ $kind == vehicles ]] && echo "$f" || echo "$f550")|" \
            -e "s|\.\./\.\./controller_under_test/gains/paper_smc_dob_pid.yaml|$([[ $kind == gains ]] && echo "$f" || echo "$g0")|" \
            -e "s|\.\./\.\./|$root/|g" "$root/scenarios/paper/table1_proposed_short.yaml" >"$sc"
        "$exe" run "$sc" --validate-only >"$work/$kind/$name.err" 2>&1 || rc=$? ;;
    esac
    echo "$name.yaml $rc" >>"$work/$kind.codes"
}
for kind in vehicles gains sweeps; do
    for f in "$work/$kind"/*.yaml; do verdict "$kind" "$f"; done
done
# The loader's verdict on each bad file.
for f in "$root"/scenarios/bad/*.yaml; do
    rc=0
    "$exe" run "$f" --validate-only >/dev/null 2>&1 || rc=$?
    echo "$(basename "$f") $rc" >>"$work/loader.txt"
done
"$py" - "$root" "$shipped" "$work/loader.txt" "$work" <<'PY' || fails=$((fails + 1))
import glob, json, os, sys
import jsonschema, yaml
root, shipped, loader = sys.argv[1], sys.argv[2], sys.argv[3]
schema = json.load(open(shipped))
jsonschema.Draft202012Validator.check_schema(schema)
v = jsonschema.Draft202012Validator(schema)
fails = 0
def say(ok, what):
    global fails
    print(("ok   " if ok else "FAIL ") + what)
    fails += 0 if ok else 1
files = [f for f in sorted(glob.glob(root + "/scenarios/**/*.yaml", recursive=True))
         if "/bad/" not in f and not open(f).read().startswith("sweep:") and "\nsweep:" not in open(f).read()]
bad_line, invalid = [], []
for f in files:
    first = open(f).readline().strip()
    want = "# yaml-language-server: $schema=" + os.path.relpath(shipped, os.path.dirname(f))
    if first != want:
        bad_line.append(f"{os.path.relpath(f, root)}: first line {first!r}")
    errs = list(v.iter_errors(yaml.safe_load(open(f))))
    if errs:
        invalid.append(f"{os.path.relpath(f, root)}: {errs[0].json_path}: {errs[0].message}")
say(len(files) > 30, f"{len(files)} shipped scenario files found")
say(not bad_line, "every shipped scenario names the schema on its first line" + "".join("\n     " + b for b in bad_line))
say(not invalid, "every shipped scenario validates" + "".join("\n     " + b for b in invalid))
# Bad by schema: what a schema can say (a key, a type, a range, a required key, an integer).
by_schema = {"unknown_key.yaml", "wrong_type.yaml", "missing_key.yaml", "out_of_range.yaml",
             "fractional_integer.yaml", "sigma_word.yaml"}
codes = dict(line.split() for line in open(loader))
say(set(codes) >= by_schema, "every bad-by-schema case is a file of scenarios/bad/")
for name, code in sorted(codes.items()):
    doc = yaml.safe_load(open(os.path.join(root, "scenarios/bad", name)))
    refused = not v.is_valid(doc)
    say(code == "2", f"{name}: the loader refuses it (exit {code})")
    if name in by_schema:
        say(refused, f"{name}: the schema refuses it too")
    else:
        print(f"     {name}: bad by the loader's own checks only; the schema {'refuses it too' if refused else 'accepts it'}")
work = sys.argv[4]
def check_kind(kind, folder, shipped_files, first_line, planted_keys):
    """Shipped files of a kind name its schema (on their first line, or on
    any line) and validate; each planted file is refused by the loader,
    which names the planted key, and by the schema."""
    sv = jsonschema.Draft202012Validator(json.load(open(f"{root}/bench/schema/{kind}.schema.json")))
    say(len(shipped_files) > 0, f"{len(shipped_files)} shipped {kind} files found")
    for f in shipped_files:
        rel = os.path.relpath(f, root)
        want = "# yaml-language-server: $schema=" + os.path.relpath(f"{root}/bench/schema/{kind}.schema.json", os.path.dirname(f))
        lines = open(f).read().splitlines()
        named = (lines[0] == want) if first_line else (want in lines)
        errs = list(sv.iter_errors(yaml.safe_load(open(f))))
        say(named and not errs, f"{rel} names the {kind} schema and validates" + (f": {errs[0].message[:120]}" if errs else ""))
    codes = dict(line.split() for line in open(f"{work}/{folder}.codes"))
    say(set(codes) == set(planted_keys), f"{len(codes)} planted {kind} files")
    for name, code in sorted(codes.items()):
        err = open(f"{work}/{folder}/{name[:-5]}.err").read()
        why = f"/{folder}/{name}:" in err and f"key '{planted_keys[name]}'" in err
        say(code == "2" and why, f"{kind} {name}: the loader refuses it for its {planted_keys[name]} (exit {code}: {err.strip()[:120]})")
        say(not sv.is_valid(yaml.safe_load(open(f"{work}/{folder}/{name}"))), f"{kind} {name}: the schema refuses it")

check_kind("vehicle", "vehicles", sorted(glob.glob(root + "/plant_model/vehicles/*.yaml")), False,
           {"out_of_range.yaml": "mass_kg", "missing_key.yaml": "mass_kg", "unknown_key.yaml": "mass_g",
            "fractional_integer.yaml": "gyro_lpf_order", "wrong_type.yaml": "arm_length_m"})
check_kind("gains", "gains", sorted(glob.glob(root + "/controller_under_test/gains/*.yaml")), True,
           {"out_of_range.yaml": "K1", "unknown_key.yaml": "gain_unit", "fractional_integer.yaml": "hold_periods",
            "missing_key.yaml": "outer_pid", "estimator_out_of_range.yaml": "tilt_time_constant_s"})
check_kind("sweep", "sweeps", [f for f in sorted(glob.glob(root + "/scenarios/**/*.yaml", recursive=True))
                               if "/bad/" not in f and "\nsweep:" in open(f).read()], True,
           {"out_of_range.yaml": "runs", "unknown_key.yaml": "parameter", "missing_key.yaml": "scenario"})
sys.exit(1 if fails else 0)
PY
if ((fails == 0)); then echo "input schemas: every check holds"; else echo "input schemas: $fails check(s) failed"; fi
((fails == 0))
