#include "cfgail/rl/ddpg.h"

#include <ATen/CPUGeneratorImpl.h>

#include "cfgail/core/error.h"
#include "cfgail/core/phase_times.h"
#include "cfgail/nn/archive.h"
#include "cfgail/nn/data_parallel.h"
#include "cfgail/nn/mlp.h"

namespace cfgail::rl {

void DdpgConfig::Validate() const {
  CheckFieldRanges(*this, "ddpg config");
  if (clip_target && clip_target_low > clip_target_high) {
    throw Error("ddpg config: 'clip_target_low' must be <= clip_target_high, got " +
                Json(clip_target_low).dump() + " > " + Json(clip_target_high).dump());
  }
}

double DdpgConfig::ClipLow() const { return clip_target_low / (1.0 - gamma); }
double DdpgConfig::ClipHigh() const { return clip_target_high / (1.0 - gamma); }

Json DdpgConfig::ToJson() const { return ConfigToJson(*this); }

DdpgConfig DdpgConfig::FromJson(const Json& j) {
  DdpgConfig c;
  ConfigFromJson(j, "ddpg config", c);
  c.Validate();
  return c;
}

// networks, their targets, optimisers and the ActOne weight cache
struct Ddpg::Impl {
  Impl(int actor_in, int critic_in, int action, const DdpgConfig& config, Collective* world_in)
      : actor_in_dim(actor_in),
        critic_in_dim(critic_in),
        action_dim(action),
        bf16(config.bf16_matmul),
        actor(nn::MakeMlp(actor_in, config.hidden, action)),
        critic(nn::MakeMlp(critic_in + action, config.hidden, 1)),
        actor_target(nn::MakeMlp(actor_in, config.hidden, action)),
        critic_target(nn::MakeMlp(critic_in + action, config.hidden, 1)),
        actor_opt(actor->parameters(), torch::optim::AdamOptions(config.actor_lr)),
        critic_opt(critic->parameters(), torch::optim::AdamOptions(config.critic_lr)),
        world(world_in) {
    actor->push_back(torch::nn::Tanh());
    actor_target->push_back(torch::nn::Tanh());
    // every rank starts from rank 0's weights; the targets copy them
    nn::BroadcastFromRank0(actor->parameters(), world);
    nn::BroadcastFromRank0(critic->parameters(), world);
    nn::CopyParameters(*actor, *actor_target);
    nn::CopyParameters(*critic, *critic_target);
    for (auto& p : actor_target->parameters()) p.set_requires_grad(false);
    for (auto& p : critic_target->parameters()) p.set_requires_grad(false);
    actor_params = actor->parameters();
    critic_params = critic->parameters();
  }

  // the forward of `net` used by the updates: float32, or bfloat16 hidden matmuls
  torch::Tensor Forward(torch::nn::Sequential& net, const torch::Tensor& in) const {
    return bf16 ? nn::ForwardBf16(net, in) : net->forward(in);
  }

  // Q(critic_in, a) of `net`: [B, critic_in_dim], [B, action_dim] -> [B, 1]
  torch::Tensor QOf(torch::nn::Sequential& net, const torch::Tensor& critic_in,
                    const torch::Tensor& actions) const {
    return Forward(net, torch::cat({critic_in, actions}, 1));
  }

  int actor_in_dim, critic_in_dim, action_dim;
  bool bf16;
  torch::nn::Sequential actor, critic, actor_target, critic_target;
  torch::optim::Adam actor_opt, critic_opt;
  Collective* world;  // the ranks whose gradients each step averages (null: one process)
  std::vector<torch::Tensor> actor_params, critic_params;  // their parameters' handles, listed once
  nn::FastMlp act_one;
  int64_t act_one_version = -1;  // sum of the actor parameters' versions when act_one was read
};

Ddpg::Ddpg(int actor_in_dim, int critic_in_dim, int action_dim, const DdpgConfig& config,
           Collective* world)
    : config_(config) {
  config.Validate();
  if (actor_in_dim <= 0 || critic_in_dim <= 0 || action_dim <= 0) {
    throw Error("Ddpg: input and action dimensions must be positive");
  }
  impl_ = std::make_shared<Impl>(actor_in_dim, critic_in_dim, action_dim, config, world);
}

torch::Tensor Ddpg::Act(const torch::Tensor& actor_in) {
  torch::NoGradGuard no_grad;
  return impl_->actor->forward(actor_in);
}

void Ddpg::ActOne(const float* actor_in, float* action_out) {
  // re-read the weights when any in-place change has bumped a parameter's version
  int64_t version = 0;
  for (const auto& p : impl_->actor_params) version += p._version();
  if (version != impl_->act_one_version) {
    impl_->act_one.Refresh(impl_->actor);
    impl_->act_one_version = version;
  }
  impl_->act_one.Forward(actor_in, action_out);
}

torch::Tensor Ddpg::Q(const torch::Tensor& critic_in, const torch::Tensor& actions) {
  torch::NoGradGuard no_grad;
  return impl_->QOf(impl_->critic, critic_in, actions);
}

torch::Tensor Ddpg::TargetQ(const DdpgBatch& batch) {
  // y = r + gamma (1 - stop) Q'(s', pi'(s')), clipped (eq. 9): [B, 1]
  Impl& m = *impl_;
  torch::NoGradGuard no_grad;
  const auto next_q =
      m.QOf(m.critic_target, batch.next_critic_in, m.Forward(m.actor_target, batch.next_actor_in));
  auto bootstrap = batch.stop_bootstrap.defined()
                       ? (1.0 - batch.stop_bootstrap) * (config_.gamma * next_q)
                       : config_.gamma * next_q;
  auto target = batch.rewards + bootstrap;
  if (config_.clip_target) target = target.clamp(config_.ClipLow(), config_.ClipHigh());
  return target;
}

DdpgMetrics Ddpg::Update(const DdpgBatch& batch) {
  DdpgMetrics metrics;
  StepActor(batch, metrics);
  StepCritic(batch, metrics);
  return metrics;
}

void Ddpg::StepActor(const DdpgBatch& batch, DdpgMetrics& metrics) {
  // actor loss -Q(s, pi(s)) + action_l2 mean(pi^2) [+ bc_weight MSE(pi(s_E), a_E)] (eq. 10),
  // differentiated for the actor's parameters only (the critic's weight gradients are skipped)
  ScopedPhase phase("ddpg/actor");
  Impl& m = *impl_;
  const auto pi = m.Forward(m.actor, batch.actor_in);
  auto actor_loss =
      -m.QOf(m.critic, batch.critic_in, pi).mean() + config_.action_l2 * pi.pow(2).mean();
  if (config_.bc_weight > 0.0 && batch.bc_actor_in.defined() && batch.bc_actions.defined()) {
    const auto bc = torch::mse_loss(m.Forward(m.actor, batch.bc_actor_in), batch.bc_actions);
    actor_loss = actor_loss + config_.bc_weight * bc;
    metrics.bc_loss = bc.item<double>();
  }
  auto grads = torch::autograd::grad({actor_loss}, m.actor_params);
  for (size_t i = 0; i < grads.size(); ++i) m.actor_params[i].mutable_grad() = grads[i];
  nn::AverageGradients(m.actor_params, m.world);
  {
    ScopedPhase adam("ddpg/adam");
    m.actor_opt.step();
  }
  metrics.actor_loss = actor_loss.item<double>();
}

void Ddpg::StepCritic(const DdpgBatch& batch, DdpgMetrics& metrics) {
  // critic loss MSE(Q(s, a), y) (eq. 9)
  ScopedPhase phase("ddpg/critic");
  Impl& m = *impl_;
  const auto target = TargetQ(batch);
  const auto q = m.QOf(m.critic, batch.critic_in, batch.actions);
  const auto critic_loss = torch::mse_loss(q, target);
  m.critic_opt.zero_grad();
  critic_loss.backward();
  nn::AverageGradients(m.critic_params, m.world);
  {
    ScopedPhase adam("ddpg/adam");
    m.critic_opt.step();
  }
  metrics.critic_loss = critic_loss.item<double>();
  metrics.q_mean = q.mean().item<double>();
}

void Ddpg::UpdateTargets() {
  ScopedPhase phase("ddpg/targets");
  nn::PolyakUpdate(*impl_->actor, *impl_->actor_target, config_.polyak);
  nn::PolyakUpdate(*impl_->critic, *impl_->critic_target, config_.polyak);
}

torch::nn::Sequential Ddpg::Actor() const { return impl_->actor; }
torch::nn::Sequential Ddpg::Critic() const { return impl_->critic; }
torch::nn::Sequential Ddpg::CriticTarget() const { return impl_->critic_target; }

std::vector<torch::Tensor> Ddpg::Parameters() const {
  std::vector<torch::Tensor> all;
  for (const auto& net : {impl_->actor, impl_->critic, impl_->actor_target, impl_->critic_target}) {
    for (const torch::Tensor& p : net->parameters()) all.push_back(p);
  }
  return all;
}

torch::OrderedDict<std::string, torch::Tensor> Ddpg::ActorParameters() const {
  return impl_->actor->named_parameters();
}

namespace {

// the networks of a checkpoint, by archive key
std::vector<std::pair<const char*, torch::nn::Sequential*>> Networks(Ddpg::Impl& m) {
  return {{"actor", &m.actor},
          {"critic", &m.critic},
          {"actor_target", &m.actor_target},
          {"critic_target", &m.critic_target}};
}

std::string Signature(const Ddpg::Impl& m) {
  return Json{{"module", "ddpg"},
              {"actor_in", m.actor_in_dim},
              {"critic_in", m.critic_in_dim},
              {"action", m.action_dim}}
      .dump();
}

}  // namespace

void Ddpg::Save(const std::string& path) const {
  // every network and optimiser under its own key
  Impl& m = *impl_;
  torch::serialize::OutputArchive archive;
  archive.write("dims", torch::tensor({m.actor_in_dim, m.critic_in_dim, m.action_dim}));
  for (const auto& [name, net] : Networks(m)) nn::WriteState(archive, name, **net);
  nn::WriteState(archive, "actor_opt", m.actor_opt);
  nn::WriteState(archive, "critic_opt", m.critic_opt);
  nn::SaveArchive(archive, Signature(m), path);
}

void Ddpg::Load(const std::string& path) {
  // load into fresh networks, check every shape, then swap them in
  // (built with the global torch generator saved and restored, so loading draws no numbers)
  std::shared_ptr<Impl> fresh;
  {
    auto generator = at::detail::getDefaultCPUGenerator();
    const auto state = generator.get_state();
    fresh = std::make_shared<Impl>(impl_->actor_in_dim, impl_->critic_in_dim, impl_->action_dim,
                                   config_, nullptr);
    generator.set_state(state);
    fresh->world = impl_->world;  // no broadcast: the loaded weights replace these
  }
  nn::LoadArchive(path, "ddpg", Signature(*fresh), [&](torch::serialize::InputArchive& archive) {
    torch::Tensor dims;
    archive.read("dims", dims);
    const auto expected =
        torch::tensor({fresh->actor_in_dim, fresh->critic_in_dim, fresh->action_dim});
    if (!dims.sizes().equals(expected.sizes()) || !dims.equal(expected)) {
      throw Error(path + ": ddpg checkpoint dims (actor_in, critic_in, action) differ from " +
                  "this agent's");
    }
    for (const auto& [name, net] : Networks(*fresh)) {
      // the archive replaces tensors whatever their shape, so compare before and after
      std::vector<std::vector<int64_t>> shapes;
      for (const auto& p : (*net)->parameters()) shapes.push_back(p.sizes().vec());
      nn::ReadState(archive, name, **net);
      const auto params = (*net)->parameters();
      for (size_t i = 0; i < params.size(); ++i) {
        if (params[i].sizes().vec() != shapes[i]) {
          throw Error(path + ": " + name + " parameter " + std::to_string(i) + " has shape " +
                      c10::str(params[i].sizes()) + ", expected " + c10::str(shapes[i]));
        }
      }
    }
    nn::ReadState(archive, "actor_opt", fresh->actor_opt);
    nn::ReadState(archive, "critic_opt", fresh->critic_opt);
  });
  impl_ = fresh;
}

}  // namespace cfgail::rl
