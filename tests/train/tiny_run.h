// A small but complete training run for the train tests: every part of each method runs, in
// seconds.
#pragma once

#include <filesystem>
#include <string>

#include "cfgail/train/config.h"

namespace cfgail::train {

// `variant` is a method name, or "<method>+<policy_input>" (cf-goalgail with the policy on the
// motivator alone)
inline TrainConfig TinyConfig(const std::string& variant) {
  TrainConfig c;
  c.env = "FetchReach";
  const size_t plus = variant.find('+');
  c.method = ParseMethod(variant.substr(0, plus));
  if (plus != std::string::npos) {
    c.policy_input = ParseEnum<PolicyInput>(variant.substr(plus + 1), "policy input");
  }
  c.seed = 7;
  c.epochs = 3;
  c.cycles = 2;
  c.updates_per_cycle = 3;
  c.batch_size = 32;
  c.test_episodes = 2;
  c.num_demos = 2;
  c.reward_samples = 16;
  c.buffer_episodes = 100;
  c.discriminator.updates_per_cycle = 2;
  c.discriminator.batch_size = 32;
  c.scm.pretrain_iterations = 5;
  c.scm.updates_per_cycle = 2;
  c.scm.batch_size = 32;
  return c;
}

// an empty temp path for one test: <tmp>/cfgail_<suite>_<name>
inline std::filesystem::path FreshDir(const std::string& suite, const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("cfgail_" + suite + "_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace cfgail::train
