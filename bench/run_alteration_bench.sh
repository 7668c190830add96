#!/usr/bin/env bash
# Coupled alteration benchmark (issue 9): wall time and its breakdown (chemistry, relax, network
# update) from summary.json alteration.time_s, on 2 threads:
# - inputs/examples/prescribed_k0.yaml (350-grain box, prescribed dissolution, 40 s);
# - inputs/examples/computed_oedometric.yaml (350-grain box, 1,658 pores, computed chemistry, 2 min);
# - the same computed example over 5 min at max_radius_change 0.2, plain and with the quasi-steady
#   coupling at acceleration 10 (`computed_r02`, `computed_r02_qs10`: what the acceleration gains
#   where the radius bound leaves it room, docs/alteration.md);
# - with --paper: inputs/entrada/alteration_oedometric.yaml (the 7,900-grain sample, computed
#   chemistry) for --set alteration.max_steps=3 coupled steps only, to measure the cost per step
#   against the issue's target (the default alteration until the carbonate cement is gone in
#   < 5 min on 2 cores). Several minutes (the sample is built first).
# No peer code runs this problem. Writes bench/results/alteration_<date>_<commit>.md.
# Usage: bench/run_alteration_bench.sh [BUILD_DIR] [--paper]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=build-ci; PAPER=0
for a in "$@"; do if [[ $a == --paper ]]; then PAPER=1; else BUILD=$a; fi; done
EXE=$BUILD/src/app/reactdem
commit=$(git rev-parse --short=12 HEAD)
date=$(date +%F)
out=bench/results/alteration_${date}_${commit}.md
tmp=$(mktemp -d)
export OMP_NUM_THREADS=2 OMP_WAIT_POLICY=passive
"$EXE" run inputs/examples/prescribed_k0.yaml --out "$tmp/prescribed" --quiet
"$EXE" run inputs/examples/computed_oedometric.yaml --out "$tmp/computed" --quiet
for qs in 1 10; do
  name=computed_r02; [[ $qs == 1 ]] || name=computed_r02_qs$qs
  "$EXE" run inputs/examples/computed_oedometric.yaml --out "$tmp/$name" --quiet --set alteration.duration=5min \
    --set alteration.max_radius_change=0.2 --set transport.quasi_steady.acceleration=$qs
done
if [[ $PAPER == 1 ]]; then
  "$EXE" run inputs/entrada/alteration_oedometric.yaml --out "$tmp/paper" --quiet --set alteration.max_steps=3
fi
python3 - "$tmp" "$out" "$commit" "$date" <<'PY'
import json, os, platform, sys
tmp, out, commit, date = sys.argv[1:]
rows = []
for name in ("prescribed", "computed", "computed_r02", "computed_r02_qs10", "paper"):
    f = f"{tmp}/{name}/summary.json"
    if not os.path.exists(f):
        continue
    s = json.load(open(f))
    a = s["alteration"]
    t = a["time_s"]
    steps = a["coupled_steps"]
    pores = a.get("network", {}).get("pores", "")
    net = a.get("network", {})
    aqueous = net.get("quasi_steady", {}).get("aqueous_pore_volumes", "")
    dissolved = sum(v for k, v in a["final"].items() if k.startswith("dissolved_") and v is not None)
    rows.append((name, s["sample"]["particles"], pores, steps, a["final"]["t_s"], net.get("pore_volumes", ""), aqueous,
                 dissolved, s["run"]["wall_time_s"], t["chemistry"], t["relax"], t["network_update"],
                 a["relax"]["steps_mean"], (t["chemistry"] / steps) if steps else 0.0))
sys.path.insert(0, "bench")
from bench_util import machine
with open(out, "w") as f:
    f.write(f"# Coupled alteration benchmark, {date}, commit {commit}\n\n")
    f.write(f"Machine: {machine()}; OMP_NUM_THREADS=2.\n")
    f.write("Command: `bench/run_alteration_bench.sh [--paper]`. No peer code runs a coupled alteration.\n\n")
    f.write("| run | grains | pores | coupled steps | simulated s | pore volumes | aqueous pore volumes | dissolved mol | wall s | chemistry s | relax s | network update s | DEM steps per relax | chemistry s per step |\n")
    f.write("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
    for r in rows:
        f.write("| " + " | ".join(f"{v:.4g}" if isinstance(v, float) else str(v) for v in r) + " |\n")
    f.write("\nTarget (issue 9): the paper-size sample, default oedometric alteration with computed chemistry until the\n"
            "carbonate cement is gone, < 5 min on 2 cores. The `paper` row (if present) measures 3 coupled steps only;\n"
            "docs/alteration.md gives the lower bound the radius bound puts on that run (>= 2,500 coupled steps).\n"
            "`dissolved mol`: every mineral, summed. `aqueous pore volumes`: how far the brine advanced (quasi-steady\n"
            "coupling); without acceleration it equals `pore volumes`.\n")
print(open(out).read())
PY
