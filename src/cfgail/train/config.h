// train: composes every module into Algorithm 1 (the paper) and its special cases her and
// goalgail: the resolved TrainConfig, the Trainer, rollouts and recording, evaluation, the run
// directory (config.json, progress.csv, rewards/, checkpoint/) and resume.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cfgail/core/config_fields.h"
#include "cfgail/core/file_format.h"
#include "cfgail/core/json.h"
#include "cfgail/gail/discriminator.h"
#include "cfgail/nn/normaliser.h"
#include "cfgail/rl/ddpg.h"
#include "cfgail/scm/causal_model.h"

namespace cfgail::train {

// The training methods of `--method`: "her", "goalgail", "cf-goalgail".
enum class Method { kHer, kGoalGail, kCfGoalGail };
Method ParseMethod(const std::string& name);  // Error naming the known methods otherwise
std::string MethodName(Method method);
const std::vector<std::string>& MethodNames();

// The actor's input for cf-goalgail: pi(s, g, m) as eq. 8-9 write it ("state-goal-motivator"),
// or m alone as the text of section 4.3 says ("motivator"); m = e_m(s, g, mu_u*).
enum class PolicyInput { kStateGoalMotivator, kMotivator };

// How DDPG's target y of the D-rewarded methods is clipped: to the range the reward can take over
// the horizon, [r_min, r_max] / (1 - gamma) ("reward-range"), or to (-inf, 0] ("nonpositive",
// GoalGAIL's code: with the success term a success step's target is 0, the best a state can get).
enum class TargetClip { kRewardRange, kNonPositive };

// The order of the two updates in a cycle of Algorithm 1 (after the rollouts and the SCM
// finetuning): D then the policy ("d-then-policy", the paper), or the policy then D
// ("policy-then-d", GoalGAIL's code).
enum class CycleOrder { kDiscriminatorFirst, kPolicyFirst };

// The discriminator defaults of GoalGAIL: the gradient penalty with lambda 10 and 20 batches of
// 256 per cycle.
inline gail::DiscriminatorConfig GoalGailDiscriminator() {
  gail::DiscriminatorConfig d;
  d.grad_penalty = 10.0;
  d.updates_per_cycle = 20;
  return d;
}

// Every setting of a run; written fully resolved into <run>/config.json. Defaults follow the
// baselines HER settings (DESIGN.md "Methods").
struct TrainConfig {
  std::string env = "FetchPush";
  Method method = Method::kCfGoalGail;
  uint64_t seed = 0;
  int threads = 1;  // LibTorch threads of this process
  int ranks = 1;    // MPI ranks of the run: set from mpirun -np at the start

  // loop sizes (an epoch = cycles x (episodes_per_cycle rollouts, updates_per_cycle updates))
  int epochs = 50;
  int cycles = 50;
  int episodes_per_cycle = 2;
  int updates_per_cycle = 40;
  int batch_size = 256;
  int test_episodes = 10;
  int buffer_episodes = 20000;  // 1e6 transitions of 50 steps

  // exploration and relabelling
  double noise_eps = 0.2;   // Gaussian action noise std (of max action 1)
  double random_eps = 0.3;  // probability of a uniformly random action
  double future_p = 0.8;    // HER 'future' share, replay_k = 4 (D's: discriminator.relabel_p)

  // demonstrations (goalgail, cf-goalgail)
  std::string demos;  // dataset folder; empty: record num_demos with the expert
  int num_demos = 10;
  // GoalGAIL's recipe (Ding et al. 2019): r = log D with the bootstrap stopped where the
  // (relabelled) goal is reached and a gradient penalty on D. The paper writes r = D: with the
  // stop on success a positive reward teaches the agent to avoid the goal, and without it D
  // alone did not learn FetchReach here (see results/), so `d` is an option, not the default.
  gail::RewardTransform reward = gail::RewardTransform::kLogProb;  // d | log-d | neg-log-1m-d
  // the reward of goalgail and cf-goalgail, row by row (after relabelling):
  //   r = success_reward * 1[|g - ag'| <= the env's distance_threshold] + d_reward_weight * T(D)
  // with T the `reward` transform. success_reward > 0 puts the env's success signal into the
  // reward (GoalGAIL's code): imitation from demos alone no longer.
  double success_reward = 0.0;
  double d_reward_weight = 1.0;
  TargetClip target_clip = TargetClip::kRewardRange;
  int expert_mix = 0;                     // expert transitions appended to each DDPG batch
  bool stop_bootstrap_on_success = true;  // y = r where the (relabelled) goal is reached
  CycleOrder cycle_order = CycleOrder::kDiscriminatorFirst;
  // the named preset (presets.h) whose keys this config was started with; "" for none
  std::string preset;
  // bf16=true also where bfloat16 products are emulated (nn::Bf16ProductPath: ~22x slower
  // than float32); false: such a start is an Error
  bool allow_emulated_bf16 = false;

  // the paper's method (cf-goalgail); its counterfactual keys are the SCM's (scm.cf_*)
  PolicyInput policy_input = PolicyInput::kStateGoalMotivator;

  // logging
  int reward_samples = 512;            // D samples per side and epoch, in rewards/samples.csv.gz
  std::vector<int> trajectory_epochs;  // epochs (1-based) whose per-step D is written (Fig. 6);
                                       // empty: first, middle, last

  nn::NormaliserConfig normaliser;
  rl::DdpgConfig ddpg;
  gail::DiscriminatorConfig discriminator = GoalGailDiscriminator();
  scm::ScmConfig scm;

  // every field once, with the values it takes and its help: ToJson, FromJson, the range checks
  // of Validate and `cfgail train --list-keys` follow from this list
  template <typename Self, typename Visit>
  static void Fields(Self& c, Visit&& visit) {
    visit("env", c.env, {"", "task: FetchReach, FetchPush, FetchPickAndPlace, FetchSlide"});
    visit("method", c.method, {"", "her (DDPG + HER), goalgail (D as the reward) or the paper's"});
    visit("seed", c.seed, {"", "the one seed of every RNG"});
    visit("threads", c.threads, {"[1, 256]", "LibTorch threads of each process"});
    visit("ranks", c.ranks, {"[1, 65536]", "MPI ranks of the run (set from mpirun -np)"});
    visit("epochs", c.epochs, {"[1, 1000000]", "epochs of cycles, each ending in a test"});
    visit("cycles", c.cycles, {"[1, 1000000]", "cycles per epoch (Algorithm 1's loop)"});
    visit("episodes_per_cycle", c.episodes_per_cycle, {"[1, 100000]", "rollouts per cycle"});
    visit("updates_per_cycle", c.updates_per_cycle, {"[1, 100000]", "DDPG updates per cycle"});
    visit("batch_size", c.batch_size, {"[1, 1048576]", "transitions of a DDPG batch"});
    visit("test_episodes", c.test_episodes, {"[1, 1000000]", "test episodes after each epoch"});
    visit("buffer_episodes", c.buffer_episodes,
          {"[1, 1000000]", "episodes the replay buffer holds"});
    visit("noise_eps", c.noise_eps,
          {"[0, inf)", "std of the Gaussian action noise (max action 1)"});
    visit("random_eps", c.random_eps, {"[0, 1]", "probability of a uniformly random action"});
    visit("future_p", c.future_p, {"[0, 1]", "HER 'future' share of relabelled DDPG goals"});
    visit("demos", c.demos, {"", "demonstration dataset folder; empty: record num_demos"});
    visit("num_demos", c.num_demos,
          {"[1, 2147483647]", "demonstrations (at most 100000 recorded)"});
    visit("reward", c.reward, {"", "transform T of D in the reward: d, log-d, neg-log-1m-d"});
    visit("success_reward", c.success_reward,
          {"[0, inf)", "weight of the env's success signal in the reward (0: demos only)"});
    visit("d_reward_weight", c.d_reward_weight, {"[0, inf)", "weight of T(D) in the reward"});
    visit("target_clip", c.target_clip, {"", "clip of DDPG's target for the D-rewarded methods"});
    visit("expert_mix", c.expert_mix,
          {"[0, 1048576]", "expert transitions added to each DDPG batch"});
    visit("stop_bootstrap_on_success", c.stop_bootstrap_on_success,
          {"", "y = r where the (relabelled) goal is reached"});
    visit("cycle_order", c.cycle_order, {"", "order of the D and policy updates in a cycle"});
    visit("preset", c.preset, {"", "the preset the run started with (cfgail train --help)"});
    visit("allow_emulated_bf16", c.allow_emulated_bf16,
          {"", "allow bf16 where the CPU emulates bfloat16 products (~22x slower)"});
    visit("policy_input", c.policy_input, {"", "cf-goalgail's actor input: pi(s, g, m) or pi(m)"});
    visit("reward_samples", c.reward_samples,
          {"[1, 1048576]", "D samples per side and epoch in rewards/samples.csv.gz"});
    visit("trajectory_epochs", c.trajectory_epochs,
          {"[1, 1000000]", "epochs whose per-step D is written (empty: first, middle, last)"});
    visit("normaliser", c.normaliser, {"", ""}), visit("ddpg", c.ddpg, {"", ""});
    visit("discriminator", c.discriminator, {"", ""}), visit("scm", c.scm, {"", ""});
  }

  // Throws Error naming the key and the expected value.
  void Validate() const;
  Json ToJson() const { return ConfigToJson(*this); }
  // Missing keys keep their defaults; unknown keys are errors. A config of an older format
  // (ConfigFileFormat; a --config file without "format_version" is one) is migrated first.
  static TrainConfig FromJson(const Json& j);
  // config.json as a run writes it: ToJson with "format_version".
  Json ToFileJson() const;
  bool UsesDemos() const { return method != Method::kHer; }
  bool PolicyOnMotivatorOnly() const { return policy_input == PolicyInput::kMotivator; }
};

// config.json's format: version 1 holds the counterfactual keys in scm (version 0, before
// versions, had cf_sigma, cf_per_sample and cf_source at the top level).
const FileFormat& ConfigFileFormat();

// Applies "a.b=value" (value parsed as JSON, else taken as a string) to a config JSON object.
// "bf16=true" is short for ddpg.bf16_matmul, discriminator.bf16_matmul and scm.bf16_matmul:
// every network's hidden-layer products in bfloat16. "preset=NAME" sets every key of that preset
// and "preset" itself (presets.h).
void ApplyOverride(Json& config, const std::string& assignment);

}  // namespace cfgail::train

namespace cfgail {
template <>
struct EnumNames<train::Method> {
  static const std::vector<std::string>& Get() { return train::MethodNames(); }
};
template <>
struct EnumNames<train::PolicyInput> {
  static const std::vector<std::string>& Get();
};
template <>
struct EnumNames<train::TargetClip> {
  static const std::vector<std::string>& Get();  // "reward-range", "nonpositive"
};
template <>
struct EnumNames<train::CycleOrder> {
  static const std::vector<std::string>& Get();  // "d-then-policy", "policy-then-d"
};
}  // namespace cfgail
