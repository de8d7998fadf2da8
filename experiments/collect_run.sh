#!/usr/bin/env bash
# Copies what a finished (or interrupted) run directory holds for results/ into DEST: the resolved
# config, run.json (command, commit), progress.csv, eval.json, D's samples of every epoch in one
# rewards/samples.csv.gz, D along trajectories (rewards/trajectories_epoch_<k>.csv), and
# eval_rewards.csv and eval_goal_probe.csv gzipped; every gzip without a name or timestamp; never
# the checkpoint, buffers or demos. Collecting a collected run dir copies it unchanged.
# Usage: experiments/collect_run.sh RUN_DIR DEST_DIR
set -euo pipefail
run=${1:?usage: collect_run.sh RUN_DIR DEST_DIR}
dest=${2:?usage: collect_run.sh RUN_DIR DEST_DIR}
[ -f "$run/config.json" ] || { echo "collect_run.sh: $run is not a cfgail run (no config.json)" >&2; exit 1; }
mkdir -p "$dest"
for f in config.json run.json progress.csv eval.json; do
  [ -f "$run/$f" ] && cp "$run/$f" "$dest/"
done
# eval_rewards.csv and eval_goal_probe.csv only when the last evaluation wrote them (eval.json
# names them); a collected run has them gzipped already
for key in rewards:eval_rewards goal_probe:eval_goal_probe; do
  stem=${key#*:}
  if [ -f "$run/$stem.csv.gz" ]; then
    cp "$run/$stem.csv.gz" "$dest/"
  elif grep -q "\"${key%%:*}\"" "$run/eval.json" 2>/dev/null; then
    gzip -n -c "$run/$stem.csv" > "$dest/$stem.csv.gz"
  fi
done
if [ -d "$run/rewards" ]; then
  mkdir -p "$dest/rewards"
  # D's samples (epoch,source,d) as the run wrote them, or packed from the per-epoch
  # rewards/epoch_<k>.csv (source,d) of older binaries: epochs in numeric order, each epoch's rows
  # in its file's order
  if [ -f "$run/rewards/samples.csv.gz" ]; then
    cp "$run/rewards/samples.csv.gz" "$dest/rewards/"
  elif compgen -G "$run/rewards/epoch_*.csv" > /dev/null; then
    { echo "epoch,source,d"
      for k in $(ls "$run/rewards" | sed -n 's/^epoch_\([0-9][0-9]*\)\.csv$/\1/p' | sort -n); do
        tail -n +2 "$run/rewards/epoch_$k.csv" | sed "s/^/$k,/"
      done
    } | gzip -n > "$dest/rewards/samples.csv.gz"
  fi
  # D along the recorded trajectories, as they are
  if compgen -G "$run/rewards/trajectories_epoch_*.csv" > /dev/null; then
    cp "$run"/rewards/trajectories_epoch_*.csv "$dest/rewards/"
  fi
fi
echo "$dest: $(($(wc -l < "$dest/progress.csv") - 1)) epochs"
