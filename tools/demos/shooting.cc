#include "tools/demos/shooting.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/error.h"
#include "core/envs/inverted_double_pendulum.h"
#include "core/envs/inverted_pendulum.h"
#include "core/envs/reacher.h"
#include "core/envs/sparse_reward.h"

namespace apprentice::demo_tools {
namespace {

constexpr int kStageExtra[] = {4, 8, 1};  // residuals per stage besides controls, by Kind

struct RolloutFunctor {
  ShootingDemonstrator* self;
  bool operator()(double const* const* parameters, double* residuals) const {
    self->Residuals(parameters[0], residuals);
    return true;
  }
};

}  // namespace

envs::MujocoEnv* UnwrapMujoco(envs::Env& env) {
  envs::Env* e = &env;
  if (auto* sparse = dynamic_cast<envs::SparseRewardEnv*>(e)) e = &sparse->inner();
  return dynamic_cast<envs::MujocoEnv*>(e);
}

ShootingDemonstrator::ShootingDemonstrator(const envs::Env& env, const ShootingOptions& options)
    : options_(options) {
  envs::MujocoEnv* inner = UnwrapMujoco(const_cast<envs::Env&>(env));
  if (dynamic_cast<envs::InvertedDoublePendulum*>(inner)) {
    kind_ = Kind::kDoublePendulum;
  } else if (dynamic_cast<envs::InvertedPendulum*>(inner)) {
    kind_ = Kind::kPendulum;
  } else if (dynamic_cast<envs::Reacher*>(inner)) {
    kind_ = Kind::kReacher;
  } else {
    throw Error(ErrorCode::kInvalidArgument,
                "shooting demonstrator: task '" + env.spec().name +
                    "' is not inverted-pendulum, inverted-double-pendulum or reacher (or a sparse variant)");
  }
  const int default_horizon[] = {30, 16, 12}, default_knot[] = {3, 2, 2};
  horizon_ = options_.horizon > 0 ? options_.horizon : default_horizon[static_cast<int>(kind_)];
  knot_steps_ = options_.knot_steps > 0 ? options_.knot_steps : default_knot[static_cast<int>(kind_)];
  knots_ = (horizon_ + knot_steps_ - 1) / knot_steps_;
  if (options_.max_iterations <= 0)
    throw Error(ErrorCode::kInvalidArgument, "shooting demonstrator: max_iterations must be positive");
  act_dim_ = env.spec().act_dim;
  low_ = env.spec().act_low;
  high_ = env.spec().act_high;
  sim_owner_ = inner->Clone();
  sim_ = dynamic_cast<envs::MujocoEnv*>(sim_owner_.get());
  tip_site_ = mj_name2id(sim_->model(), mjOBJ_SITE, "tip");
  fingertip_body_ = mj_name2id(sim_->model(), mjOBJ_BODY, "fingertip");
  target_body_ = mj_name2id(sim_->model(), mjOBJ_BODY, "target");
  if (kind_ == Kind::kReacher && (fingertip_body_ < 0 || target_body_ < 0))
    throw Error(ErrorCode::kModel, "shooting demonstrator: reacher model lacks body 'fingertip' or 'target'");
  if (kind_ == Kind::kDoublePendulum && tip_site_ < 0)
    throw Error(ErrorCode::kModel, "shooting demonstrator: double pendulum model has no site 'tip'");
  start_.reset(mj_makeData(sim_->model()));
  scratch_.reset(mj_makeData(sim_->model()));
  plan_.assign(static_cast<size_t>(knots_) * act_dim_, 0.0);
}

ShootingDemonstrator::~ShootingDemonstrator() = default;

int ShootingDemonstrator::num_residuals() const {
  return horizon_ * (kStageExtra[static_cast<int>(kind_)] + act_dim_);
}

double ShootingDemonstrator::Control(const double* knots, int t, int i) const {
  // Piecewise linear through knots at steps 0, knot_steps, 2·knot_steps, ...; flat after the last.
  const double k = static_cast<double>(t) / knot_steps_;
  const int k0 = std::min(static_cast<int>(k), knots_ - 1);
  const int k1 = std::min(k0 + 1, knots_ - 1);
  const double w = std::min(k - k0, 1.0);
  return (1 - w) * knots[k0 * act_dim_ + i] + w * knots[k1 * act_dim_ + i];
}

void ShootingDemonstrator::Residuals(const double* u, double* residuals) {
  const mjModel* m = sim_->model();
  mjData* d = scratch_.get();
  mj_copyData(d, m, start_.get());
  const double sqrt_rho = std::sqrt(options_.control_cost);
  const int extra = kStageExtra[static_cast<int>(kind_)];
  double* r = residuals;
  for (int t = 0; t < horizon_; ++t, r += extra + act_dim_) {
    for (int i = 0; i < act_dim_; ++i) {
      const double a = std::clamp(Control(u, t, i), static_cast<double>(low_[i]), static_cast<double>(high_[i]));
      r[extra + i] = (kind_ == Kind::kReacher ? 1.0 : sqrt_rho) * a;
      d->ctrl[i] = static_cast<float>(a);  // the env's actions are floats
    }
    for (int s = 0; s < sim_->frame_skip(); ++s) mj_step(m, d);
    switch (kind_) {
      case Kind::kDoublePendulum: {
        // 10 − r = 0.01 x_tip² + (z_tip − 2)² + 1e-3 θ̇1² + 5e-3 θ̇2² while alive: the dense
        // reward's shortfall as a sum of squares (its alive bonus is carried by the angle terms).
        const double x = d->site_xpos[3 * tip_site_], z = d->site_xpos[3 * tip_site_ + 2];
        r[0] = 0.1 * x;
        r[1] = z - 2.0;
        r[2] = std::sqrt(1e-3) * d->qvel[1];
        r[3] = std::sqrt(5e-3) * d->qvel[2];
        // The rail ends at ±1 m, further than the horizon sees coming: keep the cart central.
        r[4] = options_.rail_weight * d->qpos[0];
        r[5] = options_.cart_velocity_weight * d->qvel[0];
        // The reward is nearly flat until the poles have fallen (tip height changes by mm for a
        // 0.1 rad lean), so the stage also has the lean itself: both poles' absolute angles.
        r[6] = options_.angle_weight * d->qpos[1];
        r[7] = options_.angle_weight * (d->qpos[1] + d->qpos[2]);
        break;
      }
      case Kind::kReacher: {
        // −r = ‖tip − target‖ + ‖a‖²: √distance squared is the distance; ‖a‖² is the control
        // residual above (weight 1: the reward's own).
        const double dx = d->xpos[3 * fingertip_body_] - d->xpos[3 * target_body_];
        const double dy = d->xpos[3 * fingertip_body_ + 1] - d->xpos[3 * target_body_ + 1];
        r[0] = std::sqrt(std::hypot(dx, dy) + 1e-9);
        break;
      }
      case Kind::kPendulum:  // the alive reward's smooth surrogate: angle over its 0.2 rad bound
        r[0] = d->qpos[1] / 0.2;
        r[1] = 0.1 * d->qvel[1];
        r[2] = options_.rail_weight * d->qpos[0];
        r[3] = options_.cart_velocity_weight * d->qvel[0];
        break;
    }
  }
}

void ShootingDemonstrator::BeginEpisode(envs::Env& env, std::span<const float> obs) {
  (void)env;
  (void)obs;
  std::fill(plan_.begin(), plan_.end(), 0.0);
}

void ShootingDemonstrator::Act(envs::Env& env, std::span<const float> obs, std::span<float> action) {
  (void)obs;
  envs::MujocoEnv* real = UnwrapMujoco(env);
  mj_copyData(start_.get(), sim_->model(), real->data());
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  // The env takes float actions: a step far above float resolution keeps the differences clean.
  ceres::NumericDiffOptions diff;
  diff.relative_step_size = 1e-4;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<RolloutFunctor, ceres::FORWARD>(
      new RolloutFunctor{this}, ceres::TAKE_OWNERSHIP, diff);
  cost->AddParameterBlock(static_cast<int>(plan_.size()));
  cost->SetNumResiduals(num_residuals());
  problem.AddResidualBlock(cost, nullptr, plan_.data());
  for (int t = 0; t < knots_; ++t) {
    for (int i = 0; i < act_dim_; ++i) {
      problem.SetParameterLowerBound(plan_.data(), t * act_dim_ + i, low_[i]);
      problem.SetParameterUpperBound(plan_.data(), t * act_dim_ + i, high_[i]);
    }
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options_.max_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  for (int i = 0; i < act_dim_; ++i) action[i] = static_cast<float>(plan_[i]);
  // Warm start: the plan one step later (knot k takes the old plan's control at step
  // k·knot_steps + 1).
  const std::vector<double> old = plan_;
  for (int k = 0; k < knots_; ++k) {
    for (int i = 0; i < act_dim_; ++i) plan_[k * act_dim_ + i] = Control(old.data(), k * knot_steps_ + 1, i);
  }
}

}  // namespace apprentice::demo_tools
