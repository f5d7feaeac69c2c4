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

constexpr int kStageExtra[] = {3, 1, 1};  // residuals per stage besides controls, by Kind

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
  const int defaults[] = {10, 12, 8};
  horizon_ = options_.horizon > 0 ? options_.horizon : defaults[static_cast<int>(kind_)];
  if (options_.max_iterations <= 0)
    throw Error(ErrorCode::kInvalidArgument, "shooting demonstrator: max_iterations must be positive");
  act_dim_ = env.spec().act_dim;
  low_ = env.spec().act_low;
  high_ = env.spec().act_high;
  sim_owner_ = inner->Clone();
  sim_ = dynamic_cast<envs::MujocoEnv*>(sim_owner_.get());
  qpos_.resize(sim_->model()->nq);
  qvel_.resize(sim_->model()->nv);
  plan_.assign(static_cast<size_t>(horizon_) * act_dim_, 0.0);
  obs_.resize(sim_->spec().obs_dim);
  step_action_.resize(act_dim_);
}

ShootingDemonstrator::~ShootingDemonstrator() = default;

int ShootingDemonstrator::num_residuals() const {
  return horizon_ * (kStageExtra[static_cast<int>(kind_)] + act_dim_);
}

void ShootingDemonstrator::Residuals(const double* u, double* residuals) {
  sim_->Reset(0, obs_);
  sim_->SetState(qpos_, qvel_);
  const double sqrt_rho = std::sqrt(options_.control_cost);
  const int extra = kStageExtra[static_cast<int>(kind_)];
  // alive: the rollout has not terminated; stepping: the clone may still be stepped (a time-limit
  // truncation inside the horizon ends the rollout without a penalty).
  bool alive = true, stepping = true;
  double* r = residuals;
  for (int t = 0; t < horizon_; ++t, r += extra + act_dim_) {
    const double* ut = u + static_cast<size_t>(t) * act_dim_;
    for (int i = 0; i < act_dim_; ++i) r[extra + i] = sqrt_rho * ut[i];
    if (!stepping) {
      const double dead_shortfall[] = {2.0, 10.0, 0.0};
      std::fill_n(r, extra, 0.0);
      if (!alive) r[0] = dead_shortfall[static_cast<int>(kind_)];
      continue;
    }
    for (int i = 0; i < act_dim_; ++i) step_action_[i] = static_cast<float>(ut[i]);
    const envs::StepResult step = sim_->Step(step_action_, obs_);
    alive = !step.terminated;
    stepping = !step.terminated && !step.truncated;
    switch (kind_) {
      case Kind::kDoublePendulum:  // dense reward ≤ 10 (10 while alive minus penalties)
        r[0] = 10.0 - step.dense_reward;
        break;
      case Kind::kReacher:  // dense reward −‖tip − target‖ − ‖a‖² ≤ 0
        r[0] = -step.dense_reward;
        break;
      case Kind::kPendulum:  // obs = [slider, hinge, slider velocity, hinge velocity]
        if (!alive) {
          r[0] = 2.0, r[1] = 0.0, r[2] = 0.0;
        } else {
          r[0] = obs_[1] / 0.2;
          r[1] = 0.05 * obs_[3];
          r[2] = 0.05 * obs_[0];
        }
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
  std::copy_n(real->data()->qpos, qpos_.size(), qpos_.begin());
  std::copy_n(real->data()->qvel, qvel_.size(), qvel_.begin());
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  auto* cost = new ceres::DynamicNumericDiffCostFunction<RolloutFunctor, ceres::CENTRAL>(
      new RolloutFunctor{this});
  cost->AddParameterBlock(static_cast<int>(plan_.size()));
  cost->SetNumResiduals(num_residuals());
  problem.AddResidualBlock(cost, nullptr, plan_.data());
  for (int t = 0; t < horizon_; ++t) {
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
  // Warm start: shift the plan by one step, repeating the last control.
  std::rotate(plan_.begin(), plan_.begin() + act_dim_, plan_.end());
  std::copy_n(plan_.end() - 2 * act_dim_, act_dim_, plan_.end() - act_dim_);
}

}  // namespace apprentice::demo_tools
