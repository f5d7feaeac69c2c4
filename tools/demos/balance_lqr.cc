#include "tools/demos/balance_lqr.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "core/common/error.h"
#include "core/envs/mujoco_model.h"
#include "tools/demos/shooting.h"

namespace apprentice::demo_tools {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The discrete algebraic Riccati equation P = Q + AᵀPA − AᵀPB(R + BᵀPB)⁻¹BᵀPA by fixed-point
// iteration; returns K = (R + BᵀPB)⁻¹BᵀPA.
Eigen::MatrixXd SolveDiscreteRiccati(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                     const Eigen::MatrixXd& q, const Eigen::MatrixXd& r) {
  Eigen::MatrixXd p = q;
  for (int iteration = 0; iteration < 100000; ++iteration) {
    const Eigen::MatrixXd btp = b.transpose() * p;
    const Eigen::MatrixXd k = (r + btp * b).ldlt().solve(btp * a);
    Eigen::MatrixXd next = q + a.transpose() * p * (a - b * k);
    next = 0.5 * (next + next.transpose());
    const double change = (next - p).cwiseAbs().maxCoeff();
    p = std::move(next);
    if (!p.allFinite()) break;
    if (change <= 1e-9 * std::max(1.0, p.cwiseAbs().maxCoeff())) {
      const Eigen::MatrixXd btp_final = b.transpose() * p;
      return (r + btp_final * b).ldlt().solve(btp_final * a);
    }
  }
  throw Error(ErrorCode::kInternal, "balance-lqr: the Riccati iteration did not converge");
}

}  // namespace

BalanceLqr::BalanceLqr(const envs::Env& env, const BalanceLqrOptions& options) {
  const std::unique_ptr<envs::Env> copy = env.Clone();  // UnwrapMujoco needs a mutable env
  const envs::MujocoEnv* sim = UnwrapMujoco(*copy);
  if (sim == nullptr || !env.spec().name.starts_with("humanoid")) {
    throw Error(ErrorCode::kInvalidArgument,
                "balance-lqr: task '" + env.spec().name + "' is not a humanoid task");
  }
  const mjModel* m = sim->model();
  const int nv = m->nv;
  const int nu = m->nu;
  if (m->nq < 7 || m->jnt_type[0] != mjJNT_FREE || m->na != 0) {
    throw Error(ErrorCode::kInvalidArgument,
                "balance-lqr: the model's first joint must be free, with no activations");
  }
  const envs::ModelLookup lookup(m, env.spec().name, "of the balance LQR");
  envs::UniqueMjData d(mj_makeData(m));

  // Equilibrium: from qpos0 with the knees bent to knee_angle (qpos0's straight knee lies outside
  // the knee's range, so its limit would push), solve for the root height and the hips' pitch at
  // which the floor carries the weight exactly and the centre of mass is over the feet: the
  // inverse-dynamics root force z and root pitch moment (qfrc_inverse, qvel = qacc = 0) vanish.
  const int hips[] = {lookup.Joint("right_hip_y").qpos, lookup.Joint("left_hip_y").qpos};
  const int knees[] = {lookup.Joint("right_knee").qpos, lookup.Joint("left_knee").qpos};
  auto residual = [&](double offset, double hip) {
    mju_copy(d->qpos, m->qpos0, m->nq);
    d->qpos[2] += offset;
    for (int k : knees) d->qpos[k] = options.knee_angle;
    for (int h : hips) d->qpos[h] = hip;
    mju_zero(d->qvel, nv);
    mju_zero(d->qacc, nv);
    mj_inverse(m, d.get());
    return Eigen::Vector2d(d->qfrc_inverse[2], d->qfrc_inverse[4]);
  };
  // A start in contact: the highest offset on a 1 mm grid at which the floor carries the weight.
  double offset = 0.0;
  for (int i = 50; i >= -300; --i) {
    offset = 1e-3 * i;
    if (residual(offset, 0.0)[0] <= 0.0) break;
  }
  Eigen::Vector2d x(offset, 0.0);
  for (int iteration = 0; iteration < 50; ++iteration) {
    const Eigen::Vector2d f = residual(x[0], x[1]);
    if (f.norm() < 1e-6) break;
    Eigen::Matrix2d jacobian;
    for (int j = 0; j < 2; ++j) {
      Eigen::Vector2d step = x;
      step[j] += 1e-6;
      jacobian.col(j) = (residual(step[0], step[1]) - f) / 1e-6;
    }
    // Damped: halve the Newton step until the residual falls (contact makes it very nonlinear).
    const Eigen::Vector2d newton = jacobian.colPivHouseholderQr().solve(f);
    double scale = 1.0;
    while (scale > 1e-4 &&
           residual(x[0] - scale * newton[0], x[1] - scale * newton[1]).norm() >= f.norm())
      scale *= 0.5;
    x -= scale * newton;
  }
  if (const double norm = residual(x[0], x[1]).norm(); !(norm < 1e-3)) {
    throw Error(ErrorCode::kInternal, "balance-lqr: no standing equilibrium found (residual " +
                                          std::to_string(norm) + ")");
  }
  qpos_eq_.assign(d->qpos, d->qpos + m->nq);
  for (int i = 0; i < nu; ++i) {
    const int joint = m->actuator_trnid[2 * i];
    if (m->actuator_trntype[i] != mjTRN_JOINT || m->jnt_type[joint] != mjJNT_HINGE) {
      throw Error(ErrorCode::kInvalidArgument,
                  "balance-lqr: actuator " + std::to_string(i) + " does not drive a hinge");
    }
    u0_.push_back(d->qfrc_inverse[m->jnt_dofadr[joint]] / m->actuator_gear[6 * i]);
    low_.push_back(m->actuator_ctrlrange[2 * i]);
    high_.push_back(m->actuator_ctrlrange[2 * i + 1]);
  }

  // Linearisation about (qpos_eq, 0, u0) over one physics step, then one env step.
  mju_copy(d->qpos, qpos_eq_.data(), m->nq);
  mju_zero(d->qvel, nv);
  for (int i = 0; i < nu; ++i) d->ctrl[i] = u0_[i];
  mj_forward(m, d.get());
  RowMatrix a_step(2 * nv, 2 * nv), b_step(2 * nv, nu);
  mjd_transitionFD(m, d.get(), 1e-6, 1, a_step.data(), b_step.data(), nullptr, nullptr);
  const int frame_skip = std::max(1, static_cast<int>(std::lround(sim->dt() / m->opt.timestep)));
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(2 * nv, 2 * nv);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(2 * nv, nu);
  for (int s = 0; s < frame_skip; ++s) {
    b += a * b_step;
    a = a_step * a;
  }

  // Cost: COM over the feet, and each hinge near its pose.
  mj_forward(m, d.get());
  RowMatrix jac_com(3, nv), jac_left(3, nv), jac_right(3, nv);
  mj_jacSubtreeCom(m, d.get(), jac_com.data(), 1);
  mj_jacBodyCom(m, d.get(), jac_left.data(), nullptr, lookup.Body("left_foot"));
  mj_jacBodyCom(m, d.get(), jac_right.data(), nullptr, lookup.Body("right_foot"));
  const Eigen::MatrixXd jac_balance = (jac_com - 0.5 * (jac_left + jac_right)).topRows(2);
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(2 * nv, 2 * nv);
  q.topLeftCorner(nv, nv) = options.balance_cost * jac_balance.transpose() * jac_balance;
  for (int j = 1; j < m->njnt; ++j) {
    const std::string name = mj_id2name(m, mjOBJ_JOINT, j) ? mj_id2name(m, mjOBJ_JOINT, j) : "";
    const bool arm =
        name.find("shoulder") != std::string::npos || name.find("elbow") != std::string::npos;
    q(m->jnt_dofadr[j], m->jnt_dofadr[j]) += arm ? options.arm_cost : options.joint_cost;
  }
  const Eigen::MatrixXd r = options.control_cost * Eigen::MatrixXd::Identity(nu, nu);
  gain_ = SolveDiscreteRiccati(a, b, q, r);
  dx_.resize(2 * nv);
  u_.resize(nu);
}

void BalanceLqr::Act(envs::Env& env, std::span<const float>, std::span<float> action) {
  const envs::MujocoEnv* sim = UnwrapMujoco(env);
  const mjModel* m = sim->model();
  const mjData* d = sim->data();
  const int nv = m->nv;
  mj_differentiatePos(m, dx_.data(), 1.0, qpos_eq_.data(), d->qpos);
  for (int i = 0; i < nv; ++i) dx_[nv + i] = d->qvel[i];
  u_.noalias() = -gain_ * dx_;
  for (size_t i = 0; i < u0_.size(); ++i) {
    action[i] = static_cast<float>(
        std::clamp(u0_[i] + u_[static_cast<Eigen::Index>(i)], low_[i], high_[i]));
  }
}

}  // namespace apprentice::demo_tools
