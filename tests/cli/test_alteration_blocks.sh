#!/usr/bin/env bash
# Coupled alteration on a sample in pair blocks (4,096 grains or more: dem/neighbor.hpp
# kPairBlocksMinGrains), where the bond store is regrouped by block and a removal keeps the groups
# (docs/dem.md, "Bonds within pair blocks"): the prescribed k0 example on a 1.2 mm box (about
# 4,260 grains, 13,360 bonds), its cement dissolved within 6 s so that the coupler removes most
# bonds in batches, and some break. The histories must be the same bytes on 1 and 2 threads, the
# bonds must have gone by dissolution (not by an error), and the cement's moles must balance.
set -u
exe=$1; out=$2; root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$out"; mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }
py=/usr/bin/python3; [ -x $py ] || py=python3
for t in 1 2; do
  OMP_NUM_THREADS=$t "$exe" run "$root/inputs/examples/prescribed_k0.yaml" --out "$out/t$t" --quiet \
    --set "sample.size=[1.2 mm, 1.2 mm, 1.2 mm]" --set alteration.duration=6s \
    --set "prescribed.bond_area_rate=0.2 /s" --set output.plot=false || fail "alteration run on $t threads"
done
cmp "$out/t1/histories/alteration.csv" "$out/t2/histories/alteration.csv" || fail "alteration.csv differs between 1 and 2 threads"
$py - "$out/t1/summary.json" "$out/t2/summary.json" <<'PY' || fail "summary"
import json, sys
s = json.load(open(sys.argv[1]))
# The comparison means something only if the second run used two threads.
assert [json.load(open(f))["run"]["threads"] for f in sys.argv[1:]] == [1, 2], "thread counts"
n, nb = s["sample"]["particles"], s["sample"]["bonds"]
assert n >= 4096, f"{n} grains: below the pair-block threshold, the test would not test blocks"
f = s["alteration"]["final"]
assert f["bonds_dissolved"] > 0.5 * nb, f"{f['bonds_dissolved']} of {nb} bonds dissolved"
assert f["bonds_intact"] + f["bonds_dissolved"] + f["bonds_broken_tension"] + f["bonds_broken_shear"] == nb, f
# The coupler's cement balance (dissolved moles against the cement volume lost), relative; 1e-12
# is far above its rounding (0 or ~3e-16 in these runs) and far below one bond's share (7.5e-5).
assert s["alteration"]["max_conservation_error"] < 1e-12, s["alteration"]["max_conservation_error"]
print(f"{n} grains, {nb} bonds: {f['bonds_dissolved']:.0f} dissolved, "
      f"{f['bonds_broken_tension'] + f['bonds_broken_shear']:.0f} broken, histories equal on 1 and 2 threads")
PY
echo "PASS"
