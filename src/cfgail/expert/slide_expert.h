// expert (internal): the FetchSlide expert. It approaches the puck with the stateless striker's
// rules (scripted.h), then, once, at strike time, plans the strike on copies of the simulator
// state: each candidate strike (direction, speed) is simulated to the last step of the episode
// from a snapshot, the final puck position corrects the next candidate (a shooting method), and
// the first candidate that ends within the plan tolerance of the goal, or the best one, is flown.
// Snapshot replay is exact, so the flown strike ends where its simulation did. Measured: about 85 %
// success at step 50 (below the 90 % aim). Goals beyond about 0.65 m need more puck speed than a
// strike from a standing start gives in time, and near-x strikes hit the flat finger face, whose
// normal, not the aim, sets the puck's direction.
#pragma once

#include <string>
#include <vector>

#include "cfgail/env/fetch_env.h"
#include "cfgail/expert/fetch_obs.h"
#include "cfgail/expert/policy.h"

namespace cfgail::expert {

class SlideExpert : public Policy {
 public:
  // `env` must outlive the expert; Act steps it (and restores it) while planning.
  explicit SlideExpert(env::FetchEnv& env);

  void Reset() override;
  std::vector<double> Act(const env::GoalObservation& obs) override;
  std::string Name() const override { return "scripted_slide_planner"; }

  // Candidate strikes simulated in the last plan (for tests and benchmarks).
  int LastPlanCandidates() const { return last_candidates_; }

 private:
  // A strike: drive the leading finger corner along `dir` through the puck centre, ramping up to
  // `speed` (m/s), until the struck puck slides clear; then back off once and stay still.
  struct Strike {
    Vec3 dir;
    double speed = 0.0;
  };
  // Progress through a strike.
  struct StrikeState {
    Strike strike;
    int step = 0;
    int since_release = -1;  // -1 until released
  };

  static std::vector<double> StrikeAction(const FetchView& view, StrikeState& state);
  // Final puck position (xy) when `strike` is flown from the current state (observed as `obs`)
  // for `steps_left` steps; leaves the env stepped (the caller restores it).
  Vec3 Simulate(const env::GoalObservation& obs, const Strike& strike, int steps_left);
  Strike PlanStrike(const env::GoalObservation& obs);

  env::FetchEnv& env_;
  bool planned_ = false;
  StrikeState state_;
  int last_candidates_ = 0;
};

}  // namespace cfgail::expert
