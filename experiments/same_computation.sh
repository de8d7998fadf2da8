#!/usr/bin/env bash
# Whether two cfgail binaries train the same way: short seeded runs of every method with each
# binary, their progress.csv compared without the wall-time columns: FetchPush her, goalgail and
# cf-goalgail at full batch sizes (2 epochs of 3 cycles, seed 7, 200 SCM pretraining
# iterations), and FetchPickAndPlace goalgail and cf-goalgail at small sizes (2 epochs of 3
# cycles, seed 3), both also on --preset goalgail-authors (cf-goalgail from each counterfactual
# source). Used before a sweep switches binaries mid-figure, and by every change that
# claims to keep the computation. Run both under the same OPENBLAS_CORETYPE.
# Usage: experiments/same_computation.sh OLD_CFGAIL NEW_CFGAIL   (exit 1 when they differ)
set -euo pipefail
old=${1:?usage: same_computation.sh OLD_CFGAIL NEW_CFGAIL}
new=${2:?usage: same_computation.sh OLD_CFGAIL NEW_CFGAIL}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
push=(--env FetchPush --epochs 2 --seed 7 --set cycles=3 --set scm.pretrain_iterations=200 --quiet)
small=(--env FetchPickAndPlace --epochs 2 --seed 3 --set cycles=3 --set updates_per_cycle=4
       --set batch_size=32 --set test_episodes=3 --set num_demos=3 --set scm.pretrain_iterations=5
       --set reward_samples=16 --set discriminator.updates_per_cycle=3
       --set discriminator.batch_size=32 --quiet)
# the same on the authors' GoalGAIL preset, counterfactuals from the policy batch and the demos
preset=("${small[@]}" --preset goalgail-authors)
preset_expert=("${preset[@]}" --set scm.cf_source=expert)
# progress.csv without wall_s and time/updates_per_s
strip_time() {
  /usr/bin/python3 -c '
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
keep = [i for i, c in enumerate(rows[0]) if c not in ("wall_s", "time/updates_per_s")]
for row in rows: print(",".join(row[i] for i in keep))' "$1"
}
status=0
for run in push:her push:goalgail push:cf-goalgail small:goalgail small:cf-goalgail \
           preset:goalgail preset:cf-goalgail preset_expert:cf-goalgail; do
  size=${run%%:*} method=${run#*:}
  args="$size[@]"
  for side in old new; do
    "${!side}" train --method "$method" --run "$work/$size-$method-$side" "${!args}" > /dev/null 2>&1 ||
      { echo "$size $method: the $side binary failed"; status=1; continue 2; }
    strip_time "$work/$size-$method-$side/progress.csv" > "$work/$size-$method-$side.csv"
  done
  if cmp -s "$work/$size-$method-old.csv" "$work/$size-$method-new.csv"; then
    echo "$size $method: identical progress ($(($(wc -l < "$work/$size-$method-new.csv") - 1)) epochs)"
  else
    echo "$size $method: the binaries differ"
    diff "$work/$size-$method-old.csv" "$work/$size-$method-new.csv" | head
    status=1
  fi
done
exit $status
