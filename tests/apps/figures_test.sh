#!/usr/bin/env bash
# The figure, summary and collect scripts on a fixture of run dirs: the statistics against hand
# values, the table's numbers recomputed from progress.csv and eval.json (+- the sample std), the
# figure script grouping runs by their config, drawing every figure and testing the paper's
# claims, collect_run.sh packing D's samples, and running either twice giving the same files.
# Usage: figures_test.sh PYTHON SOURCE_DIR
set -euo pipefail
python=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# the statistics: Student's t quantiles; the paired test of differences 0.1, 0.3, 0.2 (mean 0.2,
# sample std 0.1, se 0.1 / sqrt(3), t = 2 sqrt(3) on 2 df, whose two-sided p is
# 1 - t / sqrt(2 + t^2) = 1 - sqrt(12 / 14)), its 95 % interval 0.2 +- t(0.975, 2) se with
# t(0.975, 2) = 0.95 / sqrt(2 * 0.975 * 0.025) and the smallest difference it detects with 80 %
# power, (t(0.975, 2) + t(0.8, 2)) se with t(0.8, 2) = 0.6 / sqrt(0.32); the sample std
"$python" - "$src/experiments" <<'PY'
import math
import sys
sys.path.insert(0, sys.argv[1])
from figlib.stats import mean_std, paired, t_quantile
def near(x, y):
    assert abs(x - y) < 1e-6, (x, y)
near(t_quantile(0.975, 4), 2.7764451)
near(t_quantile(0.975, 1), 12.7062047)
t975, t80, se = 0.95 / math.sqrt(2 * 0.975 * 0.025), 0.6 / math.sqrt(0.32), 0.1 / math.sqrt(3)
near(t_quantile(0.975, 2), t975)
test = paired([0.3, 0.5, 0.4], [0.2, 0.2, 0.2])
near(test.diff, 0.2)
near(test.p, 1 - math.sqrt(12 / 14))
near(test.low, 0.2 - t975 * se)
near(test.high, 0.2 + t975 * se)
near(test.detectable, (t975 + t80) * se)
near(mean_std([0.4, 0.6])[1], math.sqrt(0.02))
assert math.isnan(mean_std([0.4])[1])
# differences that do not vary (to rounding: 0.7 - 0.4 and 0.8 - 0.5) give no test: p NaN, the
# interval one point
flat = paired([0.7, 0.8], [0.4, 0.5])
assert math.isnan(flat.p) and abs(flat.low - 0.3) < 1e-12 and abs(flat.high - 0.3) < 1e-12, flat
# a curve's verdict from its runs' rises: across 0 flat, above rising, below falling
from figlib.convergence import flat_verdict
assert flat_verdict(paired([0.1, -0.1, 0.05], [0, 0, 0])) == "flat: no rise shown"
assert flat_verdict(paired([0.3, 0.5, 0.4], [0, 0, 0])) == "still rising"
assert flat_verdict(paired([-0.3, -0.5, -0.4], [0, 0, 0])) == "falling"
assert flat_verdict(None) == "too few runs"
PY

# summarise.py: two runs per group, 3 epochs of 1,000 env steps and 10 minutes
fixture() {  # dir, success at epochs 1..3
  mkdir -p "$work/$1"
  { echo "epoch,env_steps,wall_s,test/success_rate"
    echo "1,1000,600,$2"; echo "2,2000,1200,$3"; echo "3,3000,1800,$4"; } > "$work/$1/progress.csv"
}
fixture a1 0.0 0.4 0.8; fixture a2 0.2 0.6 1.0
fixture b1 0.0 0.2 0.4; fixture b2 0.0 0.0 0.2
table=$("$python" "$src/experiments/summarise.py" "A=$work/a1,$work/a2" "B=$work/b1,$work/b2")
echo "$table"
# A: final 0.9 +- 0.14 (the sample std of 0.8 and 1.0: 0.2 / sqrt(2)), AUC mean of (0.4, 0.6)
# = 0.50 +- 0.14, mean curve 0.1 0.5 0.9, 30 min per run and 1.0 h for both
echo "$table" | grep -q "| A | 2 | 3 | 0.90 +- 0.14 | 0.50 +- 0.14 | 2,000 | 3,000 | 30 min | 1.0 h | - | - | - |"
# B: final 0.3 +- 0.14, AUC (0.2, 0.0667) -> 0.13 +- 0.09, never 0.5; Welch t = 4.243 with
# 2 degrees of freedom: two-sided p = 0.0513
echo "$table" | grep -q "| B | 2 | 3 | 0.30 +- 0.14 | 0.13 +- 0.09 | never | never | 30 min | 1.0 h | 0.051 | - | - |"
"$python" "$src/experiments/plot_curves.py" --out "$work/c1.png" "A=$work/a1,$work/a2" "B=$work/b1"
"$python" "$src/experiments/plot_curves.py" --out "$work/c2.png" "A=$work/a1,$work/a2" "B=$work/b1"
cmp "$work/c1.png" "$work/c2.png"
grep -q "^A,2000,0.5,0.141421" "$work/c1.csv"
grep -q "^B,2000,0.2,nan" "$work/c1.csv"

# collect_run.sh: a run's per-epoch D samples packed into rewards/samples.csv.gz (epochs in
# numeric order, gzip without a timestamp), no curve.png; a collected run collects unchanged
raw="$work/raw-run"
mkdir -p "$raw/rewards"
echo '{"method": "goalgail"}' > "$raw/config.json"
printf 'epoch\n1\n' > "$raw/progress.csv"
touch "$raw/curve.png"
for e in 10 2; do printf 'source,d\nexpert,0.%s\npolicy,0.1\n' $e > "$raw/rewards/epoch_$e.csv"; done
echo "kind,t,d" > "$raw/rewards/trajectories_epoch_2.csv"
bash "$src/experiments/collect_run.sh" "$raw" "$work/collected"
packed="$work/collected/rewards/samples.csv.gz"
[ "$(gzip -dc "$packed")" = "$(printf 'epoch,source,d\n2,expert,0.2\n2,policy,0.1\n10,expert,0.10\n10,policy,0.1')" ]
[ "$(od -An -tx1 -j4 -N4 "$packed" | tr -d ' ')" = 00000000 ]
[ ! -e "$work/collected/curve.png" ]
cmp "$raw/rewards/trajectories_epoch_2.csv" "$work/collected/rewards/trajectories_epoch_2.csv"
bash "$src/experiments/collect_run.sh" "$work/collected" "$work/again"
diff -r "$work/collected" "$work/again"

# figures.py: a results tree of FetchPush runs (goalgail, cf-goalgail, a sigma and a source
# variant, her, 5-demo runs for Fig. 7, and runs trained for longer) with reward samples,
# trajectories and evaluations
run() {  # dir, method, num_demos, seed, final success, eval success[, counterfactual keys]
  local d="$work/results/$1"
  mkdir -p "$d/rewards"
  echo "{\"env\": \"FetchPush\", \"method\": \"$2\", \"num_demos\": $3, \"seed\": $4," \
       "\"epochs\": 2, \"reward\": \"log-d\"," \
       "${7:-\"cf_source\": \"policy\", \"cf_sigma\": 0.05}}" > "$d/config.json"
  { echo "epoch,env_steps,wall_s,test/success_rate,cf/err_cf,cf/err_plain,cf/err_random"
    echo "1,1000,60,0.1,0.5,0.6,1.2"; echo "2,2000,120,$5,0.4,0.6,1.2"; } > "$d/progress.csv"
  echo "{\"epoch\": 2, \"episodes\": 100, \"success_rate\": $6}" > "$d/eval.json"
  # D's samples of epochs 1 and 2: on the expert's, 0.8 and 0.9 (goalgail), 0.5 and 0.7
  # (cf-goalgail) at epoch 2
  local low=0.8 high=0.9
  [ "$2" = cf-goalgail ] && low=0.5 high=0.7
  { echo "epoch,source,d"
    echo "1,expert,0.8"; echo "1,expert,0.9"; echo "2,expert,$low"; echo "2,expert,$high"
    for e in 1 2; do echo "$e,policy,0.2"; echo "$e,counterfactual,0.1"; done
  } | gzip -n > "$d/rewards/samples.csv.gz"
  { echo "kind,t,d"; for t in 0 1 2; do echo "expert,$t,0.8"; echo "failure,$t,$5"; done
  } > "$d/rewards/trajectories_epoch_2.csv"
  # evaluation episodes, as collect_run.sh keeps them: D 0.2 along a successful one, D = final
  # success along a failed one
  { echo "episode,success,t,d,goal_distance,a0,a1,a2,a3"
    for t in 0 1 2; do echo "0,1,$t,0.2,0.01,0,0,0,-1"; echo "1,0,$t,$5,0.3,0,0,0,-1"; done
  } | gzip -n > "$d/eval_rewards.csv.gz"
  # the goal probe: D 0.9 along the demo with its own goal, 0.8 with a goal 0.02 from it, the
  # final success with one 0.15 away, 0.1 with one 0.4 away; over its last steps 0.95 with its
  # own goal and 0.05 with the others
  { echo "demo,goal_episode,goal_shift,d_mean,d_end"
    echo "0,-1,0,0.9,0.95"; echo "0,0,0.02,0.8,0.05"; echo "0,1,0.15,$5,0.05"; echo "0,2,0.4,0.1,0.05"
  } | gzip -n > "$d/eval_goal_probe.csv.gz"
}
run goalgail/push-s0 goalgail 10 0 0.4 0.40; run goalgail/push-s1 goalgail 10 1 0.6 0.50
run cf-goalgail/push-s0 cf-goalgail 10 0 0.8 0.70; run cf-goalgail/push-s1 cf-goalgail 10 1 1.0 0.80
# variants: runs are labelled by the config keys in which they differ from most runs of their
# method, a key nested as newer runs write it (scm.cf_sigma) being the same as the top-level one
run cf-goalgail/push-sigma0.1-s0 cf-goalgail 10 0 0.5 0.50 '"cf_source": "policy", "cf_sigma": 0.1'
run cf-goalgail/push-sigma0.1-s1 cf-goalgail 10 1 0.5 0.50 '"scm": {"cf_source": "policy", "cf_sigma": 0.1}'
# (the source runs on datasets of `cfgail demos`, the others on the demos train recorded: pairs
# on other demos)
run cf-goalgail/push-source-expert-s0 cf-goalgail 10 0 0.9 0.90 '"demos": "runs/demos/FetchPush-10-s0", "scm": {"cf_source": "expert", "cf_sigma": 0.05}'
run cf-goalgail/push-source-expert-s1 cf-goalgail 10 1 0.8 0.80 '"demos": "runs/demos/FetchPush-10-s1/", "scm": {"cf_source": "expert", "cf_sigma": 0.05}'
# bf16=true runs of goalgail (evaluated 0.45 twice against float32's 0.40 and 0.50 of the same
# seeds: paired differences +0.05 and -0.05)
bf16='"cf_source": "policy", "cf_sigma": 0.05, "ddpg": {"bf16_matmul": true}, "discriminator": {"bf16_matmul": true}, "scm": {"bf16_matmul": true}'
run goalgail/push-bf16-s0 goalgail 10 0 0.5 0.45 "$bf16"; run goalgail/push-bf16-s1 goalgail 10 1 0.5 0.45 "$bf16"
# runs of a preset: labelled by it, not by its keys, and compared with their method's runs of
# the same preset (cf-goalgail evaluated 0.65 and 0.75 against goalgail's 0.6 and 0.7)
authors='"preset": "goalgail-authors", "success_reward": 1.0, "cycle_order": "policy-then-d", "cf_source": "policy", "cf_sigma": 0.05'
run goalgail/push-authors-s0 goalgail 10 0 0.6 0.60 "$authors"; run goalgail/push-authors-s1 goalgail 10 1 0.7 0.70 "$authors"
run cf-goalgail/push-authors-s0 cf-goalgail 10 0 0.6 0.65 "$authors"; run cf-goalgail/push-authors-s1 cf-goalgail 10 1 0.7 0.75 "$authors"
run her/push-s0 her 10 0 0.2 0.10
run goalgail/push-d5-s0 goalgail 5 0 0.3 0.30
run cf-goalgail/push-d5-s0 cf-goalgail 5 0 0.5 0.50
run cf-goalgail/push-d5-source-expert-s0 cf-goalgail 5 0 0.7 0.70 '"scm": {"cf_source": "expert", "cf_sigma": 0.05}'
# refits of D (`cfgail refit-d`): two 10-demo goalgail ones with relabel_p 0 (own goal 0.9, the
# goal 0.4 away 0.1 and 0.3: falls 0.8 and 0.6), written before D had mismatch_p (so 0), and one
# of a 5-demo run's with mismatch_p 0.5, probing 2 demos
refit() {  # dir, relabel_p, accuracy, D with the far goal, demos probed[, mismatch_p]
  local d="$work/results/refit-d/$1"
  mkdir -p "$d"
  echo "{\"env\": \"FetchPush\", \"method\": \"goalgail\", \"cycles\": 50," \
       "\"discriminator\": {\"relabel_p\": $2${6:+, \"mismatch_p\": $6}}," \
       "\"last_cycle\": {\"gail/accuracy\": $3}}" > "$d/refit.json"
  { echo "demo,goal_episode,goal_shift,d_mean,d_end"
    for demo in $(seq 0 $(($5 - 1))); do echo "$demo,-1,0,0.9,0.9"; echo "$demo,0,0.4,$4,$4"; done
  } | gzip -n > "$d/eval_goal_probe.csv.gz"
}
refit a 0 0.9 0.1 1; refit b 0 0.7 0.3 1; refit c 0.8 1.0 0.5 2 0.5
# runs trained for longer than their method's others (4 epochs of 1,000 steps): their own curve
# figure, and a point of their own in Fig. 7 (evaluated 0.6 and 0.8 for goalgail)
# goalgail's rise 0.2 per epoch (test success 0.2, 0.4, 0.6, 0.8); cf-goalgail's first 2 epochs
# are those of its 2-epoch runs but for the wall time, then 0.6 and 0.8
longer() {  # dir, method, seed, eval success
  local d="$work/results/$1"
  mkdir -p "$d"
  echo "{\"env\": \"FetchPush\", \"method\": \"$2\", \"num_demos\": 10, \"seed\": $3," \
       "\"epochs\": 4, \"reward\": \"log-d\", \"cf_source\": \"policy\", \"cf_sigma\": 0.05}" \
    > "$d/config.json"
  if [ "$2" = goalgail ]; then
    { echo "epoch,env_steps,wall_s,test/success_rate"
      for e in 1 2 3 4; do echo "$e,${e}000,60,0.$((e * 2))"; done; } > "$d/progress.csv"
  else
    sed -e 's/^\(.,.000\),[0-9]*,/\1,99,/' "$work/results/cf-goalgail/push-s$3/progress.csv" > "$d/progress.csv"
    { echo "3,3000,180,0.6,0.4,0.6,1.2"; echo "4,4000,240,0.8,0.4,0.6,1.2"; } >> "$d/progress.csv"
  fi
  echo "{\"epoch\": 4, \"episodes\": 100, \"success_rate\": $4}" > "$d/eval.json"
}
longer goalgail/push-converge-s0 goalgail 0 0.6; longer goalgail/push-converge-s1 goalgail 1 0.8
longer cf-goalgail/push-converge-s0 cf-goalgail 0 0.9; longer cf-goalgail/push-converge-s1 cf-goalgail 1 0.9
"$python" "$src/experiments/figures.py" "$work/results"
summary="$work/results/SUMMARY.md"
grep -q "^### FetchPush, 1 demos: D refitted alone" "$summary"
grep -q "| goalgail | 0 | 0 | 50 | all steps | 2 | 0.80 +- 0.14 | 0.90 +- 0.00 | - | - | - | - | 0.20 +- 0.14 | 0.70 +- 0.14 |" "$summary"
grep -q "^### FetchPush, 2 demos: D refitted alone" "$summary"
# (one refit: its values alone, no std)
grep -q "| goalgail | 0.8 | 0.5 | 50 | last 10 steps | 1 | 1.00 | 0.90 | - | - | - | - | 0.50 | 0.40 |" "$summary"
cat "$summary"
# the 10-demo table: goalgail first; cf-goalgail final 0.9 vs 0.5 (t = 2.828, df 2: p = 0.106),
# evaluated 0.75 vs 0.45 (t = 4.243, df 2: p = 0.051); the variants and her after them
grep -q "^## FetchPush, 10 demos" "$summary"
grep -q "| goalgail | 2 | 2 | 0.50 +- 0.14 | 0.30 +- 0.07 | 2,000 | never | 2 min | 0.1 h | - | 0.45 +- 0.07 (100 ep.) | - |" "$summary"
grep -q "| cf-goalgail | 2 | 2 | 0.90 +- 0.14 | 0.50 +- 0.07 | 2,000 | 2,000 | 2 min | 0.1 h | 0.106 | 0.75 +- 0.07 (100 ep.) | 0.051 |" "$summary"
grep -q "| cf-goalgail cf_sigma=0.1 | 2 |" "$summary"
grep -q "| cf-goalgail cf_source=expert | 2 |" "$summary"
grep -q "| goalgail epochs=4 | 2 | 4 |" "$summary"
grep -q "| her | 1 | 2 | 0.20 | 0.15 |" "$summary"
grep -q "| goalgail preset=goalgail-authors | 2 | 2 | 0.65 +- 0.07 |" "$summary"
grep -q "| cf-goalgail preset=goalgail-authors | 2 | 2 | 0.65 +- 0.07 |" "$summary"
if grep -q "success_reward=\|cycle_order=" "$summary"; then
  echo "figures: a preset's runs labelled by its keys" >&2; exit 1
fi
grep -q "| Fig. 4 on goalgail-authors: cf-goalgail reaches a higher final success | evaluated success (100 episodes) | cf-goalgail: 0.700 +- 0.071 (2) | goalgail: 0.650 +- 0.071 (2) | +0.050 \[+0.050, +0.050\] (paired, 2 seeds) |" "$summary"
grep -q "| goalgail on goalgail-authors ahead of goalgail on cfgail's base | evaluated success (100 episodes) | goalgail on goalgail-authors: 0.650 +- 0.071 (2) | goalgail: 0.450 +- 0.071 (2) | +0.200 \[+0.200, +0.200\] (paired, 2 seeds) |" "$summary"
# bf16 against float32, paired by seed: mean difference 0, sample std 0.0707, se 0.05, so the
# interval is +- 12.706 x 0.05 = 0.635
grep -q "^### FetchPush: bf16 against float32" "$summary"
grep -q "| 10 demos: bf16 learns as float32 does: final success | evaluated success (100 episodes) | goalgail bf16: 0.450 +- 0.000 (2) | goalgail float32: 0.450 +- 0.071 (2) | +0.000 \[-0.635, +0.635\] (paired, 2 seeds) | 1.000 | .* | no difference shown" "$summary"
# the multiplicity line: every success test of the claims tables counted, Holm's survivors named,
# the rows whose differences do not vary (no test) counted apart; the bf16 table is not a
# claims table
grep -q "^The claims tables above hold 5 tests of success" "$summary" &&
  grep -q "these survive: none\. .* 6 more rows have differences that do not vary, so no test" "$summary" ||
  { echo "figures: the multiplicity line" >&2; grep -A3 "## Multiplicity" "$summary" >&2; exit 1; }
# (not their wall times: the runs' machines and loads differ)
if grep -q "bf16 trains faster" "$summary"; then echo "figures: a wall-time row for bf16" >&2; exit 1; fi
# the claims, paired by seed: cf-goalgail's evaluations 0.7 and 0.8 against goalgail's 0.4 and
# 0.5 differ by 0.3 in both seeds (a pairing across seeds would not), so the interval is one
# point and there is no paired test (Welch's has one); D on expert samples at the last epoch
# 0.6 against 0.85 on every run: no test either way
grep -q "| Fig. 4: cf-goalgail reaches a higher final success | evaluated success (100 episodes) | cf-goalgail: 0.750 +- 0.071 (2) | goalgail: 0.450 +- 0.071 (2) | +0.300 \[+0.300, +0.300\] (paired, 2 seeds) | n/a | 0.051 | 0.000 | untestable: the differences do not vary |" "$summary"
grep -q "| Fig. 5: .* | mean D on expert samples, epoch 2 | cf-goalgail: 0.600 +- 0.000 (2) | goalgail: 0.850 +- 0.000 (2) | -0.250 \[-0.250, -0.250\] (paired, 2 seeds) | n/a | n/a | 0.000 | untestable: the differences do not vary |" "$summary"
# the expert as counterfactual source (0.9 and 0.8) against goalgail: differences 0.5 and 0.3,
# mean 0.4, se 0.1, t = 4 on 1 df: p = 1 - 2 atan(4) / pi = 0.156; interval 0.4 +- 12.706 x 0.1;
# detectable (12.706 + t(0.8, 1) = tan(0.3 pi) = 1.376) x 0.1 = 1.408; against cf_source=policy
# (0.7, 0.8): differences 0.2 and 0, t = 1: p = 0.5
grep -q "| cf_source=expert ahead of goalgail in final success | evaluated success (100 episodes) | cf-goalgail cf_source=expert: 0.850 +- 0.071 (2) | goalgail: 0.450 +- 0.071 (2) | +0.400 \[-0.871, +1.671\] (paired, 2 seeds, 2 on other demos) | 0.156 | .* | 1.408 | not shown (80% power only for a difference of 1.408 or more) |" "$summary"
grep -q "| cf_source=expert ahead of cf-goalgail cf_source=policy in final success | .* | +0.100 \[-1.171, +1.371\] (paired, 2 seeds, 2 on other demos) | 0.500 |" "$summary"
# Fig. 5's claim with the expert source: its D on expert samples (0.5, 0.7) against goalgail's
grep -q "| Fig. 5 with cf_source=expert: .* | mean D on expert samples, epoch 2 | cf-goalgail cf_source=expert: 0.600 +- 0.000 (2) | goalgail: 0.850 +- 0.000 (2) | -0.250 \[-0.250, -0.250\] (paired, 2 seeds, 2 on other demos) | .* | untestable: the differences do not vary |" "$summary"
# the expert source at 5 demos too, named by its count (one seed: no test)
grep -q "| cf_source=expert ahead of goalgail at 5 demos in final success | evaluated success (100 episodes) | cf-goalgail cf_source=expert: 0.700 (1) | goalgail: 0.300 (1) | - | - | - | - | too few runs |" "$summary"
# Fig. 7's decline: one seed at 5 demos, so no test; the longer runs' claim
grep -q "| Fig. 7: cf-goalgail declines less from 10 to 5 demos | .* | too few runs |" "$summary"
grep -q "| Fig. 7 at convergence: cf-goalgail ahead at 10 demos after 4 epochs | .* | cf-goalgail epochs=4: 0.900 +- 0.000 (2) | goalgail epochs=4: 0.700 +- 0.141 (2) |" "$summary"
# towards convergence: goalgail's rise over its 4 epochs 0.6 in both runs, and its first epochs
# (0.2, 0.4) differ from its 2-epoch runs' (0.1, 0.4 and 0.1, 0.6) by up to 0.2; cf-goalgail's
# rises (slopes of 0.1, 0.8, 0.6, 0.8 and 0.1, 1.0, 0.6, 0.8: 0.19 and 0.17 per epoch) 0.57 and
# 0.51, mean 0.54, sample std 0.042, interval 0.54 +- 12.706 x 0.03; its first epochs identical
grep -q "^### FetchPush, 10 demos: towards convergence" "$summary"
grep -q "| goalgail epochs=4 | 2 | 4 | 4 | 0.600 +- 0.000 | \[+0.600, +0.600\] | still rising | 0 of 2 identical (largest difference 0.2) |" "$summary"
grep -q "| cf-goalgail epochs=4 | 2 | 4 | 4 | 0.540 +- 0.042 | \[+0.159, +0.921\] | still rising | 2 of 2 identical |" "$summary"
grep -q "^## FetchPush, 5 demos" "$summary"
for f in fig4_push fig5_push fig6_push fig7_push cf_quality_push ablation_push converge_push bf16_push presets_push; do
  [ -s "$work/results/figures/$f.png" ] && [ -s "$work/results/figures/$f.csv" ] ||
    { echo "figures: $f.png/.csv missing" >&2; exit 1; }
done
# the bf16 runs in a figure of their own beside their float32 twins, not among the ablations
grep -q "^goalgail bf16,2000,0.5,0.0" "$work/results/figures/bf16_push.csv"
grep -q "^goalgail float32,2000,0.5,0.141421" "$work/results/figures/bf16_push.csv"
if grep -q "preset" "$work/results/figures/ablation_push.csv"; then
  echo "figures: a preset's runs among the ablations" >&2; exit 1
fi
if grep -q "bf16" "$work/results/figures/ablation_push.csv"; then
  echo "figures: the bf16 runs among the ablations" >&2; exit 1
fi
# Fig. 5 from samples.csv.gz: goalgail's expert samples at epoch 2, 0.8 and 0.9 in both runs,
# put half of the density in the bin of width 0.04 from 0.88: 0.5 / 0.04 = 12.5
grep -q $'^goalgail,2,expert,0.88,12.5\r$' "$work/results/figures/fig5_push.csv"
# Fig. 7 points, from the evaluations: goalgail 0.3 at 5 demos, 0.45 +- 0.05 at 10
grep -q "^goalgail,5,0.3,nan,1" "$work/results/figures/fig7_push.csv"
grep -q "^goalgail,10,0.45,0.070711,2" "$work/results/figures/fig7_push.csv"
# the longer runs: a Fig. 7 point of their own, and their curves alone in converge_push, not in
# Fig. 4 or the ablations
grep -q "^goalgail epochs=4,10,0.7,0.141421,2" "$work/results/figures/fig7_push.csv"
grep -q "^cf-goalgail epochs=4,4000,0.8,0.0" "$work/results/figures/converge_push.csv"
if grep -q "epochs=4" "$work/results/figures/fig4_push.csv" "$work/results/figures/ablation_push.csv"; then
  echo "figures: the longer runs in Fig. 4 or the ablations" >&2; exit 1
fi
# Fig. 6: the first run's episodes, and the mean and std over the runs of their evaluation
# episodes (failure D = final success); SUMMARY's table of D at the episodes' ends
fig6="$work/results/figures/fig6_push.csv"
grep -q "^goalgail,push-s0 epoch 2,failure,1,0.4,,1" "$fig6"
grep -q "^goalgail,\"all runs, evaluation episodes\",failure,1,0.5,0.141421,2" "$fig6"
grep -q "^goalgail,\"all runs, evaluation episodes\",success,0,0.2,0.0,2" "$fig6"
grep -q "^cf-goalgail,\"all runs, evaluation episodes\",expert,2,0.8,0.0,2" "$fig6"
grep -q "^### FetchPush, 10 demos: D at the end of the evaluation episodes" "$summary"
# (successful episodes end 0.01 from the goal, failed ones 0.3; gripper command -1 throughout)
grep -q "| goalgail | 2 | 0.20 (2, -1.00) | - | - | 0.50 (2, -1.00) | 2 of 2 |" "$summary"
grep -q "| cf-goalgail | 2 | 0.20 (2, -1.00) | - | - | 0.90 (2, -1.00) | 2 of 2 |" "$summary"
# the goal probe: per bin the mean over the two runs (0.1-0.2: final success 0.4 and 0.6), "-"
# where no goal fell; the fall from the own goal to > 0.3 is 0.8 in both
grep -q "^### FetchPush, 10 demos: D on the demonstrations under other goals" "$summary"
grep -q "| goalgail | all steps | 2 | 0.90 +- 0.00 | 0.80 +- 0.00 | - | 0.50 +- 0.14 | - | 0.10 +- 0.00 | 0.80 +- 0.00 |" "$summary"
grep -q "| cf-goalgail | last 10 steps | 2 | 0.95 +- 0.00 | 0.05 +- 0.00 | - | 0.05 +- 0.00 | - | 0.05 +- 0.00 | 0.90 +- 0.00 |" "$summary"
grep -q "^goalgail,all steps,0.1-0.2,0.5,0.141421,2" "$work/results/figures/goal_probe_push.csv"
# and one table per demo count: the 5-demo runs' (final success 0.3 at the 0.15 shift)
grep -q "^### FetchPush, 5 demos: D on the demonstrations under other goals" "$summary"
grep -q "| goalgail | all steps | 1 | 0.90 | 0.80 | - | 0.30 | - | 0.10 | 0.80 |" "$summary"
if grep -q "^goalgail,all steps,0.05-0.1," "$work/results/figures/goal_probe_push.csv"; then
  echo "figures: a goal-probe bin without goals has a row" >&2; exit 1
fi
[ -s "$work/results/figures/goal_probe_push.png" ]
# the fall against the number of demos: 0.8 over all steps, 0.9 over the last, at 5 and 10 demos
probe_demos="$work/results/figures/goal_probe_demos_push.csv"
grep -q "^goalgail,all steps,5,0.8,nan,1" "$probe_demos"
grep -q "^cf-goalgail,last 10 steps,10,0.9,0.0,2" "$probe_demos"
[ -s "$work/results/figures/goal_probe_demos_push.png" ]
# a second run writes the same bytes
cp -r "$work/results/figures" "$work/first" && cp "$summary" "$work/first.md"
"$python" "$src/experiments/figures.py" "$work/results"
diff -r "$work/first" "$work/results/figures"
cmp "$work/first.md" "$summary"
# with one run unevaluated, Fig. 7 uses every run's last test epoch instead: 0.5 +- 0.14 at 10;
# with one goalgail run without eval_rewards, Fig. 6 uses the recorded episodes for goalgail, and
# SUMMARY's D table leaves goalgail out
rm "$work/results/goalgail/push-d5-s0/eval.json" "$work/results/goalgail/push-s1/eval_rewards.csv.gz"
"$python" "$src/experiments/figures.py" "$work/results"
grep -q "^goalgail,10,0.5,0.141421,2" "$work/results/figures/fig7_push.csv"
grep -q "^goalgail,\"all runs, last epoch\",failure,1,0.5,0.141421,2" "$fig6"
grep -q "^cf-goalgail,\"all runs, evaluation episodes\",failure,1,0.9,0.141421,2" "$fig6"
if grep -q "^| goalgail | 2 | 0.20" "$summary"; then echo "goalgail's D row without eval_rewards"; exit 1; fi
grep -q "^| cf-goalgail | 2 | 0.20" "$summary"
# a group of one longer run (the first of a sweep's convergence runs) has no std: its Fig. 7 point
# is drawn without an error bar (its last test epoch, 0.8), its std nan in the CSV
rm -r "$work/results/goalgail/push-converge-s1"
"$python" "$src/experiments/figures.py" "$work/results"
grep -q "^goalgail epochs=4,10,0.8,nan,1" "$work/results/figures/fig7_push.csv"
echo "figures: table and figures reproduced from the fixture"
