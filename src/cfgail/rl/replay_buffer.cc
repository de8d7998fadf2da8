#include "cfgail/rl/replay_buffer.h"

#include <cstring>

#include "cfgail/core/error.h"
#include "cfgail/core/files.h"

namespace cfgail::rl {
namespace {

constexpr char kMagic[8] = {'C', 'F', 'G', 'R', 'B', 'U', 'F', '1'};

// appends raw bytes of `n` values to `out`
template <typename T>
void Put(std::string& out, const T* values, size_t n) {
  out.append(reinterpret_cast<const char*>(values), n * sizeof(T));
}

// reads raw bytes of `n` values from `in` at `pos`; Error naming `path` when it runs short
template <typename T>
void Get(const std::string& in, size_t& pos, T* values, size_t n, const std::string& path) {
  const size_t bytes = n * sizeof(T);
  if (pos + bytes > in.size()) throw Error(path + ": replay buffer file is truncated");
  std::memcpy(values, in.data() + pos, bytes);
  pos += bytes;
}

}  // namespace

int FutureGoalIndex(int t, int horizon, int offset) {
  if (t < 0 || t >= horizon || offset < 0 || offset >= horizon - t) {
    throw Error("FutureGoalIndex: offset " + std::to_string(offset) + " of step " +
                std::to_string(t) + " outside [0, " + std::to_string(horizon - t) + ")");
  }
  return t + 1 + offset;
}

ReplayBuffer::ReplayBuffer(int obs_dim, int goal_dim, int action_dim, int horizon,
                           int capacity_episodes, uint64_t seed)
    : obs_dim_(obs_dim),
      goal_dim_(goal_dim),
      action_dim_(action_dim),
      horizon_(horizon),
      capacity_(capacity_episodes),
      rng_(seed) {
  if (obs_dim <= 0 || goal_dim <= 0 || action_dim <= 0 || horizon <= 0 || capacity_episodes <= 0) {
    throw Error("ReplayBuffer: dimensions, horizon and capacity must be positive");
  }
}

void ReplayBuffer::StoreEpisode(const float* obs, const float* achieved, const float* goals,
                                const float* actions) {
  // slots fill in order 0, 1, ...; storage grows with them, then the oldest slot is overwritten
  const long t1 = horizon_ + 1;
  const long t0 = horizon_;
  if (next_ == size_) {
    const long slots = size_ + 1;
    obs_.resize(slots * t1 * obs_dim_);
    achieved_.resize(slots * t1 * goal_dim_);
    goals_.resize(slots * t0 * goal_dim_);
    actions_.resize(slots * t0 * action_dim_);
  }
  const long slot = next_;
  std::memcpy(&obs_[slot * t1 * obs_dim_], obs, t1 * obs_dim_ * sizeof(float));
  std::memcpy(&achieved_[slot * t1 * goal_dim_], achieved, t1 * goal_dim_ * sizeof(float));
  std::memcpy(&goals_[slot * t0 * goal_dim_], goals, t0 * goal_dim_ * sizeof(float));
  std::memcpy(&actions_[slot * t0 * action_dim_], actions, t0 * action_dim_ * sizeof(float));
  next_ = (next_ + 1) % capacity_;
  if (size_ < capacity_) ++size_;
}

TransitionBatch ReplayBuffer::Sample(int batch_size, double future_p, const RewardFn& reward_fn) {
  if (size_ == 0) throw Error("ReplayBuffer::Sample: the buffer is empty");
  if (batch_size <= 0) throw Error("ReplayBuffer::Sample: batch_size must be positive");
  TransitionBatch b;
  const int n = batch_size;
  b.size = n;
  b.obs.resize(static_cast<size_t>(n) * obs_dim_);
  b.next_obs.resize(static_cast<size_t>(n) * obs_dim_);
  b.achieved.resize(static_cast<size_t>(n) * goal_dim_);
  b.next_achieved.resize(static_cast<size_t>(n) * goal_dim_);
  b.goals.resize(static_cast<size_t>(n) * goal_dim_);
  b.actions.resize(static_cast<size_t>(n) * action_dim_);
  b.rewards.resize(n);
  b.episode.resize(n);
  b.t.resize(n);
  b.goal_t.resize(n);
  const size_t obs_bytes = obs_dim_ * sizeof(float);
  const size_t goal_bytes = goal_dim_ * sizeof(float);
  for (int i = 0; i < n; ++i) {
    // (episode, t) uniform over stored transitions
    const int e = static_cast<int>(rng_.UniformInt(size_));
    const int t = static_cast<int>(rng_.UniformInt(horizon_));
    // her 'future' as baselines her_sampler: offset int(U * (T - t)), U in [0, 1)
    int goal_t = -1;
    if (rng_.Uniform01() < future_p) {
      goal_t = FutureGoalIndex(t, horizon_, static_cast<int>(rng_.Uniform01() * (horizon_ - t)));
    }
    const float* ep_obs = EpisodeObs(e);
    const float* ep_ag = EpisodeAchieved(e);
    std::memcpy(&b.obs[i * obs_dim_], ep_obs + t * obs_dim_, obs_bytes);
    std::memcpy(&b.next_obs[i * obs_dim_], ep_obs + (t + 1) * obs_dim_, obs_bytes);
    std::memcpy(&b.achieved[i * goal_dim_], ep_ag + t * goal_dim_, goal_bytes);
    std::memcpy(&b.next_achieved[i * goal_dim_], ep_ag + (t + 1) * goal_dim_, goal_bytes);
    const float* goal = goal_t < 0 ? EpisodeGoals(e) + t * goal_dim_ : ep_ag + goal_t * goal_dim_;
    std::memcpy(&b.goals[i * goal_dim_], goal, goal_bytes);
    std::memcpy(&b.actions[i * action_dim_], EpisodeActions(e) + t * action_dim_,
                action_dim_ * sizeof(float));
    b.episode[i] = e;
    b.t[i] = t;
    b.goal_t[i] = goal_t;
  }
  // reward of every row from its next achieved goal and (possibly relabelled) goal
  reward_fn(b.next_achieved.data(), b.goals.data(), n, b.rewards.data());
  return b;
}

const float* ReplayBuffer::EpisodeObs(int slot) const {
  CheckSlot(slot);
  return &obs_[static_cast<size_t>(slot) * (horizon_ + 1) * obs_dim_];
}

const float* ReplayBuffer::EpisodeAchieved(int slot) const {
  CheckSlot(slot);
  return &achieved_[static_cast<size_t>(slot) * (horizon_ + 1) * goal_dim_];
}

const float* ReplayBuffer::EpisodeGoals(int slot) const {
  CheckSlot(slot);
  return &goals_[static_cast<size_t>(slot) * horizon_ * goal_dim_];
}

const float* ReplayBuffer::EpisodeActions(int slot) const {
  CheckSlot(slot);
  return &actions_[static_cast<size_t>(slot) * horizon_ * action_dim_];
}

void ReplayBuffer::CheckSlot(int slot) const {
  if (slot < 0 || slot >= size_) {
    throw Error("ReplayBuffer: slot " + std::to_string(slot) + " not stored (" +
                std::to_string(size_) + " episodes)");
  }
}

void ReplayBuffer::Save(const std::string& path) const {
  // header: magic, dims, ring position, rng state; then the stored slots' arrays
  std::string out(kMagic, sizeof(kMagic));
  const int32_t header[7] = {obs_dim_, goal_dim_, action_dim_, horizon_, capacity_, size_, next_};
  Put(out, header, 7);
  const std::string rng = rng_.State();
  const uint64_t rng_size = rng.size();
  Put(out, &rng_size, 1);
  out += rng;
  Put(out, obs_.data(), obs_.size());
  Put(out, achieved_.data(), achieved_.size());
  Put(out, goals_.data(), goals_.size());
  Put(out, actions_.data(), actions_.size());
  WriteFileAtomic(path, out);
}

void ReplayBuffer::Load(const std::string& path) {
  const std::string in = ReadFile(path);
  size_t pos = 0;
  char magic[sizeof(kMagic)];
  Get(in, pos, magic, sizeof(kMagic), path);
  if (std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) {
    throw Error(path + ": not a cfgail replay buffer file (bad magic)");
  }
  // dimensions must match this buffer's
  int32_t header[7];
  Get(in, pos, header, 7, path);
  const int32_t expected[5] = {obs_dim_, goal_dim_, action_dim_, horizon_, capacity_};
  const char* names[5] = {"obs_dim", "goal_dim", "action_dim", "horizon", "capacity"};
  for (int i = 0; i < 5; ++i) {
    if (header[i] != expected[i]) {
      throw Error(path + ": replay buffer " + names[i] + " is " + std::to_string(header[i]) +
                  ", expected " + std::to_string(expected[i]));
    }
  }
  const int size = header[5], next = header[6];
  if (size < 0 || size > capacity_ || next < 0 || next >= capacity_ ||
      (size < capacity_ && next != size)) {
    throw Error(path + ": replay buffer ring position is inconsistent");
  }
  uint64_t rng_size = 0;
  Get(in, pos, &rng_size, 1, path);
  if (rng_size > 4096) throw Error(path + ": replay buffer rng state is corrupt");
  std::string rng(rng_size, '\0');
  Get(in, pos, rng.data(), rng_size, path);
  // contents, then nothing after them
  const long slots = size;
  std::vector<float> obs(slots * (horizon_ + 1) * obs_dim_);
  std::vector<float> achieved(slots * (horizon_ + 1) * goal_dim_);
  std::vector<float> goals(slots * horizon_ * goal_dim_);
  std::vector<float> actions(slots * horizon_ * action_dim_);
  Get(in, pos, obs.data(), obs.size(), path);
  Get(in, pos, achieved.data(), achieved.size(), path);
  Get(in, pos, goals.data(), goals.size(), path);
  Get(in, pos, actions.data(), actions.size(), path);
  if (pos != in.size()) throw Error(path + ": replay buffer file has trailing bytes");
  Rng restored;
  try {
    restored.SetState(rng);
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  rng_ = restored;
  size_ = size;
  next_ = next;
  obs_ = std::move(obs);
  achieved_ = std::move(achieved);
  goals_ = std::move(goals);
  actions_ = std::move(actions);
}

}  // namespace cfgail::rl
