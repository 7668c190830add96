#!/usr/bin/env bash
# Chemistry from the command line: the three batch examples run with one command each and write
# every promised output (summary.json, run.h5, histories/kinetics.csv with the issue's columns,
# kinetics.png); --set reaches chemistry values (list items too); `reactdem brine` answers as text
# and JSON; bad chemistry input exits 2 with the file:line:col message.
set -u
exe=$1; out=$2; inputs=$(cd "$(dirname "$0")/../../inputs/chem" && pwd)
rm -rf "$out"; mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }
py=/usr/bin/python3; [ -x $py ] || py=python3

for ex in batch_calcite batch_hematite batch_mixed; do
  "$exe" run "$inputs/$ex.yaml" --out "$out/$ex" --quiet || fail "$ex"
  for f in summary.json run.h5 histories/kinetics.csv; do [ -s "$out/$ex/$f" ] || fail "$ex: missing $f"; done
  head -1 "$out/$ex/histories/kinetics.csv" | grep -q '^t_s,pH,' || fail "$ex: CSV header"
  for c in Ca_molal Fe_molal; do head -1 "$out/$ex/histories/kinetics.csv" | grep -q "$c" || fail "$ex: no $c column"; done
  if $py -c "import matplotlib" 2> /dev/null; then [ -s "$out/$ex/kinetics.png" ] || fail "$ex: no kinetics.png"; fi
  $py - "$out/$ex/summary.json" <<'PY' || fail "$ex: summary"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["conservation"]["max_relative_element_error"] < 1e-10, s["conservation"]
assert s["integration"]["rhs_evaluations"] > 0
assert "effective_config" in s and "provenance" in s
PY
done
head -1 "$out/batch_calcite/histories/kinetics.csv" | grep -q 'SI_Calcite' || fail "no SI_Calcite"
head -1 "$out/batch_calcite/histories/kinetics.csv" | grep -q 'dissolved_Calcite_mol' || fail "no dissolved_Calcite_mol"
# PHREEQC's t50 for this case is 34.56 s (../shared/reference/README.md); 1 % as in the physics test.
$py - "$out/batch_calcite/summary.json" <<'PY' || fail "calcite t50"
import json, sys
m = json.load(open(sys.argv[1]))["minerals"][0]
assert abs(m["t50_s"] / 34.56 - 1) < 0.01, m
PY

# --set reaches list items and chemistry values: doubling the area halves t50.
"$exe" run "$inputs/batch_calcite.yaml" --out "$out/area2" --quiet --set 'kinetics.minerals[0].area=0.02 m2' || fail "--set area"
$py - "$out/batch_calcite/summary.json" "$out/area2/summary.json" <<'PY' || fail "area scaling"
import json, sys
a = json.load(open(sys.argv[1]))["minerals"][0]["t50_s"]; b = json.load(open(sys.argv[2]))["minerals"][0]["t50_s"]
assert abs(a / b - 2) < 1e-3, (a, b)
PY
msg=$("$exe" run "$inputs/batch_calcite.yaml" --out "$out/bad" --set 'kinetics.minerals[4].area=1' 2>&1); rc=$?
[ $rc -eq 2 ] || fail "bad list index: rc $rc"
echo "$msg" | grep -q "index 4 is out of range" || fail "bad list index message: $msg"
"$exe" run "$inputs/batch_calcite.yaml" --check > "$out/check.json" || fail "--check"
grep -q '"palandri_kharaka_calcite"' "$out/check.json" || fail "--check lacks the effective config"

# A sweep compares kinetics scenarios: the P_CO2 convention (a list of names) changes t50 by the
# carbonate term's ratio (it is 99 % of the rate here), not the end state.
"$exe" sweep "$inputs/batch_calcite.yaml" --param "kinetics.minerals[0].rate.pco2=fugacity_atm,partial_pressure_bar" \
  --out "$out/sweep" --quiet --jobs 2 || fail "batch sweep"
$py - "$out/sweep/sweep.json" <<'PY' || fail "batch sweep report"
import json, sys
rows = json.load(open(sys.argv[1]))["rows"]
assert len(rows) == 3 and all(r["ok"] for r in rows), rows
f, p = rows[1]["t50_Calcite_s"], rows[2]["t50_Calcite_s"]
assert 1.3 < f / p < 1.8, (f, p)
assert abs(rows[1]["dissolved_Calcite_mol"] / rows[2]["dissolved_Calcite_mol"] - 1) < 1e-9
PY

# brine: text and JSON.
"$exe" brine --temperature 50degC --pressure 10MPa --nacl 1 --co2-saturated --equilibrate-with Calcite > "$out/brine.txt" || fail "brine"
grep -q '^pH 4.899' "$out/brine.txt" || fail "brine pH: $(head -1 "$out/brine.txt")"
"$exe" brine --temperature 50degC --pressure 10MPa --nacl 1 --co2-saturated --json > "$out/brine.json" || fail "brine --json"
$py - "$out/brine.json" <<'PY' || fail "brine json"
import json, sys
j = json.load(open(sys.argv[1]))
assert abs(j["pH"] - 3.0684) < 0.005, j["pH"]
assert abs(j["CO2_molal"] / 0.97192 - 1) < 0.005, j["CO2_molal"]
for k in ("molalities", "saturation_indices", "ionic_strength_molal", "gas"):
    assert k in j, k
PY
"$exe" brine --nacl 1 --co2-saturated --co2-model duan_sun --json > "$out/brine_ds.json" || fail "brine duan_sun"
msg=$("$exe" brine --temperature 50 2>&1); rc=$?
[ $rc -eq 2 ] || fail "brine bad temperature: rc $rc"
echo "$msg" | grep -q -- "--temperature: 50 K is outside 0-300 C" || fail "brine temperature message: $msg"
msg=$("$exe" brine --nacl 1 --equilibrate-with Calcit 2>&1); rc=$?
[ $rc -eq 2 ] || fail "brine unknown mineral: rc $rc ($msg)"
echo "$msg" | grep -q -- "--equilibrate-with Calcit: .*did you mean 'Calcite'" || fail "brine mineral message: $msg"
# Any brine (issue 13): --molality EL=VALUE. Mass balance holds (K and Cl as given, per kg water,
# with the CO2 that came in), charge balances, and Duan & Sun (2003, eq. 9) treat K as Na: a 1 m KCl
# brine dissolves exactly the CO2 of a 1 m NaCl brine under co2_model duan_sun.
"$exe" brine --molality K=1 --molality Cl=1 --co2-saturated --co2-model duan_sun --json > "$out/kcl.json" || fail "KCl brine"
"$exe" brine --nacl 1 --co2-saturated --co2-model duan_sun --json > "$out/nacl_ds.json" || fail "NaCl brine"
"$exe" brine --molality Ca=1 --molality Cl=2 --json > "$out/cacl2.json" || fail "CaCl2 brine"
# A brine without Na needs no Na among --components (--nacl 0, its default, adds nothing).
"$exe" brine --molality K=1 --molality Cl=1 --components K Cl C --co2-saturated > /dev/null || fail "KCl brine without Na"
$py - "$out/kcl.json" "$out/nacl_ds.json" "$out/cacl2.json" <<'PY' || fail "--molality brines"
import json, sys
k, n, c = (json.load(open(f)) for f in sys.argv[1:])
assert abs(k["molalities"]["K"] / k["molalities"]["Cl"] - 1) < 1e-12, k["molalities"]
assert abs(k["charge_eq_per_kgw"]) < 1e-12, k["charge_eq_per_kgw"]
assert abs(k["CO2_molal"] / n["CO2_molal"] - 1) < 1e-12, (k["CO2_molal"], n["CO2_molal"])
assert abs(c["molalities"]["Cl"] / c["molalities"]["Ca"] - 2) < 1e-12, c["molalities"]
# I = 0.5 sum m z^2 = 3 mol/kg for 1 m CaCl2 without ion pairs (the builtin data has none for Ca-Cl).
assert abs(c["ionic_strength_molal"] - 3.0) < 1e-3, c["ionic_strength_molal"]
print("KCl CO2", k["CO2_molal"], "NaCl CO2", n["CO2_molal"], "CaCl2 I", c["ionic_strength_molal"])
PY
# --salt NAME=VALUE is the salt's elements (chem::salt_ions): 0.5 m Na2SO4 + 1 m KCl is Na 1, S 0.5, K 1, Cl 1.
"$exe" brine --database pitzer.dat --salt Na2SO4=0.5 --salt KCl=1 --json > "$out/salts.json" || fail "--salt brine"
"$exe" brine --database pitzer.dat --molality Na=1 --molality S=0.5 --molality K=1 --molality Cl=1 --json > "$out/salts_el.json" || fail "element brine"
$py - "$out/salts.json" "$out/salts_el.json" <<'PY' || fail "--salt equals its elements"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
assert a["molalities"] == b["molalities"], (a["molalities"], b["molalities"])
assert abs(a["pH"] - b["pH"]) == 0, (a["pH"], b["pH"])
PY
msg=$("$exe" brine --salt NaCI=1 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$msg" | grep -q -- "--salt: salt 'NaCI' is not known (known: NaCl, KCl, CaCl2, MgCl2, Na2SO4)" || fail "bad --salt: rc $rc, $msg"
msg=$("$exe" brine --molality K 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$msg" | grep -q -- "--molality 'K': expected ELEMENT=MOLALITY" || fail "bad --molality: rc $rc, $msg"
# Pitzer (issue 13): pitzer.dat selects the model by itself; PHREEQC's state for 3 m NaCl at 50 C and
# 20 MPa with calcite is pH 4.6535 (equilibrium_pitzer_50C.csv); the Pitzer batch example runs.
pz="$(dirname "$inputs")/../tests/data/reference/phreeqc/databases/pitzer.dat"
"$exe" brine --database "$pz" --components Na Cl C Ca --temperature 50degC --pressure 20MPa --nacl 3 --co2-saturated \
  --equilibrate-with Calcite --json > "$out/pitzer.json" || fail "pitzer brine"
$py - "$out/pitzer.json" <<'PY' || fail "pitzer brine json"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["activity_model"] == "pitzer", j.get("activity_model")
assert abs(j["pH"] - 4.6535) < 0.001, j["pH"]
PY
# Without --components, the defaults pitzer.dat lacks (Fe(3)) are left out and named; given ones must exist.
"$exe" brine --database pitzer.dat --nacl 3 --json > "$out/pitzer_default.json" 2>/dev/null || fail "pitzer brine, default components"
$py - "$out/pitzer_default.json" <<'PY' || fail "pitzer dropped_components"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["dropped_components"] == ["Fe(3)"], j["dropped_components"]
PY
msg=$("$exe" brine --database pitzer.dat --components Na Cl 'Fe(3)' 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$msg" | grep -q "component 'Fe(3)' has no SOLUTION_MASTER_SPECIES entry" || fail "given component: rc $rc, $msg"
"$exe" run "$inputs/batch_calcite_pitzer.yaml" --out "$out/pitzer_batch" --quiet || fail "pitzer batch"
$py - "$out/pitzer_batch/summary.json" <<'PY' || fail "pitzer batch summary"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["activity_model"] == "pitzer", s["activity_model"]
assert s["conservation"]["max_relative_element_error"] < 1e-9, s["conservation"]
PY
# Redox (issue 13): the hematite example under redox equilibrium writes pe and the valence columns;
# Fe(III) is what hematite released, Fe(II) the part water reduced (PHREEQC: 5.0337e-10, pe 13.37).
"$exe" run "$inputs/batch_hematite_redox.yaml" --out "$out/redox" --quiet || fail "redox batch"
$py - "$out/redox/histories/kinetics.csv" "$out/redox/summary.json" <<'PY' || fail "redox batch outputs"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for c in ("pe", "Fe(2)_molal", "Fe(3)_molal", "Fe_molal"):
    assert c in rows[0], (c, list(rows[0]))
last = rows[-1]
assert abs(float(last["Fe(3)_molal"]) / 5.0337e-10 - 1) < 0.02, last["Fe(3)_molal"]
assert abs(float(last["pe"]) - 13.37) < 0.05, last["pe"]
s = json.load(open(sys.argv[2]))
assert s["redox"] is True and "pe" in s["final_solution"], s["final_solution"].keys()
PY
"$exe" brine --redox --components Na Cl C Fe --molality 'Fe(3)=1e-6' --json > "$out/redox_brine.json" || fail "redox brine"
$py - "$out/redox_brine.json" <<'PY' || fail "redox brine json"
import json, sys
j = json.load(open(sys.argv[1])); v = j["valence_molalities"]
assert abs(v["Fe(2)"] + v["Fe(3)"] - j["molalities"]["Fe"]) < 1e-15, v
assert v["Fe(3)"] > 0.99e-6 and j["redox"] is True, (v, j["pe"])
PY
msg=$("$exe" brine --redox --components Na Cl --molality 'Na(1)=1' 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$msg" | grep -q "brine component 'Na(1)': Na has no valence states in this database" \
  || fail "redox valence of a one-valence element: rc $rc, $msg"
msg=$("$exe" brine --database "$pz" --components Na Cl C --activity-model pitzr 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$msg" | grep -q "activity model 'pitzr' is not known (wateq, davies, bdot, ideal, pitzer)" \
  || fail "bad --activity-model: rc $rc, $msg"
echo "PASS"
