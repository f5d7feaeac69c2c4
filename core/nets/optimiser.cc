#include "core/nets/optimiser.h"

#include <fmt/format.h>

#include <cmath>

#include "core/common/error.h"
#include "core/nets/serialisation.h"

namespace apprentice::nets {
namespace {

void CheckSame(uint64_t expected_hash, const Layout& expected, const Parameters& p,
               const char* what) {
  if (p.layout().Hash() != expected_hash) {
    CheckLayout(expected, p.layout().ToString(), p.layout().Hash(), p.size(), what);
  }
}

void CheckState(const OptimiserState& s, const char* kind, const Layout& layout,
                std::size_t expected_values) {
  if (s.kind != kind) {
    throw Error(ErrorCode::kLayoutMismatch,
                fmt::format("optimiser state: kind '{}' cannot be loaded into '{}'", s.kind, kind));
  }
  CheckLayout(layout, s.layout, s.layout_hash, static_cast<std::size_t>(layout.size()),
              "optimiser state");
  if (s.values.size() != expected_values || s.step < 0) {
    throw Error(ErrorCode::kLayoutMismatch,
                fmt::format("optimiser state '{}': {} values and step {}, expected {} values", kind,
                            s.values.size(), s.step, expected_values));
  }
}

}  // namespace

Adam::Adam(const Layout& layout, const AdamConfig& config)
    : layout_(layout),
      hash_(layout.Hash()),
      config_(config),
      m_(Vector::Zero(layout.size())),
      v_(Vector::Zero(layout.size())) {}

void Adam::Step(Parameters& p) {
  CheckSame(hash_, layout_, p, "adam");
  ++step_;
  const AdamConfig& c = config_;
  const double t = static_cast<double>(step_);
  const auto bc1 = static_cast<float>(1.0 - std::pow(double{c.beta1}, t));
  const auto bc2_sqrt = static_cast<float>(std::sqrt(1.0 - std::pow(double{c.beta2}, t)));
  const float step_size = c.learning_rate / bc1;
  float* theta = p.value_data();
  const float* grad = p.grad_data();
  // Blocks of 1024 keep m, v, theta and g in L1 across the three statements: one pass over
  // memory instead of three, with Eigen's vectorised sqrt.
  constexpr Eigen::Index kBlock = 1024;
  for (Eigen::Index start = 0; start < m_.size(); start += kBlock) {
    const Eigen::Index n = std::min(kBlock, m_.size() - start);
    Eigen::Map<Eigen::ArrayXf> th(theta + start, n);
    const Eigen::Map<const Eigen::ArrayXf> g(grad + start, n);
    auto m = m_.segment(start, n).array();
    auto v = v_.segment(start, n).array();
    if (c.weight_decay != 0.0f) {
      m = c.beta1 * m + (1.0f - c.beta1) * (g + c.weight_decay * th);
      v = c.beta2 * v + (1.0f - c.beta2) * (g + c.weight_decay * th).square();
    } else {
      m = c.beta1 * m + (1.0f - c.beta1) * g;
      v = c.beta2 * v + (1.0f - c.beta2) * g.square();
    }
    th -= step_size * m / (v.sqrt() / bc2_sqrt + c.epsilon);
  }
}

OptimiserState Adam::SaveState() const {
  OptimiserState s{"adam", layout_.ToString(), hash_, step_, {}};
  s.values.resize(2 * m_.size());
  VectorMap(s.values.data(), m_.size()) = m_;
  VectorMap(s.values.data() + m_.size(), v_.size()) = v_;
  return s;
}

void Adam::LoadState(const OptimiserState& s) {
  CheckState(s, "adam", layout_, 2 * static_cast<std::size_t>(m_.size()));
  m_ = ConstVectorMap(s.values.data(), m_.size());
  v_ = ConstVectorMap(s.values.data() + m_.size(), v_.size());
  step_ = s.step;
}

Sgd::Sgd(const Layout& layout, const SgdConfig& config)
    : layout_(layout), hash_(layout.Hash()), config_(config) {
  if (config.momentum != 0.0f) velocity_.setZero(layout.size());
}

void Sgd::Step(Parameters& p) {
  CheckSame(hash_, layout_, p, "sgd");
  ++step_;
  VectorMap values = p.values();
  const VectorMap grads = p.grads();
  auto theta = values.array();
  const auto g = grads.array() + config_.weight_decay * theta;
  if (config_.momentum != 0.0f) {
    velocity_.array() = config_.momentum * velocity_.array() + g;
    theta -= config_.learning_rate * velocity_.array();
  } else {
    theta -= config_.learning_rate * g;
  }
}

OptimiserState Sgd::SaveState() const {
  return OptimiserState{"sgd", layout_.ToString(), hash_, step_,
                        std::vector<float>(velocity_.data(), velocity_.data() + velocity_.size())};
}

void Sgd::LoadState(const OptimiserState& s) {
  CheckState(s, "sgd", layout_, static_cast<std::size_t>(velocity_.size()));
  velocity_ = ConstVectorMap(s.values.data(), velocity_.size());
  step_ = s.step;
}

float ClipGradNorm(std::initializer_list<Parameters*> params, float max_norm) {
  double sq = 0;
  for (const Parameters* p : params) sq += p->grads().cast<double>().squaredNorm();
  const auto norm = static_cast<float>(std::sqrt(sq));
  if (norm > max_norm) {
    // The 1e-6 matches PyTorch and keeps a zero norm from dividing by zero.
    const float scale = max_norm / (norm + 1e-6f);
    for (Parameters* p : params) p->grads() *= scale;
  }
  return norm;
}

double AddL2Regularisation(Parameters& p, float lambda) {
  p.grads() += lambda * p.values();
  return 0.5 * lambda * p.values().cast<double>().squaredNorm();
}

void PolyakUpdate(const Parameters& online, Parameters& target, float tau) {
  if (online.layout().Hash() != target.layout().Hash()) {
    CheckLayout(target.layout(), online.layout().ToString(), online.layout().Hash(), online.size(),
                "polyak update");
  }
  target.values() = tau * online.values() + (1.0f - tau) * target.values();
}

}  // namespace apprentice::nets
