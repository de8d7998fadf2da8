// rl: the episode replay buffer with HER 'future' relabelling, and DDPG (ddpg.h). No MuJoCo: the
// reward of a relabelled goal comes from a RewardFn the trainer builds from env.ComputeReward.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "cfgail/core/json.h"
#include "cfgail/core/rng.h"

namespace cfgail::rl {

// reward[i] for next_achieved[i, goal_dim] against goal[i, goal_dim], i < n.
using RewardFn =
    std::function<void(const float* next_achieved, const float* goal, int n, float* reward)>;

// HER 'future' relabelling (as baselines' her_sampler): the goal of transition t (of an episode
// of T steps) becomes the achieved goal ag_{t'} at t' = t + 1 + offset, offset in [0, T - t), so
// t' in [t+1, T]. Both relabellers use it (the buffer's sampler and the normaliser's update);
// each draws its offset with its own RNG call, kept as it was so runs keep their numbers.
int FutureGoalIndex(int t, int horizon, int offset);

// A batch of transitions, row-major float arrays of `size` rows.
struct TransitionBatch {
  int size = 0;
  std::vector<float> obs;            // [B, obs_dim]      s_t
  std::vector<float> next_obs;       // [B, obs_dim]      s_{t+1}
  std::vector<float> achieved;       // [B, goal_dim]     ag_t
  std::vector<float> next_achieved;  // [B, goal_dim]     ag_{t+1}
  std::vector<float> goals;          // [B, goal_dim]     g (relabelled or original)
  std::vector<float> actions;        // [B, action_dim]   a_t
  std::vector<float> rewards;        // [B]               RewardFn(ag_{t+1}, g)
  std::vector<int> episode;          // [B] episode slot of each row
  std::vector<int> t;                // [B] time index of each row
  std::vector<int> goal_t;  // [B] -1: original goal; else the future index whose ag_{goal_t} is g
};

// Fixed-horizon episodes in a ring of `capacity_episodes` slots (oldest overwritten first).
// Episode arrays: obs [T+1, obs_dim], achieved [T+1, goal_dim], goals [T, goal_dim],
// actions [T, action_dim].
class ReplayBuffer {
 public:
  ReplayBuffer(int obs_dim, int goal_dim, int action_dim, int horizon, int capacity_episodes,
               uint64_t seed);

  void StoreEpisode(const float* obs, const float* achieved, const float* goals,
                    const float* actions);

  // HER 'future' sampling: pick (episode, t) uniformly over stored transitions; with probability
  // future_p replace g by ag_{t'} with t' uniform in [t+1, T]; reward = reward_fn(ag_{t+1}, g).
  // Throws Error when the buffer is empty. The buffer owns the sampling RNG.
  TransitionBatch Sample(int batch_size, double future_p, const RewardFn& reward_fn);

  int ObsDim() const { return obs_dim_; }
  int GoalDim() const { return goal_dim_; }
  int ActionDim() const { return action_dim_; }
  int Horizon() const { return horizon_; }
  int Capacity() const { return capacity_; }
  int NumEpisodes() const { return size_; }
  long NumTransitions() const { return static_cast<long>(size_) * horizon_; }
  // all stored rows of one episode slot (for normaliser updates and the SCM)
  const float* EpisodeObs(int slot) const;       // [T+1, obs_dim]
  const float* EpisodeAchieved(int slot) const;  // [T+1, goal_dim]
  const float* EpisodeGoals(int slot) const;     // [T, goal_dim]
  const float* EpisodeActions(int slot) const;   // [T, action_dim]

  // Restarts the sampling RNG from `seed` (a refit of D on a checkpoint's frozen buffer).
  void Reseed(uint64_t seed) { rng_ = Rng(seed); }

  // Binary checkpoint of contents, ring position and RNG; Load throws Error on a mismatch.
  void Save(const std::string& path) const;
  void Load(const std::string& path);

 private:
  void CheckSlot(int slot) const;  // throws Error unless 0 <= slot < NumEpisodes()

  int obs_dim_, goal_dim_, action_dim_, horizon_, capacity_;
  int size_ = 0;  // stored episodes
  int next_ = 0;  // slot written next
  std::vector<float> obs_, achieved_, goals_, actions_;
  Rng rng_;
};

}  // namespace cfgail::rl
