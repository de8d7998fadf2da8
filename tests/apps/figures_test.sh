#!/usr/bin/env bash
# The figure and summary scripts on a fixture of run dirs: the table's numbers are recomputed
# from progress.csv, and plotting twice gives the same files.
# Usage: figures_test.sh PYTHON SOURCE_DIR
set -euo pipefail
python=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# two runs per group, 3 epochs of 1,000 env steps
fixture() {  # dir, success at epochs 1..3
  mkdir -p "$work/$1"
  { echo "epoch,env_steps,wall_s,test/success_rate"
    echo "1,1000,60,$2"; echo "2,2000,120,$3"; echo "3,3000,180,$4"; } > "$work/$1/progress.csv"
}
fixture a1 0.0 0.4 0.8; fixture a2 0.2 0.6 1.0
fixture b1 0.0 0.2 0.4; fixture b2 0.0 0.0 0.2
table=$("$python" "$src/experiments/summarise.py" "A=$work/a1,$work/a2" "B=$work/b1,$work/b2")
echo "$table"
# A: final 0.9 +- 0.1, AUC mean of (0.4, 0.6) = 0.50 +- 0.10, mean curve 0.1 0.5 0.9
echo "$table" | grep -q "| A | 2 | 3 | 0.90 +- 0.10 | 0.50 +- 0.10 | 2,000 | 3,000 | 3 min | - |"
# B: final 0.3 +- 0.1, AUC (0.2, 0.0667) -> 0.13 +- 0.07, never 0.5; Welch p of 0.9 vs 0.3 < 0.05
echo "$table" | grep -q "| B | 2 | 3 | 0.30 +- 0.10 | 0.13 +- 0.07 | never | never | 3 min | 0.0"
"$python" "$src/experiments/plot_curves.py" --out "$work/c1.png" "A=$work/a1,$work/a2" "B=$work/b1"
"$python" "$src/experiments/plot_curves.py" --out "$work/c2.png" "A=$work/a1,$work/a2" "B=$work/b1"
cmp "$work/c1.png" "$work/c2.png"
grep -q "^A,2000,0.5,0.1" "$work/c1.csv"
echo "figures: table and curves reproduced from the fixture"
