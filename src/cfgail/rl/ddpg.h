// DDPG (Lillicrap et al. 2015) for goal-conditioned control, as in baselines HER: actor
// pi(actor_in) -> tanh action, critic Q(critic_in, a), target networks with polyak averaging,
// target clipping to [-1/(1-gamma), 0] and the action_l2 penalty. The actor's input is whatever
// the trainer gives: (s, g) normalised for her/goalgail, the motivator m for cf-goalgail
// (eq. 9-10). Includes LibTorch.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

#include "cfgail/core/collective.h"
#include "cfgail/core/config_fields.h"
#include "cfgail/core/json.h"
#include "cfgail/nn/normaliser.h"
#include "cfgail/rl/replay_buffer.h"

namespace cfgail::rl {

struct DdpgConfig {
  std::vector<int> hidden = {256, 256, 256};  // actor and critic widths
  double actor_lr = 1e-3;
  double critic_lr = 1e-3;
  double polyak = 0.95;  // target = polyak * target + (1 - polyak) * online
  double gamma = 0.98;
  double action_l2 = 1.0;         // weight of mean(pi^2) in the actor loss
  bool clip_target = true;        // clip y to [low, high] / (1 - gamma)
  double clip_target_low = -1.0;  // in units of the horizon 1/(1-gamma): -1 for rewards in [-1, 0]
  double clip_target_high = 0.0;  // in the same units: 0 for rewards <= 0, 1 for rewards in [0, 1]
  double bc_weight = 0.0;         // weight of the behaviour-cloning term on expert data (0 = off)
  // hidden-layer matmuls of the updates in bfloat16 (nn::ForwardBf16; float32 weights, Adam and
  // output layers; speed measured there); rollouts stay float32. Off by default.
  bool bf16_matmul = false;

  template <typename Self, typename Visit>
  static void Fields(Self& c, Visit&& visit) {
    visit("hidden", c.hidden, {"[1, 1048576]", "hidden-layer widths of actor and critic", 1});
    visit("actor_lr", c.actor_lr, {"(0, inf)", "Adam learning rate of the actor"});
    visit("critic_lr", c.critic_lr, {"(0, inf)", "Adam learning rate of the critic"});
    visit("polyak", c.polyak, {"[0, 1]", "target = polyak * target + (1 - polyak) * online"});
    visit("gamma", c.gamma, {"(0, 1)", "discount factor"});
    visit("action_l2", c.action_l2, {"[0, inf)", "weight of mean(pi^2) in the actor loss"});
    visit("clip_target", c.clip_target,
          {"", "clip the critic's target y to [low, high] / (1 - gamma)"});
    visit("clip_target_low", c.clip_target_low,
          {"", "lower clip of y in units of the horizon 1 / (1 - gamma)"});
    visit("clip_target_high", c.clip_target_high,
          {"", "upper clip of y in units of the horizon 1 / (1 - gamma)"});
    visit("bc_weight", c.bc_weight,
          {"[0, inf)", "weight of behaviour cloning on expert data (0: off)"});
    visit("bf16_matmul", c.bf16_matmul, {"", "hidden-layer products of the updates in bfloat16"});
  }

  void Validate() const;    // throws Error on a bad value
  double ClipLow() const;   // lower bound of y: clip_target_low / (1 - gamma)
  double ClipHigh() const;  // upper bound of y: clip_target_high / (1 - gamma)
  Json ToJson() const;
  static DdpgConfig FromJson(const Json& j);  // missing keys keep defaults; unknown keys are errors
};

// One update's inputs, all float32 and already normalised where they should be.
struct DdpgBatch {
  torch::Tensor actor_in;        // [B, actor_in_dim]
  torch::Tensor critic_in;       // [B, critic_in_dim]   (s, g)
  torch::Tensor actions;         // [B, action_dim]
  torch::Tensor rewards;         // [B, 1]
  torch::Tensor next_actor_in;   // [B, actor_in_dim]
  torch::Tensor next_critic_in;  // [B, critic_in_dim]
  torch::Tensor
      stop_bootstrap;  // [B, 1] 1 where the target is r only (success), else 0; may be undefined
  torch::Tensor bc_actor_in;  // [E, actor_in_dim] expert inputs for the BC term; may be undefined
  torch::Tensor bc_actions;   // [E, action_dim]
};

struct DdpgMetrics {
  double critic_loss = 0.0;
  double actor_loss = 0.0;
  double q_mean = 0.0;
  double bc_loss = 0.0;
};

class Ddpg {
 public:
  // With a `world` of several ranks (core/collective.h) the actor and critic start from rank 0's
  // initial weights and every step averages their gradients over the ranks first.
  Ddpg(int actor_in_dim, int critic_in_dim, int action_dim, const DdpgConfig& config,
       Collective* world = nullptr);

  // Deterministic policy, no gradient: [B, actor_in_dim] -> [B, action_dim] in [-1, 1].
  torch::Tensor Act(const torch::Tensor& actor_in);
  // Fast batch-1 forward of the same weights (no autograd, no allocation per call beyond `out`).
  // The weights are cached and re-read whenever an in-place change of the actor's parameters
  // (Update, Load, or one made through Actor() under NoGradGuard) bumps their version.
  void ActOne(const float* actor_in, float* action_out);

  // One critic step (eq. 9) and one actor step (eq. 10); targets are not moved. As in baselines
  // both losses see the networks as they were before this update: StepActor then StepCritic.
  DdpgMetrics Update(const DdpgBatch& batch);
  // The two halves of Update (separately for timing): Adam step of the actor on eq. 10, filling
  // actor_loss and bc_loss; Adam step of the critic on eq. 9, filling critic_loss and q_mean.
  void StepActor(const DdpgBatch& batch, DdpgMetrics& metrics);
  void StepCritic(const DdpgBatch& batch, DdpgMetrics& metrics);
  // Polyak-averages the target networks towards the online ones.
  void UpdateTargets();
  // The critic's regression target y of eq. 9 for `batch`, no gradient: [B, 1].
  torch::Tensor TargetQ(const DdpgBatch& batch);

  // Q(critic_in, a) [B, 1], no gradient.
  torch::Tensor Q(const torch::Tensor& critic_in, const torch::Tensor& actions);

  // Networks and optimiser states to/from a file; Load throws Error on a shape mismatch.
  void Save(const std::string& path) const;
  void Load(const std::string& path);

  const DdpgConfig& Config() const { return config_; }
  // the networks (shared handles): actor ends in tanh, critic takes concat(critic_in, action)
  torch::nn::Sequential Actor() const;
  torch::nn::Sequential Critic() const;
  torch::nn::Sequential CriticTarget() const;
  // every parameter of the four networks, in a fixed order
  std::vector<torch::Tensor> Parameters() const;
  // the actor's parameters by their torch::nn::Sequential names ("0.weight", "0.bias", "2.weight",
  // ...: Linear layers with ReLU between them and Tanh last)
  torch::OrderedDict<std::string, torch::Tensor> ActorParameters() const;

  // the networks, targets and optimisers (defined in ddpg.cc)
  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
  DdpgConfig config_;
};

}  // namespace cfgail::rl
