// expert (internal): a named view of a Fetch goal observation (fetch_spec.md section 4) and the
// small 3-vector algebra the scripted experts are written in.
#pragma once

#include <cmath>
#include <vector>

#include "cfgail/env/goal_env.h"

namespace cfgail::expert {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;

  Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  Vec3 operator*(double s) const { return {x * s, y * s, z * s}; }
  double Dot(const Vec3& o) const { return x * o.x + y * o.y + z * o.z; }
  double Norm() const { return std::sqrt(Dot(*this)); }
  // the horizontal part (z = 0)
  Vec3 Xy() const { return {x, y, 0.0}; }
  // this (xy) rotated by +90 degrees about world z
  Vec3 PerpXy() const { return {-y, x, 0.0}; }
};

// The horizontal unit vector along `v`; (1, 0, 0) when `v` has no horizontal extent.
Vec3 UnitXy(const Vec3& v);

// Seconds per env step: 20 substeps of 0.002 s (fetch_spec.md 1.1).
inline constexpr double kEnvDt = 0.04;

// The quantities of a goal observation that the experts use. Reach (10-D) has no object: its
// object fields stay zero.
struct FetchView {
  Vec3 grip;          // grip_pos, obs 0-2 (both layouts)
  Vec3 object;        // object_pos, obs 3-5
  Vec3 rel;           // object_pos - grip_pos, obs 6-8
  double finger_sum;  // r + l finger qpos (0 closed, 0.1 fully open); obs 9-10 (Reach 3-4)
  Vec3 object_vel;    // absolute object velocity in m/s: (obs 14-16 + obs 20-22) / dt
  Vec3 grip_vel;      // grip site velocity in m/s: obs 20-22 / dt (Reach 5-7)
  Vec3 goal;          // desired_goal
};

// Reads `obs`; throws Error when its observation is neither 10-D nor 25-D or a goal is not 3-D.
FetchView ViewOf(const env::GoalObservation& obs);

// Clips every component to [-1, 1] and packs (xyz, gripper) into the 4-D action.
std::vector<double> ClippedAction(const Vec3& xyz, double gripper);

}  // namespace cfgail::expert
