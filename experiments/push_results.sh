#!/usr/bin/env bash
# Collects the FetchPush runs of runs/push-<method>-s<seed> into results/<method>/ and draws the
# comparison (p-values against goalgail, the first group): results/push_curves.png (+ .csv), results/push_cf_quality.png and results/PUSH.md.
# Usage: experiments/push_results.sh [CFGAIL_BINARY]
set -euo pipefail
cd "$(dirname "$0")/.."
cfgail=${1:-build/apps/cfgail/cfgail}
py=/usr/bin/python3
groups=()
for method in goalgail cf-goalgail her; do
  runs=()
  for run in runs/push-$method-s*; do
    [ -f "$run/progress.csv" ] || continue
    seed=${run##*-s}
    # 100 deterministic test episodes of the last checkpoint, then the run's files
    "$cfgail" eval "$run" --episodes 100 --json > /dev/null
    experiments/collect_run.sh "$run" "results/$method/push-s$seed"
    runs+=("results/$method/push-s$seed")
  done
  [ ${#runs[@]} -gt 0 ] && groups+=("$method=$(IFS=,; echo "${runs[*]}")")
done
$py experiments/plot_curves.py --out results/push_curves.png \
  --title "FetchPush, 10 demos (her: env reward, no demos)" "${groups[@]}"
$py experiments/summarise.py "${groups[@]}" --out results/PUSH.md
# counterfactual quality of cf-goalgail: distance to the expert's action for (s, g')
cf=$(printf '%s\n' "${groups[@]}" | grep '^cf-goalgail=' | cut -d= -f2)
if [ -n "$cf" ]; then
  $py experiments/plot_curves.py --out results/push_cf_quality.png --column cf/err_cf \
    --title "cf-goalgail: |a' - expert(s, g')|, eq. 6 counterfactual" "cf=$cf"
  $py experiments/plot_curves.py --out results/push_cf_plain.png --column cf/err_plain \
    --title "cf-goalgail: |pi(s, g', e_m(s, g', mu_u*)) - expert(s, g')|, no abduction" "plain=$cf"
fi
