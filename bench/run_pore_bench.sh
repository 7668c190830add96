#!/usr/bin/env bash
# Pore network and reactive transport benchmark: extraction and flow on the 8000-grain dense
# packing (tests/data/packing8000, the DEM peers' packing), median of 5 runs of
# `reactdem permeability --json`; the PHREEQC kinetic calcite column (inputs/transport/column_kin.yaml),
# CPU per cell-step beside PHREEQC's 2.8 ms (../shared/reference/README.md; PHREEQC is not a Debian
# package, so it is not run here). Peak memory from /usr/bin/time when present.
# Writes bench/results/pore_<date>_<commit>.md. Usage: bench/run_pore_bench.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build-ci}
EXE=$BUILD/src/app/reactdem
commit=$(git rev-parse --short=12 HEAD)
date=$(date +%F)
out=bench/results/pore_${date}_${commit}.md
tmp=$(mktemp -d)
for k in 1 2 3 4 5; do "$EXE" permeability tests/data/packing8000/packing.txt --json > "$tmp/perm$k.json"; done
"$EXE" run inputs/transport/column_kin.yaml --out "$tmp/col" --quiet
mem="n/a"
if [[ -x /usr/bin/time ]]; then
  mem=$( { /usr/bin/time -f "%M" "$EXE" permeability tests/data/packing8000/packing.txt > /dev/null; } 2>&1 | tail -1 )" KB"
fi
python3 - "$tmp" "$out" "$commit" "$date" "$mem" <<'PY'
import json, sys, statistics, platform, os
tmp, out, commit, date, mem = sys.argv[1:]
runs = [json.load(open(f"{tmp}/perm{k}.json")) for k in range(1, 6)]
ext = statistics.median(r["time_s"]["extraction"] for r in runs)
flow = statistics.median(r["time_s"]["flow"] for r in runs)
col = json.load(open(f"{tmp}/col/summary.json"))
cpu = col["cost"]["cpu_per_cell_step_ms"]
cpuinfo = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), platform.processor())
r = runs[0]
with open(out, "w") as f:
    f.write(f"# Pore network and transport benchmark, {date}, commit {commit}\n\n")
    f.write(f"Machine: {cpuinfo}, {os.cpu_count()} cores.\n\n")
    f.write("| what | reactdem | target / peer |\n|---|---|---|\n")
    f.write(f"| extraction, 8000 grains ({r['pores']} pores, {r['throats']} throats) | {ext:.3f} s | < 2 s |\n")
    f.write(f"| flow solve (Jacobi CG, {r['cg_iterations']} iterations) | {flow:.3f} s | < 0.5 s |\n")
    f.write(f"| peak memory of `reactdem permeability` | {mem} | |\n")
    f.write(f"| permeability, porosity | {r['permeability_m2']:.4e} m2, {r['porosity']:.4f} | YADE FlowEngine not run (not installed) |\n")
    f.write(f"| column (20 cells, 100 shifts): CPU per cell-step | {cpu:.3f} ms | PHREEQC 2.8 ms; target 20x cheaper (0.14 ms) |\n")
    f.write(f"| column effluent Ca at 5 PV | {col['effluent_final']['Ca_molal']:.6f} mol/kgw | PHREEQC 0.039728 |\n")
print(open(out).read())
PY
