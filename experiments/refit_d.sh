#!/usr/bin/env bash
# Refits D alone on finished runs' frozen buffers (`cfgail refit-d`), once per D setting, and
# keeps each refit's refit.json and gzipped goal probe in
# results/refit-d/<method>/<name>-<setting> (<name> as collect_results.sh names the run; the
# setting without its '=' and with '-' for ','), then redraws results/SUMMARY.md, which gets a
# table of them (experiments/figures.py).
# A setting is one or more D config keys, comma-separated: relabel_p=0 or relabel_p=0.8,mismatch_p=0.5
# Usage: experiments/refit_d.sh CFGAIL_BINARY CYCLES "SETTING..." RUN_DIR...
#   e.g. experiments/refit_d.sh build/apps/cfgail/cfgail 50 "relabel_p=0.8 relabel_p=0" runs/fig4/FetchPush-goalgail-10demos-s0
set -euo pipefail
cd "$(dirname "$0")/.."
usage="usage: refit_d.sh CFGAIL_BINARY CYCLES \"SETTING...\" RUN_DIR..."
cfgail=${1:?$usage} cycles=${2:?$usage} settings=${3:?$usage}
shift 3
[ $# -gt 0 ] || { echo "$usage" >&2; exit 1; }
for run in "$@"; do
  method=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["method"])' \
           "$run/config.json")
  name=$(basename "$run")
  name=${name/-$method-/-}
  for setting in $settings; do
    dest="results/refit-d/$method/$name-$(echo "$setting" | tr -d '=' | tr ',' '-')"
    flags=()
    for key_value in ${setting//,/ }; do flags+=(--set "discriminator.$key_value"); done
    "$cfgail" refit-d "$run" --out "$dest" --cycles "$cycles" "${flags[@]}"
    gzip -n -f "$dest/eval_goal_probe.csv"
  done
done
/usr/bin/python3 experiments/figures.py results
