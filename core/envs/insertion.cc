#include "core/envs/insertion.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace apprentice::envs {
namespace {

const char* ModelName(InsertionEnv::Kind kind) {
  return kind == InsertionEnv::Kind::kPeg ? "peg_insertion" : "clip_insertion";
}

std::string TaskName(InsertionEnv::Kind kind, bool shaped, InsertionEnv::Variant variant) {
  return std::string(kind == InsertionEnv::Kind::kPeg ? "peg-insertion" : "clip-insertion") +
         (variant == InsertionEnv::Variant::kHard ? "-hard" : "") + (shaped ? "-shaped" : "");
}

// The start and target randomisation of each variant (insertion.h).
struct Ranges {
  double joint, goal, yaw;
};
constexpr Ranges kStandardRanges{0.02, 0.02, 0.0};
constexpr Ranges kHardRanges{0.10, 0.06, 0.0};
constexpr Ranges RangesOf(InsertionEnv::Variant v) {
  return v == InsertionEnv::Variant::kHard ? kHardRanges : kStandardRanges;
}

constexpr const char* kJointNames[InsertionEnv::kJoints] = {"j1", "j2", "j3", "j4",
                                                            "j5", "j6", "j7"};

// Column c of a site's rotation matrix: the site's c axis in world coordinates.
double Axis(const double* xmat, int c, int row) { return xmat[3 * row + c]; }

}  // namespace

InsertionEnv::InsertionEnv(Kind kind, bool shaped, const Config& config, Variant variant)
    : InsertionEnv(kind, shaped, config, LoadTaskModel(ModelName(kind), config), variant) {}

InsertionEnv::InsertionEnv(Kind kind, bool shaped, const Config& config, LoadedModel model,
                           Variant variant)
    : MujocoEnv(BoxSpec(TaskName(kind, shaped, variant), 26, kJoints, -1, 1, 250), config,
                std::move(model), 10),
      kind_(kind),
      shaped_(shaped),
      variant_(variant),
      tip_(lookup().Site("tool_tip")),
      goal_(lookup().Site("goal")),
      tolerance_(config.Get<double>("success_tolerance", 0.01,
                                    {"insertion succeeds within this distance (m)", 0})),
      max_step_(config.Get<double>("max_target_step", 0.03,
                                   {"largest end-effector target step per action (m)", 0})),
      joint_noise_(config.Get<double>(
          "joint_noise", RangesOf(variant).joint,
          {"initial joint noise: U(±this) rad on each joint (-hard tasks: 0.1)", 0})),
      goal_noise_(config.Get<double>(
          "goal_noise", RangesOf(variant).goal,
          {"fixture position noise: U(±this) m in x and y (-hard tasks: 0.06)", 0})),
      goal_yaw_noise_(config.Get<double>(
          "goal_yaw_noise", RangesOf(variant).yaw,
          {"fixture yaw noise: U(±this) rad about the vertical (not observed)", 0})),
      terminate_on_success_(
          config.Get<bool>("terminate_on_success", true, {"end the episode at success"})) {
  const mjModel* m = this->model();
  for (int i = 0; i < kJoints; ++i) {
    joints_[i] = lookup().Joint(kJointNames[i]);
    if (m->actuator_trntype[i] != mjTRN_JOINT || m->actuator_trnid[2 * i] != joints_[i].id) {
      std::string what = "has actuator ";
      what += std::to_string(i);
      what += " not driving joint '";
      what += kJointNames[i];
      what += "'";
      lookup().Fail(what);
    }
  }
  // Actions are target increments, not the servo targets themselves: the box is [-1, 1].
  mutable_spec().act_low.assign(kJoints, -1.0f);
  mutable_spec().act_high.assign(kJoints, 1.0f);
  const int fixture = lookup().Body("fixture");
  fixture_mocap_ = m->body_mocapid[fixture];
  if (fixture_mocap_ < 0) lookup().Fail("has body 'fixture' but it is not a mocap body");
  home_key_ = mj_name2id(m, mjOBJ_KEY, "home");
}

std::unique_ptr<Env> InsertionEnv::Clone() const {
  return std::make_unique<InsertionEnv>(kind_, shaped_, config(), loaded_model(), variant_);
}

Pose InsertionEnv::EndEffectorPose() const {
  Pose pose;
  const mjData* d = data();
  std::copy_n(d->site_xpos + 3 * tip_, 3, pose.pos.begin());
  mju_mat2Quat(pose.quat.data(), d->site_xmat + 9 * tip_);
  return pose;
}

Pose InsertionEnv::GoalPose() const {
  Pose pose;
  const mjData* d = data();
  std::copy_n(d->site_xpos + 3 * goal_, 3, pose.pos.begin());
  mju_mat2Quat(pose.quat.data(), d->site_xmat + 9 * goal_);
  return pose;
}

double InsertionEnv::goal_distance() const {
  const mjData* d = data();
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double diff = d->site_xpos[3 * tip_ + i] - d->site_xpos[3 * goal_ + i];
    sum += diff * diff;
  }
  return std::sqrt(sum);
}

std::array<double, InsertionEnv::kJoints> InsertionEnv::joint_positions() const {
  std::array<double, kJoints> q{};
  for (int i = 0; i < kJoints; ++i) q[i] = data()->qpos[joints_[i].qpos];
  return q;
}

void InsertionEnv::ActionTowards(std::span<const double> q, std::span<float> action) const {
  for (int i = 0; i < kJoints; ++i) {
    action[i] = static_cast<float>(std::clamp((q[i] - targets_[i]) / max_step_, -1.0, 1.0));
  }
}

double InsertionEnv::AlignmentError() const {
  const double* tool = data()->site_xmat + 9 * tip_;
  const double* goal = data()->site_xmat + 9 * goal_;
  double zz = 0.0;
  double xx = 0.0;
  for (int r = 0; r < 3; ++r) {
    zz += Axis(tool, 2, r) * Axis(goal, 2, r);
    xx += Axis(tool, 0, r) * Axis(goal, 0, r);
  }
  // The clip is symmetric under a half turn about its axis, hence |x·x_goal|.
  return (1.0 - zz) + (kind_ == Kind::kClip ? 1.0 - std::abs(xx) : 0.0);
}

void InsertionEnv::ResetState(Rng& rng) {
  const mjModel* m = model();
  mjData* d = data();
  if (home_key_ >= 0) {
    mj_resetDataKeyframe(m, d, home_key_);
  } else {
    mj_resetData(m, d);
  }
  for (int i = 0; i < kJoints; ++i) {
    const JointRef& j = joints_[i];
    double q = d->qpos[j.qpos] + rng.Uniform(-joint_noise_, joint_noise_);
    if (m->jnt_limited[j.id]) q = std::clamp(q, m->jnt_range[2 * j.id], m->jnt_range[2 * j.id + 1]);
    d->qpos[j.qpos] = q;
    d->qvel[j.dof] = 0.0;
    targets_[i] = q;
    d->ctrl[i] = q;
  }
  for (int k = 0; k < 2; ++k) {
    d->mocap_pos[3 * fixture_mocap_ + k] += rng.Uniform(-goal_noise_, goal_noise_);
  }
  if (goal_yaw_noise_ > 0) {
    // Turn the fixture about the world vertical: q ← rot_z(yaw) ⊗ q.
    const double half = 0.5 * rng.Uniform(-goal_yaw_noise_, goal_yaw_noise_);
    const double turn[4] = {std::cos(half), 0, 0, std::sin(half)};
    double* q = d->mocap_quat + 4 * fixture_mocap_;
    double turned[4];
    mju_mulQuat(turned, turn, q);
    std::copy_n(turned, 4, q);
  }
  mj_forward(m, d);
}

StepResult InsertionEnv::Advance(std::span<const float> action) {
  const mjModel* m = model();
  mjData* d = data();
  for (int i = 0; i < kJoints; ++i) {
    const int id = joints_[i].id;
    const double a = std::clamp(static_cast<double>(action[i]), -1.0, 1.0);
    targets_[i] =
        std::clamp(targets_[i] + a * max_step_, m->jnt_range[2 * id], m->jnt_range[2 * id + 1]);
    d->ctrl[i] = targets_[i];
  }
  StepPhysics();
  mj_kinematics(m, d);  // site poses of the new state, not of the last substep's start
  StepResult result;
  result.success = inserted();
  result.terminated = result.success && terminate_on_success_;
  result.dense_reward = -goal_distance() - 0.05 * AlignmentError() + (result.success ? 1.0 : 0.0);
  result.reward = shaped_ ? result.dense_reward : (result.success ? 1.0 : 0.0);
  return result;
}

void InsertionEnv::Observe(std::span<float> obs) const {
  const mjData* d = data();
  int out = 0;
  for (const JointRef& j : joints_) obs[out++] = static_cast<float>(d->qpos[j.qpos]);
  for (const JointRef& j : joints_) obs[out++] = static_cast<float>(d->qvel[j.dof]);
  const double* tip = d->site_xpos + 3 * tip_;
  const double* goal = d->site_xpos + 3 * goal_;
  for (int i = 0; i < 3; ++i) obs[out++] = static_cast<float>(tip[i]);
  for (int i = 0; i < 3; ++i) obs[out++] = static_cast<float>(tip[i] - goal[i]);
  const double* xmat = d->site_xmat + 9 * tip_;
  for (int c : {0, 2}) {
    for (int r = 0; r < 3; ++r) obs[out++] = static_cast<float>(Axis(xmat, c, r));
  }
}

}  // namespace apprentice::envs
