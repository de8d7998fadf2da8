#!/usr/bin/env bash
# Evaluates each run directory's last checkpoint on 100 test episodes (eval.json, and D along
# them in eval_rewards.csv for the imitation methods), copies what
# results/ keeps of it (experiments/collect_run.sh) to results/<method>/<name>, where <name> is the
# run dir's name without its method (runs/push-goalgail-s0 -> results/goalgail/push-s0), then
# redraws every figure and results/SUMMARY.md (experiments/figures.py).
# Usage: experiments/collect_results.sh CFGAIL_BINARY RUN_DIR...
set -euo pipefail
cd "$(dirname "$0")/.."
cfgail=${1:?usage: collect_results.sh CFGAIL_BINARY RUN_DIR...}
shift
for run in "$@"; do
  method=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["method"])' \
           "$run/config.json")
  name=$(basename "$run")
  name=${name/-$method-/-}
  "$cfgail" eval "$run" --episodes 100 --rewards --json > /dev/null
  experiments/collect_run.sh "$run" "results/$method/$name"
done
/usr/bin/python3 experiments/figures.py results
