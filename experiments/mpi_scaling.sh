#!/usr/bin/env bash
# Wall time per epoch of FetchPush her on 1 rank and on 2 ranks (mpirun -np 2) with the same
# per-rank settings, so 2 ranks process twice the episodes and batches per cycle: alternating
# runs of EPOCHS epochs (default 2), REPEATS times (default 2); each run's time per epoch is the
# wall_s of its last epoch minus that of its first (the first includes start-up). Prints every
# run, the medians and their ratio (goal: 2 ranks <= 1.15x of 1 rank). Run it on an idle machine
# of >= 2 cores, with one OPENBLAS_CORETYPE.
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
for k in $(seq 1 "$repeats"); do
  for ranks in 1 2; do
    run="$work/r$ranks-$k"
    launch=()
    [ "$ranks" -gt 1 ] && launch=(mpirun -np "$ranks")
    "${launch[@]}" "$cfgail" train --env FetchPush --method her --epochs "$epochs" --seed "$k" \
      --run "$run" --quiet > /dev/null 2> "$work/stderr.txt" || { cat "$work/stderr.txt" >&2; exit 1; }
    echo "ranks $ranks run $k: $(per_epoch "$run/progress.csv") s/epoch"
  done
done | tee "$work/times.txt"
/usr/bin/python3 - "$work/times.txt" <<'PY'
import statistics, sys
times = {1: [], 2: []}
for line in open(sys.argv[1]):
    words = line.split()
    times[int(words[1])].append(float(words[4]))
one, two = statistics.median(times[1]), statistics.median(times[2])
print(f"median s/epoch: 1 rank {one:.2f} (runs {times[1]}), 2 ranks {two:.2f} (runs {times[2]});"
      f" 2 ranks / 1 rank = {two / one:.3f} for twice the episodes and batches")
PY
