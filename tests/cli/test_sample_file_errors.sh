#!/usr/bin/env bash
# A sample file that disagrees with itself (issue 12's fuzzing cases: truncated positions, mineral
# code 99, a duplicate id, a bond joining a particle to itself, a one-element cylinder geometry,
# negative segment counts, a wall normal of length 0, the wall names as a variable-length string)
# gets a located error and exit 2 (4 for an HDF5 type reactdem never writes), never a crash.
set -u
exe=$1; out=$2
rm -rf "$out"; mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }
py=/usr/bin/python3; [ -x $py ] || py=python3
$py -c "import h5py" 2> /dev/null || { echo "SKIP: h5py is not installed"; exit 0; }
"$exe" sample --out "$out/good" --quiet || fail "sample"
corrupt() {  # name, python statements on the h5py file f, expected message part[, exit status (2)]
  cp "$out/good/sample.h5" "$out/$1.h5"
  $py - "$out/$1.h5" <<PY || fail "$1: h5py"
import h5py, numpy as np, sys
f = h5py.File(sys.argv[1], "r+")
$2
f.close()
PY
  msg=$("$exe" run --set "sample={file: $out/$1.h5}" --out "$out/run_$1" --quiet 2>&1); rc=$?
  [ $rc -eq "${4:-2}" ] || fail "$1: exit $rc ($msg)"
  echo "$msg" | grep -q -- "$3" || fail "$1: message '$msg' lacks '$3'"
}
corrupt truncated 'x = f["particles/position"][:-1]; del f["particles/position"]; f["particles/position"] = x' \
  "/particles/position: .* values for .* particles"
corrupt mineral99 'f["particles/mineral"][0] = 99' "/particles/mineral: a code outside"
corrupt dup_id 'f["particles/id"][1] = f["particles/id"][0]' "appears twice"
corrupt self_bond 'p = f["bonds/particle_ids"][...]; p[0, 1] = p[0, 0]; f["bonds/particle_ids"][...] = p' "to itself"
corrupt cyl_short 'del f["cylinder/geometry"]; f["cylinder/geometry"] = np.array([0.0])' "/cylinder/geometry: 1 values"
corrupt cyl_neg 'g = f["cylinder/geometry"][...]; g[2] = -4; f["cylinder/geometry"][...] = g' "segment counts"
corrupt normal0 'n = f["walls/normal"][...]; n[0] = 0; f["walls/normal"][...] = n' "normal of length 0"
corrupt vlen_names 'del f["walls"].attrs["names"]; f["walls"].attrs.create("names", "bottom,top", dtype=h5py.string_dtype())' \
  "variable-length string" 4   # an HDF5 type reactdem never writes: a file error
# A run file whose history columns differ in length: `reactdem export` says so (exit 4), no garbage.
"$exe" run --out "$out/run" --set test.strain_limit=0.002 --set output.plot=false -q || fail "run"
$py - "$out/run/run.h5" <<'PY' || fail "h5py: shorten a column"
import h5py, sys
f = h5py.File(sys.argv[1], "r+")
d = f["histories/compression/porosity"][...]
del f["histories/compression/porosity"]
f["histories/compression/porosity"] = d[:-1]
PY
msg=$("$exe" export "$out/run/run.h5" --history compression --csv - 2>&1 > /dev/null); rc=$?
[ $rc -eq 4 ] && echo "$msg" | grep -q "column 'porosity' has .* rows" || fail "ragged history: rc $rc, $msg"
# The mineral table (dem.minerals): a sample cemented by siderite keeps its table in the file; a
# scenario whose table lacks siderite is refused with the fix, one that has it (in another order)
# reads the sample and counts its cements by name.
"$exe" sample --out "$out/siderite" --quiet --set 'dem.minerals=[quartz, siderite]' --set dem.bond.cement=siderite || fail "siderite sample"
$py - "$out/siderite" <<'PY' || fail "siderite sample: table or counts"
import h5py, json, sys
d = sys.argv[1]
f = h5py.File(d + "/sample.h5", "r")
names = f["particles/mineral_names"][()]
names = names.decode() if isinstance(names, bytes) else str(names)
assert names == "quartz,siderite", names
s = json.load(open(d + "/sample.json"))["sample"]
assert s["bonds_by_cement"]["siderite"] == s["bonds"] > 0, s
assert s["grains_by_mineral"]["quartz"] == s["particles"], s
PY
msg=$("$exe" run --set "sample={file: $out/siderite/sample.h5}" --set test.strain_limit=0.002 --set output.plot=false \
      --out "$out/run_siderite_missing" --quiet 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$msg" | grep -q "holds cement of 'siderite'.*add 'siderite' to dem.minerals" || fail "table without siderite: rc $rc, $msg"
"$exe" run --set "sample={file: $out/siderite/sample.h5}" --set 'dem.minerals=[siderite, calcite, quartz]' \
  --set dem.bond.cement=siderite --set test.strain_limit=0.002 --set output.plot=false --out "$out/run_siderite" --quiet \
  || fail "a table with siderite in another order"
$py - "$out/run_siderite/run.h5" <<'PY' || fail "run.h5 codes of the remapped table"
import h5py, sys
f = h5py.File(sys.argv[1], "r")
g = [k for k in f["snapshots"].keys()][0]
codes = f["snapshots/" + g + "/bonds/cement"].attrs["codes"]
codes = codes.decode() if isinstance(codes, bytes) else str(codes)
assert codes == "0=siderite,1=calcite,2=quartz", codes
assert set(f["snapshots/" + g + "/bonds/cement"][...].tolist()) == {0}
assert set(f["snapshots/" + g + "/particles/mineral"][...].tolist()) == {2}
PY
echo "sample file errors: OK"
