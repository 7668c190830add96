#!/usr/bin/env bash
# DEM benchmark beside LAMMPS on the shared peer problem (../shared/peers/dem), one command:
#   bench/run_bench.sh [BUILD_DIR]          (default build; needs `scripts/install-deps.sh --peers`)
# Measures, in one run on this machine: reactdem (unbonded Hertz-Mindlin and bonded) on 1 and 2
# threads, LAMMPS gran/hertz/history on 1 and 2 MPI ranks, the cost at N = 1k, 8k, 64k,
# instructions per particle-step from callgrind (difference of 100- and 300-step runs, as
# ../shared/peers/dem/callgrind_peers.sh does), and peak memory. Writes
# bench/results/dem_<date>_<commit>.md and .json. The timed runs go in REPEATS rounds (default 3),
# each round every run once in the same order, so that a slow phase of a shared machine hits every
# run alike; each run reports its fastest round, with the range of all rounds beside it (one round
# of the 2026-12-25 runs put reactdem's two threads 28 % slower than the same binary ran minutes
# later).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd); root=$(dirname "$here")
build=${1:-$root/build}
peers=$(cd "$root/../shared/peers/dem" && pwd); pack=$peers/packing8000
exe=$build/bench/bench_dem
[ -x "$exe" ] || { echo "bench: $exe not built (cmake --build $build)"; exit 2; }
command -v lmp > /dev/null || { echo "bench: LAMMPS (lmp) missing: scripts/install-deps.sh --peers"; exit 2; }
commit=$(git -C "$root" rev-parse --short=12 HEAD); day=$(date -u +%Y-%m-%d)
out=$here/results; mkdir -p "$out"; tmp=$(mktemp -d)
steps=${STEPS:-5000}
repeats=${REPEATS:-3}
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}  # explicit (the programs would set it themselves: common/process.hpp)
json=$tmp/runs.jsonl; : > "$json"

rd() { # label mode steps replicate threads
  local r; r=$("$exe" "$pack" "$2" "$3" "$4" "$5"); echo "{\"label\": \"$1\", \"code\": \"reactdem\", \"run\": $r}" >> "$json"; echo "$1: $r"; }
lmp_run() { # label ranks
  local cmd=(lmp -log none -in "$peers/in.lammps_hertz" -var pack "$pack" -var nsteps "$steps" -var vwall 0.146 -var model hertzhist)
  [ "$2" -gt 1 ] && cmd=(mpirun --allow-run-as-root --oversubscribe --bind-to core -np "$2" "${cmd[@]}")
  local loop; loop=$(cd "$tmp" && "${cmd[@]}" 2>&1 | awk '/^Loop time of/ {print $4}')
  echo "{\"label\": \"$1\", \"code\": \"lammps gran/hertz/history\", \"run\": {\"particles\": 8000, \"steps\": $steps, \"loop_s\": $loop, \"particle_steps_per_s\": $(python3 -c "print(8000*$steps/$loop)"), \"threads\": $2}}" >> "$json"
  echo "$1: loop $loop s"; }

for round in $(seq "$repeats"); do
  echo "round $round of $repeats"
  lmp_run lammps_1 1
  rd hertz_8k_1t hertz "$steps" 1 1
  lmp_run lammps_2 2
  rd hertz_8k_2t hertz "$steps" 1 2
  rd bonded_8k_1t bonded "$steps" 1 1
  rd bonded_8k_2t bonded "$steps" 1 2
  rd bonded_intact_8k_1t bonded_intact "$steps" 1 1
  rd bonded_intact_8k_2t bonded_intact "$steps" 1 2
  rd hertz_1k_1t hertz "$steps" 0.125 1
  rd hertz_64k_1t hertz $((steps / 5)) 8 1
  rd hertz_64k_2t hertz $((steps / 5)) 8 2
done

# Instructions per particle-step (callgrind), reactdem and LAMMPS, 100 and 300 steps.
ir() { grep -E '^(summary|totals):' "$1" | head -1 | awk '{print $2}'; }
for n in 100 300; do
  valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.rd_hertz.$n" "$exe" "$pack" hertz $n 1 1 > /dev/null 2>&1
  valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.rd_bonded.$n" "$exe" "$pack" bonded $n 1 1 > /dev/null 2>&1
  (cd "$tmp" && valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.lammps.$n" lmp -log none -in "$peers/in.lammps_hertz" \
     -var pack "$pack" -var nsteps $n -var vwall 0.146 -var model hertzhist > /dev/null 2>&1)
done
for k in rd_hertz rd_bonded lammps; do
  a=$(ir "$tmp/cg.$k.100"); b=$(ir "$tmp/cg.$k.300")
  echo "{\"label\": \"callgrind_$k\", \"instructions_per_particle_step\": $(( (b - a) / (200 * 8000) ))}" >> "$json"
done

python3 - "$json" "$out/dem_${day}_${commit}" "$commit" "$day" <<'PY'
import json, sys, platform, os
rows_all = [json.loads(l) for l in open(sys.argv[1])]
# One row per label: the fastest round, with every round's loop time beside it.
by, rows = {}, []
for r in rows_all:
    if "run" in r:
        r["run"]["loop_s_all"] = [r["run"]["loop_s"]]
    k = r["label"]
    if k not in by:
        by[k] = r
        rows.append(r)
    elif "run" in r:
        every = by[k]["run"]["loop_s_all"] + [r["run"]["loop_s"]]
        if r["run"]["loop_s"] < by[k]["run"]["loop_s"]:
            rows[rows.index(by[k])] = r
            by[k] = r
        by[k]["run"]["loop_s_all"] = every
def ps(label): return by[label]["run"]["particle_steps_per_s"]
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
meta = {"commit": sys.argv[3], "date": sys.argv[4], "machine": f"{platform.node()} {cpu}, {os.cpu_count()} cores",
        "rounds": max(len(r["run"]["loop_s_all"]) for r in rows if "run" in r)}
res = {"meta": meta, "runs": rows}
res["ratios"] = {
  "hertz_vs_lammps_1core": ps("hertz_8k_1t") / ps("lammps_1"),
  "hertz_vs_lammps_2cores": ps("hertz_8k_2t") / ps("lammps_2"),
  "bonded_cost_over_hertz_1t": ps("hertz_8k_1t") / ps("bonded_8k_1t"),
  "bonded_intact_cost_over_hertz_1t": ps("hertz_8k_1t") / ps("bonded_intact_8k_1t"),
  "two_threads_over_one_hertz_8k": ps("hertz_8k_2t") / ps("hertz_8k_1t"),
  "cost_per_particle_step_64k_over_8k_1t": ps("hertz_8k_1t") / ps("hertz_64k_1t"),
  "cost_per_particle_step_1k_over_8k_1t": ps("hertz_8k_1t") / ps("hertz_1k_1t"),
}
json.dump(res, open(sys.argv[2] + ".json", "w"), indent=2)
with open(sys.argv[2] + ".md", "w") as f:
    f.write(f"# DEM benchmark, {meta['date']}, commit {meta['commit']}\n\nMachine: {meta['machine']}\n\n")
    f.write("Command: `bench/run_bench.sh` (peer problem ../shared/peers/dem, 5000 steps unless noted); "
            f"{meta['rounds']} rounds, each run's fastest shown, the range of its rounds beside it\n\n")
    f.write("| run | code | particles | bonds | steps | threads/ranks | loop s | rounds, s | particle-steps/s | peak RSS MB |\n"
            "|---|---|---|---|---|---|---|---|---|---|\n")
    for r in rows:
        if "run" not in r: continue
        u = r["run"]
        f.write(f"| {r['label']} | {r['code']} | {u['particles']} | {u.get('bonds', '-')} | {u['steps']} | {u['threads']} | "
                f"{u['loop_s']:.3f} | {min(u['loop_s_all']):.3f}-{max(u['loop_s_all']):.3f} | "
                f"{u['particle_steps_per_s']/1e6:.2f} M | {u.get('peak_rss_kb', 0)/1024:.1f} |\n")
    f.write("\n| callgrind | instructions per particle-step |\n|---|---|\n")
    for r in rows:
        if "instructions_per_particle_step" in r:
            f.write(f"| {r['label']} | {r['instructions_per_particle_step']} |\n")
    f.write("\n| ratio | value |\n|---|---|\n")
    for k, v in res["ratios"].items(): f.write(f"| {k} | {v:.3f} |\n")
print(open(sys.argv[2] + ".md").read())
PY
rm -rf "$tmp"
