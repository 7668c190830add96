#!/usr/bin/env bash
# Pore network and reactive transport benchmark, side by side with YADE FlowEngine in one run:
# - extraction + flow on the 8000-grain dense packing (tests/data/packing8000, the DEM peers'
#   packing): `reactdem permeability --json` on one thread and YADE 2023.02a's FlowEngine on one
#   core (bench/peers/yade_permeability.py; Debian package yade; skipped with a note when absent),
#   five interleaved pairs (medians, and the median of the pairs' ratios); pores, permeability, time;
# - the PHREEQC kinetic calcite column (inputs/transport/column_kin.yaml) as posed (split lie,
#   rtol 1e-5), at rtol 1e-9 (the accuracy reference), split strang at rtol 1e-9 and split source:
#   CPU per cell-step beside PHREEQC's 2.8 ms (../shared/reference/README.md; PHREEQC is not a
#   Debian package), the plateau's error and the largest effluent difference from the reference;
# - with --sample-flow: inputs/transport/sample_flow.yaml (builds the 7,900-grain sample, 5 pore
#   volumes of reactive flow) on 2 threads, with its time breakdown, in both splits (source is the
#   example's own, lie is set; about 2.5 minutes).
# Peak memory from /usr/bin/time when present. Writes bench/results/pore_<date>_<commit>.md.
# Usage: bench/run_pore_bench.sh [BUILD_DIR] [--sample-flow]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=build-ci; SAMPLE_FLOW=0
for a in "$@"; do if [[ $a == --sample-flow ]]; then SAMPLE_FLOW=1; else BUILD=$a; fi; done
EXE=$BUILD/src/app/reactdem
commit=$(git rev-parse --short=12 HEAD)
date=$(date +%F)
out=bench/results/pore_${date}_${commit}.md
tmp=$(mktemp -d)
# Interleaved: reactdem, then YADE, five times, so that both see the same machine (this VM's speed
# drifts by 25-50 % within minutes); the ratio is the median of the five pairs' ratios.
for k in 1 2 3 4 5; do
  OMP_NUM_THREADS=1 "$EXE" permeability tests/data/packing8000/packing.txt --json > "$tmp/perm$k.json"
  if command -v yade > /dev/null; then
    yade -n -x -j1 bench/peers/yade_permeability.py tests/data/packing8000 "$tmp/yade$k.json" > "$tmp/yade$k.log" 2>&1 || true
  fi
done
# The column as the scenario poses it (split lie, rtol 1e-5), the same at rtol 1e-9 (the accuracy
# reference), Strang at rtol 1e-9 and the source split; three runs each (CPU: the median).
for k in 1 2 3; do
  "$EXE" run inputs/transport/column_kin.yaml --out "$tmp/col_$k" --quiet
  "$EXE" run inputs/transport/column_kin.yaml --out "$tmp/col_tight_$k" --quiet --set solver.rtol=1e-9
  "$EXE" run inputs/transport/column_kin.yaml --out "$tmp/col_strang_$k" --quiet --set transport.split=strang --set solver.rtol=1e-9
  "$EXE" run inputs/transport/column_kin.yaml --out "$tmp/col_source_$k" --quiet --set transport.split=source
done
if [[ $SAMPLE_FLOW == 1 ]]; then
  timed=()
  [[ -x /usr/bin/time ]] && timed=(/usr/bin/time -f "%M")
  for split in lie source; do
    tag=sflow; [[ $split == source ]] && tag=sflow_source
    if [[ ${#timed[@]} -gt 0 ]]; then
      "${timed[@]}" -o "$tmp/$tag.rss" "$EXE" run inputs/transport/sample_flow.yaml --out "$tmp/$tag" --quiet --set transport.split=$split
    else
      "$EXE" run inputs/transport/sample_flow.yaml --out "$tmp/$tag" --quiet --set transport.split=$split
    fi
  done
fi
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
both = statistics.median(r["time_s"]["extraction"] + r["time_s"]["flow"] for r in runs)
cpuinfo = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), platform.processor())
r = runs[0]
ys = [json.load(open(f"{tmp}/yade{k}.json")) for k in range(1, 6) if os.path.exists(f"{tmp}/yade{k}.json")]
y = ys[0] if len(ys) == 5 else None
if y:
    y_time = statistics.median(v["time_triangulation_and_solve_s"] for v in ys)
    pair = sorted(v["time_triangulation_and_solve_s"] / (r_["time_s"]["extraction"] + r_["time_s"]["flow"]) for v, r_ in zip(ys, runs))
with open(out, "w") as f:
    f.write(f"# Pore network and transport benchmark, {date}, commit {commit}\n\n")
    f.write(f"Machine: {cpuinfo}, {os.cpu_count()} cores. Command: bench/run_pore_bench.sh\n\n")
    f.write("| what | reactdem | peer / target |\n|---|---|---|\n")
    f.write(f"| extraction, 8000 grains, 1 thread | {ext:.3f} s | target < 2 s |\n")
    f.write(f"| flow solve (AMG-preconditioned CG, {r['cg_iterations']} iterations), 1 thread | {flow:.3f} s | target < 0.5 s |\n")
    if y:
        f.write(f"| extraction + flow, 1 core (median of 5, interleaved with YADE) | {both:.3f} s | YADE FlowEngine {y_time:.3f} s "
                f"(median of 5); YADE / reactdem per interleaved pair: median {statistics.median(pair):.2f}x, "
                f"range {pair[0]:.2f}-{pair[-1]:.2f}x; target >= 2x |\n")
        f.write(f"| pores (cells) | {r['pores']} ({r['pores'] + r['health']['merged_cells']} cells before merging) | YADE {y['cells']} cells |\n")
        f.write(f"| permeability along z | {r['permeability_m2']:.4e} m2 | YADE {y['permeability_m2']:.4e} m2 ({r['permeability_m2'] / y['permeability_m2']:.3f}x) |\n")
    else:
        f.write("| YADE FlowEngine | not run (yade not installed) | |\n")
    f.write(f"| throats, porosity | {r['throats']}, {r['porosity']:.4f} | |\n")
    f.write(f"| peak memory of `reactdem permeability` | {mem} | |\n")
    def effluent(tag):
        import csv
        return [(float(r["Ca_molal"]), float(r["pH"])) for r in csv.DictReader(open(f"{tmp}/{tag}_1/histories/effluent.csv"))]
    tight = effluent("col_tight")
    for tag, rtol in (("col", "1e-5"), ("col_tight", "1e-9"), ("col_strang", "1e-9"), ("col_source", "1e-5")):
        cs = [json.load(open(f"{tmp}/{tag}_{k}/summary.json")) for k in (1, 2, 3)]
        c = cs[0]
        cc = statistics.median(x["cost"]["cpu_per_cell_step_ms"] for x in cs)
        ca = c["effluent_final"]["Ca_molal"]
        e = effluent(tag)
        dca = max(abs(a[0] / b[0] - 1) for a, b in zip(e, tight))
        dph = max(abs(a[1] - b[1]) for a, b in zip(e, tight))
        f.write(f"| column (20 cells, 100 shifts, split {c['split']}, rtol {rtol}): CPU per cell-step (median of 3), CVODE steps per cell-step | {cc:.3f} ms, "
                f"{c['integration']['cvode_steps_per_cell_step']:.1f} | PHREEQC 2.8 ms ({2.8 / cc:.1f}x); target 20x |\n")
        f.write(f"| column (split {c['split']}, rtol {rtol}): effluent Ca at 5 PV; largest difference over the history from lie at rtol 1e-9 | {ca:.6f} mol/kgw ({100 * (ca / 0.039728 - 1):+.2f} %); "
                f"Ca {dca:.1e} relative, pH {dph:.1e} | PHREEQC 0.039728 |\n")
    for tag in ("sflow", "sflow_source"):
        if not os.path.exists(f"{tmp}/{tag}/summary.json"):
            continue
        s = json.load(open(f"{tmp}/{tag}/summary.json"))
        c = s["cost"]
        f.write(f"| sample_flow (split {s['split']}): {s['pores']} pores, 5 PV, 2 threads | {s['run']['wall_time_s']:.1f} s wall (sample {c['wall_sample_s']:.1f}, "
                f"network+flow {c['wall_network_and_flow_s']:.1f}, cells {c['wall_cells_s']:.1f}, transport+reactions {c['wall_transport_s']:.1f}) | target < 60 s |\n")
        f.write(f"| sample_flow (split {s['split']}): permeability, dissolved calcite | {s['permeability_m2']:.4e} m2, {s['dissolved']['dissolved_Calcite_mol']:.4e} mol "
                f"of {s['minerals_initial']['Calcite_mol']:.4e} | balance {s['mass_balance_relative_error']:.1e} |\n")
        if os.path.exists(f"{tmp}/{tag}.rss"):
            rss = int(open(f"{tmp}/{tag}.rss").read().split()[-1])
            f.write(f"| sample_flow (split {s['split']}): peak memory (sample build included) | {rss / 1024:.0f} MB, "
                    f"{rss / s['pores']:.1f} KB per pore | |\n")
print(open(out).read())
PY
