// Tests of the counterfactual data of eq. 6 and eq. 8: the spread and count of g', the rows they
// come from, and that a' is the actor's action for the abducted motivator m'.
#include "cfgail/scm/counterfactuals.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cfgail::scm {
namespace {

constexpr int kS = 5, kG = 3, kA = 4;

// source goals in env units, row i = (i, 10 + i, 20 + i)
std::vector<float> SourceGoals(int rows) {
  std::vector<float> g;
  for (int i = 0; i < rows; ++i) g.insert(g.end(), {float(i), 10.0f + i, 20.0f + i});
  return g;
}

TEST(CounterfactualGoalsTest, SpreadMatchesSigmaAndRowsCycleThroughTheSource) {
  ScmConfig config;
  config.cf_sigma = 0.05;
  config.cf_per_sample = 2.0;
  const nn::Normaliser identity(kG);  // no data yet: mean 0, std 1 (clipped at +-5)
  Rng rng(11);
  const int sources = 500;
  const std::vector<float> g = SourceGoals(sources);
  const CounterfactualGoals goals = SampleCounterfactualGoals(g, kG, config, identity, rng);
  // round(per_sample * B) goals, goal i from source row i % B
  ASSERT_EQ(goals.rows.size(), 1000u);
  ASSERT_EQ(goals.raw.size(), 3000u);
  for (size_t i = 0; i < goals.rows.size(); ++i) ASSERT_EQ(goals.rows[i], int64_t(i % sources));
  EXPECT_TRUE(goals.index.equal(torch::tensor(goals.rows, torch::kInt64)));
  // g' - g has mean 0 and sample std sigma in every dim (3000 draws: std error ~ 0.0011)
  for (int k = 0; k < kG; ++k) {
    double sum = 0.0, sumsq = 0.0;
    for (size_t i = 0; i < goals.rows.size(); ++i) {
      const double d = goals.raw[i * kG + k] - g[goals.rows[i] * kG + k];
      sum += d, sumsq += d * d;
    }
    const double n = static_cast<double>(goals.rows.size());
    const double mean = sum / n, std = std::sqrt((sumsq - n * mean * mean) / (n - 1));
    EXPECT_NEAR(mean, 0.0, 0.006) << "dim " << k;
    EXPECT_NEAR(std, 0.05, 0.005) << "dim " << k;
  }
  // the normalised goals are the raw ones through the caller's normaliser
  std::vector<float> expected(goals.raw.size());
  identity.Normalise(goals.raw.data(), 1000, expected.data());
  EXPECT_TRUE(goals.normalised.equal(torch::from_blob(expected.data(), {1000, kG}).clone()));
}

TEST(CounterfactualGoalsTest, ZeroSigmaKeepsTheGoalsAndAtLeastOneRow) {
  ScmConfig config;
  config.cf_sigma = 0.0;
  config.cf_per_sample = 0.01;
  const nn::Normaliser norm(kG);
  Rng rng(3);
  const std::vector<float> g = SourceGoals(4);
  const CounterfactualGoals goals = SampleCounterfactualGoals(g, kG, config, norm, rng);
  ASSERT_EQ(goals.rows.size(), 1u);
  EXPECT_EQ(std::vector<float>(goals.raw.begin(), goals.raw.end()),
            std::vector<float>(g.begin(), g.begin() + kG));
}

TEST(CounterfactualsTest, ActionsAreTheActorsForTheAbductedMotivator) {
  torch::manual_seed(5);
  ScmConfig config;
  config.hidden = {16};
  config.cf_sigma = 0.3;
  CausalModel model(kS, kG, kA, config);
  const int n = 6;
  const torch::Tensor s = torch::randn({n, kS}), g = torch::randn({n, kG}),
                      a = torch::randn({n, kA});
  std::vector<float> g_raw(g.data_ptr<float>(), g.data_ptr<float>() + g.numel());
  nn::Normaliser norm(kG);
  // an actor that records what it was given and answers with a fixed function of it
  torch::Tensor seen_m;
  const Actor actor = [&](const torch::Tensor& s_in, const torch::Tensor& g_in,
                          const torch::Tensor& m_in) {
    seen_m = m_in;
    return torch::tanh(s_in.slice(1, 0, kA) + g_in.sum(1, true) + m_in.sum(1, true));
  };
  Rng rng(9);
  const Counterfactuals cf = MakeCounterfactuals(model, s, g, a, g_raw, norm, rng, actor);
  ASSERT_EQ(cf.s.size(0), n);
  EXPECT_TRUE(cf.s.equal(s));  // cf_per_sample 1: row i from row i
  // m' = e_m(s, g', e_u(s, g, a)) (eq. 6), handed to the actor, and a' is the actor's answer
  const torch::Tensor m_prime = model.EncodeM(s, cf.goals.normalised, model.EncodeU(s, g, a));
  EXPECT_TRUE(torch::allclose(cf.m_prime, m_prime));
  EXPECT_TRUE(seen_m.equal(cf.m_prime));
  EXPECT_TRUE(torch::allclose(
      cf.a_prime,
      torch::tanh(s.slice(1, 0, kA) + cf.goals.normalised.sum(1, true) + m_prime.sum(1, true))));
  // the intervention moved every goal
  EXPECT_FALSE(torch::allclose(cf.goals.normalised, g, 0.0, 1e-3));
}

}  // namespace
}  // namespace cfgail::scm
