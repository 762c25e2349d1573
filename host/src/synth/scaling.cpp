#include "synth/scaling.hpp"

#include <cmath>

namespace obsctl::synth {
namespace {

double powerOfTwo(double v) { return std::exp2(std::round(std::log2(v))); }

// |A| with each varying entry at its largest magnitude: the matrix whose conditioning
// the solver sees at the worst vertex.
Eigen::MatrixXd magnitude(const Polytope& poly) {
  Eigen::MatrixXd a = poly.A.cwiseAbs();
  for (const auto& c : poly.fCoords)
    a(c.row, c.col) = std::max(std::abs(poly.A(c.row, c.col) + c.lo), std::abs(poly.A(c.row, c.col) + c.hi));
  return a;
}

}  // namespace

bool Scaling::isIdentity() const { return tau == 1.0 && (d.array() == 1.0).all(); }

double Scaling::spread(const Polytope& poly) {
  const Eigen::MatrixXd a = magnitude(poly);
  double lo = std::numeric_limits<double>::infinity();
  double hi = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    const double v = a(i);
    if (v == 0.0) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return hi > 0.0 ? hi / lo : 1.0;
}

// Osborne's balancing (as in LAPACK's gebal): equalise row and column norms of D^-1 |A| D,
// then pick tau so that the scaled matrix has entries of order one.
Scaling Scaling::balance(const Polytope& poly) {
  const Eigen::MatrixXd a = magnitude(poly);
  const Eigen::Index n = a.rows();
  Scaling s;
  s.d = Eigen::VectorXd::Ones(n);
  for (int sweep = 0; sweep < 40; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      double row = 0.0;
      double col = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        row += a(i, j) * s.d(j) / s.d(i);
        col += a(j, i) * s.d(i) / s.d(j);
      }
      if (row == 0.0 || col == 0.0) continue;
      const double f = powerOfTwo(std::sqrt(row / col));
      if (f != 1.0) {
        s.d(i) *= f;
        changed = true;
      }
    }
    if (!changed) break;
  }
  Eigen::MatrixXd scaled(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) scaled(i, j) = a(i, j) * s.d(j) / s.d(i);
  const double norm = scaled.maxCoeff();
  s.tau = norm > 1.0 ? powerOfTwo(1.0 / norm) : 1.0;
  return s;
}

DesignData Scaling::apply(const DesignData& o) const {
  const Eigen::Index n = d.size();
  const Eigen::Index m = o.poly.B.cols();
  const Eigen::MatrixXd D = d.asDiagonal();
  const Eigen::MatrixXd Dinv = d.cwiseInverse().asDiagonal();
  DesignData s = o;
  s.poly.A = tau * Dinv * o.poly.A * D;
  s.poly.B = tau * Dinv * o.poly.B;
  s.poly.C = o.poly.C * D;
  for (auto& c : s.poly.fCoords) {
    const double k = tau * d(c.col) / d(c.row);
    c.lo *= k;
    c.hi *= k;
  }
  for (auto& c : s.poly.gCoords) {
    c.lo *= d(c.col);
    c.hi *= d(c.col);
  }
  // J = int z^T M z dt with z = diag(D, I) zs and dt = tau dts.
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(n + m, n + m);
  T.topLeftCorner(n, n) = D;
  s.Mplus = tau * T.transpose() * o.Mplus * T;
  s.x0 = Dinv * o.x0;
  s.e0 = Dinv * o.e0;
  s.mu = o.mu * tau;
  s.metric = tau * d.cwiseProduct(d).cwiseProduct(o.metric.size() ? o.metric : Eigen::VectorXd::Ones(n));
  // ||K|| <= ||Ks|| / min(d) and ||L|| <= max(d) ||Ls|| / tau: bounds that imply the
  // user's bounds in the original coordinates.
  s.maxGainK = o.maxGainK * d.minCoeff();
  s.maxGainL = o.maxGainL * tau / d.maxCoeff();
  return s;
}

Eigen::MatrixXd Scaling::gainKBack(const Eigen::MatrixXd& ks) const { return ks * d.cwiseInverse().asDiagonal(); }
Eigen::MatrixXd Scaling::gainLBack(const Eigen::MatrixXd& ls) const { return d.asDiagonal() * ls / tau; }
Eigen::MatrixXd Scaling::lyapunovBack(const Eigen::MatrixXd& ps) const {
  const Eigen::MatrixXd Dinv = d.cwiseInverse().asDiagonal();
  return Dinv * ps * Dinv;
}
Eigen::MatrixXd Scaling::gainKForward(const Eigen::MatrixXd& k) const { return k * d.asDiagonal(); }
Eigen::MatrixXd Scaling::gainLForward(const Eigen::MatrixXd& l) const { return tau * d.cwiseInverse().asDiagonal() * l; }

}  // namespace obsctl::synth
