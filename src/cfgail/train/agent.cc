#include "cfgail/train/agent.h"

#include "cfgail/core/error.h"
#include "cfgail/nn/data_parallel.h"
#include "cfgail/train/methods.h"
#include "cfgail/train/rollout.h"

namespace cfgail::train {

// the method's learner, acting as the deterministic policy
struct Agent::Impl : expert::Policy {
  std::unique_ptr<Learner> learner;

  std::vector<double> Act(const env::GoalObservation& obs) override {
    return learner->Policy().Act(obs);
  }
  std::string Name() const override { return "cfgail-" + MethodName(Config().method); }
  const TrainConfig& Config() const { return learner->Policy().Config(); }

  // the expert buffer, which every step of an imitation method needs
  rl::ReplayBuffer* Demos(rl::ReplayBuffer* expert) const {
    if (expert == nullptr && Config().UsesDemos()) {
      throw Error("method " + MethodName(Config().method) + " needs expert demonstrations");
    }
    return expert;
  }
};

void MetricMeans::Add(const std::string& key, double value) {
  sums_[key].first += value;
  sums_[key].second += 1;
}

void MetricMeans::Add(const Metrics& metrics) {
  for (const auto& [key, value] : metrics) Add(key, value);
}

Metrics MetricMeans::Means() const {
  Metrics out;
  for (const auto& [key, sum] : sums_) out[key] = sum.first / sum.second;
  return out;
}

Agent::Agent(const TrainConfig& config, AgentDims dims, rl::RewardFn env_reward, Collective* world)
    : impl_(std::make_unique<Impl>()) {
  impl_->learner = MakeLearner(config, dims, std::move(env_reward), world);
}

Agent::~Agent() = default;

AgentDims DimsOf(const env::GoalEnv& env) { return {env.ObsDim(), env.GoalDim(), env.ActionDim()}; }

std::unique_ptr<Agent> MakeAgent(const TrainConfig& config, const env::GoalEnv& env,
                                 Collective* world) {
  return std::make_unique<Agent>(config, DimsOf(env), EnvReward(env), world);
}

expert::Policy& Agent::Policy() { return *impl_; }

std::vector<NamedArray> Agent::PolicyState() const {
  std::vector<NamedArray> arrays;
  for (const auto& [name, tensor] : impl_->learner->PolicyTensors()) {
    NamedArray a;
    a.name = name;
    a.shape = tensor.sizes().vec();
    a.float64 = tensor.scalar_type() == torch::kFloat64;
    const torch::Tensor values = tensor.to(torch::kFloat64).contiguous();
    a.values.assign(values.data_ptr<double>(), values.data_ptr<double>() + values.numel());
    arrays.push_back(std::move(a));
  }
  return arrays;
}

void Agent::UpdateNormalisers(const data::Episode& episode, Rng& rng) {
  impl_->learner->Policy().UpdateNormalisers(episode, rng);
}

Metrics Agent::PretrainScm(rl::ReplayBuffer* expert) {
  rl::ReplayBuffer* demos = impl_->Demos(expert);
  return demos ? impl_->learner->PretrainScm(*demos) : Metrics{};
}

Metrics Agent::FinetuneScm(rl::ReplayBuffer& policy, rl::ReplayBuffer* expert) {
  rl::ReplayBuffer* demos = impl_->Demos(expert);
  return demos ? impl_->learner->FinetuneScm(policy, *demos) : Metrics{};
}

Metrics Agent::UpdateDiscriminator(rl::ReplayBuffer& policy, rl::ReplayBuffer* expert, Rng& rng) {
  rl::ReplayBuffer* demos = impl_->Demos(expert);
  return demos ? impl_->learner->UpdateReward(policy, *demos, rng) : Metrics{};
}

Metrics Agent::UpdatePolicy(rl::ReplayBuffer& policy, rl::ReplayBuffer* expert) {
  return impl_->learner->Policy().UpdatePolicy(policy, impl_->Demos(expert));
}

void Agent::ResetDiscriminator(const gail::DiscriminatorConfig& config) {
  impl_->learner->ResetDiscriminator(config);
}

RewardSamples Agent::SampleRewards(rl::ReplayBuffer& policy, rl::ReplayBuffer& expert, int rows,
                                   Rng& rng) {
  return impl_->learner->ProbeRewards(policy, expert, rows, rng);
}

std::vector<float> Agent::EpisodeRewards(const data::Episode& episode) {
  return impl_->learner->ProbeEpisodeRewards(episode);
}

CounterfactualQuality Agent::MeasureCounterfactuals(rl::ReplayBuffer& expert, int rows, Rng& rng) {
  return impl_->learner->ProbeCounterfactuals(expert, rows, rng);
}

void Agent::Save(const std::filesystem::path& dir) const { impl_->learner->Save(dir); }

void Agent::Load(const std::filesystem::path& dir) { impl_->learner->Load(dir); }

std::string Agent::StateDigest() const { return nn::TensorsDigest(impl_->learner->StateTensors()); }

}  // namespace cfgail::train
