#!/usr/bin/env bash
# The sweep runner records shared demos, runs every job, and on a second call skips finished runs.
# Usage: sweep_test.sh PYTHON SOURCE_DIR CFGAIL_BINARY
set -euo pipefail
python=$1 src=$2 cfgail=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$python" "$src/experiments/sweep.py" "$src/experiments/tiny_sweep.json" --cfgail "$cfgail" > first.txt
[ -f runs/tiny/demos/FetchReach-2-s0/data/main_data.hdf5 ] || { echo "no shared demos"; exit 1; }
for m in goalgail cf-goalgail; do
  rows=$(($(wc -l < "runs/tiny/FetchReach-$m-2demos-s0/progress.csv") - 1))
  [ "$rows" -eq 2 ] || { echo "$m: $rows epochs, expected 2"; exit 1; }
done
"$python" "$src/experiments/sweep.py" "$src/experiments/tiny_sweep.json" --cfgail "$cfgail" > second.txt
[ "$(grep -c '^done' second.txt)" -eq 2 ] || { echo "finished runs were not skipped"; cat second.txt; exit 1; }
echo "sweep: 2 runs, demos shared, finished runs skipped"
