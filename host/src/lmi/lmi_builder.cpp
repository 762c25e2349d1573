#include "lmi/lmi_builder.hpp"

#include <stdexcept>

namespace obsctl::lmi {

SymmetricVar Variables::symmetric(int n) {
  const SymmetricVar v{count_, n};
  count_ += n * (n + 1) / 2;
  return v;
}

MatrixVar Variables::matrix(int rows, int cols) {
  const MatrixVar v{count_, rows, cols};
  count_ += rows * cols;
  return v;
}

ScalarVar Variables::scalar() { return ScalarVar{count_++}; }

Eigen::MatrixXd Variables::value(const Eigen::VectorXd& y, SymmetricVar v) {
  Eigen::MatrixXd out(v.n, v.n);
  int k = v.offset;
  for (int c = 0; c < v.n; ++c)
    for (int r = 0; r <= c; ++r) out(r, c) = out(c, r) = y(k++);
  return out;
}

Eigen::MatrixXd Variables::value(const Eigen::VectorXd& y, MatrixVar v) {
  Eigen::MatrixXd out(v.rows, v.cols);
  int k = v.offset;
  for (int c = 0; c < v.cols; ++c)
    for (int r = 0; r < v.rows; ++r) out(r, c) = y(k++);
  return out;
}

void LmiBuilder::requireNegativeDefinite(const AffineMatrix& g, double eps) { add(g, -1.0, eps); }
void LmiBuilder::requirePositiveDefinite(const AffineMatrix& g, double eps) { add(g, 1.0, eps); }

// The solver wants F(y) >= 0: for sign * G(y) >= eps I that is F = sign * G - eps I.
void LmiBuilder::add(const AffineMatrix& g, double sign, double eps) {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(numVariables_);
  const Eigen::MatrixXd g0 = g(y);
  if (g0.rows() != g0.cols() || g0.rows() == 0) throw std::logic_error("LMI block must be square and non-empty");
  solver::LmiBlock block;
  block.size = static_cast<int>(g0.rows());
  block.constant = sign * 0.5 * (g0 + g0.transpose()) - eps * Eigen::MatrixXd::Identity(block.size, block.size);
  for (int i = 0; i < numVariables_; ++i) {
    y(i) = 1.0;
    const Eigen::MatrixXd gi = g(y) - g0;
    y(i) = 0.0;
    const Eigen::MatrixXd fi = sign * 0.5 * (gi + gi.transpose());
    if ((fi.array() != 0.0).any()) block.coefficients.emplace_back(i, fi.sparseView());
  }
  problem_.blocks.push_back(std::move(block));
  problem_.numVariables = numVariables_;
}

void LmiBuilder::minimise(const AffineScalar& objective) {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(numVariables_);
  const double c0 = objective(y);
  problem_.objective = Eigen::VectorXd::Zero(numVariables_);
  for (int i = 0; i < numVariables_; ++i) {
    y(i) = 1.0;
    problem_.objective(i) = objective(y) - c0;
    y(i) = 0.0;
  }
  problem_.numVariables = numVariables_;
}

}  // namespace obsctl::lmi
