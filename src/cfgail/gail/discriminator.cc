// Discriminator D(s, g, a): its config, network, Adam update on eq. 7 / eq. 8 (plus the optional
// gradient penalty) and checkpoint files.
#include "cfgail/gail/discriminator.h"

#include <string>

#include "cfgail/core/error.h"
#include "cfgail/core/phase_times.h"
#include "cfgail/nn/archive.h"
#include "cfgail/nn/data_parallel.h"
#include "cfgail/nn/mlp.h"

namespace cfgail::gail {
namespace {

const char* const kWhere = "discriminator config";

}  // namespace

void DiscriminatorConfig::Validate() const { CheckFieldRanges(*this, kWhere); }

Json DiscriminatorConfig::ToJson() const { return ConfigToJson(*this); }

DiscriminatorConfig DiscriminatorConfig::FromJson(const Json& j) {
  DiscriminatorConfig c;
  ConfigFromJson(j, kWhere, c);
  c.Validate();
  return c;
}

struct Discriminator::Impl {
  int in_dim;
  std::vector<int> hidden;
  bool bf16;  // hidden-layer products in bfloat16
  torch::nn::Sequential net;
  torch::optim::Adam optimiser;
  std::vector<torch::Tensor> params;  // the network's parameters' handles, listed once
  Collective* world;  // the ranks whose gradients each step averages (null: one process)

  Impl(int in, const DiscriminatorConfig& config, Collective* world_in)
      : in_dim(in),
        hidden(config.hidden),
        bf16(config.bf16_matmul),
        net(nn::MakeMlp(in, config.hidden, 1, config.activation)),
        optimiser(net->parameters(), torch::optim::AdamOptions(config.lr)),
        params(net->parameters()),
        world(world_in) {
    nn::BroadcastFromRank0(params, world);  // every rank starts from rank 0's weights
  }

  // x [B, in_dim] checked, -> logits [B, 1]
  torch::Tensor Forward(const torch::Tensor& x) {
    TORCH_CHECK(x.dim() == 2 && x.size(1) == in_dim, "Discriminator: expected input [B, ", in_dim,
                "], got ", x.sizes());
    return bf16 ? nn::ForwardBf16(net, x) : net->forward(x);
  }

  // the architecture a checkpoint must match
  std::string Signature() const {
    return Json{{"module", "discriminator"}, {"in_dim", in_dim}, {"hidden", hidden}}.dump();
  }
};

Discriminator::Discriminator(int in_dim, const DiscriminatorConfig& config, Collective* world)
    : config_(config) {
  config_.Validate();
  if (in_dim <= 0) throw Error("Discriminator: in_dim must be > 0, got " + std::to_string(in_dim));
  impl_ = std::make_shared<Impl>(in_dim, config_, world);
}

// [B, in_dim] -> [B, 1]
torch::Tensor Discriminator::Logits(const torch::Tensor& x) { return impl_->Forward(x); }

// [B, in_dim] -> [B, 1]
torch::Tensor Discriminator::Prob(const torch::Tensor& x) {
  torch::NoGradGuard no_grad;
  return torch::sigmoid(impl_->Forward(x));
}

// [B, in_dim] -> [B, 1]
torch::Tensor Discriminator::Reward(const torch::Tensor& x, RewardTransform transform) {
  torch::NoGradGuard no_grad;
  return LogitsToReward(impl_->Forward(x), transform, config_.reward_clip, config_.reward_eps);
}

// expert_in [E, in_dim], policy_in [P, in_dim]
DiscriminatorMetrics Discriminator::Update(const torch::Tensor& expert_in,
                                           const torch::Tensor& policy_in) {
  // eq. 7 (eq. 8 when policy_in carries counterfactual rows), plus lambda * penalty
  ScopedPhase loss_phase("d/loss");
  const torch::Tensor expert_logits = impl_->Forward(expert_in);
  const torch::Tensor policy_logits = impl_->Forward(policy_in);
  const torch::Tensor gail_loss = GailLoss(expert_logits, policy_logits);
  torch::Tensor loss = gail_loss;
  DiscriminatorMetrics metrics;
  if (config_.grad_penalty > 0.0) {
    ScopedPhase phase("d/grad_penalty");
    const torch::Tensor penalty = GradientPenalty(
        [this](const torch::Tensor& x) {
          return nn::ForwardForInputGradient(impl_->net, x, impl_->bf16);
        },
        expert_in, policy_in);
    loss = loss + config_.grad_penalty * penalty;
    metrics.grad_penalty = penalty.item<double>();
  }

  // one Adam step
  {
    ScopedPhase phase("d/backward");
    impl_->optimiser.zero_grad();
    loss.backward();
  }
  nn::AverageGradients(impl_->params, impl_->world);
  {
    ScopedPhase phase("d/adam");
    impl_->optimiser.step();
  }

  // statistics of the batch as seen before the step; loss is the GAIL term alone
  torch::NoGradGuard no_grad;
  const torch::Tensor d_expert = torch::sigmoid(expert_logits);
  const torch::Tensor d_policy = torch::sigmoid(policy_logits);
  const double correct =
      (d_expert > 0.5).sum().item<double>() + (d_policy < 0.5).sum().item<double>();
  metrics.loss = gail_loss.item<double>();
  metrics.accuracy = correct / static_cast<double>(d_expert.numel() + d_policy.numel());
  metrics.d_expert = d_expert.mean().item<double>();
  metrics.d_policy = d_policy.mean().item<double>();
  return metrics;
}

std::vector<torch::Tensor> Discriminator::Parameters() const { return impl_->net->parameters(); }

void Discriminator::Save(const std::string& path) const {
  // network and optimiser in one archive
  torch::serialize::OutputArchive archive;
  nn::WriteState(archive, "net", *impl_->net);
  nn::WriteState(archive, "optimiser", impl_->optimiser);
  nn::SaveArchive(archive, impl_->Signature(), path);
}

void Discriminator::Load(const std::string& path) {
  Impl& impl = *impl_;
  nn::LoadArchive(path, "discriminator", impl.Signature(),
                  [&impl](torch::serialize::InputArchive& archive) {
                    nn::ReadState(archive, "net", *impl.net);
                    nn::ReadState(archive, "optimiser", impl.optimiser);
                  });
}

}  // namespace cfgail::gail

namespace cfgail {
const std::vector<std::string>& EnumNames<gail::PolicyGoals>::Get() {
  static const std::vector<std::string> names = {"relabelled", "own"};
  return names;
}
}  // namespace cfgail
