#!/usr/bin/env bash
# Refits D alone on finished runs' frozen buffers (`cfgail refit-d`), once per D relabelling
# share, and keeps each refit's refit.json and gzipped goal probe in
# results/refit-d/<method>/<name>-relabel<p> (<name> as collect_results.sh names the run), then
# redraws results/SUMMARY.md, which gets a table of them (experiments/figures.py).
# Usage: experiments/refit_d.sh CFGAIL_BINARY CYCLES "RELABEL_P..." RUN_DIR...
#   e.g. experiments/refit_d.sh build/apps/cfgail/cfgail 100 "0.8 0" runs/fig4/FetchPush-goalgail-10demos-s0
set -euo pipefail
cd "$(dirname "$0")/.."
usage="usage: refit_d.sh CFGAIL_BINARY CYCLES \"RELABEL_P...\" RUN_DIR..."
cfgail=${1:?$usage} cycles=${2:?$usage} shares=${3:?$usage}
shift 3
[ $# -gt 0 ] || { echo "$usage" >&2; exit 1; }
for run in "$@"; do
  method=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["method"])' \
           "$run/config.json")
  name=$(basename "$run")
  name=${name/-$method-/-}
  for p in $shares; do
    dest="results/refit-d/$method/$name-relabel$p"
    "$cfgail" refit-d "$run" --out "$dest" --cycles "$cycles" --set "discriminator.relabel_p=$p"
    gzip -n -f "$dest/eval_goal_probe.csv"
  done
done
/usr/bin/python3 experiments/figures.py results
