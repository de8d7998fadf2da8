#!/usr/bin/env bash
# Whether two cfgail binaries train the same way: the same tiny FetchPickAndPlace goalgail and
# cf-goalgail runs (2 epochs of 3 cycles, seed 3) with each, and their progress.csv compared
# without the wall-time columns. Used before a sweep switches binaries mid-figure.
# Usage: experiments/same_computation.sh OLD_CFGAIL NEW_CFGAIL   (exit 1 when they differ)
set -euo pipefail
old=${1:?usage: same_computation.sh OLD_CFGAIL NEW_CFGAIL}
new=${2:?usage: same_computation.sh OLD_CFGAIL NEW_CFGAIL}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
small=(--set cycles=3 --set updates_per_cycle=4 --set batch_size=32 --set test_episodes=3
       --set num_demos=3 --set scm.pretrain_iterations=5 --set reward_samples=16
       --set discriminator.updates_per_cycle=3 --set discriminator.batch_size=32 --quiet)
# progress.csv without wall_s and time/updates_per_s
strip_time() {
  /usr/bin/python3 -c '
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
keep = [i for i, c in enumerate(rows[0]) if c not in ("wall_s", "time/updates_per_s")]
for row in rows: print(",".join(row[i] for i in keep))' "$1"
}
status=0
for method in goalgail cf-goalgail; do
  for side in old new; do
    "${!side}" train --env FetchPickAndPlace --method "$method" --epochs 2 --seed 3 \
      --run "$work/$method-$side" "${small[@]}" > /dev/null 2>&1
    strip_time "$work/$method-$side/progress.csv" > "$work/$method-$side.csv"
  done
  if cmp -s "$work/$method-old.csv" "$work/$method-new.csv"; then
    echo "$method: identical progress ($(($(wc -l < "$work/$method-new.csv") - 1)) epochs)"
  else
    echo "$method: the binaries differ"; diff "$work/$method-old.csv" "$work/$method-new.csv" | head
    status=1
  fi
done
exit $status
