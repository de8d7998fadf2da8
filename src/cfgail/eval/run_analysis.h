// eval: analyses of a finished run's checkpoint that leave its training state alone: the evaluation
// (success over fresh test episodes, D along them, the goal probe of D) and a refit of D alone
// on the run's frozen buffers with a changed D config.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "cfgail/core/json.h"

namespace cfgail::eval {

// Loads the checkpoint of `run_dir`, runs `episodes` deterministic test episodes (seeds from
// `seed`) and writes <run_dir>/eval.json. Returns {"success_rate", "episodes", "epoch", ...}.
// With write_rewards, a run with a discriminator also gets <run_dir>/eval_rewards.csv, D along
// every one of these episodes (WriteEvalRewards), named in the result as "rewards", and
// <run_dir>/eval_goal_probe.csv, D along each demo with its own goal and with each evaluation
// episode's goal (WriteGoalProbe), named as "goal_probe" beside the two means "d_demo_own_goal"
// and "d_demo_other_goals".
Json EvaluateRun(const std::filesystem::path& run_dir, int episodes, uint64_t seed,
                 bool write_rewards = false);

struct RefitOptions {
  int cycles = 100;  // cycles of D updates (discriminator.updates_per_cycle each)
  std::vector<std::string>
      overrides;                    // "discriminator.<key>=<value>" changes of the run's D config
  int episodes = 100;               // evaluation episodes whose goals the probe uses
  uint64_t episode_seed = 1000003;  // their seed (EvaluateRun's default: the same goals)
  uint64_t seed = 0;                // the refit's torch, sampling and counterfactual seed
};

// Refits D on the checkpoint of `run_dir` (Trainer::RefitDiscriminator) with the run's D config
// changed by options.overrides, then writes the refitted D's goal probe over the evaluation
// episodes' goals to <out_dir>/eval_goal_probe.csv and <out_dir>/refit.json: the run, its
// epoch, the D config used, cycles, seed, the last cycle's gail/* metrics, "goal_probe",
// "d_demo_own_goal", "d_demo_other_goals". The run directory is not written. Throws Error, and
// writes nothing, for her, for an override outside discriminator.*, and when out_dir is run_dir.
Json RefitRun(const std::filesystem::path& run_dir, const std::filesystem::path& out_dir,
              const RefitOptions& options);

}  // namespace cfgail::eval
