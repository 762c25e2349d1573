#include "synth/cost_weight.hpp"

namespace obsctl::synth {

CostWeight makeCostWeight(const DesignSettings& design) {
  const Eigen::Index n = design.Q.rows();
  const Eigen::Index m = design.R.rows();
  CostWeight w;
  w.M.resize(n + m, n + m);
  w.M << design.Q, design.S, design.S.transpose(), design.R;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(w.M);
  w.minEigenvalue = eig.eigenvalues().minCoeff();
  w.indefinite = w.minEigenvalue < 0.0;
  if (!w.indefinite) {
    w.Mplus = w.M;
    return w;
  }
  const Eigen::VectorXd clipped = eig.eigenvalues().cwiseMax(0.0);
  // The shift dominates the rounding of V diag V^T, so M+ - M is positive definite in
  // exact arithmetic; it costs a relative 1e-9 of conservatism.
  const double shift = 1e-9 * eig.eigenvalues().cwiseAbs().maxCoeff();
  w.Mplus = eig.eigenvectors() * clipped.asDiagonal() * eig.eigenvectors().transpose();
  w.Mplus = 0.5 * (w.Mplus + w.Mplus.transpose()) + shift * Eigen::MatrixXd::Identity(n + m, n + m);
  return w;
}

Eigen::MatrixXd CostWeight::factor() const {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Mplus);
  const double floor = 1e-14 * std::max(1.0, eig.eigenvalues().cwiseAbs().maxCoeff());
  Eigen::MatrixXd rows(0, Mplus.cols());
  for (Eigen::Index k = 0; k < eig.eigenvalues().size(); ++k) {
    const double lambda = eig.eigenvalues()(k);
    if (lambda <= floor) continue;
    rows.conservativeResize(rows.rows() + 1, Eigen::NoChange);
    rows.row(rows.rows() - 1) = std::sqrt(lambda) * eig.eigenvectors().col(k).transpose();
  }
  return rows;
}

}  // namespace obsctl::synth
