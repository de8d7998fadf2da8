#include "cfgail/rl/replay_buffer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "cfgail/core/error.h"

namespace cfgail::rl {
namespace {

constexpr int kObs = 2, kGoal = 3, kAct = 1, kT = 10;

// episode `id`: obs[t] = (id, t), ag[t] = (1000 id + t, id, t), g[t] = (-1 - id, 0, 0), a[t] = t
struct Episode {
  std::vector<float> obs, achieved, goals, actions;
};

Episode MakeEpisode(int id) {
  Episode e;
  for (int t = 0; t <= kT; ++t) {
    e.obs.insert(e.obs.end(), {float(id), float(t)});
    e.achieved.insert(e.achieved.end(), {float(1000 * id + t), float(id), float(t)});
    if (t < kT) {
      e.goals.insert(e.goals.end(), {float(-1 - id), 0.0f, 0.0f});
      e.actions.push_back(float(t));
    }
  }
  return e;
}

void Store(ReplayBuffer& buffer, int id) {
  const Episode e = MakeEpisode(id);
  buffer.StoreEpisode(e.obs.data(), e.achieved.data(), e.goals.data(), e.actions.data());
}

// reward 0 when the first coordinates agree, else -1 (any pure function of (ag', g) will do)
void Reward(const float* next_achieved, const float* goal, int n, float* reward) {
  for (int i = 0; i < n; ++i) {
    reward[i] = next_achieved[i * kGoal] == goal[i * kGoal] ? 0.0f : -1.0f;
  }
}

TEST(ReplayBufferTest, FutureGoalsComeFromLaterStepsOfTheSameEpisode) {
  ReplayBuffer buffer(kObs, kGoal, kAct, kT, 8, 1);
  for (int id = 0; id < 5; ++id) Store(buffer, id);
  const auto b = buffer.Sample(4000, 1.0, Reward);
  std::vector<int> hits(kT + 2, 0);
  for (int i = 0; i < b.size; ++i) {
    const int id = static_cast<int>(b.obs[i * kObs]);
    const int t = b.t[i];
    EXPECT_EQ(b.obs[i * kObs + 1], t);
    EXPECT_EQ(b.next_obs[i * kObs + 1], t + 1);
    EXPECT_EQ(b.actions[i], t);
    ASSERT_GE(b.goal_t[i], t + 1);
    ASSERT_LE(b.goal_t[i], kT);
    // the goal is ag at goal_t of this episode, and the reward is recomputed from ag_{t+1}
    EXPECT_EQ(b.goals[i * kGoal], 1000 * id + b.goal_t[i]);
    EXPECT_EQ(b.goals[i * kGoal + 1], id);
    EXPECT_EQ(b.rewards[i], b.goal_t[i] == t + 1 ? 0.0f : -1.0f);
    if (t == 0) ++hits[b.goal_t[i]];
  }
  // from t = 0 every index 1..T is reachable (T - t choices, as in baselines)
  for (int k = 1; k <= kT; ++k) EXPECT_GT(hits[k], 0) << k;
}

TEST(ReplayBufferTest, NoRelabellingKeepsOriginalGoals) {
  ReplayBuffer buffer(kObs, kGoal, kAct, kT, 8, 2);
  for (int id = 0; id < 3; ++id) Store(buffer, id);
  const auto b = buffer.Sample(500, 0.0, Reward);
  for (int i = 0; i < b.size; ++i) {
    const int id = static_cast<int>(b.obs[i * kObs]);
    EXPECT_EQ(b.goal_t[i], -1);
    EXPECT_EQ(b.goals[i * kGoal], -1 - id);
    EXPECT_EQ(b.rewards[i], -1.0f);
  }
}

TEST(ReplayBufferTest, RelabelledShareIsFutureP) {
  ReplayBuffer buffer(kObs, kGoal, kAct, kT, 8, 3);
  Store(buffer, 0);
  const auto b = buffer.Sample(20000, 0.8, Reward);
  int relabelled = 0;
  for (int i = 0; i < b.size; ++i) relabelled += b.goal_t[i] >= 0;
  EXPECT_NEAR(relabelled / 20000.0, 0.8, 0.015);
}

TEST(ReplayBufferTest, WrapAroundDropsTheOldest) {
  ReplayBuffer buffer(kObs, kGoal, kAct, kT, 4, 4);
  for (int id = 0; id < 6; ++id) Store(buffer, id);
  EXPECT_EQ(buffer.NumEpisodes(), 4);
  EXPECT_EQ(buffer.NumTransitions(), 4 * kT);
  // slots 0 and 1 now hold episodes 4 and 5
  EXPECT_EQ(buffer.EpisodeObs(0)[0], 4.0f);
  EXPECT_EQ(buffer.EpisodeObs(1)[0], 5.0f);
  EXPECT_EQ(buffer.EpisodeObs(2)[0], 2.0f);
  const auto b = buffer.Sample(2000, 0.5, Reward);
  std::vector<int> seen(6, 0);
  for (int i = 0; i < b.size; ++i) {
    const int id = static_cast<int>(b.obs[i * kObs]);
    ASSERT_GE(id, 2);
    ASSERT_LE(id, 5);
    EXPECT_EQ(buffer.EpisodeObs(b.episode[i])[0], id);
    ++seen[id];
  }
  for (int id = 2; id < 6; ++id) EXPECT_GT(seen[id], 0);
  EXPECT_THROW(buffer.EpisodeObs(4), Error);
}

TEST(ReplayBufferTest, SamplingBeforeTheFirstEpisodeThrows) {
  ReplayBuffer buffer(kObs, kGoal, kAct, kT, 4, 5);
  EXPECT_THROW(buffer.Sample(8, 0.8, Reward), Error);
}

TEST(ReplayBufferTest, SaveLoadRoundTripRestoresContentsAndRng) {
  const auto dir = std::filesystem::temp_directory_path() / "cfgail_replay_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "buffer.bin").string();
  ReplayBuffer a(kObs, kGoal, kAct, kT, 3, 6);
  for (int id = 0; id < 5; ++id) Store(a, id);
  a.Sample(7, 0.8, Reward);
  a.Save(path);
  ReplayBuffer b(kObs, kGoal, kAct, kT, 3, 99);
  b.Load(path);
  EXPECT_EQ(b.NumEpisodes(), 3);
  const auto sa = a.Sample(64, 0.8, Reward);
  const auto sb = b.Sample(64, 0.8, Reward);
  EXPECT_EQ(sa.obs, sb.obs);
  EXPECT_EQ(sa.goals, sb.goals);
  EXPECT_EQ(sa.rewards, sb.rewards);
  // the ring position survives: the next episode overwrites the same slot in both
  Store(a, 7);
  Store(b, 7);
  EXPECT_EQ(a.EpisodeObs(2)[0], 7.0f);
  EXPECT_EQ(b.EpisodeObs(2)[0], 7.0f);
  // other dimensions or a missing file name the file
  ReplayBuffer other(kObs, kGoal, kAct, kT + 1, 3, 6);
  try {
    other.Load(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("horizon"), std::string::npos);
  }
  EXPECT_THROW(b.Load((dir / "missing.bin").string()), Error);
}

}  // namespace
}  // namespace cfgail::rl
