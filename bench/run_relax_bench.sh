#!/usr/bin/env bash
# Relaxation benchmark (issue 11), one command:  bench/run_relax_bench.sh [BUILD_DIR] [THREADS]
# The paper's sample (about 7,900 grains, 10 x 12 servo segments, 1 MPa), a 1 % reduction of every
# bond radius, then: the approach to equilibrium every 10 steps (damped), and the steps each method
# (damped, FIRE) needs at force tolerances 1e-2, 1e-3, 1e-4, with the boundary-motion test off and
# at its default, all from one checkpoint. Step counts do not depend on the machine; wall times do.
# Writes bench/results/relax_<date>_<commit>.md and .jsonl.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd); root=$(dirname "$here")
build=${1:-$root/build}; threads=${2:-2}
exe=$build/bench/bench_relax
[ -x "$exe" ] || { echo "bench: $exe not built (cmake --build $build)"; exit 2; }
commit=$(git -C "$root" rev-parse --short=12 HEAD); day=$(date -u +%Y-%m-%d)
out=$here/results/relax_${day}_${commit}
"$exe" 1.27 2.54 10 12 "$threads" > "$out.jsonl"
python3 - "$out.jsonl" "$out.md" "$commit" "$day" <<'PY'
import json, sys, platform, os
rows = [json.loads(l) for l in open(sys.argv[1])]
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
head = rows[0]; g0 = rows[1]
trace = [r for r in rows if "trace_step" in r]
runs = [r for r in rows if "method" in r]
hf, rf = trace[-1]["height_m"], trace[-1]["radius_m"]
h0, r0 = g0["height0_m"], g0["radius0_m"]
L = [f"# Relaxation after a 1 % bond shrink, {sys.argv[4]}, commit {sys.argv[3]}", "",
     f"Machine: {platform.node()} {cpu}, {os.cpu_count()} cores; command `bench/run_relax_bench.sh` ({head['threads']} threads)", "",
     f"Sample: {head['particles']} grains, {head['bonds']} bonds (unbreakable), cylinder 1.27 x 2.54 mm, 10 x 12 servo segments, "
     f"1 MPa on every boundary; built and pre-relaxed in {head['setup_s']} s ({head['prerelax_steps']} steps).", "",
     f"Settlement after the shrink (trace end, 4000 steps): axial {h0 - hf:.3e} m, radial {r0 - rf:.3e} m.", "",
     "## Approach to equilibrium (damped), fraction of the settlement still to come", "",
     "| step | force ratio | servo error | axial left | radial left |", "|---|---|---|---|---|"]
for r in trace:
    if r["trace_step"] in (10, 20, 50, 100, 120, 150, 200, 300, 400, 500, 650, 800, 1000, 1500, 2000, 4000):
        L.append(f"| {r['trace_step']} | {r['ratio']:.1e} | {r['stress_error']:.1e} | {(r['height_m'] - hf) / (h0 - hf):.3f} | {(r['radius_m'] - rf) / (r0 - rf):.3f} |")
L += ["", "## Steps to the criterion", "",
      "| method | boundary motion tol | force tol | steps | converged | axial settlement left | wall s |", "|---|---|---|---|---|---|---|"]
for r in runs:
    if r["method"] == "force_ratio_only":
        L.append(f"| force ratio only (old relax, every 10 steps) | - | {r['tolerance']:g} | {r['steps']} | - | {(r['height_m'] - hf) / (h0 - hf):.3f} | - |")
    else:
        L.append(f"| {r['method']} | {r['boundary_motion_tolerance']:g} | {r['tolerance']:g} | {r['steps']} | {r['converged']} | "
                 f"{(r['height_m'] - hf) / (h0 - hf):.3f} | {r['wall_s']} |")
open(sys.argv[2], "w").write("\n".join(L) + "\n")
print("\n".join(L))
PY
