#!/usr/bin/env bash
# Wall time per epoch of FetchPush her on 1 rank and on 2 ranks (mpirun -np 2) with the same
# per-rank settings, so 2 ranks process twice the episodes and batches per cycle; and, as the
# limit of 2 ranks on this machine, two independent 1-rank runs at once (both cores busy, no MPI).
# Runs of EPOCHS epochs (default 2), REPEATS times (default 2), the three kinds alternating; each
# run's time per epoch is the wall_s of its last epoch minus that of its first (the first
# includes start-up). Prints every run, the medians and their ratios (goal: 2 ranks <= 1.15x of
# 1 rank). Run it on an idle machine of >= 2 cores, with one OPENBLAS_CORETYPE.
# Usage: experiments/mpi_scaling.sh CFGAIL [EPOCHS] [REPEATS]   (as root: export
#        OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1)
set -euo pipefail
cfgail=${1:?usage: mpi_scaling.sh CFGAIL [EPOCHS] [REPEATS]}
epochs=${2:-2}
repeats=${3:-2}
[ "$epochs" -ge 2 ] || { echo "mpi_scaling.sh: EPOCHS must be >= 2" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# seconds per epoch after the first: (wall_s[last] - wall_s[first]) / (epochs - 1)
per_epoch() {
  /usr/bin/python3 -c '
import csv, sys
wall = [float(row["wall_s"]) for row in csv.DictReader(open(sys.argv[1]))]
print("%.2f" % ((wall[-1] - wall[0]) / (len(wall) - 1)))' "$1"
}
# one training run: train RUN_DIR SEED [LAUNCHER...]
train() {
  local run=$1 seed=$2
  shift 2
  "$@" "$cfgail" train --env FetchPush --method her --epochs "$epochs" --seed "$seed" \
    --run "$run" --quiet > /dev/null 2> "$run.stderr" || { cat "$run.stderr" >&2; exit 1; }
}
for k in $(seq 1 "$repeats"); do
  train "$work/one-$k" "$k"
  echo "ranks 1 run $k: $(per_epoch "$work/one-$k/progress.csv") s/epoch"
  train "$work/two-$k" "$k" mpirun -np 2
  echo "ranks 2 run $k: $(per_epoch "$work/two-$k/progress.csv") s/epoch"
  train "$work/pair-a-$k" "$k" & train "$work/pair-b-$k" "$((k + 100))" & wait
  a=$(per_epoch "$work/pair-a-$k/progress.csv") b=$(per_epoch "$work/pair-b-$k/progress.csv")
  echo "ranks 0 run $k: $(/usr/bin/python3 -c "print('%.2f' % ((${a} + ${b}) / 2))") s/epoch (two 1-rank runs at once: $a, $b)"
done | tee "$work/times.txt"
/usr/bin/python3 - "$work/times.txt" <<'PY'
import statistics, sys
times = {0: [], 1: [], 2: []}  # 0: two independent 1-rank runs at once
for line in open(sys.argv[1]):
    words = line.split()
    times[int(words[1])].append(float(words[4]))
one, two, pair = (statistics.median(times[k]) for k in (1, 2, 0))
print(f"median s/epoch: 1 rank {one:.2f} (runs {times[1]}), 2 ranks {two:.2f} (runs {times[2]}),"
      f" two 1-rank runs at once {pair:.2f} (runs {times[0]})")
print(f"2 ranks / 1 rank = {two / one:.3f} for twice the episodes and batches; two 1-rank runs at"
      f" once / 1 rank = {pair / one:.3f} (the machine's own cost of busy cores); 2 ranks / two"
      f" runs at once = {two / pair:.3f} (what MPI adds)")
PY
