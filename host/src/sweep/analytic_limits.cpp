#include "sweep/analytic_limits.hpp"

#include <limits>

namespace obsctl::sweep {

Eigen::MatrixXd nullSpaceBasis(const Eigen::MatrixXd& m) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m, Eigen::ComputeFullV);
  const Eigen::VectorXd& s = svd.singularValues();
  const double tol = std::max(m.rows(), m.cols()) * (s.size() > 0 ? s(0) : 0.0) * std::numeric_limits<double>::epsilon();
  Eigen::Index rank = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (s(i) > tol) ++rank;
  return svd.matrixV().rightCols(m.cols() - rank);
}

double smallestSingularValueOn(const Eigen::MatrixXd& a, const Eigen::MatrixXd& basis) {
  if (basis.cols() == 0) return std::numeric_limits<double>::infinity();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a * basis);
  return svd.singularValues().minCoeff();
}

AnalyticLimits analyticLimits(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C) {
  return {smallestSingularValueOn(A, nullSpaceBasis(C)),
          smallestSingularValueOn(A.transpose(), nullSpaceBasis(B.transpose()))};
}

double lipschitzConstant(const Spec& spec, const Polytope& poly) {
  double best = 0.0;
  for (int mask = 0; mask < poly.fVertexCount(); ++mask) {
    const Eigen::MatrixXd jacobian = poly.vertexA(static_cast<unsigned>(mask)) - spec.A;
    best = std::max(best, jacobian.operatorNorm());
  }
  return best;
}

}  // namespace obsctl::sweep
