#include "cfgail/train/algorithm.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "cfgail/core/phase_times.h"
#include "cfgail/train/data_parallel.h"
#include "cfgail/train/rollout.h"

namespace cfgail::train {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// "epoch 3/50  env steps 12500  812 updates/s  success 0.40"
std::string ProgressText(const RunState& run, double updates_per_s) {
  char success[16] = "-";
  if (!run.rows.empty()) {
    std::snprintf(success, sizeof(success), "%.2f", run.rows.back().at("test/success_rate"));
  }
  char text[160];
  std::snprintf(text, sizeof(text), "epoch %d/%d  env steps %ld  %.0f updates/s  success %s",
                run.epoch, run.config.epochs, run.env_steps * SizeOf(run.world), updates_per_s,
                success);
  return text;
}

// episodes_per_cycle exploring episodes stored in R and added to the normalisers; returns how
// many ended in success
int CollectEpisodes(RunState& run, ExplorationPolicy& explorer, rl::ReplayBuffer& R) {
  int successes = 0;
  for (int k = 0; k < run.config.episodes_per_cycle; ++k) {
    ScopedPhase phase("rollouts");
    const data::Episode e = RunEpisode(
        *run.env, explorer, SplitSeed(SplitSeed(run.rank_seed, kTrainEpisodes), run.episodes++));
    StoreEpisode(e, R);
    ScopedPhase normalisers("normalisers");
    run.agent->UpdateNormalisers(e, run.norm_rng);
    run.env_steps += e.Steps();
    successes += e.FinalSuccess();
  }
  return successes;
}

// an epoch's progress row: mean metrics (over the ranks) and counters (summed over the ranks)
Metrics EpochRow(const RunState& run, const MetricMeans& means, int train_successes,
                 double update_s) {
  const TrainConfig& c = run.config;
  Metrics row = means.Means();
  row["train/success_rate"] =
      static_cast<double>(train_successes) / (c.cycles * c.episodes_per_cycle);
  row["time/updates_per_s"] = c.cycles * c.updates_per_cycle / std::max(update_s, 1e-9);
  AverageOverRanks(row, run.world);
  row["epoch"] = run.epoch;
  row["episodes"] = SumOverRanks(static_cast<double>(run.episodes), run.world);
  row["env_steps"] = SumOverRanks(static_cast<double>(run.env_steps), run.world);
  return row;
}

}  // namespace

void RunAlgorithm1(RunState& run, int last_epoch, const EpochEnd& end, ProgressLine* progress) {
  const TrainConfig& c = run.config;
  Agent& agent = *run.agent;
  rl::ReplayBuffer& R = *run.buffer;
  rl::ReplayBuffer* D_E = run.expert_buffer.get();
  long cycles_done = 0;

  // SCM pretraining: D_SCM <- D_E, n updates of eq. 4 and eq. 5 (once, before the first epoch)
  if (!run.scm_pretrained) {
    agent.PretrainScm(D_E);
    run.scm_pretrained = true;
  }
  // the policy learning loop: epochs of `cycles` iterations of Algorithm 1
  while (run.epoch < last_epoch) {
    ExplorationPolicy explorer(agent.Policy(), c.noise_eps, c.random_eps, run.explore_rng);
    const Clock::time_point epoch_start = Clock::now();
    double update_s = 0.0;
    int train_successes = 0;
    MetricMeans means;
    ++run.epoch;
    for (int cycle = 0; cycle < c.cycles; ++cycle) {
      // interaction with the environment: D_pi <- {(s, g, a) ~ pi}, R <- R u D_pi
      train_successes += CollectEpisodes(run, explorer, R);
      const Clock::time_point update_start = Clock::now();
      // SCM finetuning: D_SCM <- D_E u D_pi, updates of eq. 4 and eq. 5
      means.Add(agent.FinetuneScm(R, D_E));
      // counterfactuals D_pi^cf (eq. 6, per D batch) and the reward update: minimise eq. 8
      // (eq. 7 for goalgail); then the policy update: the Q-function on eq. 9, pi on eq. 10 (in
      // the other order under cycle_order "policy-then-d")
      const bool d_first = c.cycle_order == CycleOrder::kDiscriminatorFirst;
      if (d_first) means.Add(agent.UpdateDiscriminator(R, D_E, run.cf_rng));
      means.Add(agent.UpdatePolicy(R, D_E));
      if (!d_first) means.Add(agent.UpdateDiscriminator(R, D_E, run.cf_rng));
      update_s += SecondsSince(update_start);
      if (progress) {
        progress->Update(++cycles_done, ProgressText(run, (cycle + 1) * c.updates_per_cycle /
                                                              std::max(update_s, 1e-9)));
      }
    }
    // the epoch's row, the caller's evaluation, then the checkpoint
    Metrics row = EpochRow(run, means, train_successes, update_s);
    end.evaluate(row);
    run.wall_s += SecondsSince(epoch_start);
    row["wall_s"] = run.wall_s;
    run.rows.push_back(row);
    end.save();
  }
}

}  // namespace cfgail::train
