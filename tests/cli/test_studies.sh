#!/usr/bin/env bash
# reactdem sample / sweep / calibrate on a tiny sample. The calibration must recover the tensile
# strength that produced its targets (a known parameter set).
set -u
exe=$1; out=$2; here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out"; mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }
py=/usr/bin/python3; [ -x $py ] || py=python3
cat > "$out/tiny.yaml" <<'YAML'
scenario: triaxial
seed: 5
dem:
  density_scaling: 100
  bond: {lambda: 0.5, tensile_strength: 10 MPa, shear_strength: 10 MPa}
sample: {shape: cylinder, diameter: 0.4 mm, height: 0.8 mm, segments_z: 3, segments_theta: 6}
test: {confining_stresses: [0.5 MPa, 3 MPa], strain_rate: 20 /s, strain_limit: 0.03, stop_after_peak: 1.6}
output: {snapshots: 2, plot: false}
YAML
"$exe" sample "$out/tiny.yaml" --out "$out/sample" -q || fail "sample"
[ -s "$out/sample/sample.h5" ] || fail "no sample.h5"
# A saved sample reproduces the run that built it (issue 12): read with its bonds, or re-bonded
# with the same bond settings, the series equals the scenario run alone bit for bit (the file's
# /state image carries velocities, contact history, bond forces, clock and the generator).
"$exe" run "$out/tiny.yaml" --out "$out/alone" -q || fail "run alone"
for mode in file install; do
  "$exe" run "$out/tiny.yaml" --out "$out/from_$mode" -q \
    --set "sample={file: \"$out/sample/sample.h5\", bonds: $mode}" || fail "run on the sample ($mode)"
  $py "$here/compare_runs.py" "$out/alone" "$out/from_$mode" config effective_config sample \
    || fail "the run on sample.h5 (bonds: $mode) differs from the run alone"
done
# Truth: the strength 14 MPa gives the target peak.
"$exe" run "$out/tiny.yaml" --out "$out/truth" -q --set "dem.bond.tensile_strength=14 MPa" \
  --set "sample={file: \"$out/sample/sample.h5\", bonds: install}" || fail "truth run"
target=$($py -c "import json;t=json.load(open('$out/truth/summary.json'))['triaxial'];print(', '.join(str(x['peak_deviatoric_stress_Pa']) for x in t))")
cat > "$out/cal.yaml" <<YAML
scenario: tiny.yaml
parameters:
  - {key: dem.bond.tensile_strength, unit: MPa, min: 4, max: 30, start: 8}
targets:
  peak_deviatoric_stress: [$target]
optimizer: {algorithm: bobyqa, max_evaluations: 25, relative_tolerance: 1e-4}
YAML
"$exe" calibrate "$out/cal.yaml" --out "$out/cal" -q || fail "calibrate"
$py - "$out/cal/fit_report.json" <<'PY' || fail "calibration did not recover 14 MPa"
import json, sys
r = json.load(open(sys.argv[1]))
v = float(r["calibrated"]["dem.bond.tensile_strength"].split()[0])
print("recovered", v, "MPa after", r["evaluations"], "evaluations; objective", r["best_objective"])
# The peak strength is a step function of sigma_c on a finite sample (each bond breaks at its own
# threshold), and on this one the 0.5 MPa peak switches between two failure branches 6 % apart:
# scanned on 2026-12-25 (after the contact law's reciprocal distance), sigma_c 13.0-13.6 MPa gave
# 3.55-3.56 MPa, 13.7 3.71, 13.8 3.58, 13.9-14.6 3.75-3.78 (the 3 MPa peak rises by 0.5 % per 0.1
# MPa through it, within +-1 %). A fit can stop on the lower branch anywhere the two interleave,
# down to 3 % below the truth (13.53 MPa, objective 0.0032, that day), or on the upper one, whose
# 0.5 MPa peak at 14.1-14.6 MPa (+1 to +4 %) is the truth's within 0.6 %: the map resolves sigma_c
# to about 5 %, not better.
sys.exit(0 if abs(v / 14.0 - 1) < 0.05 else 1)
PY
[ -s "$out/cal/calibrated.yaml" ] || fail "no calibrated.yaml"
"$exe" run "$out/cal/calibrated.yaml" --check > /dev/null || fail "calibrated.yaml does not validate"
# Sweep, one at a time, two jobs.
"$exe" sweep "$out/tiny.yaml" --param dem.bond.lambda=0.3:0.7:2 --out "$out/sweep" --jobs 2 -q || fail "sweep"
[ "$(wc -l < "$out/sweep/sweep.csv")" -eq 4 ] || fail "sweep.csv should have a header and 3 rows"
# Run 0 of a one-at-a-time sweep is the scenario itself, and the report says so.
$py - "$out/sweep/sweep.json" <<'PY' || fail "sweep.json baseline"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["baseline_run"] == 0 and r["rows"][0]["baseline"] and not any(x["baseline"] for x in r["rows"][1:]), r["rows"]
PY
# ... and on the shared sample it equals the scenario run alone.
$py - "$out/sweep/sweep.json" "$out/alone/summary.json" <<'PY' || fail "the sweep baseline differs from the run alone"
import json, sys
row = json.load(open(sys.argv[1]))["rows"][0]
tests = json.load(open(sys.argv[2]))["triaxial"]
alone = [t["peak_deviatoric_stress_Pa"] for t in tests]
# Columns are named by the test's confining stress (peak_q_Pa_sigma3_0.5MPa).
swept = [row["peak_q_Pa_sigma3_%gMPa" % (t["confining_stress_Pa"] / 1e6)] for t in tests]
print("baseline peaks", swept, "alone", alone)
sys.exit(0 if swept == alone else 1)
PY
msg=$("$exe" sweep "$out/tiny.yaml" --param dem.bond.lambda=0.3:0.7 --out "$out/bad" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "bad --param rc $rc"
echo "$msg" | grep -q "expected LO:HI:N" || fail "bad --param message: $msg"
echo "studies tests passed"
