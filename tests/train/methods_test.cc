// Tests of what each method adds (methods.h): the counterfactual rows of cf-goalgail on D's
// policy side (from the source the config names, and not the plain policy rows), their absence
// for goalgail, and the HER relabelling share of the normalisers' goals.
#include "cfgail/train/methods.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tiny_run.h"

namespace cfgail::train {
namespace {

constexpr AgentDims kDims{10, 3, 4};  // FetchReach

// the sparse reward of an achieved goal within 0.05 of the goal
void SparseReward(const float* achieved, const float* goal, int n, float* out) {
  for (int i = 0; i < n; ++i) {
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) d2 += std::pow(achieved[i * 3 + k] - goal[i * 3 + k], 2);
    out[i] = std::sqrt(d2) < 0.05 ? 0.0f : -1.0f;
  }
}

// n random normalised rows with goals (raw) around `centre`
Rows RandomRows(int n, float centre) {
  Rows r;
  r.n = n;
  r.s = torch::randn({n, kDims.obs});
  r.s_next = torch::randn({n, kDims.obs});
  r.g = torch::randn({n, kDims.goal});
  r.a = torch::rand({n, kDims.action}) * 2 - 1;
  r.r_env = -torch::ones({n, 1});
  r.g_raw.assign(static_cast<size_t>(n) * kDims.goal, centre);
  return r;
}

TrainConfig CfConfig(scm::CounterfactualSource source) {
  TrainConfig c = TinyConfig("cf-goalgail");
  c.scm.cf_source = source;
  return c;
}

TEST(CounterfactualRowsTest, ComeFromTheConfiguredSourceAndDifferFromThePolicyRows) {
  torch::manual_seed(1);
  const Rows policy = RandomRows(8, 0.0f), expert = RandomRows(8, 1.0f);
  for (const auto source : {scm::CounterfactualSource::kPolicy, scm::CounterfactualSource::kExpert}) {
    CfGoalGail method(CfConfig(source), kDims, SparseReward);
    Rng rng(2);
    const torch::Tensor rows = method.CounterfactualRows(policy, expert, rng);
    ASSERT_EQ(rows.sizes(), (std::vector<int64_t>{8, kDims.obs + kDims.goal + kDims.action}));
    // the states are the source's rows, one counterfactual per row (cf_per_sample 1)
    const Rows& from = source == scm::CounterfactualSource::kExpert ? expert : policy;
    const Rows& other = source == scm::CounterfactualSource::kExpert ? policy : expert;
    EXPECT_TRUE(rows.slice(1, 0, kDims.obs).equal(from.s));
    EXPECT_FALSE(rows.slice(1, 0, kDims.obs).equal(other.s));
    // not the plain policy rows: other goals (g'), and the actor's actions, not the recorded ones
    const torch::Tensor plain = gail::JoinTuples(policy.Tuples());
    EXPECT_FALSE(torch::allclose(rows, plain));
    EXPECT_FALSE(torch::allclose(rows.slice(1, kDims.obs + kDims.goal), from.a));
    // D's policy side of eq. 8 carries them after the policy rows
    const gail::DiscriminatorBatch batch = gail::AssembleBatch(expert.Tuples(), policy.Tuples(), rows, 0.0);
    EXPECT_EQ(batch.policy_in.size(0), 16);
    EXPECT_TRUE(batch.policy_in.slice(0, 8).equal(rows));
  }
}

TEST(CounterfactualRowsTest, GoalGailHasNone) {
  torch::manual_seed(1);
  GoalGail method(TinyConfig("goalgail"), kDims, SparseReward);
  Rng rng(2);
  EXPECT_FALSE(method.CounterfactualRows(RandomRows(8, 0.0f), RandomRows(8, 1.0f), rng).defined());
}

// an episode of T steps whose desired goal is 1 everywhere and achieved goal 0 everywhere
data::Episode TwoGoalEpisode(int steps) {
  data::Episode e;
  e.obs_dim = kDims.obs, e.goal_dim = kDims.goal, e.action_dim = kDims.action;
  e.observations.assign(static_cast<size_t>(steps + 1) * kDims.obs, 0.0);
  e.achieved_goals.assign(static_cast<size_t>(steps + 1) * kDims.goal, 0.0);
  e.desired_goals.assign(static_cast<size_t>(steps + 1) * kDims.goal, 1.0);
  e.actions.assign(static_cast<size_t>(steps) * kDims.action, 0.0);
  e.rewards.assign(steps, -1.0);
  e.terminations.assign(steps, 0);
  e.truncations.assign(steps, 0);
  e.success.assign(steps + 1, 0);
  return e;
}

TEST(NormaliserUpdateTest, GoalsAreRelabelledAtFutureP) {
  for (const double future_p : {0.0, 0.8, 1.0}) {
    TrainConfig c = TinyConfig("her");
    c.future_p = future_p;
    Learner learner(c, kDims, SparseReward);
    Rng rng(4);
    for (int k = 0; k < 100; ++k) learner.UpdateNormalisers(TwoGoalEpisode(50), rng);
    // the goal mean is the share of goals kept (desired = 1); 5,000 draws: std error 0.006
    EXPECT_NEAR(learner.GoalNorm().Mean()[0], 1.0 - future_p, 0.025) << "future_p " << future_p;
  }
}

}  // namespace
}  // namespace cfgail::train
