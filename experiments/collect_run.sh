#!/usr/bin/env bash
# Copies what a finished (or interrupted) run directory holds for results/ into DEST: the resolved
# config, run.json (command, commit), progress.csv, the reward CSVs, eval.json, eval_rewards.csv and
# eval_goal_probe.csv (gzipped, without a timestamp); never the checkpoint, buffers or demos.
# Usage: experiments/collect_run.sh RUN_DIR DEST_DIR
set -euo pipefail
run=${1:?usage: collect_run.sh RUN_DIR DEST_DIR}
dest=${2:?usage: collect_run.sh RUN_DIR DEST_DIR}
[ -f "$run/config.json" ] || { echo "collect_run.sh: $run is not a cfgail run (no config.json)" >&2; exit 1; }
mkdir -p "$dest"
for f in config.json run.json progress.csv eval.json curve.png; do
  [ -f "$run/$f" ] && cp "$run/$f" "$dest/"
done
# eval_rewards.csv and eval_goal_probe.csv only when the last evaluation wrote them (eval.json
# names them)
for key in rewards:eval_rewards goal_probe:eval_goal_probe; do
  if grep -q "\"${key%%:*}\"" "$run/eval.json" 2>/dev/null; then
    gzip -n -c "$run/${key#*:}.csv" > "$dest/${key#*:}.csv.gz"
  fi
done
if [ -d "$run/rewards" ]; then
  mkdir -p "$dest/rewards" && cp "$run"/rewards/*.csv "$dest/rewards/" 2>/dev/null || true
fi
echo "$dest: $(($(wc -l < "$dest/progress.csv") - 1)) epochs"
