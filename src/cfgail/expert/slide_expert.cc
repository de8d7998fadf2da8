#include "cfgail/expert/slide_expert.h"

#include <algorithm>
#include <cmath>

#include "cfgail/expert/scripted.h"

namespace cfgail::expert {
namespace {

// strike: gripper speed ramp per step (m/s), longest drive, back-off action after the impact
constexpr double kRamp = 0.5;
constexpr int kMaxDriveSteps = 25;
constexpr double kBackoffAction = 0.3;
// planning: gripper speed range (m/s), the candidate budget, the tolerance that ends the search
// (half the 5 cm success radius)
constexpr double kMinSpeed = 0.05;
constexpr double kMaxSpeed = 1.25;
constexpr int kMaxCandidates = 24;
constexpr double kPlanTolerance = 0.025;
// shooting: correction steps, the bounds of one speed correction, the least travel (m) trusted
constexpr int kShootingSteps = 4;
constexpr double kMinSpeedRatio = 0.6;
constexpr double kMaxSpeedRatio = 1.6;
constexpr double kMinTravel = 0.02;
// pattern search: first steps of the direction (rad) and of the relative speed
constexpr double kAngleStep = 0.08;
constexpr double kSpeedStep = 0.15;

// `v` (xy) rotated by `angle` radians about world z.
Vec3 RotateXy(const Vec3& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x - s * v.y, s * v.x + c * v.y, 0.0};
}

// Signed angle from `a` to `b` (xy).
double AngleXy(const Vec3& a, const Vec3& b) {
  return std::atan2(a.x * b.y - a.y * b.x, a.x * b.x + a.y * b.y);
}

}  // namespace

SlideExpert::SlideExpert(env::FetchEnv& env) : env_(env) {}

void SlideExpert::Reset() {
  planned_ = false;
  last_candidates_ = 0;
  state_ = StrikeState();
}

std::vector<double> SlideExpert::Act(const env::GoalObservation& obs) {
  // plan once per episode, when the approach first stands ready behind the puck
  if (!planned_ && SlideReadyToStrike(obs)) {
    state_ = StrikeState{PlanStrike(obs)};
    planned_ = true;
  }
  if (!planned_) return SlideAction(obs);
  return StrikeAction(ViewOf(obs), state_);
}

std::vector<double> SlideExpert::StrikeAction(const FetchView& view, StrikeState& state) {
  const Strike& strike = state.strike;
  // release once the struck puck slides clear or the drive ran out
  if (state.since_release < 0 &&
      (SlideSeparated(view, strike.dir, SlideCorner(strike.dir)) || state.step >= kMaxDriveSteps)) {
    state.since_release = 0;
  }
  // after release: one back-off step, then stay still
  if (state.since_release >= 0) {
    return ClippedAction(state.since_release++ == 0 ? strike.dir * -kBackoffAction : Vec3{}, 0.0);
  }
  // drive along the strike direction, ramping the speed up
  const double speed = std::min(kRamp * (++state.step), strike.speed);
  return ClippedAction(SlideDrive(view, strike.dir, SlideCorner(strike.dir), speed), 0.0);
}

Vec3 SlideExpert::Simulate(const env::GoalObservation& obs, const Strike& strike, int steps_left) {
  StrikeState state{strike};
  env::GoalObservation o = obs;
  for (int i = 0; i < steps_left; ++i) o = env_.Step(StrikeAction(ViewOf(o), state)).obs;
  return ViewOf(o).object.Xy();
}

SlideExpert::Strike SlideExpert::PlanStrike(const env::GoalObservation& obs) {
  const env::FetchEnv::Snapshot start = env_.SaveSnapshot();
  const FetchView view = ViewOf(obs);
  const Vec3 origin = view.object.Xy();
  const Vec3 to_goal = view.goal.Xy() - origin;
  const int steps_left = env_.MaxEpisodeSteps() - start.step;

  // score a candidate on a copy of the current state; keep the best
  Strike best;
  double best_error = 1e9;
  last_candidates_ = 0;
  auto evaluate = [&](const Strike& strike) {
    env_.RestoreSnapshot(start);
    const Vec3 travelled = Simulate(obs, strike, steps_left) - origin;
    ++last_candidates_;
    const double error = (travelled - to_goal).Norm();
    if (error < best_error) {
      best_error = error;
      best = strike;
    }
    return travelled;
  };
  auto searching = [&] {
    return best_error >= kPlanTolerance && last_candidates_ < kMaxCandidates;
  };

  // shooting: from a strike straight at the goal, turn by the miss angle and scale the speed by
  // the square root of the distance ratio (the sliding distance grows with the speed squared)
  Strike candidate{UnitXy(to_goal), SlideGripperSpeed(to_goal.Norm())};
  for (int i = 0; i < kShootingSteps && searching(); ++i) {
    const Vec3 travelled = evaluate(candidate);
    const double travel = std::max(travelled.Dot(UnitXy(to_goal)), kMinTravel);
    if (travelled.Norm() > kMinTravel) {
      candidate.dir = RotateXy(candidate.dir, AngleXy(travelled, to_goal));
    }
    candidate.speed = std::clamp(candidate.speed * std::clamp(std::sqrt(to_goal.Norm() / travel),
                                                              kMinSpeedRatio, kMaxSpeedRatio),
                                 kMinSpeed, kMaxSpeed);
  }
  // pattern search around the best: try the four neighbours, halve the steps when none improves
  double angle_step = kAngleStep, speed_step = kSpeedStep;
  while (searching()) {
    const Strike centre = best;
    const double centre_error = best_error;
    const Strike neighbours[] = {
        {RotateXy(centre.dir, angle_step), centre.speed},
        {RotateXy(centre.dir, -angle_step), centre.speed},
        {centre.dir, std::min(kMaxSpeed, centre.speed * (1.0 + speed_step))},
        {centre.dir, std::max(kMinSpeed, centre.speed * (1.0 - speed_step))},
    };
    for (const Strike& n : neighbours) {
      if (!searching() || best_error < centre_error) break;
      evaluate(n);
    }
    if (best_error >= centre_error) {
      angle_step *= 0.5;
      speed_step *= 0.5;
    }
  }
  env_.RestoreSnapshot(start);
  return best;
}

}  // namespace cfgail::expert
