// expert (internal): the stateless scripted rules, one per task. Each is a pure function of one
// goal observation (state and goal): the phase of the script is inferred from the observation,
// never remembered, so each rule also gives the expert's action for any other goal.
#pragma once

#include <vector>

#include "cfgail/env/goal_env.h"
#include "cfgail/expert/fetch_obs.h"

namespace cfgail::expert {

// fetch_spec.md 8.1: a = 10 (G - g), gripper 0.
std::vector<double> ReachAction(const env::GoalObservation& obs);

// fetch_spec.md 8.3 (fast variant, K = 10) with the phase read off the observation: carry when the
// block sits between closed fingers near the grip site, close when the grip site is on the block,
// descend when above it with open fingers, otherwise hover 5 cm above it with the gripper opening.
std::vector<double> PickAndPlaceAction(const env::GoalObservation& obs);

// fetch_spec.md 8.4 (K = 15, hover 0.08, back-off 0.055, contact 0.04) with the phase read off the
// observation: push when the low gripper is behind the block on the object->goal line, descend when
// above the pre-push point, otherwise rise and transit; zero action once the block is at the goal.
std::vector<double> PushAction(const env::GoalObservation& obs);

// fetch_spec.md 8.5, a striker: approach the strike point behind the puck on the puck->goal line,
// then drive the leading finger corner through the puck centre (so that the impact normal points
// at the goal) at the speed whose impact slides the puck the remaining distance; wait while the
// puck slides, strike again if it stops short.
std::vector<double> SlideAction(const env::GoalObservation& obs);

// The pieces of the Slide strike that the planning Slide expert shares.
// True when SlideAction would drive: the gripper low with its leading corner behind the resting
// puck on the puck->goal line (the puck not at the goal).
bool SlideReadyToStrike(const env::GoalObservation& obs);
// The leading finger corner (offset from the grip site, xy) for a drive along unit `dir`; it
// slides to the face centre as `dir` nears world x.
Vec3 SlideCorner(const Vec3& dir);
// Where the grip site stands before a drive along `dir`.
Vec3 SlideStrikePoint(const FetchView& v, const Vec3& dir);
// True once the struck puck slides clear ahead of the finger `corner` driven along `dir`.
bool SlideSeparated(const FetchView& v, const Vec3& dir, const Vec3& corner);
// The action (unclipped) of a drive along `dir` at `speed` (m/s) that keeps the finger `corner` on
// the line through the puck centre and the grip site at the strike height.
Vec3 SlideDrive(const FetchView& v, const Vec3& dir, const Vec3& corner, double speed);
// The gripper impact speed (m/s) expected to slide the puck `distance` metres.
double SlideGripperSpeed(double distance);

}  // namespace cfgail::expert
