// Trainer: Algorithm 1 end to end for every method (her, goalgail, cf-goalgail) over a run
// directory: config.json (resolved), run.json (commit, command), demos/ (the demonstrations used,
// Minari layout), progress.csv (one row per epoch), rewards/ (D samples and per-step D along
// trajectories), checkpoint/ (written atomically every epoch; Resume continues from it).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cfgail/core/json.h"
#include "cfgail/data/episode.h"
#include "cfgail/train/config.h"

namespace cfgail::train {

class Trainer {
 public:
  // Starts a new run in `run_dir`; throws Error when it already holds one. `command` is stored in
  // run.json. Records the demos (or reads config.demos) and pretrains the SCM.
  static std::unique_ptr<Trainer> Create(const TrainConfig& config,
                                         const std::filesystem::path& run_dir,
                                         const std::string& command = "");
  // Continues the run in `run_dir` from its last checkpoint; throws Error when `run_dir` is not
  // a run or its checkpoint is corrupt or does not match its config.
  // With epochs > 0 the run's budget becomes `epochs` (at least the epochs done), written back to
  // config.json: a finished run can be extended.
  static std::unique_ptr<Trainer> Resume(const std::filesystem::path& run_dir, int epochs = 0);
  // Appends {commit, command, from_epoch} of a resumed training call to run.json's "resumes".
  void RecordResume(const std::string& command);
  ~Trainer();

  // Trains until the config's epochs are done; with stop_after > 0, stops after that many epochs
  // of this call. A progress line goes to stderr unless quiet.
  void Train(int stop_after = 0, bool quiet = false);

  int EpochsDone() const;
  const TrainConfig& Config() const;
  // the last epoch's test success rate (0 before the first epoch)
  double LastTestSuccess() const;
  // `episodes` episodes of the current deterministic policy, seeded from `seed`.
  std::vector<data::Episode> TestEpisodes(int episodes, uint64_t seed);
  // Success rate of TestEpisodes(episodes, seed).
  double Evaluate(int episodes, uint64_t seed);
  // D(s_t, g, a_t) [T] along an episode; empty for her (no discriminator).
  std::vector<float> EpisodeRewards(const data::Episode& episode);
  // the run's demonstrations (its demos/ dataset)
  const std::vector<data::Episode>& Demos() const;

 private:
  struct Impl;
  explicit Trainer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Loads the checkpoint of `run_dir`, runs `episodes` deterministic test episodes (seeds from
// `seed`) and writes <run_dir>/eval.json. Returns {"success_rate", "episodes", "epoch", ...}.
// With write_rewards, a run with a discriminator also gets <run_dir>/eval_rewards.csv, D along
// every one of these episodes (WriteEvalRewards), named in the result as "rewards", and
// <run_dir>/eval_goal_probe.csv, D along each demo with its own goal and with each evaluation
// episode's goal (WriteGoalProbe), named as "goal_probe" beside the two means "d_demo_own_goal"
// and "d_demo_other_goals".
Json EvaluateRun(const std::filesystem::path& run_dir, int episodes, uint64_t seed,
                 bool write_rewards = false);

// The progress.csv columns, in order.
const std::vector<std::string>& ProgressColumns();

}  // namespace cfgail::train
