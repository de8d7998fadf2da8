// Data-parallel training on 2 ranks (ctest runs this binary under `mpirun -np 2`): gradients
// averaged, initial weights broadcast, the normaliser's statistics those of the union of the
// ranks' rows, and every method's learnable state identical on both ranks after updates on
// different data (and different without the averaging, so the check can fail).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <vector>

#include "cfgail/core/rng.h"
#include "cfgail/expert/policy.h"
#include "cfgail/nn/data_parallel.h"
#include "cfgail/nn/normaliser.h"
#include "cfgail/run/mpi_world.h"
#include "cfgail/train/methods.h"
#include "cfgail/train/rollout.h"
#include "tests/train/tiny_run.h"

namespace cfgail::train {
namespace {
using run::MpiWorld;

Collective* g_world = nullptr;  // set by main: the 2 ranks

// every rank's text, on every rank (rank 0 gathers, then broadcasts each)
std::vector<std::string> AllTexts(const std::string& text) {
  std::vector<std::string> texts = g_world->Gather(text);
  texts.resize(g_world->Size());
  for (std::string& t : texts) g_world->Broadcast(t);
  return texts;
}

// n rows [n, dim] of rank-specific values
std::vector<float> RowsOfRank(int rank, int n, int dim) {
  Rng rng(100 + rank);
  std::vector<float> rows(static_cast<size_t>(n) * dim);
  for (float& x : rows) x = static_cast<float>(rng.Normal(rank * 2.0, 1.0 + rank));
  return rows;
}

TEST(MpiTest, RunsOnTwoRanks) { ASSERT_EQ(g_world->Size(), 2); }

TEST(MpiTest, AverageGradientsGivesTheMeanOverTheRanks) {
  // rank r's gradient is r + 1 everywhere: the mean is 1.5 on both
  torch::Tensor w = torch::zeros({3, 4}, torch::requires_grad());
  torch::Tensor b = torch::zeros({4}, torch::requires_grad());
  ((w.sum() + b.sum()) * (g_world->Rank() + 1.0)).backward();
  nn::AverageGradients({w, b}, g_world);
  EXPECT_TRUE(w.grad().eq(1.5).all().item<bool>());
  EXPECT_TRUE(b.grad().eq(1.5).all().item<bool>());
}

TEST(MpiTest, NormaliserHoldsTheStatisticsOfBothRanksRows) {
  const int dim = 5;
  nn::Normaliser shared(dim, {}, g_world), alone(dim);
  for (int step = 0; step < 3; ++step) {
    const std::vector<float> mine = RowsOfRank(g_world->Rank() + 2 * step, 40 + step, dim);
    shared.Update(mine.data(), 40 + step);
    // the single-process normaliser sees both ranks' rows
    for (int r = 0; r < 2; ++r) {
      const std::vector<float> rows = RowsOfRank(r + 2 * step, 40 + step, dim);
      alone.Update(rows.data(), 40 + step);
    }
  }
  EXPECT_EQ(shared.Count(), alone.Count());
  for (int d = 0; d < dim; ++d) {
    EXPECT_NEAR(shared.Mean()[d], alone.Mean()[d], 1e-12) << d;
    EXPECT_NEAR(shared.Std()[d], alone.Std()[d], 1e-12) << d;
  }
}

// a learner of `method` on FetchReach over `world` (null: alone), torch seeded by rank, its
// buffers and normalisers filled with this rank's own episodes
struct RankLearner {
  std::unique_ptr<env::GoalEnv> env = env::MakeEnv("FetchReach");
  std::unique_ptr<Learner> learner;
  std::unique_ptr<rl::ReplayBuffer> policy, expert;
  Rng rng;

  RankLearner(const std::string& method, Collective* world) : rng(31 + g_world->Rank()) {
    const TrainConfig config = TinyConfig(method);
    const int rank = g_world->Rank();
    torch::manual_seed(17 + rank);
    const AgentDims dims{env->ObsDim(), env->GoalDim(), env->ActionDim()};
    const env::GoalEnv* e = env.get();
    rl::RewardFn reward = [e](const float* achieved, const float* goal, int n, float* out) {
      std::vector<double> a(achieved, achieved + n * 3), g(goal, goal + n * 3), r(n);
      e->ComputeReward(a.data(), g.data(), n, r.data());
      for (int i = 0; i < n; ++i) out[i] = static_cast<float>(r[i]);
    };
    learner = MakeLearner(config, dims, reward, world);
    policy = std::make_unique<rl::ReplayBuffer>(dims.obs, dims.goal, dims.action, 50, 10, 5 + rank);
    expert = std::make_unique<rl::ReplayBuffer>(dims.obs, dims.goal, dims.action, 50, 10, 9 + rank);
    // this rank's episodes: the expert's, and its noisy version as the policy's
    std::unique_ptr<expert::Policy> scripted = expert::MakeExpert(*env);
    ExplorationPolicy noisy(*scripted, 0.2, 0.5, rng);
    for (int i = 0; i < 3; ++i) {
      const uint64_t seed = 1000 * rank + i;
      const data::Episode shown = RunEpisode(*env, *scripted, seed);
      const data::Episode tried = RunEpisode(*env, noisy, seed + 500);
      StoreEpisode(shown, *expert);
      StoreEpisode(tried, *policy);
      learner->Policy().UpdateNormalisers(shown, rng);
      learner->Policy().UpdateNormalisers(tried, rng);
    }
  }

  // Algorithm 1's updates, twice
  void Train() {
    learner->PretrainScm(*expert);
    for (int cycle = 0; cycle < 2; ++cycle) {
      learner->FinetuneScm(*policy, *expert);
      learner->UpdateReward(*policy, *expert, rng);
      learner->Policy().UpdatePolicy(*policy, expert.get());
    }
  }

  std::string Digest() const { return nn::TensorsDigest(learner->StateTensors()); }
};

class MpiMethodTest : public ::testing::TestWithParam<std::string> {};

TEST_P(MpiMethodTest, LearnableStateIsTheSameOnBothRanksAfterUpdates) {
  RankLearner shared(GetParam(), g_world);
  const std::string start = shared.Digest();
  shared.Train();
  const std::vector<std::string> digests = AllTexts(shared.Digest());
  EXPECT_NE(digests[g_world->Rank()], start) << "the updates changed nothing";
  EXPECT_EQ(digests[0], digests[1]) << GetParam() << ": the ranks' networks or normalisers differ";
  // the control: the same learners without the world end apart
  RankLearner alone(GetParam(), nullptr);
  alone.Train();
  const std::vector<std::string> apart = AllTexts(alone.Digest());
  EXPECT_NE(apart[0], apart[1]) << "the ranks would agree without averaging";
}

// a refit's fresh D (Trainer::RefitDiscriminator) starts from rank 0's weights and averages its
// gradients over the ranks, as the run's own D does
TEST(MpiTest, AResetDiscriminatorStaysOnTheRanks) {
  RankLearner shared("goalgail", g_world);
  torch::manual_seed(40 + g_world->Rank());  // alone, each rank would start D elsewhere
  shared.learner->ResetDiscriminator(TinyConfig("goalgail").discriminator);
  for (int k = 0; k < 2; ++k) {
    shared.learner->UpdateReward(*shared.policy, *shared.expert, shared.rng);
  }
  const std::vector<std::string> digests = AllTexts(shared.Digest());
  EXPECT_EQ(digests[0], digests[1]) << "the reset D differs between the ranks";
}

INSTANTIATE_TEST_SUITE_P(Methods, MpiMethodTest,
                         ::testing::Values("her", "goalgail", "cf-goalgail"), [](const auto& info) {
                           std::string name = info.param;
                           name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
                           return name;
                         });

}  // namespace
}  // namespace cfgail::train

// gtest's main inside one MPI session; a rank's failure is its exit code, which mpirun reports
int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const std::unique_ptr<cfgail::train::MpiWorld> mpi = cfgail::train::MpiWorld::JoinIfLaunched();
  if (!mpi || mpi->Size() != 2) {
    std::fprintf(stderr, "mpi_test: run it under mpirun -np 2\n");
    return 1;
  }
  cfgail::train::g_world = mpi.get();
  // only rank 0 prints gtest's report
  if (mpi->Rank() != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  return RUN_ALL_TESTS();
}
