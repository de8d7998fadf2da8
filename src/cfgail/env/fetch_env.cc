#include "cfgail/env/fetch_env.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "cfgail/core/error.h"
#include "cfgail/env/fetch_model.h"

namespace cfgail::env {
namespace {

// weld eq_data layout on MuJoCo 2.2.2: anchor[0:3], relpos[3:6], relquat[6:10], torquescale[10]
static_assert(mjNEQDATA == 11, "the weld eq_data layout below is MuJoCo 2.2.2's");
constexpr int kWeldRelQuatW = 6;
constexpr int kWeldTorqueScale = 10;

// GR rotations.mat2euler of a row-major 3x3 matrix (m[3 * row + col]), output (x, y, z)
std::array<double, 3> Mat2Euler(const mjtNum* m) {
  const double cy = std::sqrt(m[8] * m[8] + m[5] * m[5]);
  if (cy > 4.0 * DBL_EPSILON) {
    return {-std::atan2(m[5], m[8]), -std::atan2(-m[2], cy), -std::atan2(m[1], m[0])};
  }
  return {0.0, -std::atan2(-m[2], cy), -std::atan2(-m[3], m[4])};
}

void Append(std::vector<double>& out, const double* values, int n) {
  out.insert(out.end(), values, values + n);
}

// throws Error naming the snapshot field unless it holds `n` values
void CheckSize(const std::vector<double>& values, int n, const char* field) {
  if (static_cast<int>(values.size()) != n) {
    throw Error(std::string("FetchEnv::RestoreSnapshot: ") + field + " has " +
                std::to_string(values.size()) + " values, expected " + std::to_string(n));
  }
}

// copies `from` into a mjtNum array of `n`
void CopyInto(const std::vector<double>& from, mjtNum* to, int n, const char* field) {
  CheckSize(from, n, field);
  std::copy(from.begin(), from.end(), to);
}

}  // namespace

FetchEnv::FetchEnv(const FetchTask& task)
    : task_(task), model_(LoadFetchModel(task)), goal_(kFetchGoalDim, 0.0) {
  data_.reset(mj_makeData(model_.get()));
  if (!data_) throw Error(task_.name + ": mj_makeData failed");
  ResolveIds();
  Setup();
}

void FetchEnv::ResolveIds() {
  const mjModel* m = model_.get();
  grip_site_ = RequireId(m, mjOBJ_SITE, "robot0:grip");
  gripper_body_ = RequireId(m, mjOBJ_BODY, "robot0:gripper_link");
  const int mocap_body = RequireId(m, mjOBJ_BODY, "robot0:mocap");
  mocap_ = m->body_mocapid[mocap_body];
  // the weld between the mocap and the gripper
  for (int i = 0; i < m->neq; ++i) {
    if (m->eq_type[i] == mjEQ_WELD && m->eq_obj1id[i] == mocap_body &&
        m->eq_obj2id[i] == gripper_body_) {
      weld_ = i;
    }
  }
  if (mocap_ < 0 || weld_ < 0) throw Error(task_.name + ": model lacks the mocap weld");
  const int r_finger = RequireId(m, mjOBJ_JOINT, "robot0:r_gripper_finger_joint");
  const int l_finger = RequireId(m, mjOBJ_JOINT, "robot0:l_gripper_finger_joint");
  r_finger_qpos_ = m->jnt_qposadr[r_finger];
  l_finger_qpos_ = m->jnt_qposadr[l_finger];
  r_finger_dof_ = m->jnt_dofadr[r_finger];
  l_finger_dof_ = m->jnt_dofadr[l_finger];
  if (task_.has_object) {
    object_site_ = RequireId(m, mjOBJ_SITE, "object0");
    object_qpos_ = m->jnt_qposadr[RequireId(m, mjOBJ_JOINT, "object0:joint")];
  }
}

void FetchEnv::Setup() {
  mjModel* m = model_.get();
  mjData* d = data_.get();
  // initial qpos (3.1): base slides and object pose; everything else stays at qpos0
  const char* slides[3] = {"robot0:slide0", "robot0:slide1", "robot0:slide2"};
  for (int k = 0; k < 3; ++k) {
    d->qpos[m->jnt_qposadr[RequireId(m, mjOBJ_JOINT, slides[k])]] = task_.base_slides[k];
  }
  if (task_.has_object) {
    std::copy(task_.object_qpos.begin(), task_.object_qpos.end(), d->qpos + object_qpos_);
  }
  // weld relative pose := identity (1.3), then forward
  mjtNum* weld = m->eq_data + mjNEQDATA * weld_;
  mju_zero(weld, mjNEQDATA);
  weld[kWeldRelQuatW] = 1.0;
  weld[kWeldTorqueScale] = 1.0;
  mj_forward(m, d);
  // mocap target below and behind the qpos0 grip site, gripper pointing down (3.2 step 3)
  for (int k = 0; k < 3; ++k) {
    d->mocap_pos[3 * mocap_ + k] = d->site_xpos[3 * grip_site_ + k] + kInitialMocapOffset[k];
  }
  d->mocap_pos[3 * mocap_ + 2] += task_.gripper_extra_height;
  std::copy(kGripperDownQuat.begin(), kGripperDownQuat.end(), d->mocap_quat + 4 * mocap_);
  // settle, then record the state that every reset restores (read stale, without forward)
  Simulate(kSettleEnvSteps * task_.n_substeps);
  CheckWarnings(d, task_.name + " setup");
  std::copy(d->site_xpos + 3 * grip_site_, d->site_xpos + 3 * grip_site_ + 3,
            initial_gripper_xpos_.begin());
  if (task_.has_object) height_offset_ = d->site_xpos[3 * object_site_ + 2];
  initial_time_ = d->time;
  initial_qpos_.assign(d->qpos, d->qpos + m->nq);
  initial_qvel_.assign(d->qvel, d->qvel + m->nv);
}

void FetchEnv::Simulate(int n_steps) {
  for (int i = 0; i < n_steps; ++i) mj_step(model_.get(), data_.get());
}

GoalObservation FetchEnv::Reset(uint64_t seed) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  rng_ = Rng(seed);
  // v4 reset: clear everything, then restore the settled time, qpos and qvel (3.3 step 1)
  mj_resetData(m, d);
  d->time = initial_time_;
  std::copy(initial_qpos_.begin(), initial_qpos_.end(), d->qpos);
  std::copy(initial_qvel_.begin(), initial_qvel_.end(), d->qvel);
  if (task_.has_object) PlaceObject();
  mj_forward(m, d);
  CheckWarnings(d, task_.name + " reset");
  goal_ = SampleGoal();
  step_ = 0;
  started_ = true;
  return Observe();
}

void FetchEnv::PlaceObject() {
  // draw the object xy until it is at least 0.1 from the gripper (3.3 step 2)
  const double gx = initial_gripper_xpos_[0];
  const double gy = initial_gripper_xpos_[1];
  double x = gx;
  double y = gy;
  while (std::hypot(x - gx, y - gy) < kMinObjectGripperDistance) {
    x = gx + rng_.Uniform(-task_.obj_range, task_.obj_range);
    y = gy + rng_.Uniform(-task_.obj_range, task_.obj_range);
  }
  data_->qpos[object_qpos_] = x;
  data_->qpos[object_qpos_ + 1] = y;
}

std::vector<double> FetchEnv::SampleGoal() {
  std::vector<double> goal(kFetchGoalDim);
  for (int k = 0; k < kFetchGoalDim; ++k) {
    goal[k] = initial_gripper_xpos_[k] + rng_.Uniform(-task_.target_range, task_.target_range);
  }
  if (!task_.has_object) return goal;
  // object tasks: offset, on the table, and half of PickAndPlace's goals lifted (3.3 step 4)
  for (int k = 0; k < kFetchGoalDim; ++k) goal[k] += task_.target_offset[k];
  goal[2] = height_offset_;
  if (task_.target_in_the_air && rng_.Uniform01() < kAirGoalProbability) {
    goal[2] += rng_.Uniform(0.0, kMaxAirGoalHeight);
  }
  return goal;
}

StepResult FetchEnv::Step(const std::vector<double>& action) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  // validate and clip
  if (!started_) throw Error(task_.name + ": Step called before Reset");
  if (static_cast<int>(action.size()) != kFetchActionDim) {
    throw Error(task_.name + ": action has " + std::to_string(action.size()) +
                " values, expected " + std::to_string(kFetchActionDim));
  }
  std::array<double, kFetchActionDim> a;
  for (int i = 0; i < kFetchActionDim; ++i) {
    if (!std::isfinite(action[i])) {
      throw Error(task_.name + ": action[" + std::to_string(i) + "] is not finite (" +
                  std::to_string(action[i]) + ")");
    }
    a[i] = std::clamp(action[i], -1.0, 1.0);
  }
  // finger servos (PickAndPlace only): targets relative to the current finger qpos (1.2)
  if (!task_.block_gripper) {
    for (int i = 0; i < m->nu; ++i) {
      const int qpos = m->jnt_qposadr[m->actuator_trnid[2 * i]];
      d->ctrl[i] = (m->actuator_biastype[i] == mjBIAS_NONE ? 0.0 : d->qpos[qpos]) + a[3];
    }
  }
  SetMocapFromAction(a);
  Simulate(task_.n_substeps);
  // blocked gripper: close the fingers, keep their velocity, and refresh the kinematics
  if (task_.block_gripper) {
    d->qpos[r_finger_qpos_] = 0.0;
    d->qpos[l_finger_qpos_] = 0.0;
    mj_forward(m, d);
  }
  CheckWarnings(d, task_.name + " step");
  ++step_;
  // observe, reward, success
  StepResult result;
  result.obs = Observe();
  ComputeReward(result.obs.achieved_goal.data(), result.obs.desired_goal.data(), 1, &result.reward);
  result.is_success = GoalReached(result.obs.achieved_goal.data(), result.obs.desired_goal.data(),
                                  kFetchGoalDim, task_.distance_threshold);
  result.truncated = step_ >= task_.max_episode_steps;
  return result;
}

void FetchEnv::SetMocapFromAction(const std::array<double, 4>& action) {
  // re-anchor the mocap on the gripper_link, then add the lead and the down quaternion (1.2)
  mjData* d = data_.get();
  for (int k = 0; k < 3; ++k) {
    d->mocap_pos[3 * mocap_ + k] =
        d->xpos[3 * gripper_body_ + k] + kActionPositionScale * action[k];
  }
  for (int k = 0; k < 4; ++k) {
    d->mocap_quat[4 * mocap_ + k] = d->xquat[4 * gripper_body_ + k] + kGripperDownQuat[k];
  }
}

void FetchEnv::ComputeReward(const double* achieved, const double* desired, int n,
                             double* reward) const {
  SparseGoalReward(achieved, desired, n, kFetchGoalDim, task_.distance_threshold, reward);
}

GoalObservation FetchEnv::Observe() const {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  const double dt = task_.n_substeps * m->opt.timestep;
  const int nv = m->nv;
  std::vector<mjtNum> jacp(3 * nv), jacr(3 * nv);
  // gripper: site position, site velocity and finger state
  const double* grip_pos = d->site_xpos + 3 * grip_site_;
  double grip_velp[3];
  mj_jacSite(m, d, jacp.data(), nullptr, grip_site_);
  mju_mulMatVec(grip_velp, jacp.data(), d->qvel, 3, nv);
  mju_scl3(grip_velp, grip_velp, dt);
  const double gripper_state[2] = {d->qpos[r_finger_qpos_], d->qpos[l_finger_qpos_]};
  const double gripper_vel[2] = {d->qvel[r_finger_dof_] * dt, d->qvel[l_finger_dof_] * dt};

  GoalObservation obs;
  obs.observation.reserve(ObsDim());
  obs.desired_goal = goal_;
  if (!task_.has_object) {
    Append(obs.observation, grip_pos, 3);
    Append(obs.observation, gripper_state, 2);
    Append(obs.observation, grip_velp, 3);
    Append(obs.observation, gripper_vel, 2);
    obs.achieved_goal.assign(grip_pos, grip_pos + 3);
    return obs;
  }
  // object: position, Euler angles, velocities relative to the gripper
  const double* object_pos = d->site_xpos + 3 * object_site_;
  const std::array<double, 3> object_rot = Mat2Euler(d->site_xmat + 9 * object_site_);
  double object_velp[3], object_velr[3], object_rel_pos[3];
  mj_jacSite(m, d, jacp.data(), jacr.data(), object_site_);
  mju_mulMatVec(object_velp, jacp.data(), d->qvel, 3, nv);
  mju_scl3(object_velp, object_velp, dt);
  mju_subFrom3(object_velp, grip_velp);
  mju_mulMatVec(object_velr, jacr.data(), d->qvel, 3, nv);
  mju_scl3(object_velr, object_velr, dt);
  mju_sub3(object_rel_pos, object_pos, grip_pos);

  Append(obs.observation, grip_pos, 3);
  Append(obs.observation, object_pos, 3);
  Append(obs.observation, object_rel_pos, 3);
  Append(obs.observation, gripper_state, 2);
  Append(obs.observation, object_rot.data(), 3);
  Append(obs.observation, object_velp, 3);
  Append(obs.observation, object_velr, 3);
  Append(obs.observation, grip_velp, 3);
  Append(obs.observation, gripper_vel, 2);
  obs.achieved_goal.assign(object_pos, object_pos + 3);
  return obs;
}

void FetchEnv::SetGoal(const std::vector<double>& goal) {
  if (static_cast<int>(goal.size()) != kFetchGoalDim) {
    throw Error(task_.name + ": goal has " + std::to_string(goal.size()) + " values, expected " +
                std::to_string(kFetchGoalDim));
  }
  for (double g : goal) {
    if (!std::isfinite(g)) throw Error(task_.name + ": goal value is not finite");
  }
  goal_ = goal;
}

FetchEnv::Snapshot FetchEnv::SaveSnapshot() const {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  Snapshot s;
  s.qpos.assign(d->qpos, d->qpos + m->nq);
  s.qvel.assign(d->qvel, d->qvel + m->nv);
  s.act.assign(d->act, d->act + m->na);
  s.mocap_pos.assign(d->mocap_pos, d->mocap_pos + 3 * m->nmocap);
  s.mocap_quat.assign(d->mocap_quat, d->mocap_quat + 4 * m->nmocap);
  s.ctrl.assign(d->ctrl, d->ctrl + m->nu);
  s.qacc_warmstart.assign(d->qacc_warmstart, d->qacc_warmstart + m->nv);
  s.gripper_anchor.assign(d->xpos + 3 * gripper_body_, d->xpos + 3 * gripper_body_ + 3);
  s.gripper_anchor.insert(s.gripper_anchor.end(), d->xquat + 4 * gripper_body_,
                          d->xquat + 4 * gripper_body_ + 4);
  s.time = d->time;
  s.step = step_;
  return s;
}

void FetchEnv::RestoreSnapshot(const Snapshot& s) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  CopyInto(s.qpos, d->qpos, m->nq, "qpos");
  CopyInto(s.qvel, d->qvel, m->nv, "qvel");
  CopyInto(s.act, d->act, m->na, "act");
  CopyInto(s.mocap_pos, d->mocap_pos, 3 * m->nmocap, "mocap_pos");
  CopyInto(s.mocap_quat, d->mocap_quat, 4 * m->nmocap, "mocap_quat");
  CopyInto(s.ctrl, d->ctrl, m->nu, "ctrl");
  CopyInto(s.qacc_warmstart, d->qacc_warmstart, m->nv, "qacc_warmstart");
  d->time = s.time;
  step_ = s.step;
  started_ = true;
  mj_forward(m, d);
  // mj_forward overwrites the warmstart with its own solution: put the saved one back; and give the
  // next Step the saved (in PickAndPlace stale) gripper pose to anchor the mocap on
  CopyInto(s.qacc_warmstart, d->qacc_warmstart, m->nv, "qacc_warmstart");
  CheckSize(s.gripper_anchor, 7, "gripper_anchor");
  std::copy(s.gripper_anchor.begin(), s.gripper_anchor.begin() + 3, d->xpos + 3 * gripper_body_);
  std::copy(s.gripper_anchor.begin() + 3, s.gripper_anchor.end(), d->xquat + 4 * gripper_body_);
  CheckWarnings(d, task_.name + " restore");
}

}  // namespace cfgail::env
