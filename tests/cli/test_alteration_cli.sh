#!/usr/bin/env bash
# Coupled alteration from the command line: the prescribed k0 example (shortened) writes
# histories/alteration.csv with the issue's columns, summary.json with alteration.initial/final
# under the same keys, alteration.png and a run.xdmf whose time axis is the alteration's (checked
# in ParaView when pvpython is installed); `reactdem export --history alteration` gives the same
# table; the permeability column holds the pore network's reading every 2nd row; --check validates;
# the computed-chemistry example (shortened) fills the effluent columns and the network summary,
# and refuses a prescribed: section; `reactdem compare` writes one table and an overlaid plot.
set -u
exe=$1; out=$2; root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$out"; mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }
py=/usr/bin/python3; [ -x $py ] || py=python3
ex=$root/inputs/examples/prescribed_k0.yaml

"$exe" run "$ex" --check > "$out/check.json" || fail "--check"
grep -q '"bond_area_rate"' "$out/check.json" || fail "--check: effective config"
"$exe" run "$ex" --out "$out/k0" --quiet --set alteration.duration=12s --set alteration.permeability_every=2 || fail "alteration run"
for f in summary.json run.h5 run.xdmf histories/alteration.csv; do [ -s "$out/k0/$f" ] || fail "missing $f"; done
if $py -c "import matplotlib" 2> /dev/null; then [ -s "$out/k0/alteration.png" ] || fail "missing alteration.png"; fi
want="t_s,axial_strain,lateral_strain,volumetric_strain,sigma_axial_Pa,sigma_lateral_Pa,k0,porosity,permeability_m2,bonds_intact,bonds_broken_tension,bonds_broken_shear,bonds_dissolved,grains_removed,dissolved_Calcite_mol,effluent_pH,effluent_Ca_molal,effluent_Fe_molal"
head -1 "$out/k0/histories/alteration.csv" | grep -q "^$want," || fail "alteration.csv header: $(head -1 "$out/k0/histories/alteration.csv")"
"$exe" export "$out/k0/run.h5" --history alteration --csv "$out/exported.csv" || fail "export"
$py - "$out/k0" "$out/exported.csv" <<'PY' || fail "summary / export"
import csv, json, sys
out, exported = sys.argv[1], sys.argv[2]
s = json.load(open(out + "/summary.json"))
a = s["alteration"]
rows = list(csv.DictReader(open(out + "/histories/alteration.csv")))
assert set(a["initial"]) == set(rows[0]), (set(a["initial"]) ^ set(rows[0]))
assert abs(a["final"]["t_s"] - 12.0) < 1e-9, a["final"]["t_s"]
assert abs(float(rows[-1]["k0"]) - a["final"]["k0"]) < 1e-12
assert abs(a["initial"]["k0"] - 0.2) < 0.01, a["initial"]["k0"]
assert a["final"]["k0"] > a["initial"]["k0"], (a["initial"]["k0"], a["final"]["k0"])
assert a["max_conservation_error"] < 1e-9, a["max_conservation_error"]
for k in ("steps_total", "steps_max", "steps_mean", "unconverged"):
    assert k in a["relax"], k
k = [float(r["permeability_m2"]) for r in rows]
assert 1e-13 < k[0] < 1e-9 and 1e-13 < k[2] < 1e-9, k  # rows 0, 2, 4...: the pore network's Stokes flow
assert k[1] != k[1], k  # rows between readings are empty (nan)
ex = list(csv.DictReader(open(exported)))
assert len(ex) == len(rows) and abs(float(ex[-1]["k0"]) - float(rows[-1]["k0"])) < 1e-12
PY
n=$(grep -c '<Grid Name="particles_' "$out/k0/run.xdmf")
grep -q '<Time Value="12"/>' "$out/k0/run.xdmf" || fail "run.xdmf: no snapshot at the alteration's end (t = 12 s)"
pv=$(command -v pvpython || command -v pvbatch || true)
if [ -n "$pv" ] && command -v xvfb-run > /dev/null; then
  timeout 300 xvfb-run -a "$pv" "$root/tests/cli/check_run_xdmf.py" "$out/k0" "$n" 300 > "$out/pv.txt" 2>&1 || fail "ParaView: $(tail -3 "$out/pv.txt")"
  timeout 300 xvfb-run -a "$pv" "$root/tests/cli/check_split_xdmf.py" "$out/k0" "$n" 300 > "$out/pv2.txt" 2>&1 \
    || fail "ParaView, particles.xdmf/bonds.xdmf: $(tail -3 "$out/pv2.txt")"
  grep -q "run.xdmf ok" "$out/pv.txt" || fail "ParaView check"
else
  echo "skipped: the ParaView check of run.xdmf (no pvpython/pvbatch or xvfb-run; scripts/install-deps.sh --peers installs them)"
fi
# Computed chemistry (pore-network reactive transport), shortened: effluent columns filled.
"$exe" run "$root/inputs/examples/computed_oedometric.yaml" --out "$out/computed" --quiet --set alteration.duration=6s \
  || fail "computed alteration run"
$py - "$out/computed" <<'PY' || fail "computed alteration outputs"
import csv, json, sys
out = sys.argv[1]
rows = list(csv.DictReader(open(out + "/histories/alteration.csv")))
last = rows[-1]
assert 3.0 < float(last["effluent_pH"]) < 7.0, last["effluent_pH"]
assert float(last["effluent_Ca_molal"]) > 0 and float(last["dissolved_Calcite_mol"]) > 0, last
assert float(last["permeability_m2"]) > 0, last["permeability_m2"]
a = json.load(open(out + "/summary.json"))["alteration"]
assert a["chemistry"] == "computed" and a["max_conservation_error"] < 1e-9, a["max_conservation_error"]
for k in ("pores", "permeability_m2", "pore_volumes", "mass_balance_relative_error", "rebuilds",
          "last_rebuild_reason", "rebuild_water_change_kg", "rebuild_gross_exchange_kg", "rebuild_solute_change_mol"):
    assert k in a["network"], k
assert a["network"]["mass_balance_relative_error"] < 1e-9
assert "Calcite" in a["unbooked_mol"] and set(a["time_s"]) == {"chemistry", "relax", "network_update"}
PY
# A rebuild threshold out of range is refused, located.
"$exe" run "$root/inputs/examples/computed_oedometric.yaml" --check --set network.rebuild.displacement=-1 > /dev/null 2> "$out/err.txt"; rc=$?
[ $rc -eq 2 ] || fail "negative rebuild displacement: exit $rc"
grep -q "displacement" "$out/err.txt" || fail "rebuild displacement message: $(cat "$out/err.txt")"
# A prescribed-only key under computed chemistry is refused, located.
"$exe" run "$root/inputs/examples/computed_oedometric.yaml" --check --set prescribed.bond_area_rate=0.1/s > /dev/null 2> "$out/err.txt"; rc=$?
[ $rc -eq 2 ] || fail "prescribed key under computed: exit $rc"
grep -q "prescribed" "$out/err.txt" || fail "prescribed key message: $(cat "$out/err.txt")"
# reactdem compare: two scenarios side by side, one table in the history's column order, a plot.
"$exe" compare "$ex" "$root/inputs/examples/layered_oedometric.yaml" --out "$out/cmp" --set alteration.duration=6s > "$out/cmp.txt" \
  || fail "compare"
head -1 "$out/cmp/compare.csv" | grep -q '^scenario,title,t_s,axial_strain,lateral_strain,' || fail "compare.csv header: $(head -1 "$out/cmp/compare.csv")"
[ "$(wc -l < "$out/cmp/compare.csv")" -eq 3 ] || fail "compare.csv rows"
# The layered run reports per-layer stresses (Love-Weber per slab): each layer carries the 5 MPa
# axial stress within the slabs' discreteness (10 %, tests/physics/test_conservation.cpp).
$py - "$out/cmp/2_layered_oedometric/summary.json" <<'PY' || fail "layered: per-layer stresses"
import json, sys
layers = json.load(open(sys.argv[1]))["alteration"]["layers"]
assert [l["layer"] for l in layers] == ["below", "reactive", "above"], layers
for l in layers:
    for k in ("sigma_axial_initial_Pa", "sigma_axial_final_Pa", "sigma_lateral_initial_Pa", "sigma_lateral_final_Pa"):
        assert k in l, (k, l)
    assert abs(l["sigma_axial_final_Pa"] / 5e6 - 1) < 0.1, l
    assert 0 < l["sigma_lateral_final_Pa"] < l["sigma_axial_final_Pa"], l
PY
if $py -c "import matplotlib" 2> /dev/null; then [ -s "$out/cmp/compare.png" ] || fail "missing compare.png"; fi
"$exe" compare "$ex" "$root/inputs/transport/column_kin.yaml" --out "$out/cmp2" 2> "$out/cmp_err.txt"; rc=$?
[ $rc -eq 2 ] || fail "compare of a transport scenario: exit $rc"
grep -q "runs alteration scenarios" "$out/cmp_err.txt" || fail "compare message: $(cat "$out/cmp_err.txt")"
# The paper-size inputs validate (too long to run here).
for f in alteration_oedometric altered_triaxial; do
  "$exe" run "$root/inputs/entrada/$f.yaml" --check > /dev/null || fail "inputs/entrada/$f.yaml does not validate"
done
echo "alteration CLI ok"
