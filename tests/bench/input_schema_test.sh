#!/usr/bin/env bash
# The scenario file's published schema: it is what the loader's key tables
# generate; every shipped scenario names it on its first line (for
# yaml-language-server) and validates under an independent validator
# (python3-jsonschema over python3-yaml); every file of scenarios/bad/ that
# is bad by schema is refused by the schema and by the loader, and every
# other bad file is refused by the loader (the checks a schema cannot say).
#   input_schema_test.sh HILBENCH ROOT
set -uo pipefail
exe=$1 root=$2
py=/usr/bin/python3
[[ -x $py ]] || py=python3
work=$(mktemp -d /tmp/hil-inschema.XXXXXX)
trap 'rm -rf "$work"' EXIT
fails=0
shipped=$root/bench/schema/scenario.schema.json
if "$exe" schema scenario >"$work/gen.json" && cmp -s "$work/gen.json" "$shipped"; then
    echo "ok   the shipped scenario schema is what 'hilbench schema scenario' generates"
else
    echo "FAIL $shipped differs from 'hilbench schema scenario' (regenerate: hilbench schema scenario > $shipped)"
    fails=$((fails + 1))
fi
# The loader's verdict on each bad file.
for f in "$root"/scenarios/bad/*.yaml; do
    rc=0
    "$exe" run "$f" --validate-only >/dev/null 2>&1 || rc=$?
    echo "$(basename "$f") $rc" >>"$work/loader.txt"
done
"$py" - "$root" "$shipped" "$work/loader.txt" <<'PY' || fails=$((fails + 1))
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
sys.exit(1 if fails else 0)
PY
if ((fails == 0)); then echo "scenario schema: every check holds"; else echo "scenario schema: $fails check(s) failed"; fi
((fails == 0))
