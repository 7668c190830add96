#!/usr/bin/env bash
# True restarts (issue 12, issue 9): a triaxial series stopped by --time-limit (several times, the
# first ones in its sample build, resumed on alternating thread counts), by SIGTERM and by SIGKILL and continued with `reactdem run --resume`
# ends bit for bit where the uninterrupted run does (tests/cli/compare_runs.py: every history, every
# run.h5 dataset, the summary without wall times). Also: the folder lock, a folder holding an
# interrupted run, a damaged checkpoint, the exit codes and the provenance.
set -u
exe=$1; src=$2; out=$3
rm -rf "$out"; mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }
trap 'jobs -p | xargs -r kill -9 2> /dev/null' EXIT
py=/usr/bin/python3; [ -x $py ] || py=python3
$py -c "import h5py" 2> /dev/null || { echo "SKIP: h5py is not installed"; exit 0; }
scenario="$src/inputs/examples/triaxial_small.yaml"
# Two of the example's three tests and no plots: about 5 s uninterrupted on one core.
args=(--set 'test.confining_stresses=[0.5 MPa, 5 MPa]' --set output.plot=false --set output.checkpoint_interval=0.2s)
compare() { $py "$src/tests/cli/compare_runs.py" "$out/ref" "$1" || fail "$1 differs from the uninterrupted run"; }
# The stop counts below must not depend on the machine's speed (CI once ran a 10 s alteration in
# under 2 s, so a fixed 1 s limit stopped it once). Each case's --time-limit is therefore the
# smaller of its nominal value and a fraction of what its uninterrupted reference run took here:
# limit_for NOMINAL_S REF_S DIVISOR.
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { print b - a }'; }  # seconds since the time T0 of now
limit_for() { awk -v a="$1" -v r="$2" -v d="$3" 'BEGIN { l = r / d; if (l > a) l = a; if (l < 0.01) l = 0.01; printf "%.3fs", l }'; }

t0=$(now)
env -u GLIBC_TUNABLES "$exe" run "$scenario" --out "$out/ref" -j 2 -q "${args[@]}" || fail "reference run"
ref_s=$(since "$t0")
[ -e "$out/ref/checkpoint.bin" ] && fail "a completed run left its checkpoint"
grep -q '"scenario_sha256": "'"$(sha256sum "$scenario" | cut -d' ' -f1)"'"' "$out/ref/summary.json" || fail "scenario hash"
grep -q '"command_line"' "$out/ref/summary.json" && grep -q '"dirty_tree"' "$out/ref/summary.json" || fail "provenance"
# The program sets its own process environment when the user has not (common/process.hpp).
grep -q '"GLIBC_TUNABLES": "glibc.malloc.hugetlb=1"' "$out/ref/summary.json" || fail "provenance: environment"
# One XDMF time series per specimen, with the walls (issue 12); ParaView opens them when installed.
for sp in triaxial_0.50MPa triaxial_5.00MPa; do
  for f in "$sp.xdmf" "${sp}_particles.xdmf" "${sp}_bonds.xdmf" "${sp}_walls.xdmf"; do [ -s "$out/ref/$f" ] || fail "missing $f"; done
done
grep -q 'TopologyType="Quadrilateral"' "$out/ref/walls.xdmf" || fail "walls.xdmf topology"
pv=$(command -v pvbatch || command -v pvpython)
if [ -n "$pv" ] && command -v xvfb-run > /dev/null; then
  timeout 300 xvfb-run -a "$pv" "$src/tests/cli/check_series_xdmf.py" "$out/ref" triaxial_0.50MPa triaxial_5.00MPa \
    > "$out/pv.txt" 2>&1 || fail "ParaView: $(tail -5 "$out/pv.txt")"
  grep -q "series xdmf ok" "$out/pv.txt" || fail "ParaView check"
else
  echo "skipped: the ParaView check of the series XDMF (no pvpython/pvbatch or xvfb-run; scripts/install-deps.sh --peers installs them)"
fi

# 1. --time-limit: stop, resume, stop again ... on 1 and 2 threads in turn. The reference ran on
# 2 threads, these stops alternate 1 and 2: a tenth of its time gives about ten stops.
lim=$(limit_for 0.5 "$ref_s" 10)
"$exe" run "$scenario" --out "$out/limit" -j 1 -q --time-limit "$lim" "${args[@]}"
rc=$?; [ $rc = 5 ] || fail "--time-limit exit status $rc (expected 5)"
[ -s "$out/limit/checkpoint.bin" ] || fail "no checkpoint after --time-limit"
stops=1
for i in $(seq 1 60); do
  "$exe" run --resume "$out/limit" -j $((1 + i % 2)) -q --time-limit "$lim" 2> "$out/limit.err"; rc=$?
  [ $rc = 0 ] && break
  [ $rc = 5 ] || { cat "$out/limit.err"; fail "resume $i exit status $rc"; }
  grep -q "continue with 'reactdem run --resume" "$out/limit.err" || fail "the stop message says how to continue"
  stops=$((stops + 1))
done
[ $rc = 0 ] || fail "the run did not finish in 60 resumes"
[ $stops -ge 3 ] || fail "only $stops stops: the test did not interrupt the loading"
# The sample build (about 2 s) is checkpointed and resumed too: the first stops fall in it.
grep -q "checkpoint: sample build" "$out/limit/run.log" && grep -q "resumed from .*: the sample build" "$out/limit/run.log" \
  || fail "no stop fell in the sample build (run.log)"
grep -q '"resumes": '$stops "$out/limit/summary.json" || fail "summary counts $stops resumes"
compare "$out/limit"
echo "time-limit: $stops stops, equal to the uninterrupted run"

# 2. SIGTERM: a checkpoint at the next chunk, exit 5; meanwhile a second run into the folder is refused.
wait_for() {  # file, pattern: waits up to 60 s for a line of the log
  for _ in $(seq 1 600); do grep -q "$2" "$1" 2> /dev/null && return 0; sleep 0.1; done; return 1
}
"$exe" run "$scenario" --out "$out/term" -j 1 -q "${args[@]}" & pid=$!
wait_for "$out/term/run.log" "checkpoint: test 1 of 2, step" || fail "no checkpoint in the log"
"$exe" run "$scenario" --out "$out/term" -q "${args[@]}" 2> "$out/lock.err"; rc=$?
[ $rc = 4 ] && grep -q "in use by another reactdem run" "$out/lock.err" || { cat "$out/lock.err"; fail "lock: status $rc"; }
kill -TERM $pid; wait $pid; rc=$?
[ $rc = 5 ] || fail "SIGTERM: exit status $rc (expected 5; 0 means the run ended before the signal)"
"$exe" run --resume "$out/term" -j 2 -q || fail "resume after SIGTERM"
compare "$out/term"
echo "SIGTERM: equal to the uninterrupted run"

# 3. SIGKILL in the second test: the last periodic checkpoint is kept.
"$exe" run "$scenario" --out "$out/kill" -j 1 -q "${args[@]}" & pid=$!
wait_for "$out/kill/run.log" "checkpoint: test 2 of 2, step" || fail "no checkpoint of the second test"
kill -KILL $pid; wait $pid 2> /dev/null
[ -e "$out/kill/summary.json" ] && fail "the run ended before SIGKILL"
# A new run into the folder is refused while it holds an interrupted run.
"$exe" run "$scenario" --out "$out/kill" -q "${args[@]}" 2> "$out/busy.err"; rc=$?
[ $rc = 2 ] && grep -q -- "--resume" "$out/busy.err" && grep -q -- "--overwrite" "$out/busy.err" || { cat "$out/busy.err"; fail "interrupted folder: status $rc"; }
"$exe" run --resume "$out/kill" -j 2 -q || fail "resume after SIGKILL"
compare "$out/kill"
echo "SIGKILL: equal to the uninterrupted run"

# 3b. Alteration with prescribed chemistry, alteration followed by triaxials on both samples, and
# alteration with computed (pore-network reactive transport) chemistry: stopped by --time-limit
# through the coupled steps and both series, resumed on 1 and 2 threads. summary.json's
# alteration.time_s (wall-clock costs) is left out of the comparison. The computed run is cut to
# 10 s of alteration (7 coupled steps of about 1 s of chemistry each); its second case rebuilds the
# pore network at every coupled step (any grain motion triggers it), so that stops fall after
# rebuilds and the checkpoint's rebuilt network (format 5) is what the resumes continue from; its
# third case accelerates (the quasi-steady coupling, spun up after 0.2 pore volumes), so that the
# aqueous time the checkpoint holds decides which steps accelerate after a resume.
for case in "prescribed_k0 0.7s" "altered_triaxial_small 0.7s" "computed_oedometric 1s alteration.duration=10s" \
            "computed_oedometric:rebuilt 1s alteration.duration=10s network.rebuild.displacement=1e-6" \
            "computed_oedometric:accelerated 1s alteration.duration=20s transport.quasi_steady.acceleration=4 transport.quasi_steady.spin_up_pore_volumes=0.2"; do
  read -r name limit extra <<< "$case"
  ex=${name%%:*}
  [ "$name" != "$ex" ] && { tag=${name#*:}; name="${ex}_$tag"; }
  set_args=(--set output.plot=false)
  for s in $extra; do set_args+=(--set "$s"); done
  t0=$(now)
  "$exe" run "$src/inputs/examples/$ex.yaml" --out "$out/${name}_ref" -q "${set_args[@]}" || fail "$name reference"
  limit=$(limit_for "${limit%s}" "$(since "$t0")" 6)
  "$exe" run "$src/inputs/examples/$ex.yaml" --out "$out/${name}_cut" -q "${set_args[@]}" --time-limit $limit
  rc=$?; [ $rc = 5 ] || fail "$name --time-limit: exit $rc"
  n=1
  for i in $(seq 1 60); do
    "$exe" run --resume "$out/${name}_cut" -q -j $((1 + i % 2)) --time-limit $limit 2> /dev/null; rc=$?
    [ $rc = 0 ] && break
    [ $rc = 5 ] || fail "$name resume $i: exit $rc"
    n=$((n + 1))
  done
  [ $rc = 0 ] || fail "$name did not finish in 60 resumes"
  [ $n -ge 2 ] || fail "$name: only $n stop"
  # The two prescribed examples build their samples for longer than the limit: stops fall in the build.
  if [ "$ex" != computed_oedometric ]; then
    grep -q "resumed from .*: the sample build" "$out/${name}_cut/run.log" || fail "$name: no stop fell in the sample build"
  fi
  $py "$src/tests/cli/compare_runs.py" "$out/${name}_ref" "$out/${name}_cut" time_s || fail "$name resumed differs"
  if [ "$name" = computed_oedometric_accelerated ]; then
    $py -c "import json, sys; a = json.load(open(sys.argv[1]))['alteration']; q = a['network']['quasi_steady']; assert q['aqueous_time_s'] < 0.9 * a['final']['t_s'], q" \
      "$out/${name}_ref/summary.json" || fail "$name: the coupling did not accelerate"
  fi
  if [ "$name" = computed_oedometric_rebuilt ]; then
    $py -c "import json, sys; n = json.load(open(sys.argv[1]))['alteration']['network']['rebuilds']; assert n >= 3, n" \
      "$out/${name}_ref/summary.json" || fail "$name: the network was not rebuilt"
  fi
  echo "$name: $n stops, equal to the uninterrupted run"
done

# 3c. `reactdem sample` checkpoints its build too: stopped by --time-limit, resumed on 1 and 2
# threads, its sample.h5 equals the uninterrupted build's in every dataset (provenance aside).
t0=$(now)
"$exe" sample "$scenario" --out "$out/sample_ref" -q || fail "sample reference"
slim=$(limit_for 0.5 "$(since "$t0")" 4)
"$exe" sample "$scenario" --out "$out/sample_cut" -q --time-limit "$slim"; rc=$?
[ $rc = 5 ] || fail "sample --time-limit: exit $rc"
"$exe" sample "$scenario" --out "$out/sample_cut" -q 2> "$out/sample_busy.err"; rc=$?
[ $rc = 2 ] && grep -q "reactdem sample --resume" "$out/sample_busy.err" || { cat "$out/sample_busy.err"; fail "interrupted sample folder: status $rc"; }
for i in $(seq 1 30); do
  "$exe" sample --resume "$out/sample_cut" -q -j $((1 + i % 2)) --time-limit "$slim" 2> /dev/null; rc=$?
  [ $rc = 0 ] && break
  [ $rc = 5 ] || fail "sample resume $i: exit $rc"
done
[ $rc = 0 ] || fail "the sample build did not finish in 30 resumes"
[ -e "$out/sample_cut/checkpoint.bin" ] && fail "a finished sample build left its checkpoint"
$py - "$out/sample_ref/sample.h5" "$out/sample_cut/sample.h5" <<'PY' || fail "resumed sample.h5 differs"
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
names = []
a.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) and not n.startswith("provenance") else None)
assert len(names) > 10, names
bad = [n for n in names if not np.array_equal(np.asarray(a[n][()]), np.asarray(b[n][()]))]
assert not bad, bad
PY
"$exe" run "$scenario" --out "$out/kind" -q --time-limit 0.1s "${args[@]}"; [ $? = 5 ] || fail "short run for the kind check"
"$exe" sample --resume "$out/kind" -q 2> "$out/kind.err"; rc=$?
[ $rc = 2 ] && grep -q "reactdem run --resume" "$out/kind.err" || { cat "$out/kind.err"; fail "sample --resume of a run: status $rc"; }
echo "sample build: resumed, equal to the uninterrupted build"

# 4. Errors: no checkpoint, a damaged one, --resume with a scenario.
"$exe" run --resume "$out/ref" -q 2> "$out/none.err"; rc=$?
[ $rc = 2 ] && grep -q "no checkpoint to resume from" "$out/none.err" || { cat "$out/none.err"; fail "no checkpoint: status $rc"; }
"$exe" run "$scenario" --out "$out/damaged" -q --time-limit 0.1s "${args[@]}"; [ $? = 5 ] || fail "short run"
head -c 5000 "$out/damaged/checkpoint.bin" > "$out/damaged/cut" && mv "$out/damaged/cut" "$out/damaged/checkpoint.bin"
"$exe" run --resume "$out/damaged" -q 2> "$out/damaged.err"; rc=$?
[ $rc = 2 ] && grep -q "checkpoint field .* the buffer ends early\|runs past the end" "$out/damaged.err" || { cat "$out/damaged.err"; fail "damaged checkpoint: status $rc"; }
"$exe" run "$scenario" --resume "$out/damaged" -q 2> "$out/both.err"; rc=$?
[ $rc = 2 ] && grep -q "excludes" "$out/both.err" || { cat "$out/both.err"; fail "--resume with a scenario: status $rc"; }
# --overwrite starts again in a folder with a checkpoint.
"$exe" run "$scenario" --out "$out/damaged" -q --overwrite --time-limit 0.1s "${args[@]}"; [ $? = 5 ] || fail "--overwrite"
# 5. A finished folder is cleared first, and says so.
"$exe" run "$scenario" --out "$out/ref" --time-limit 0.1s "${args[@]}" > /dev/null 2> "$out/clear.err"; rc=$?
[ $rc = 5 ] && grep -q "cleared the previous run's outputs" "$out/clear.err" || { cat "$out/clear.err"; fail "clearing: $rc"; }
[ -e "$out/ref/summary.json" ] && fail "an old summary.json beside a new partial run"
echo "PASS"
