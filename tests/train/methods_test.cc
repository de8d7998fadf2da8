// Tests of what each method's components do (methods.h): the counterfactual rows of cf-goalgail
// on D's policy side (from the source the config names, and not the plain policy rows), their
// absence for goalgail, the HER relabelling share of the normalisers' goals, and the keys of the
// goalgail-authors preset: the reward with its success term, the target at success, the expert
// rows of a DDPG batch, D's policy-side goals and the noise on both sides' actions.
#include <gtest/gtest.h>

#include <cmath>

#include "cfgail/train/cf_goalgail.h"
#include "cfgail/train/goalgail.h"
#include "cfgail/train/her.h"
#include "cfgail/train/presets.h"
#include "cfgail/train/rollout.h"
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
  for (const auto source :
       {scm::CounterfactualSource::kPolicy, scm::CounterfactualSource::kExpert}) {
    CfGoalGail method(CfConfig(source), kDims, SparseReward);
    Rng rng(2);
    const torch::Tensor rows = method.Scm().CounterfactualRows(policy, expert, rng);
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
    const gail::DiscriminatorBatch batch =
        gail::AssembleBatch(expert.Tuples(), policy.Tuples(), {rows}, 0.0);
    EXPECT_EQ(batch.policy_in.size(0), 16);
    EXPECT_TRUE(batch.policy_in.slice(0, 8).equal(rows));
  }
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
    Her learner(c, kDims, SparseReward);
    Rng rng(4);
    for (int k = 0; k < 100; ++k) learner.Policy().UpdateNormalisers(TwoGoalEpisode(50), rng);
    // the goal mean is the share of goals kept (desired = 1); 5,000 draws: std error 0.006
    EXPECT_NEAR(learner.Policy().GoalNorm().Mean()[0], 1.0 - future_p, 0.025)
        << "future_p " << future_p;
  }
}

// TinyConfig(method) with the goalgail-authors preset
TrainConfig AuthorsConfig(const std::string& method) {
  Json j = TinyConfig(method).ToJson();
  ApplyPreset(j, "goalgail-authors");
  return TrainConfig::FromJson(j);
}

// n rows as RandomRows, every other one a success (r_env = 0)
Rows HalfSuccessRows(int n) {
  Rows r = RandomRows(n, 0.0f);
  for (int i = 0; i < n; i += 2) r.r_env[i][0] = 0.0f;
  return r;
}

TEST(AuthorsRewardTest, IsSuccessPlusATenthOfLogDRowByRow) {
  torch::manual_seed(3);
  GoalGail method(AuthorsConfig("goalgail"), kDims, SparseReward);
  const Rows rows = HalfSuccessRows(16);
  const torch::Tensor r = method.Reward().Of(rows);
  const torch::Tensor logits = method.Reward().D().Logits(gail::JoinTuples(rows.Tuples()));
  for (int i = 0; i < rows.n; ++i) {
    const double success = rows.r_env[i][0].item<float>() == 0.0f ? 1.0 : 0.0;
    const double d = 1.0 / (1.0 + std::exp(-logits[i][0].item<double>()));
    EXPECT_NEAR(r[i][0].item<double>(), success + 0.1 * std::log(d + 1e-8), 1e-6) << "row " << i;
  }
  // a D that says ~0 everywhere (output bias -100): success + 0.1 ln 1e-8, the floor of the eps
  {
    torch::NoGradGuard no_grad;
    method.Reward().D().Parameters().back().fill_(-100.0);
  }
  const torch::Tensor floor = method.Reward().Of(rows);
  for (int i = 0; i < rows.n; ++i) {
    const double success = rows.r_env[i][0].item<float>() == 0.0f ? 1.0 : 0.0;
    EXPECT_NEAR(floor[i][0].item<double>(), success + 0.1 * std::log(1e-8), 1e-5) << "row " << i;
  }
  // the default reward is log D alone, whatever the success
  torch::manual_seed(3);
  GoalGail plain(TinyConfig("goalgail"), kDims, SparseReward);
  const torch::Tensor r0 = plain.Reward().Of(rows);
  const torch::Tensor l0 = plain.Reward().D().Logits(gail::JoinTuples(rows.Tuples()));
  EXPECT_TRUE(torch::allclose(r0, torch::log_sigmoid(l0), 1e-5, 1e-6));
}

TEST(AuthorsRewardTest, LogDFloorIsTheEpsNotTheClip) {
  // a D that says 0 everywhere: log(0 + 1e-8) = -18.4, beyond the default clip of 10
  const torch::Tensor logits = torch::full({2, 1}, -100.0);
  const torch::Tensor floor =
      gail::LogitsToReward(logits, gail::RewardTransform::kLogProb, 100, 1e-8);
  EXPECT_NEAR(floor[0][0].item<double>(), std::log(1e-8), 1e-4);
  EXPECT_NEAR(
      gail::LogitsToReward(logits, gail::RewardTransform::kLogProb, 10, 0)[0][0].item<double>(),
      -10.0, 1e-6);
}

TEST(AuthorsTargetTest, ASuccessTransitionsTargetIsItsRewardClippedToZero) {
  torch::manual_seed(4);
  for (const bool preset : {true, false}) {
    GoalGail method(preset ? AuthorsConfig("goalgail") : TinyConfig("goalgail"), kDims,
                    SparseReward);
    const Rows rows = HalfSuccessRows(16);
    const rl::DdpgBatch batch = method.Policy().PolicyBatch(rows);
    const torch::Tensor y = method.Policy().Ddpg().TargetQ(batch);
    int positive = 0;
    for (int i = 0; i < rows.n; i += 2) {
      const float r = batch.rewards[i][0].item<float>();
      positive += r > 0;
      // no bootstrap at success: y = r, clipped to (-inf, 0] on the preset ([-10, 0] / (1 -
      // gamma) for log D alone, where r <= 0 already)
      EXPECT_EQ(y[i][0].item<float>(), std::min(r, 0.0f)) << "row " << i << " preset " << preset;
    }
    // on the preset a success's reward 1 + 0.1 log D is mostly > 0, and its target exactly 0
    if (preset) EXPECT_GT(positive, 0);
  }
}

// a FetchReach-sized episode of T steps with every observation and action at `value`, desired
// goal 1, achieved goal 0
data::Episode ConstantEpisode(int steps, double value) {
  data::Episode e = TwoGoalEpisode(steps);
  std::fill(e.observations.begin(), e.observations.end(), value);
  std::fill(e.actions.begin(), e.actions.end(), value);
  return e;
}

// a buffer of FetchReach-sized episodes, all ConstantEpisode(50, value)
std::unique_ptr<rl::ReplayBuffer> ConstantBuffer(double value, uint64_t seed) {
  auto buffer =
      std::make_unique<rl::ReplayBuffer>(kDims.obs, kDims.goal, kDims.action, 50, 4, seed);
  for (int k = 0; k < 4; ++k) StoreEpisode(ConstantEpisode(50, value), *buffer);
  return buffer;
}

TEST(CounterfactualRowsTest, GoalGailHasNoneAndCfGoalGailOnePerSourceRow) {
  // the rows each method puts beside the policy's on D's policy side (ProbeRewards measures D on
  // the same rows its update uses): none for goalgail (eq. 7), C = cf_per_sample * 8 for eq. 8
  auto policy = ConstantBuffer(0.0, 5), expert = ConstantBuffer(1.0, 6);
  torch::manual_seed(1);
  GoalGail goalgail(TinyConfig("goalgail"), kDims, SparseReward);
  CfGoalGail cf(CfConfig(scm::CounterfactualSource::kPolicy), kDims, SparseReward);
  Rng rng(2);
  const RewardSamples plain = goalgail.ProbeRewards(*policy, *expert, 8, rng);
  EXPECT_EQ(plain.policy.size(), 8u);
  EXPECT_TRUE(plain.counterfactual.empty());
  EXPECT_EQ(cf.ProbeRewards(*policy, *expert, 8, rng).counterfactual.size(), 8u);
}

TEST(ExpertMixTest, ADdpgBatchHoldsExactlyTheExpertCount) {
  const TrainConfig c = AuthorsConfig("goalgail");
  GoalGail learner(c, kDims, SparseReward);
  auto policy = ConstantBuffer(0.0, 5), expert = ConstantBuffer(1.0, 6);
  const rl::TransitionBatch b = learner.Policy().SamplePolicyTransitions(*policy, expert.get());
  ASSERT_EQ(b.size, c.batch_size + 96);
  int from_expert = 0;
  for (int i = 0; i < b.size; ++i) from_expert += b.obs[static_cast<size_t>(i) * kDims.obs] == 1.0f;
  EXPECT_EQ(from_expert, 96);
  // without expert_mix (the default) none
  GoalGail plain(TinyConfig("goalgail"), kDims, SparseReward);
  EXPECT_EQ(plain.Policy().SamplePolicyTransitions(*policy, expert.get()).size, c.batch_size);
}

// the std of the action columns of D's input rows [N, obs + goal + action]
double ActionStd(const torch::Tensor& rows) {
  return rows.slice(1, kDims.obs + kDims.goal).std().item<double>();
}

TEST(DiscriminatorBatchTest, BothSidesActionsCarryTheNoisesStd) {
  // every stored action is 0, so what D sees of an action is the noise alone
  auto policy = ConstantBuffer(0.0, 7), expert = ConstantBuffer(0.0, 8);
  for (const double noise : {0.0, 0.15}) {
    TrainConfig c = AuthorsConfig("goalgail");
    c.discriminator.action_noise = noise;
    GoalGail method(c, kDims, SparseReward);
    Rng rng(9);
    const gail::DiscriminatorBatch batch =
        method.Reward().BatchFor(method.Policy(), *policy, *expert, NoCounterfactualRows, rng);
    // 256 rows x 4 actions per side: the sample std within 0.01 of 0.15
    EXPECT_NEAR(ActionStd(batch.expert_in), noise, 0.01) << "noise " << noise;
    EXPECT_NEAR(ActionStd(batch.policy_in), noise, 0.01) << "noise " << noise;
    // the states are untouched
    EXPECT_EQ(batch.expert_in.slice(1, 0, kDims.obs).abs().max().item<float>(), 0.0f);
  }
}

TEST(DiscriminatorBatchTest, PolicySideKeepsItsOwnGoalsUnderPolicyGoalsOwn) {
  // desired goal 1, achieved 0 everywhere: a relabelled row's goal differs from an own one's
  auto policy = ConstantBuffer(0.0, 10), expert = ConstantBuffer(0.0, 11);
  for (const auto goals : {gail::PolicyGoals::kOwn, gail::PolicyGoals::kRelabelled}) {
    TrainConfig c = TinyConfig("goalgail");
    c.discriminator.policy_goals = goals;
    GoalGail method(c, kDims, SparseReward);
    Rng rng(12);
    const gail::DiscriminatorBatch batch =
        method.Reward().BatchFor(method.Policy(), *policy, *expert, NoCounterfactualRows, rng);
    const torch::Tensor policy_goal = batch.policy_in.slice(1, kDims.obs, kDims.obs + 1);
    const torch::Tensor expert_goal = batch.expert_in.slice(1, kDims.obs, kDims.obs + 1);
    const bool one_goal = (policy_goal == policy_goal[0][0]).all().item<bool>();
    EXPECT_EQ(one_goal, goals == gail::PolicyGoals::kOwn);
    // the expert side is relabelled either way
    EXPECT_FALSE((expert_goal == expert_goal[0][0]).all().item<bool>());
  }
}

}  // namespace
}  // namespace cfgail::train
