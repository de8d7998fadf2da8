#include "cfgail/train/presets.h"

#include "cfgail/core/error.h"

namespace cfgail::train {
namespace {

struct Preset {
  std::string name, about;
  std::vector<Method> methods;  // the methods it applies to
  std::vector<PresetKey> keys;
};

// GoalGAIL as its authors ran it: github.com/dingyiming0427/goalgail, mode gail_her, the learner
// code of the logged PickAndPlace runs (file:line at HEAD).
Preset GoalGailAuthors() {
  Preset p;
  p.name = "goalgail-authors";
  p.about =
      "GoalGAIL as its authors' code ran it (dingyiming0427/goalgail, mode gail_her). Its reward "
      "holds the env's success signal: not imitation from demos alone. Kept from cfgail: the "
      "Fetch tasks' 25-dim observation and 50-step horizon (theirs: 10 dims, 100 steps), 10 "
      "demos (theirs 20), 2 rollouts per cycle (theirs 1; 2 keep an epoch at 5,000 env steps and "
      "2,000 updates, the budget of cfgail's other runs), D on (s, g, a) (their runs fed D "
      "(s, g, s'), so their action noise never reached D; the paper's counterfactuals are "
      "actions), D's inputs normalised, Glorot init (theirs orthogonal), the normalisers seeded "
      "by the demos too (theirs by policy episodes only; cf-goalgail's SCM pretrains on "
      "normalised demos before any policy episode exists).";
  p.methods = {Method::kGoalGail, Method::kCfGoalGail};
  p.keys = {
      {"reward=log-d", "baselines/her/her.py:127-171: log(sigmoid(D) + 1e-8)"},
      {"discriminator.reward_eps=1e-8", "her.py:127-171"},
      {"discriminator.reward_clip=100",
       "her.py: no clip (dis_bound inf); 100 never binds, the floor is ln 1e-8 = -18.4"},
      {"d_reward_weight=0.1", "gail_weight 0.1 (sandbox/experiments/goals/pick_n_place/pnp*.py)"},
      {"success_reward=1",
       "env.goal_weight 1 (sandbox/envs/pick_n_place/pick_n_place_gym.py:26) x success "
       "|g - ag'| < terminal_eps 0.05 (her.py:127-171)"},
      {"stop_bootstrap_on_success=true", "terminate_bootstrapping (baselines/her/ddpg.py:343-346)"},
      {"target_clip=nonpositive",
       "clip_return = goal_weight 0: (-inf, 0] (ddpg.py:343-346, config.py:172)"},
      {"expert_mix=96", "expert_batch_size 96 beside 256 policy rows (ddpg.py:245-253)"},
      {"cycle_order=policy-then-d",
       "rollout, 40 policy batches, target update, then 20 D batches "
       "(sandbox/algos/gail/train.py:72-90)"},
      {"discriminator.hidden=[256,256]", "sandbox/algos/gail/gail.py"},
      {"discriminator.activation=tanh", "gail.py"},
      {"discriminator.lr=0.001", "gail.py"},
      {"discriminator.grad_penalty=10", "gail.py: (|grad D(interp)| - 1)^2, lambda 10"},
      {"discriminator.updates_per_cycle=20", "train.py:72-90"},
      {"discriminator.batch_size=256", "train.py:72-90: 256 policy + 256 expert"},
      {"discriminator.relabel_p=0.8", "expert side relabelled 80 % future (replay_k 4)"},
      {"discriminator.policy_goals=own",
       "policy batch sampled with its own goals (sandbox/algos/gail/train.py)"},
      {"discriminator.action_noise=0.15",
       "Gaussian 0.15 x max_u on both sides' actions (train.py:45,57)"},
      {"ddpg.hidden=[256,256]", "pnp*.py variant"},
      {"ddpg.actor_lr=0.0001", "pnp*.py variant"},
      {"ddpg.critic_lr=0.0001", "pnp*.py variant"},
      {"ddpg.gamma=0.99", "pnp*.py variant"},
      {"ddpg.action_l2=0", "pnp*.py variant"},
      {"ddpg.polyak=0.95", "pnp*.py variant"},
      {"noise_eps=0.15", "pnp*.py variant"},
      {"random_eps=0.3", "pnp*.py variant"},
  };
  return p;
}

const std::vector<Preset>& Presets() {
  static const std::vector<Preset> presets = {GoalGailAuthors()};
  return presets;
}

const Preset& Find(const std::string& name) {
  for (const Preset& p : Presets()) {
    if (p.name == name) return p;
  }
  throw Error("unknown preset '" + name + "': expected one of " + JoinNames(PresetNames()));
}

// `text` broken into lines of at most `width` characters at spaces
std::string Wrapped(const std::string& text, size_t width) {
  std::string out, line, word;
  auto flush_word = [&] {
    if (word.empty()) return;
    if (!line.empty() && line.size() + 1 + word.size() > width) out += line + "\n", line.clear();
    line += (line.empty() ? "" : " ") + word;
    word.clear();
  };
  for (char ch : text) {
    if (ch == ' ')
      flush_word();
    else
      word += ch;
  }
  flush_word();
  return out + line + "\n";
}

}  // namespace

const std::vector<std::string>& PresetNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Preset& p : Presets()) out.push_back(p.name);
    return out;
  }();
  return names;
}

const std::vector<PresetKey>& PresetKeys(const std::string& name) { return Find(name).keys; }

void ApplyPreset(Json& config, const std::string& name) {
  for (const PresetKey& key : Find(name).keys) ApplyOverride(config, key.assignment);
  config["preset"] = name;
}

void CheckPreset(const std::string& name, Method method) {
  const Preset& p = Find(name);
  for (Method m : p.methods) {
    if (m == method) return;
  }
  std::vector<std::string> names;
  for (Method m : p.methods) names.push_back(MethodName(m));
  throw Error("preset '" + name + "' is for the methods " + JoinNames(names) + ", not " +
              MethodName(method));
}

std::string PresetHelp() {
  std::string text;
  for (const Preset& p : Presets()) {
    text += Wrapped(p.name + ": " + p.about, 90);
    for (const PresetKey& key : p.keys) text += "  " + key.assignment + "  (" + key.source + ")\n";
  }
  return text;
}

}  // namespace cfgail::train
