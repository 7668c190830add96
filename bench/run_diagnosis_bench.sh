#!/usr/bin/env bash
# Diagnosis benchmark (issue 10): wall time of `reactdem diagnose` on 2 threads for
# - a chemistry diagnosis of batch data with every chemistry mechanism (tests/data/diagnosis:
#   3 temperatures x 21 times x 3 observables = 189 points, affinity_order hidden, 1 % noise; and
#   the same conditions with nothing hidden), target < 30 s on 2 cores;
# - the CO2 solubilities of Hou et al. 2013 (36 points) and of Hou + Chabab (57 points);
# - a column diagnosis (tests/data/diagnosis/column: effluent pH and Ca of a short kinetic calcite
#   column, inhibition hidden, 1 % noise);
# - with --triaxial: a triaxial diagnosis of the 500-grain triaxial_small sample (bench/data/
#   triaxial_500: four confining stresses, friction hidden, 5 % noise; target < 10 min on 2 cores);
# - with --zigong: the Zigong sandstone study (inputs/diagnose/triaxial_zigong.yaml, 170 grains,
#   22 points, about 3 min on the response surface, 20 before);
# - with --alteration: an alteration diagnosis of the 240-grain test box (tests/data/diagnosis/
#   alteration: axial strain at 15 times, grain_dissolution hidden, noise 1e-4; no target in the
#   issue, about 5 s on the response surface, 1.5 min before).
# No peer code runs a diagnosis. Writes bench/results/diagnosis_<date>_<commit>.md.
# Usage: bench/run_diagnosis_bench.sh [BUILD_DIR] [--triaxial] [--zigong] [--alteration]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=build-ci; TRIAXIAL=0; ZIGONG=0; ALTERATION=0
for a in "$@"; do
  case $a in --triaxial) TRIAXIAL=1 ;; --zigong) ZIGONG=1 ;; --alteration) ALTERATION=1 ;; *) BUILD=$a ;; esac
done
EXE=$BUILD/src/app/reactdem
commit=$(git rev-parse --short=12 HEAD)
date=$(date +%F)
out=bench/results/diagnosis_${date}_${commit}.md
tmp=$(mktemp -d)
export OMP_NUM_THREADS=2 OMP_WAIT_POLICY=passive
"$EXE" synthesize tests/data/diagnosis/batch_study.yaml --mechanism affinity_order --seed 1 --noise 0.01 --out "$tmp/syn_aff" > /dev/null
"$EXE" synthesize tests/data/diagnosis/batch_study.yaml --mechanism none --seed 1 --noise 0.01 --out "$tmp/syn_null" > /dev/null
"$EXE" diagnose "$tmp/syn_aff/study.yaml" --out "$tmp/batch_affinity" --quiet --no-plot
"$EXE" diagnose "$tmp/syn_null/study.yaml" --out "$tmp/batch_null" --quiet --no-plot
"$EXE" diagnose inputs/diagnose/co2_solubility_hou2013.yaml --out "$tmp/solubility_hou2013" --quiet --no-plot
"$EXE" diagnose inputs/diagnose/co2_solubility_two_sets.yaml --out "$tmp/solubility_two_sets" --quiet --no-plot
"$EXE" synthesize tests/data/diagnosis/column/study.yaml --mechanism inhibition --seed 1 --noise 0.01 --out "$tmp/syn_col" > /dev/null
"$EXE" diagnose "$tmp/syn_col/study.yaml" --out "$tmp/column_inhibition" --quiet --no-plot
studies="batch_affinity batch_null solubility_hou2013 solubility_two_sets column_inhibition"
if [[ $TRIAXIAL == 1 ]]; then
  "$EXE" synthesize bench/data/triaxial_500/study.yaml --mechanism friction --seed 1 --noise 0.05 --out "$tmp/syn_tri" > /dev/null
  "$EXE" diagnose "$tmp/syn_tri/study.yaml" --out "$tmp/triaxial_500_friction" --quiet --no-plot
  studies="$studies triaxial_500_friction"
fi
if [[ $ZIGONG == 1 ]]; then
  "$EXE" diagnose inputs/diagnose/triaxial_zigong.yaml --out "$tmp/triaxial_zigong" --quiet --no-plot
  studies="$studies triaxial_zigong"
fi
if [[ $ALTERATION == 1 ]]; then
  "$EXE" synthesize tests/data/diagnosis/alteration/study.yaml --mechanism grain_dissolution --seed 1 --noise 1e-4 --out "$tmp/syn_alt" > /dev/null
  "$EXE" diagnose "$tmp/syn_alt/study.yaml" --out "$tmp/alteration_grain_dissolution" --quiet --no-plot
  studies="$studies alteration_grain_dissolution"
fi
python3 - "$tmp" "$out" "$commit" "$date" $studies <<'PY'
import json, os, platform, sys
tmp, out, commit, date = sys.argv[1:5]
studies = sys.argv[5:]
sys.path.insert(0, "bench")
from bench_util import machine
with open(out, "w") as f:
    f.write(f"# Diagnosis benchmark, {date}, commit {commit}\n\n")
    f.write(f"Machine: {machine()}; OMP_NUM_THREADS=2.\n")
    f.write("Command: `bench/run_diagnosis_bench.sh`. No peer code runs a diagnosis.\n\n")
    f.write("| study | points | folds | candidates fitted | model evaluations | wall s | named cause |\n|---|---|---|---|---|---|---|\n")
    for name in studies:
        d = json.load(open(f"{tmp}/{name}/diagnosis.json"))
        fitted = [c for c in d["candidates"] if "skipped" not in c]
        ev = sum(c["evaluations"] for c in fitted)
        f.write(f"| {name} | {d['points']} | {d['split']['folds']} | {len(fitted)} | {ev} | {d['wall_time_s']:.1f} | {d['named_cause']} |\n")
    f.write("\nPer candidate (batch_affinity): mechanism, evaluations, failed, wall s\n\n")
    d = json.load(open(f"{tmp}/batch_affinity/diagnosis.json"))
    for c in d["candidates"]:
        if "skipped" not in c:
            f.write(f"- {c['mechanism']}: {c['evaluations']} evaluations, {c['failed_evaluations']} failed, {c['wall_time_s']:.2f} s\n")
    f.write("\nTargets (issue 10): a chemistry diagnosis of batch data with all chemistry mechanisms in < 30 s on 2 cores; "
            "a triaxial diagnosis of a 500-grain sample in < 10 min (triaxial_500_friction, with --triaxial).\n")
print(open(out).read())
PY
