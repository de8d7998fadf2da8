#include "cfgail/expert/scripted.h"

#include <algorithm>
#include <cmath>

#include "cfgail/expert/fetch_obs.h"

namespace cfgail::expert {
namespace {

// reach (8.1): position gain
constexpr double kReachGain = 10.0;

// pick and place (8.3): gain, hover height above the block, alignment and arrival tolerances
constexpr double kPickGain = 10.0;
constexpr double kPickHover = 0.05;
constexpr double kPickAlignXy = 0.01;
constexpr double kPickArriveZ = 0.01;
// a block farther than this from the grip site is not held (8.3 "dropped")
constexpr double kPickDropDist = 0.04;
// finger qpos sums (0 closed, 0.1 open): squeezing the 5 cm block gives 0.048; below the first
// bound the fingers closed on nothing; above the open bound they are open enough to descend
constexpr double kPickHoldMinWidth = 0.03;
constexpr double kPickHoldMaxWidth = 0.055;
constexpr double kPickOpenWidth = 0.09;
// while the fingers are part-closed around a block this near the grip site, keep closing
constexpr double kPickClosingDist = 0.02;

// push (8.4): gain, hover height, back-off of the pre-push point, contact distance behind the block
constexpr double kPushGain = 15.0;
constexpr double kPushHover = 0.08;
constexpr double kPushBackoff = 0.055;
constexpr double kPushContact = 0.04;
// the pre-push point stays within the vertical gripper's reach
constexpr double kPushMaxX = 1.505;
// grip z below the block top clearance (fingers 1.85 cm below the grip site, block top 2.5 cm)
constexpr double kClearHeight = 0.045;
// pre-push point tolerance at height; near the table the descent keeps twice that
constexpr double kPushArriveXy = 0.01;
// the push target height below the block centre, and "low" for pushing
constexpr double kPushDepth = 0.005;
constexpr double kPushLowZ = 0.01;
// the push region behind the block: along -u between these, laterally within the bound
constexpr double kPushBehindMin = 0.015;
constexpr double kPushBehindMax = 0.075;
constexpr double kPushMaxLateral = 0.03;
// feed-forward push speed: min(cap, gain * remaining distance), in action units
constexpr double kPushFeedGain = 6.0;
constexpr double kPushFeedCap = 0.8;
// the block counts as delivered within this of the goal (xy)
constexpr double kPushDoneDist = 0.02;

// slide (8.5): gain, hover, arrival tolerance, strike height below the puck centre
constexpr double kSlideGain = 15.0;
constexpr double kSlideHover = 0.06;
constexpr double kSlideArriveXy = 0.006;
constexpr double kSlideDepth = 0.002;
// strike geometry: the finger pair's half-extents (world x, y), the puck radius, and the run-up
// gap between the leading finger corner and the puck at the strike point
constexpr double kFingerHalfX = 0.0135;
constexpr double kFingerHalfY = 0.0149;
constexpr double kPuckRadius = 0.025;
constexpr double kSlideRunUp = 0.08;
// below this |dir.y| the aim slides from the corner to the face centre (a face strike)
constexpr double kSlideCornerBlend = 0.17;
// the drive keeps the leading corner on the line through the puck centre with this gain
constexpr double kSlideLineGain = 10.0;
// measured sliding deceleration (m/s^2); the puck leaves the impact at about twice the gripper's
// speed; the speed ramp per step (m/s)
constexpr double kSlideDecel = 1.0;
constexpr double kSlideImpactGain = 2.0;
constexpr double kSlideRamp = 0.5;
// gripper speed (m/s) of a saturated action: 0.05 m mocap lead per 0.04 s step
constexpr double kFullSpeed = 0.05 / kEnvDt;
// a puck slower than this is at rest; within the done distance it is left where it is
constexpr double kSlideRestSpeed = 0.05;
constexpr double kSlideDoneDist = 0.04;
// the drive region: the leading corner behind the puck on its line, within these bounds
constexpr double kSlideDriveSlack = 0.02;
constexpr double kSlideMaxLateral = 0.01;
// after the impact the puck has left the corner by this gap
constexpr double kSlideSeparation = 0.01;

// Moves the grip site to `target` (xy) at `low_z`, travelling at `high_z` over the object: rise
// first when low and away from the target, descend only once above it.
Vec3 Approach(const FetchView& v, const Vec3& target, double high_z, double low_z, double tol,
              double gain) {
  const bool low = v.grip.z < v.object.z + kClearHeight;
  const Vec3 to_target = (target - v.grip).Xy();
  const double dist = to_target.Norm();
  // rise straight up before any sideways move near the table
  if (low && dist > 2.0 * tol) return {0.0, 0.0, gain * (high_z - v.grip.z)};
  // transit at height
  if (!low && dist > tol) return to_target * gain + Vec3{0.0, 0.0, gain * (high_z - v.grip.z)};
  // descend onto the target
  return to_target * gain + Vec3{0.0, 0.0, gain * (low_z - v.grip.z)};
}

// A point's offset from the object in the frame of a line along u: (along u, across u).
struct LineOffset {
  double along;
  double across;
};

LineOffset OffsetOnLine(const Vec3& point, const Vec3& object, const Vec3& u) {
  const Vec3 d = (point - object).Xy();
  return {d.Dot(u), d.Dot(u.PerpXy())};
}

}  // namespace

std::vector<double> ReachAction(const env::GoalObservation& obs) {
  const FetchView v = ViewOf(obs);
  return ClippedAction((v.goal - v.grip) * kReachGain, 0.0);
}

std::vector<double> PickAndPlaceAction(const env::GoalObservation& obs) {
  const FetchView v = ViewOf(obs);
  const double dist = v.rel.Norm();
  const bool on_block = v.rel.Xy().Norm() < kPickAlignXy && std::abs(v.rel.z) < kPickArriveZ;
  // carry: the block is squeezed between the fingers at the grip site
  if (dist < kPickDropDist && v.finger_sum > kPickHoldMinWidth &&
      v.finger_sum < kPickHoldMaxWidth) {
    return ClippedAction((v.goal - v.object) * kPickGain, -1.0);
  }
  // close: the grip site is on the block, or the fingers are already closing around it
  if (on_block || (dist < kPickClosingDist && v.finger_sum < kPickOpenWidth &&
                   v.finger_sum > kPickHoldMinWidth)) {
    return ClippedAction(v.rel * kPickGain, -1.0);
  }
  // descend onto the block with open fingers once aligned above it
  if (v.rel.Xy().Norm() < kPickAlignXy && v.finger_sum > kPickOpenWidth) {
    return ClippedAction(v.rel * kPickGain, 1.0);
  }
  // hover above the block, opening the fingers
  return ClippedAction((v.rel + Vec3{0.0, 0.0, kPickHover}) * kPickGain, 1.0);
}

std::vector<double> PushAction(const env::GoalObservation& obs) {
  const FetchView v = ViewOf(obs);
  const Vec3 to_goal = (v.goal - v.object).Xy();
  // hold: the block is at the goal
  if (to_goal.Norm() < kPushDoneDist) return ClippedAction({}, 0.0);
  const Vec3 u = UnitXy(to_goal);
  const LineOffset off = OffsetOnLine(v.grip, v.object, u);
  const bool low = v.grip.z - v.object.z < kPushLowZ;
  // push: low, behind the block on the push line; track the contact point plus a feed-forward
  if (low && off.along < -kPushBehindMin && off.along > -kPushBehindMax &&
      std::abs(off.across) < kPushMaxLateral) {
    const Vec3 contact = v.object - u * kPushContact;
    const double feed = std::min(kPushFeedCap, kPushFeedGain * to_goal.Norm());
    Vec3 a = (contact - v.grip).Xy() * kPushGain + u * feed;
    a.z = kPushGain * (v.object.z - kPushDepth - v.grip.z);
    return ClippedAction(a, 0.0);
  }
  // otherwise rise, transit and descend to the pre-push point behind the block
  Vec3 pre_push = v.object - u * kPushBackoff;
  pre_push.x = std::min(pre_push.x, kPushMaxX);
  return ClippedAction(Approach(v, pre_push, v.object.z + kPushHover, v.object.z - kPushDepth,
                                kPushArriveXy, kPushGain),
                       0.0);
}

Vec3 SlideCorner(const Vec3& dir) {
  return {std::copysign(kFingerHalfX, dir.x),
          kFingerHalfY * std::clamp(dir.y / kSlideCornerBlend, -1.0, 1.0), 0.0};
}

Vec3 SlideStrikePoint(const FetchView& v, const Vec3& dir) {
  return v.object.Xy() - dir * (kPuckRadius + kSlideRunUp) - SlideCorner(dir);
}

bool SlideSeparated(const FetchView& v, const Vec3& dir, const Vec3& corner) {
  return v.object_vel.Xy().Norm() > kSlideRestSpeed &&
         (v.object - v.grip - corner).Xy().Dot(dir) > kPuckRadius + kSlideSeparation;
}

Vec3 SlideDrive(const FetchView& v, const Vec3& dir, const Vec3& corner, double speed) {
  const double lateral = (v.grip + corner - v.object).Xy().Dot(dir.PerpXy());
  Vec3 a = dir * (speed / kFullSpeed) - dir.PerpXy() * (kSlideLineGain * lateral);
  a.z = kSlideGain * (v.object.z - kSlideDepth - v.grip.z);
  return a;
}

double SlideGripperSpeed(double distance) {
  return std::sqrt(2.0 * kSlideDecel * distance) / kSlideImpactGain;
}

// True when the gripper is low with the leading corner behind the puck on the line along `dir`.
bool SlideOnLine(const FetchView& v, const Vec3& dir) {
  const LineOffset off = OffsetOnLine(v.grip + SlideCorner(dir), v.object, dir);
  return v.grip.z - v.object.z < kPushLowZ && std::abs(off.across) < kSlideMaxLateral &&
         off.along > -(kPuckRadius + kSlideRunUp + kSlideDriveSlack) && off.along < 0.0;
}

bool SlideReadyToStrike(const env::GoalObservation& obs) {
  const FetchView v = ViewOf(obs);
  const Vec3 to_goal = (v.goal - v.object).Xy();
  return to_goal.Norm() >= kSlideDoneDist && v.object_vel.Xy().Norm() <= kSlideRestSpeed &&
         SlideOnLine(v, UnitXy(to_goal));
}

std::vector<double> SlideAction(const env::GoalObservation& obs) {
  const FetchView v = ViewOf(obs);
  const Vec3 to_goal = (v.goal - v.object).Xy();
  const Vec3 u = UnitXy(to_goal);
  const Vec3 corner = SlideCorner(u);
  const bool on_line = SlideOnLine(v, u);
  // wait: the puck rests at the goal, or slides free of the gripper
  if (to_goal.Norm() < kSlideDoneDist ||
      (v.object_vel.Xy().Norm() > kSlideRestSpeed && (!on_line || SlideSeparated(v, u, corner)))) {
    return ClippedAction({}, 0.0);
  }
  // drive: low, the leading corner behind the puck on its line; ramp up to the speed whose
  // impact slides the puck to the goal
  if (on_line) {
    const double speed =
        std::min(v.grip_vel.Xy().Norm() + kSlideRamp, SlideGripperSpeed(to_goal.Norm()));
    return ClippedAction(SlideDrive(v, u, corner, speed), 0.0);
  }
  // approach the strike point behind the puck
  return ClippedAction(Approach(v, SlideStrikePoint(v, u), v.object.z + kSlideHover,
                                v.object.z - kSlideDepth, kSlideArriveXy, kSlideGain),
                       0.0);
}

}  // namespace cfgail::expert
