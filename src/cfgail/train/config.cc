#include "cfgail/train/config.h"

#include "cfgail/core/error.h"
#include "cfgail/env/goal_env.h"

namespace cfgail::train {
namespace {

const char* const kWhere = "train config";

// reads key into field when present (type-checked by JsonGet)
template <typename T>
void Read(const Json& j, const char* key, T& field) {
  if (j.contains(key)) field = JsonGet<T>(j, key, kWhere);
}

void Require(bool ok, const std::string& key, const std::string& expected, const Json& value) {
  if (!ok) throw Error(std::string(kWhere) + ": '" + key + "' must be " + expected + ", got " +
                       value.dump());
}

}  // namespace

const std::vector<std::string>& MethodNames() {
  static const std::vector<std::string> names = {"her", "goalgail", "cf-goalgail"};
  return names;
}

Method ParseMethod(const std::string& name) {
  if (name == "her") return Method::kHer;
  if (name == "goalgail") return Method::kGoalGail;
  if (name == "cf-goalgail") return Method::kCfGoalGail;
  throw Error("unknown method '" + name + "': expected one of her, goalgail, cf-goalgail");
}

std::string MethodName(Method method) {
  return MethodNames().at(static_cast<int>(method));
}

void TrainConfig::Validate() const {
  env::EnvIndex(env);  // throws for an unknown env name
  ParseMethod(method);
  gail::ParseRewardTransform(reward);
  Require(epochs > 0, "epochs", "a positive integer", epochs);
  Require(cycles > 0, "cycles", "a positive integer", cycles);
  Require(episodes_per_cycle > 0, "episodes_per_cycle", "a positive integer", episodes_per_cycle);
  Require(updates_per_cycle > 0, "updates_per_cycle", "a positive integer", updates_per_cycle);
  Require(batch_size > 0, "batch_size", "a positive integer", batch_size);
  Require(test_episodes > 0, "test_episodes", "a positive integer", test_episodes);
  Require(buffer_episodes > 0, "buffer_episodes", "a positive integer", buffer_episodes);
  Require(threads > 0, "threads", "a positive integer", threads);
  Require(noise_eps >= 0, "noise_eps", ">= 0", noise_eps);
  Require(random_eps >= 0 && random_eps <= 1, "random_eps", "in [0, 1]", random_eps);
  Require(future_p >= 0 && future_p <= 1, "future_p", "in [0, 1]", future_p);
  Require(num_demos > 0, "num_demos", "a positive integer", num_demos);
  Require(expert_mix >= 0, "expert_mix", ">= 0", expert_mix);
  Require(cf_sigma >= 0, "cf_sigma", ">= 0", cf_sigma);
  Require(cf_per_sample > 0, "cf_per_sample", "> 0", cf_per_sample);
  Require(cf_source == "policy" || cf_source == "expert", "cf_source", "'policy' or 'expert'",
          cf_source);
  Require(policy_input == "state-goal-motivator" || policy_input == "motivator", "policy_input",
          "'state-goal-motivator' or 'motivator'", policy_input);
  Require(reward_samples > 0, "reward_samples", "a positive integer", reward_samples);
  for (int e : trajectory_epochs) {
    Require(e >= 1 && e <= epochs, "trajectory_epochs", "epochs in [1, epochs]", e);
  }
  Require(normaliser.eps > 0, "normaliser.eps", "> 0", normaliser.eps);
  Require(normaliser.clip_raw > 0, "normaliser.clip_raw", "> 0", normaliser.clip_raw);
  Require(normaliser.clip_range > 0, "normaliser.clip_range", "> 0", normaliser.clip_range);
  ddpg.Validate();
  discriminator.Validate();
  scm.Validate();
}

Json TrainConfig::ToJson() const {
  return Json{{"env", env},
              {"method", method},
              {"seed", seed},
              {"threads", threads},
              {"epochs", epochs},
              {"cycles", cycles},
              {"episodes_per_cycle", episodes_per_cycle},
              {"updates_per_cycle", updates_per_cycle},
              {"batch_size", batch_size},
              {"test_episodes", test_episodes},
              {"buffer_episodes", buffer_episodes},
              {"noise_eps", noise_eps},
              {"random_eps", random_eps},
              {"future_p", future_p},
              {"demos", demos},
              {"num_demos", num_demos},
              {"reward", reward},
              {"expert_mix", expert_mix},
              {"stop_bootstrap_on_success", stop_bootstrap_on_success},
              {"cf_sigma", cf_sigma},
              {"cf_per_sample", cf_per_sample},
              {"cf_source", cf_source},
              {"policy_input", policy_input},
              {"reward_samples", reward_samples},
              {"trajectory_epochs", trajectory_epochs},
              {"normaliser",
               {{"eps", normaliser.eps},
                {"clip_raw", normaliser.clip_raw},
                {"clip_range", normaliser.clip_range}}},
              {"ddpg", ddpg.ToJson()},
              {"discriminator", discriminator.ToJson()},
              {"scm", scm.ToJson()}};
}

TrainConfig TrainConfig::FromJson(const Json& config) {
  TrainConfig c;
  // unknown keys are errors: a typo must not silently fall back to a default
  const Json j = MergeKnownKeys(c.ToJson(), config, kWhere);
  Read(j, "env", c.env);
  Read(j, "method", c.method);
  Read(j, "seed", c.seed);
  Read(j, "threads", c.threads);
  Read(j, "epochs", c.epochs);
  Read(j, "cycles", c.cycles);
  Read(j, "episodes_per_cycle", c.episodes_per_cycle);
  Read(j, "updates_per_cycle", c.updates_per_cycle);
  Read(j, "batch_size", c.batch_size);
  Read(j, "test_episodes", c.test_episodes);
  Read(j, "buffer_episodes", c.buffer_episodes);
  Read(j, "noise_eps", c.noise_eps);
  Read(j, "random_eps", c.random_eps);
  Read(j, "future_p", c.future_p);
  Read(j, "demos", c.demos);
  Read(j, "num_demos", c.num_demos);
  Read(j, "reward", c.reward);
  Read(j, "expert_mix", c.expert_mix);
  Read(j, "stop_bootstrap_on_success", c.stop_bootstrap_on_success);
  Read(j, "cf_sigma", c.cf_sigma);
  Read(j, "cf_per_sample", c.cf_per_sample);
  Read(j, "cf_source", c.cf_source);
  Read(j, "policy_input", c.policy_input);
  Read(j, "reward_samples", c.reward_samples);
  Read(j, "trajectory_epochs", c.trajectory_epochs);
  // nested configs: given keys over this config's defaults
  auto nested = [&config](const char* key, const Json& defaults) {
    return config.contains(key)
               ? MergeKnownKeys(defaults, config.at(key), std::string(kWhere) + "." + key)
               : defaults;
  };
  const Json n = nested("normaliser", c.ToJson().at("normaliser"));
  Read(n, "eps", c.normaliser.eps);
  Read(n, "clip_raw", c.normaliser.clip_raw);
  Read(n, "clip_range", c.normaliser.clip_range);
  c.ddpg = rl::DdpgConfig::FromJson(nested("ddpg", c.ddpg.ToJson()));
  c.discriminator = gail::DiscriminatorConfig::FromJson(nested("discriminator", c.discriminator.ToJson()));
  c.scm = scm::ScmConfig::FromJson(nested("scm", c.scm.ToJson()));
  return c;
}

void ApplyOverride(Json& config, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw Error("--set '" + assignment + "': expected key=value, e.g. ddpg.gamma=0.95");
  }
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  Json value;
  try {
    value = Json::parse(text);
  } catch (const nlohmann::json::parse_error&) {
    value = text;  // a bare word is a string
  }
  // walk "a.b.c", creating objects on the way
  Json* node = &config;
  size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    const std::string key = path.substr(start, dot - start);
    if (key.empty()) throw Error("--set '" + assignment + "': empty key in '" + path + "'");
    if (dot == std::string::npos) {
      (*node)[key] = value;
      return;
    }
    node = &(*node)[key];
    start = dot + 1;
  }
}

}  // namespace cfgail::train
