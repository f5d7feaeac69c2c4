#include "core/nets/mlp.h"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "core/common/error.h"

namespace apprentice::nets {

Mlp::Mlp(const MlpSpec& spec, std::string_view prefix, Layout& layout) : spec_(spec) {
  if (spec.input <= 0 || spec.output <= 0) {
    throw Error(ErrorCode::kInvalidArgument,
                fmt::format("mlp '{}': input {} and output {} must be positive", prefix, spec.input,
                            spec.output));
  }
  std::vector<int> widths{spec.input};
  widths.insert(widths.end(), spec.hidden.begin(), spec.hidden.end());
  widths.push_back(spec.output);
  for (std::size_t l = 0; l + 1 < widths.size(); ++l) {
    Layer layer;
    layer.in = widths[l];
    layer.out = widths[l + 1];
    layer.weight = layout.Add(fmt::format("{}l{}.w", prefix, l), layer.out, layer.in);
    layer.bias = layout.Add(fmt::format("{}l{}.b", prefix, l), layer.out, 1);
    layer.weight_offset = layout.tensor(layer.weight).offset;
    layer.bias_offset = layout.tensor(layer.bias).offset;
    layer.activation = l + 2 == widths.size() ? spec.output_activation : spec.hidden_activation;
    layers_.push_back(layer);
  }
  acts_.resize(layers_.size() + 1);
  deltas_.resize(layers_.size() + 1);
  tangents_.resize(layers_.size() + 1);
}

void Mlp::Init(Parameters& p, std::mt19937_64& rng, float output_scale) const {
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const Layer& layer = layers_[l];
    float bound = 1.0f / std::sqrt(static_cast<float>(layer.in));
    if (l + 1 == layers_.size()) bound *= output_scale;
    std::uniform_real_distribution<float> u(-bound, bound);
    MatrixMap w = p.tensor(layer.weight);
    MatrixMap b = p.tensor(layer.bias);
    for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = u(rng);
    for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = u(rng);
  }
}

Matrix& Mlp::input(int batch) {
  acts_[0].resize(spec_.input, batch);
  return acts_[0];
}

const Matrix& Mlp::Forward(const Parameters& p, const MatrixRef& x) {
  if (x.rows() != spec_.input) {
    throw Error(ErrorCode::kInvalidArgument,
                fmt::format("mlp: input has {} rows, expected {}", x.rows(), spec_.input));
  }
  input(static_cast<int>(x.cols())) = x;
  return Forward(p);
}

const Matrix& Mlp::Forward(const Parameters& p) {
  const Eigen::Index batch = acts_[0].cols();
  const float* values = p.value_data();
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const Layer& layer = layers_[l];
    ConstMatrixMap w(values + layer.weight_offset, layer.out, layer.in);
    ConstVectorMap b(values + layer.bias_offset, layer.out);
    Matrix& z = acts_[l + 1];
    z.resize(layer.out, batch);
    // Bias first, then the GEMM accumulates onto it (BLAS beta = 1): no separate bias pass.
    for (Eigen::Index j = 0; j < batch; ++j) z.col(j) = b;  // replicate() is not vectorised
    z.noalias() += w * acts_[l];
    ApplyActivation(layer.activation, z);
  }
  return acts_.back();
}

const Matrix& Mlp::Backward(const Parameters& p, const MatrixRef& dy, GradMode mode, float* grads) {
  const Eigen::Index batch = acts_[0].cols();
  if (dy.rows() != spec_.output || dy.cols() != batch) {
    throw Error(ErrorCode::kInvalidArgument,
                fmt::format("mlp: output gradient is {}x{}, expected {}x{}", dy.rows(), dy.cols(),
                            spec_.output, batch));
  }
  const bool param_grads = mode != GradMode::kInputOnly;
  const bool input_grad = mode != GradMode::kParams;
  const float* values = p.value_data();
  const int last = num_layers() - 1;
  deltas_[last + 1] = dy;
  ActivationBackward(layers_[last].activation, acts_[last + 1], deltas_[last + 1]);
  for (int l = last; l >= 0; --l) {
    const Layer& layer = layers_[l];
    const Matrix& delta = deltas_[l + 1];
    if (param_grads) {
      MatrixMap dw(grads + layer.weight_offset, layer.out, layer.in);
      VectorMap db(grads + layer.bias_offset, layer.out);
      dw.noalias() += delta * acts_[l].transpose();
      db += delta.rowwise().sum();
    }
    ConstMatrixMap w(values + layer.weight_offset, layer.out, layer.in);
    if (l > 0) {
      deltas_[l].noalias() = w.transpose() * delta;
      ActivationBackward(layers_[l - 1].activation, acts_[l], deltas_[l]);
    } else if (input_grad) {
      dinput_.noalias() = w.transpose() * delta;
    }
  }
  return input_grad ? dinput_ : empty_;
}

const Matrix& Mlp::Jvp(const Parameters& p, const float* tangent) {
  const Eigen::Index batch = acts_[0].cols();
  const float* values = p.value_data();
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const Layer& layer = layers_[l];
    ConstMatrixMap vw(tangent + layer.weight_offset, layer.out, layer.in);
    ConstVectorMap vb(tangent + layer.bias_offset, layer.out);
    Matrix& t = tangents_[l + 1];
    t.resize(layer.out, batch);
    for (Eigen::Index j = 0; j < batch; ++j) t.col(j) = vb;
    t.noalias() += vw * acts_[l];
    if (l > 0) {  // the input does not depend on the parameters: its tangent is zero
      ConstMatrixMap w(values + layer.weight_offset, layer.out, layer.in);
      t.noalias() += w * tangents_[l];
    }
    ActivationBackward(layer.activation, acts_[l + 1], t);
  }
  return tangents_.back();
}

double Mlp::ForwardFlops(int batch) const {
  double flops = 0;
  for (const Layer& layer : layers_) flops += 2.0 * layer.out * layer.in * batch;
  return flops;
}

double Mlp::BackwardFlops(int batch, GradMode mode) const {
  double flops = 0;
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const double gemm = 2.0 * layers_[l].out * layers_[l].in * batch;
    if (mode != GradMode::kInputOnly) flops += gemm;
    if (l > 0 || mode != GradMode::kParams) flops += gemm;
  }
  return flops;
}

}  // namespace apprentice::nets
