#!/usr/bin/env bash
# Chemistry benchmark, one command:   bench/run_chem_bench.sh [BUILD_DIR]   (default build)
# The batch calcite case of PHREEQC's reference (../shared/reference/phreeqc/cases/
# kin_calcite_A0.01_closed_phreeqc.pqi; 1 ms to 1e6 s on PHREEQC's output grid): CPU time of the
# integration (median of 20 runs) and per right-hand-side evaluation, the whole process time of
# `reactdem run inputs/chem/batch_calcite.yaml` (median of 5), the cost of one speciation solve
# (warm, as inside a right-hand side, and cold), and callgrind instruction counts of the integration.
# PHREEQC itself is not a Debian package; its numbers on this kind of machine are those of
# ../shared/reference/README.md (0.075 s of CPU for the kinetics, about 44 us per RHS evaluation).
# The same case on pitzer.dat (the Pitzer model, src/chem/pitzer.hpp) against PHREEQC's cost there,
# 185-390 us per rate evaluation (../shared/reference/README.md); the issue's target is >= 10x cheaper.
# Writes bench/results/chem_<date>_<commit>.md and .json.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd); root=$(dirname "$here")
build=${1:-$root/build}
exe=$build/bench/bench_chem; rd=$build/src/app/reactdem
[ -x "$exe" ] || { echo "bench: $exe not built (cmake -DREACTDEM_BENCH=ON; cmake --build $build)"; exit 2; }
commit=$(git -C "$root" rev-parse --short=12 HEAD); day=$(date -u +%Y-%m-%d)
out=$here/results; mkdir -p "$out"; tmp=$(mktemp -d)
db=$root/data/reactdem_co2brine.dat
"$exe" "$db" 20 > "$tmp/bench.json"
cat "$tmp/bench.json"
"$exe" "$root/tests/data/reference/phreeqc/databases/pitzer.dat" 20 > "$tmp/pitzer.json"
cat "$tmp/pitzer.json"
# Whole process: one command, including reading the database and writing every output (no plot).
for i in 1 2 3 4 5; do
  /usr/bin/time -f "%e %U %S %M" -o "$tmp/time_$i" "$rd" run "$root/inputs/chem/batch_calcite.yaml" --out "$tmp/run" --quiet --set output.plot=false
done
proc=$(cat "$tmp"/time_* | sort -n | awk 'NR==3')
# Instructions (callgrind): one batch run plus the speciation loops, minus a run with 0 repeats.
ir() { valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" "$exe" "$db" "$1" 2>&1 | awk '/Collected/ {print $4}'; }
ir1=$(ir 1); ir0=$(ir 0 || true)
python3 - "$tmp/bench.json" "$proc" "$ir1" "$ir0" "$out/chem_${day}_${commit}" "$commit" "$day" "$tmp/pitzer.json" <<'PY'
import json, platform, subprocess, sys
b = json.load(open(sys.argv[1])); wall, user, sysc, rss = sys.argv[2].split()
pz = json.load(open(sys.argv[8]))
ir1, ir0 = int(sys.argv[3]), int(sys.argv[4]) if sys.argv[4] else 0
cpu = open("/proc/cpuinfo").read().split("model name")[1].split("\n")[0].split(":", 1)[1].strip()
res = {"machine": cpu, "cores": subprocess.check_output(["nproc"]).decode().strip(), "date": sys.argv[7],
       "commit": sys.argv[6], "bench": b,
       "process": {"wall_s": float(wall), "user_s": float(user), "sys_s": float(sysc), "max_rss_kb": int(rss)},
       "callgrind_batch_run_instructions": ir1 - ir0,
       "phreeqc_reference": {"kinetics_cpu_s": 0.075, "per_rhs_us": 44, "pitzer_per_rhs_us": [185, 390]},
       "pitzer": pz}
json.dump(res, open(sys.argv[5] + ".json", "w"), indent=2)
per_rhs = b["cpu_per_rhs_us_median"]; integ = b["integration_cpu_s_median"]
md = f"""# Chemistry benchmark: batch calcite (PHREEQC reference case)

- machine: {cpu}, {res['cores']} cores; date {sys.argv[7]}; commit {sys.argv[6]}
- command: `bench/run_chem_bench.sh` (bench_chem {b['repeats']} repeats; process time median of 5)
- case: 1 kg water, 1 mol/kg NaCl, CO2-saturated at 50 C and 10 MPa (Peng-Robinson), closed;
  calcite A = 0.01 m2, Palandri & Kharaka acid + neutral + carbonate, (1 - Omega); 1 ms to 1e6 s,
  91 output times; CVODE BDF, rtol 1e-9, atol 1e-15 mol; {b['species']} species, {b['components']} components.

| quantity | reactdem | PHREEQC 3 (reference README) | ratio |
|---|---|---|---|
| CPU of the kinetics integration | {integ*1e3:.2f} ms | 75 ms | {0.075/integ:.0f}x faster |
| CPU per right-hand side (one speciation + rates) | {per_rhs:.2f} us | 44 us | {44/per_rhs:.1f}x faster |
| right-hand sides (incl. Jacobian columns) | {b['rhs_evaluations']} | about 1700 RATES calls | |
| CVODE steps / Jacobians | {b['cvode_steps']} / {b['jacobians']} | | |
| Newton iterations per speciation (in the RHS) | {b['newton_iterations_per_speciation']:.2f} | | |
| one speciation, warm start (as in a RHS) | {b['speciation_warm_us']:.2f} us ({b['speciation_warm_newton_iterations']:.1f} iterations) | | |
| one speciation, cold start | {b['speciation_cold_us']:.0f} us | | |
| whole process `reactdem run inputs/chem/batch_calcite.yaml` | {float(wall):.3f} s wall, {float(user)+float(sysc):.3f} s CPU, {int(rss)/1024:.0f} MB | | |
| instructions of one batch run (callgrind) | {(ir1-ir0)/1e6:.1f} M | | |

Accuracy at these settings: final Ca {b['final_Ca_molal']:.7g} mol/kgw (PHREEQC 0.0406724), final pH
{b['final_pH']:.4f} (4.9057); t50 and t99 within 0.1 % of PHREEQC's (tests/physics/test_chem_phreeqc.cpp).

## The same case on pitzer.dat (Pitzer model)

| quantity | reactdem | PHREEQC 3 on pitzer.dat (reference README) | ratio |
|---|---|---|---|
| CPU per right-hand side (one speciation + rates) | {pz['cpu_per_rhs_us_median']:.2f} us | 185-390 us per rate evaluation | {185/pz['cpu_per_rhs_us_median']:.0f}-{390/pz['cpu_per_rhs_us_median']:.0f}x cheaper |
| one speciation, warm start | {pz['speciation_warm_us']:.2f} us ({pz['speciation_warm_newton_iterations']:.1f} Newton iterations) | | |
| one speciation, cold start | {pz['speciation_cold_us']:.0f} us | | |
| CPU of the kinetics integration | {pz['integration_cpu_s_median']*1e3:.2f} ms | | |
| right-hand sides / CVODE steps | {pz['rhs_evaluations']} / {pz['cvode_steps']} | | |
| set-up (database, system, E-theta table, brine) | {pz['setup_cpu_s']*1e3:.0f} ms | | |

Final Ca {pz['final_Ca_molal']:.7g} mol/kgw, pH {pz['final_pH']:.4f} ({pz['species']} species: pitzer.dat has no
Ca or Na carbonate complexes). The equilibria of this model match PHREEQC's (tests/physics/test_chem_pitzer.cpp).
"""
open(sys.argv[5] + ".md", "w").write(md)
print(md)
PY
