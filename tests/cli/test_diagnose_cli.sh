#!/usr/bin/env bash
# `reactdem synthesize` and `reactdem diagnose` from the command line: a hidden inhibition term is
# named, every promised output is written (diagnosis.json with the issue's keys, report.md,
# residuals.csv, extended_scenario.yaml that validates and runs, diagnosis.png), and bad input
# exits 2 with a located message.
set -u
exe=$1; out=$2; here=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$out"; mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }
py=/usr/bin/python3; [ -x $py ] || py=python3

"$exe" synthesize "$here/data/diagnosis/batch_study.yaml" --mechanism inhibition --seed 4 --noise 0.01 --out "$out/syn" \
  || fail "synthesize"
for f in study.yaml measured_0.csv measured_1.csv measured_2.csv truth.json; do [ -s "$out/syn/$f" ] || fail "synthesize: no $f"; done
sed -i 's/^plot: false/plot: true/' "$out/syn/study.yaml"   # the test study plots nothing; this run does
"$exe" diagnose "$out/syn/study.yaml" --out "$out/diag" --quiet || fail "diagnose"
for f in diagnosis.json report.md residuals.csv extended_scenario.yaml; do [ -s "$out/diag/$f" ] || fail "diagnose: no $f"; done
if $py -c "import matplotlib" 2> /dev/null; then [ -s "$out/diag/diagnosis.png" ] || fail "no diagnosis.png"; fi
$py - "$out/diag/diagnosis.json" "$out/syn/truth.json" <<'PY' || fail "diagnosis.json"
import json, sys
d = json.load(open(sys.argv[1])); t = json.load(open(sys.argv[2]))
for k in ("baseline", "candidates", "named_cause", "recovered", "extended_scenario"):
    assert k in d, k
for k in ("rmse", "bias", "chi2_per_dof", "trends"):
    assert k in d["baseline"], k
for c in d["candidates"]:
    if "skipped" not in c:
        for k in ("mechanism", "parameters", "rmse_train", "rmse_test", "delta_bic", "significant"):
            assert k in c, (c["mechanism"], k)
assert d["named_cause"] == "inhibition", d["verdict"]
x, s, true = d["recovered"]["log10_k"], d["recovered_sigma"]["log10_k"], t["parameters"]["log10_k"]
assert abs(x - true) <= 4 * s, (x, s, true)
PY
"$exe" run "$out/diag/extended_scenario.yaml" --out "$out/ext" --quiet || fail "the extended scenario does not run"

# Bad input: a located message and exit 2.
printf 'study: diagnose\nbaseline: %s\nmeasured:\n  - {file: %s, observables: [Ca_molal]}\nmechanisms: [inhibitoin]\n' \
  "$here/data/diagnosis/batch_base.yaml" "$here/data/diagnosis/batch_25C.csv" > "$out/bad.yaml"
"$exe" diagnose "$out/bad.yaml" --out "$out/bad" > "$out/bad.log" 2>&1; rc=$?
[ $rc -eq 2 ] || fail "bad mechanism: exit $rc"
grep -q "bad.yaml:5" "$out/bad.log" && grep -q "did you mean 'inhibition'" "$out/bad.log" || fail "bad mechanism message: $(cat "$out/bad.log")"
printf '# kind: batch\nt_s,Ca_molal\n1,abc\n' > "$out/bad.csv"
printf 'study: diagnose\nbaseline: %s\nmeasured:\n  - {file: bad.csv, observables: [Ca_molal]}\n' "$here/data/diagnosis/batch_base.yaml" > "$out/bad2.yaml"
"$exe" diagnose "$out/bad2.yaml" --out "$out/bad2" > "$out/bad2.log" 2>&1; rc=$?
[ $rc -eq 2 ] || fail "bad csv: exit $rc"
grep -q "bad.csv:3: column 'Ca_molal': 'abc' is not a number" "$out/bad2.log" || fail "bad csv message: $(cat "$out/bad2.log")"
"$exe" synthesize "$here/data/diagnosis/batch_study.yaml" --mechanism friction --out "$out/bad3" > "$out/bad3.log" 2>&1; rc=$?
[ $rc -eq 2 ] || fail "synthesize friction: exit $rc"
echo "diagnose CLI: OK"
