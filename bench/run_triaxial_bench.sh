#!/usr/bin/env bash
# The seed paper's triaxial series on its sample (inputs/entrada/unaltered_triaxial.yaml: 1.27 x
# 2.54 mm, ~7,900 grains, sigma_3 = 0.69, 6.9, 20.7 MPa, each to 1.5 x the strain at peak after the
# post-peak drop, or 5 %), on 2 threads. Records wall time, steps and the quasi-static indicator
# (max inertia number) per test in bench/results/triaxial_<date>_<commit>.md.
#   bench/run_triaxial_bench.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd); root=$(dirname "$here"); build=${1:-$root/build}
commit=$(git -C "$root" rev-parse --short=12 HEAD); day=$(date -u +%Y-%m-%d)
out=$(mktemp -d)
/usr/bin/time -v "$build/src/app/reactdem" run "$root/inputs/entrada/unaltered_triaxial.yaml" --out "$out" --threads 2 --quiet 2> "$out/time.txt"
python3 - "$out" "$here/results/triaxial_${day}_${commit}.md" "$commit" "$day" <<'PY'
import json, sys, platform, os, re
out, dst, commit, day = sys.argv[1:5]
s = json.load(open(os.path.join(out, "summary.json")))
t = open(os.path.join(out, "time.txt")).read()
wall = re.search(r"Elapsed \(wall clock\) time.*: (.*)", t).group(1)
rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1))
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
with open(dst, "w") as f:
    f.write(f"# Triaxial series on the seed paper's sample, {day}, commit {commit}\n\n")
    f.write(f"Machine: {platform.node()} {cpu}, {os.cpu_count()} cores; 2 OpenMP threads.\n")
    f.write("Command: `bench/run_triaxial_bench.sh` (inputs/entrada/unaltered_triaxial.yaml)\n\n")
    sm = s["sample"]
    f.write(f"Sample: {sm['particles']} particles (paper 7928), {sm['bonds']} bonds (paper 23,178), porosity {sm['porosity']:.3f} (paper 0.39), "
            f"{sm['diameter_m']*1e3:.3f} x {sm['height_m']*1e3:.3f} mm\n\n")
    f.write(f"Whole run (build + 3 tests): wall {wall}, {s['run']['wall_time_s']:.1f} s by the program, peak RSS {rss/1024:.0f} MB, "
            f"time step {s['run']['time_step_s']:.3g} s with density scaling {s['run']['density_scaling']:g}, build steps {s['run']['build_steps']}\n\n")
    f.write("| sigma_3 MPa | steps | wall s | peak q MPa | strain at peak | E50 GPa | nu | BIp | max inertia number | max servo error (to peak) |\n|---|---|---|---|---|---|---|---|---|---|\n")
    for r in s["triaxial"]:
        f.write(f"| {r['confining_stress_Pa']/1e6:.2f} | {r['steps']} | {r.get('wall_time_s', float('nan')):.1f} | {r['peak_deviatoric_stress_Pa']/1e6:.2f} | {r['axial_strain_at_peak']:.4f} | "
                f"{r['young_modulus_Pa']/1e9:.3f} | {r['poisson_ratio']:.3f} | {r['brittleness_index']:.3f} | {r['max_inertia_number']:.2e} | "
                f"{r['max_confining_stress_error']:.3f} ({r['max_confining_stress_error_to_peak']:.3f}) |\n")
    if "mohr_coulomb" in s:
        m = s["mohr_coulomb"]
        f.write(f"\nMohr-Coulomb: cohesion {m['cohesion_Pa']/1e6:.2f} MPa, friction angle {m['friction_angle_deg']:.1f} deg\n")
print(open(dst).read())
PY
cp "$out/triaxial.png" "$here/results/triaxial_${day}_${commit}.png" 2>/dev/null || true
rm -rf "$out"
