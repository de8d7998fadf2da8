#!/usr/bin/env bash
# Seconds per epoch of float32 and bf16 (`--set bf16=true`) under the same load: for each method,
# FetchPush runs of EPOCHS epochs on the bf16 comparison's seed and demos, float32 and bf16 in
# turn, REPEATS times; prints each run's median seconds per epoch (progress.csv's wall_s, the
# first epoch left out: it holds demos and pretraining) and the ratio of the medians. With a
# results dir of the committed float32 runs, also whether each float32 run's rows repeat the
# committed run of its seed (every progress.csv column but the timing ones).
# Usage: experiments/bf16_timing.sh CFGAIL [EPOCHS=10] [REPEATS=2] [SEED=2]
#                                   [DEMOS_ROOT=runs/bf16/demos]
set -euo pipefail
cd "$(dirname "$0")/.."
cfgail=${1:?usage: bf16_timing.sh CFGAIL [EPOCHS] [REPEATS] [SEED] [DEMOS_ROOT]}
epochs=${2:-10} repeats=${3:-2} seed=${4:-2} demos_root=${5:-runs/bf16/demos}
demos="$demos_root/FetchPush-10-s$seed"
[ -f "$demos/data/main_data.hdf5" ] ||
  { echo "bf16_timing: $demos: no dataset (record it with cfgail demos)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for method in goalgail cf-goalgail; do
  for i in $(seq "$repeats"); do
    for bf16 in false true; do
      run="$work/$method-$bf16-$i"
      "$cfgail" train --env FetchPush --method "$method" --seed "$seed" --epochs "$epochs" \
        --demos "$demos" --run "$run" --set "bf16=$bf16" --quiet > "$run.log" 2>&1 ||
        { echo "bf16_timing: $method bf16=$bf16 failed:" >&2; tail -5 "$run.log" >&2; exit 1; }
    done
  done
  /usr/bin/python3 - "$work" "$method" "$repeats" "$seed" <<'PY'
import os, statistics, sys
sys.path.insert(0, "experiments")
from figlib.convergence import start_difference
from plot_curves import read_progress
work, method, repeats, seed = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
def per_epoch(run):
    wall = [row["wall_s"] for row in read_progress(run)]
    return statistics.median(b - a for a, b in zip(wall, wall[1:]))
medians = {}
for bf16 in ("false", "true"):
    runs = [os.path.join(work, f"{method}-{bf16}-{i}") for i in range(1, repeats + 1)]
    times = [per_epoch(r) for r in runs]
    medians[bf16] = statistics.median(times)
    print(f"{method} bf16={bf16}: " + " / ".join(f"{t:.1f}" for t in times) + " s per epoch")
    # the float32 runs against the first epochs of the committed run of the seed
    committed = f"results/{method}/FetchPush-10demos-s{seed}"
    if bf16 == "false" and os.path.exists(os.path.join(committed, "progress.csv")):
        for run in runs:
            same = start_difference(committed, run) == 0
            print(f"  {os.path.basename(run)}: its {len(read_progress(run))} epochs "
                  f"{'repeat' if same else 'differ from'} {committed}/progress.csv")
print(f"{method}: bf16 takes {medians['true'] / medians['false']:.2f}x float32's time per epoch")
PY
done
