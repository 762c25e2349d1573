// The classical baselines' analytic limit computed the tests' own way, sharing nothing with
// sweep/analytic_limits.cpp (which takes an orthonormal SVD basis).
#pragma once

#include <Eigen/Dense>
#include <cmath>

namespace obsctl::sweep::test {

// min over v in ker(M), v != 0, of ||A v|| / ||v||, with any basis K of ker(M):
// the smallest generalised eigenvalue of (K^T A^T A K, K^T K), square-rooted.
inline double independentLimit(const Eigen::MatrixXd& a, const Eigen::MatrixXd& m) {
  const Eigen::MatrixXd k = Eigen::FullPivLU<Eigen::MatrixXd>(m).kernel();
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ges(k.transpose() * a.transpose() * a * k,
                                                                      k.transpose() * k);
  return std::sqrt(ges.eigenvalues().minCoeff());
}

}  // namespace obsctl::sweep::test
