#include "cfgail/train/probes.h"

#include <cmath>

#include "cfgail/expert/policy.h"
#include "cfgail/nn/tensor_rows.h"

namespace cfgail::train {
namespace {

// [n, d] float tensor of the first n rows of a row-major double array
torch::Tensor FloatRows(const std::vector<double>& values, int n, int d) {
  const std::vector<float> f(values.begin(), values.begin() + static_cast<long>(n) * d);
  return nn::RowsTensor(f.data(), n, d);
}

// the goal observation of batch row `row` with the goal g' number `i` in place of its own
env::GoalObservation CounterfactualObservation(const rl::TransitionBatch& b, int row,
                                               const std::vector<float>& g_prime, int i,
                                               AgentDims d) {
  env::GoalObservation obs;
  obs.observation.assign(b.obs.begin() + row * d.obs, b.obs.begin() + (row + 1) * d.obs);
  obs.achieved_goal.assign(b.achieved.begin() + row * d.goal,
                           b.achieved.begin() + (row + 1) * d.goal);
  obs.desired_goal.assign(g_prime.begin() + i * d.goal, g_prime.begin() + (i + 1) * d.goal);
  return obs;
}

}  // namespace

RewardSamples ProbeRewards(const PolicyLearner& learner, RewardModel& reward,
                           rl::ReplayBuffer& policy, rl::ReplayBuffer& expert, int rows,
                           const PolicySideRows& extra, Rng& rng) {
  RewardSamples out;
  gail::Discriminator& d = reward.D();
  const double share = learner.Config().future_p;
  const Rows p = learner.Sample(policy, rows, share);
  const Rows e = learner.Sample(expert, rows, share);
  out.policy = nn::TensorValues(d.Prob(gail::JoinTuples(p.Tuples())));
  out.expert = nn::TensorValues(d.Prob(gail::JoinTuples(e.Tuples())));
  for (const torch::Tensor& cf : extra(p, e, rng)) {
    const std::vector<float> values = nn::TensorValues(d.Prob(cf));
    out.counterfactual.insert(out.counterfactual.end(), values.begin(), values.end());
  }
  return out;
}

std::vector<float> ProbeEpisodeRewards(const PolicyLearner& learner, RewardModel& reward,
                                       const data::Episode& episode) {
  // (s_t, g, a_t) of the episode with its own desired goal, normalised
  const int steps = episode.Steps();
  torch::Tensor s = FloatRows(episode.observations, steps, episode.obs_dim);
  torch::Tensor g = FloatRows(episode.desired_goals, steps, episode.goal_dim);
  learner.ObsNorm().Normalise(s.data_ptr<float>(), steps, s.data_ptr<float>());
  learner.GoalNorm().Normalise(g.data_ptr<float>(), steps, g.data_ptr<float>());
  return nn::TensorValues(reward.D().Prob(
      gail::JoinTuples({s, g, FloatRows(episode.actions, steps, episode.action_dim)})));
}

CounterfactualActionsFn PlainCounterfactualActions(PolicyLearner& learner) {
  return [&learner](const Rows& source, Rng& rng) {
    CounterfactualActions out;
    out.cf = scm::Intervene(source.s, source.g_raw, learner.Dims().goal, learner.Config().scm,
                            learner.GoalNorm(), rng);
    out.cf.a_prime = learner.ActOn(out.cf.s, out.cf.goals.normalised);
    out.plain = out.cf.a_prime;
    return out;
  };
}

CounterfactualQuality ProbeCounterfactuals(const PolicyLearner& learner, rl::ReplayBuffer& expert,
                                           int rows, const CounterfactualActionsFn& actions,
                                           Rng& rng) {
  const AgentDims d = learner.Dims();
  const std::string& task = learner.Config().env;
  const int compared_dims = expert::ComparedActionDims(task);
  const rl::TransitionBatch b = learner.SampleTransitions(expert, rows, learner.Config().future_p);
  // the method's action for each g' (eq. 6 for cf-goalgail), and the policy's without abduction
  const CounterfactualActions made = actions(learner.Normalise(b), rng);
  const scm::Counterfactuals& cf = made.cf;
  const std::vector<float> cf_v = nn::TensorValues(cf.a_prime);
  const std::vector<float> plain_v = nn::TensorValues(made.plain);
  // L2 distances to the expert's own action for (s, g') over the compared dims
  auto distance = [&](const std::vector<double>& truth, auto action_at) {
    double d2 = 0.0;
    for (int k = 0; k < compared_dims; ++k) d2 += std::pow(truth[k] - action_at(k), 2);
    return std::sqrt(d2);
  };
  CounterfactualQuality q;
  q.rows = static_cast<int>(cf.goals.rows.size());
  q.abducted = made.abducted;
  for (int i = 0; i < q.rows; ++i) {
    const std::vector<double> truth = expert::ExpertAction(
        task, CounterfactualObservation(b, static_cast<int>(cf.goals.rows[i]), cf.goals.raw, i, d));
    q.cf += distance(truth, [&](int k) { return cf_v[i * d.action + k]; });
    q.plain += distance(truth, [&](int k) { return plain_v[i * d.action + k]; });
    q.random += distance(truth, [&](int) { return rng.Uniform(-1.0, 1.0); });
  }
  q.cf /= q.rows, q.plain /= q.rows, q.random /= q.rows;
  return q;
}

}  // namespace cfgail::train
