#!/usr/bin/env bash
# The sweep runner records shared demos, runs every job (each variant with its keys set), and on a
# second call skips finished runs; several configs make one queue in which a run dir two of them
# name runs once; a sweep in a root where another runs is refused.
# Usage: sweep_test.sh PYTHON SOURCE_DIR CFGAIL_BINARY
set -euo pipefail
python=$1 src=$2 cfgail=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$python" "$src/experiments/sweep.py" "$src/experiments/tiny_sweep.json" --cfgail "$cfgail" > first.txt
[ -f runs/tiny/demos/FetchReach-2-s0/data/main_data.hdf5 ] || { echo "no shared demos"; exit 1; }
# one line per run's end, counted, with what is left; each command on its own line
[ "$(grep -c '^\[[1-4]/4\] finished runs/tiny/FetchReach-' first.txt)" -eq 4 ] &&
  grep -q '^\[1/4\] finished .* min; 3 to go, about [0-9.]* h$' first.txt &&
  grep -q '^\[4/4\] finished .* min; 0 to go, about 0.0 h$' first.txt &&
  [ "$(grep -c "^$cfgail train " first.txt)" -eq 4 ] || { echo "progress lines:"; cat first.txt; exit 1; }
cf_sigma() { "$python" -c 'import json, sys; print(json.load(open(sys.argv[1]))["scm"]["cf_sigma"])' "$1"; }
for m in goalgail cf-goalgail; do
  for variant in "" -sigma0.1; do
    run=runs/tiny/FetchReach-$m-2demos-s0$variant
    rows=$(($(wc -l < "$run/progress.csv") - 1))
    [ "$rows" -eq 2 ] || { echo "$run: $rows epochs, expected 2"; exit 1; }
    expected=0.05; [ -n "$variant" ] && expected=0.1
    [ "$(cf_sigma "$run/config.json")" = "$expected" ] || { echo "$run: cf_sigma not $expected"; exit 1; }
  done
done
"$python" "$src/experiments/sweep.py" "$src/experiments/tiny_sweep.json" --cfgail "$cfgail" > second.txt
[ "$(grep -c '^done' second.txt)" -eq 4 ] || { echo "finished runs were not skipped"; cat second.txt; exit 1; }
# a second config after the first: its seed-0 goalgail run is the first's (run once), seed 1 is new
"$python" -c 'import json, sys
cfg = json.load(open(sys.argv[1])); cfg.update(methods=["goalgail"], seeds=[0, 1]); del cfg["variants"]
json.dump(cfg, open("more.json", "w"))' "$src/experiments/tiny_sweep.json"
# --status: each unfinished run's epochs and the totals, nothing started
"$python" "$src/experiments/sweep.py" "$src/experiments/tiny_sweep.json" more.json --status > status.txt
grep -q '^   0/2 epochs runs/tiny/FetchReach-goalgail-2demos-s1$' status.txt &&
  [ "$(tail -n 1 status.txt)" = "4 of 5 runs done, 2 epochs to go" ] && [ ! -e runs/tiny/FetchReach-goalgail-2demos-s1 ] ||
  { echo "status:"; cat status.txt; exit 1; }
"$python" "$src/experiments/sweep.py" "$src/experiments/tiny_sweep.json" more.json --cfgail "$cfgail" > third.txt
[ "$(grep -c '^done' third.txt)" -eq 4 ] && [ "$(grep -c "^$cfgail train " third.txt)" -eq 1 ] &&
  grep -q '^\[1/1\] finished runs/tiny/FetchReach-goalgail-2demos-s1 ' third.txt &&
  [ -f runs/tiny/demos/FetchReach-2-s1/data/main_data.hdf5 ] ||
  { echo "two configs as one queue:"; cat third.txt; exit 1; }
# a run collected into results/ with all its epochs counts as finished, its run dir gone (a fresh
# clone has results/ but no runs/)
"$src/experiments/collect_run.sh" runs/tiny/FetchReach-goalgail-2demos-s1 results/goalgail/FetchReach-2demos-s1 > /dev/null
rm -rf runs/tiny/FetchReach-goalgail-2demos-s1
set_commit() {  # the commit the collected run's run.json names
  "$python" -c 'import json, sys; p = sys.argv[1]; r = json.load(open(p)); r["commit"] = sys.argv[2]
json.dump(r, open(p, "w"))' results/goalgail/FetchReach-2demos-s1/run.json "$1"
}
set_commit abc1234
"$python" "$src/experiments/sweep.py" "$src/experiments/tiny_sweep.json" more.json --status > collected.txt
grep -q '^done     runs/tiny/FetchReach-goalgail-2demos-s1 (collected in results/goalgail/FetchReach-2demos-s1)$' collected.txt &&
  [ "$(tail -n 1 collected.txt)" = "5 of 5 runs done, 0 epochs to go" ] ||
  { echo "a collected run:"; cat collected.txt; exit 1; }
# ... unless it trained from an uncommitted tree: then it is trained again
set_commit abc1234-dirty
"$python" "$src/experiments/sweep.py" "$src/experiments/tiny_sweep.json" more.json --status > dirty.txt
grep -q '^retrain  runs/tiny/FetchReach-goalgail-2demos-s1 (results/goalgail/FetchReach-2demos-s1 trained from an uncommitted tree)$' dirty.txt &&
  [ "$(tail -n 1 dirty.txt)" = "4 of 5 runs done, 2 epochs to go" ] ||
  { echo "a collected run of a dirty tree:"; cat dirty.txt; exit 1; }
set_commit abc1234
# --max-runs N trains the queue's first N unfinished runs only (here of two new seeds)
"$python" -c 'import json; cfg = json.load(open("more.json")); cfg.update(seeds=[2, 3])
json.dump(cfg, open("later.json", "w"))'
"$python" "$src/experiments/sweep.py" later.json --cfgail "$cfgail" --max-runs 1 --dry-run > first-only.txt
[ "$(grep -c "^$cfgail train " first-only.txt)" -eq 1 ] &&
  grep -q "^$cfgail train .* --run runs/tiny/FetchReach-goalgail-2demos-s2 " first-only.txt ||
  { echo "--max-runs 1:"; cat first-only.txt; exit 1; }
# --ranks 2 launches each run on 2 MPI ranks, in run dirs of their own
"$python" "$src/experiments/sweep.py" later.json --cfgail "$cfgail" --ranks 2 \
  --mpirun "mpirun --oversubscribe" --max-runs 1 --dry-run > ranks.txt
grep -q "^mpirun --oversubscribe -np 2 $cfgail train .* --run runs/tiny/FetchReach-goalgail-2demos-s2-ranks2 " ranks.txt ||
  { echo "--ranks 2:"; cat ranks.txt; exit 1; }
# a variant's "methods" limits it to those methods; "preset" goes to cfgail as --preset NAME
"$python" -c 'import json; cfg = json.load(open("later.json")); cfg.update(methods=["goalgail", "cf-goalgail"], seeds=[4])
cfg["variants"] = {"authors": {"preset": "goalgail-authors"},
                   "authors-expert": {"preset": "goalgail-authors", "scm.cf_source": "expert", "methods": ["cf-goalgail"]}}
json.dump(cfg, open("limited.json", "w"))'
"$python" "$src/experiments/sweep.py" limited.json --cfgail "$cfgail" --dry-run > limited.txt
[ "$(grep -c "^$cfgail train " limited.txt)" -eq 3 ] &&
  grep -q "^$cfgail train .* --run runs/tiny/FetchReach-goalgail-2demos-s4-authors --preset=goalgail-authors --set=" limited.txt &&
  grep -q "^$cfgail train .* --run runs/tiny/FetchReach-cf-goalgail-2demos-s4-authors-expert --preset=goalgail-authors --set=.* --set=scm.cf_source=\"expert\"$" limited.txt &&
  ! grep -q "goalgail-2demos-s4-authors-expert" <(grep -- "--method goalgail " limited.txt) ||
  { echo "a variant limited to some methods:"; cat limited.txt; exit 1; }
# every run gets one OPENBLAS_CORETYPE: Haswell unless the environment or --blas-core names one
grep -q "^sweep: OPENBLAS_CORETYPE=Haswell for every run$" <(env -u OPENBLAS_CORETYPE "$python" "$src/experiments/sweep.py" limited.json --cfgail "$cfgail" --dry-run) &&
  grep -q "^sweep: OPENBLAS_CORETYPE=Zen for every run$" <("$python" "$src/experiments/sweep.py" limited.json --cfgail "$cfgail" --dry-run --blas-core Zen) ||
  { echo "the sweep's OPENBLAS_CORETYPE"; exit 1; }
# a cfgail binary that is not there is a clear error, before anything starts
if "$python" "$src/experiments/sweep.py" "$src/experiments/tiny_sweep.json" --cfgail ./no-cfgail \
    > missing.txt 2>&1 || ! grep -q "^sweep: --cfgail ./no-cfgail: not an executable file" missing.txt; then
  echo "a missing binary:"; cat missing.txt; exit 1
fi
# a second sweep in a root where one runs is refused
"$python" -c 'import fcntl, subprocess, sys
lock = open("runs/tiny/.sweep.lock", "w"); fcntl.flock(lock, fcntl.LOCK_EX)
r = subprocess.run(sys.argv[1:], capture_output=True, text=True)
sys.exit(0 if r.returncode != 0 and "another sweep is running" in r.stderr else 1)' \
  "$python" "$src/experiments/sweep.py" "$src/experiments/tiny_sweep.json" --cfgail "$cfgail" \
  || { echo "a second sweep in the same root was not refused"; exit 1; }
echo "sweep: 4 runs (2 methods x 2 variants), demos shared, variant keys set, finished runs skipped;"
echo "       two configs as one queue (the shared run once, the new one run); --status counts them;"
echo "       a run collected into results/ counts as finished unless it trained from an uncommitted"
echo "       tree; --max-runs stops the queue early; --ranks 2 launches runs under mpirun -np 2;"
echo "       a variant's \"methods\" limits it to those methods"
