// The matrix types of apprentice::nets. Everything is float32 and column-major with the BATCH
// AS COLUMNS: a batch of B observations of dimension n is an n x B matrix, one sample per column.
// A dense layer is then Y = W X + b (W is out x in), so forward and backward passes are single
// large GEMMs (W X, dY X^T, W^T dY) that Eigen hands to BLAS (EIGEN_USE_BLAS, OpenBLAS).
#pragma once

#include <Eigen/Core>

namespace apprentice::nets {

using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor>;
using Vector = Eigen::VectorXf;
using RowVector = Eigen::Matrix<float, 1, Eigen::Dynamic>;  // one value per sample of a batch
using MatrixMap = Eigen::Map<Matrix>;
using ConstMatrixMap = Eigen::Map<const Matrix>;
using VectorMap = Eigen::Map<Vector>;
using ConstVectorMap = Eigen::Map<const Vector>;
using ConstRowVectorMap = Eigen::Map<const RowVector>;  // a 1 x B network output, in place
// Inputs: a Matrix, a Map or a block of columns binds without copying.
using MatrixRef = Eigen::Ref<const Matrix>;
using RowVectorRef = Eigen::Ref<const RowVector>;

}  // namespace apprentice::nets
