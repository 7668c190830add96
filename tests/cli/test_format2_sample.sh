#!/usr/bin/env bash
# A sample file written before the pair blocks (DEM checkpoint format 2, tests/data/format2/: made
# by commit c9dada5) still loads: a refused state image would end the run with an error, and a
# short triaxial test on it gives the numbers of expected_summary.json bit for bit (summary.json
# entries written with 17 significant digits; the sample has fewer grains than
# kPairBlocksMinGrains, so the order of the sums is that of format 2). The numbers are those
# written by the last commit that changed the engine's rounding (tests/data/format2/README.md).
set -u
exe=$1; data=$2; out=$3
rm -rf "$out"; mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }
py=/usr/bin/python3; [ -x $py ] || py=python3
"$exe" run --set "sample={file: $data/sample.h5}" --set test.strain_limit=0.002 --set output.plot=false \
  --out "$out/run" --quiet || fail "run on the format-2 sample"
$py - "$data/expected_summary.json" "$out/run/summary.json" <<'PY' || fail "the run differs from expected_summary.json"
import json, sys
want = json.load(open(sys.argv[1]))
got = json.load(open(sys.argv[2]))
def walk(w, g, path):
    if isinstance(w, dict):
        for k, v in w.items():
            if k not in g: sys.exit(f"{path}/{k}: missing")
            walk(v, g[k], f"{path}/{k}")
    elif w != g:
        sys.exit(f"{path}: {g!r}, expected_summary.json holds {w!r}")
walk(want, got, "")
print("format-2 sample: the run equals expected_summary.json")
PY
