#include "sampled/discrete_certificate.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "verify/vertex_check.hpp"

namespace obsctl::sampled {
namespace {

using Q = RationalMatrix;
using MatrixL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

// The largest generalized eigenvalue of (Ad^T P Ad, P), in long double: an estimate only.
long double decreaseEstimate(const Q& P, const Q& step) {
  const MatrixL p = P.toLongDouble();
  const MatrixL a = step.toLongDouble();
  const Eigen::LLT<MatrixL> llt(p);
  if (llt.info() != Eigen::Success) return std::numeric_limits<long double>::quiet_NaN();
  const MatrixL l = llt.matrixL();
  // L^-1 A^T P A L^-T has the same eigenvalues as P^-1 A^T P A.
  const MatrixL x = llt.matrixL().solve(a.transpose() * p * a);
  const MatrixL m = l.triangularView<Eigen::Lower>().solve(x.transpose());
  const Eigen::SelfAdjointEigenSolver<MatrixL> es(0.5L * (m + m.transpose()), Eigen::EigenvaluesOnly);
  return es.info() == Eigen::Success ? es.eigenvalues().maxCoeff() : std::numeric_limits<long double>::quiet_NaN();
}

}  // namespace

RationalMatrix schurBlock(const DiscreteLoop& loop, const RationalMatrix& P, std::size_t v) {
  const int N = loop.dimension;
  const Q& step = loop.vertices.at(v).step;
  const Q pa = P * step;
  Q s(2 * N, 2 * N);
  s.setBlock(0, 0, P - loop.costWeight);
  s.setBlock(0, N, pa.transpose());
  s.setBlock(N, 0, pa);
  s.setBlock(N, N, P);
  return s;
}

RationalMatrix decreaseBlock(const DiscreteLoop& loop, const RationalMatrix& P, std::size_t v) {
  const Q& step = loop.vertices.at(v).step;
  return (1 / loop.h) * (step.transpose() * P * step - P + loop.costWeight);
}

bool provenDiscrete(const DiscreteLoop& loop, const Eigen::MatrixXd& P, double required) {
  if (P.rows() != loop.dimension || P.cols() != loop.dimension || !(P.array() == P.transpose().array()).all()) return false;
  if (loop.vertices.empty()) return false;
  const Q p = Q::fromDouble(P);
  // The Schur form's blocks are not checked one by one: with P > 0 (its lower right block),
  // S_v > 0 exactly when its Schur complement P - W - Ad^T P Ad = -h D_v is, i.e. D_v < 0,
  // which -D_v - m I > 0 below proves for m >= 0. So P > 0 once and D_v at every vertex
  // prove the same claim as S_v and D_v at every vertex.
  const bool schurByComplement = required >= 0.0 && loop.h > 0;
  if (schurByComplement && !verify::isPositiveDefinite(p)) return false;
  for (std::size_t v = 0; v < loop.vertices.size(); ++v) {
    if (!schurByComplement && !verify::isPositiveDefinite(schurBlock(loop, p, v))) return false;
    Q d = mpq_class(-1) * decreaseBlock(loop, p, v);
    long double sum = 0.0L;
    for (int r = 0; r < d.rows(); ++r)
      for (int c = 0; c < d.cols(); ++c) sum += static_cast<long double>(d(r, c).get_d()) * d(r, c).get_d();
    const mpq_class m(required * static_cast<double>(std::sqrt(sum)));
    for (int i = 0; i < d.rows(); ++i) d(i, i) -= m;
    if (!verify::isPositiveDefinite(d)) return false;
  }
  return true;
}

double provenDecreaseRate(const RationalMatrix& P, const RationalMatrix& step) {
  const Q apa = step.transpose() * P * step;
  const long double estimate = decreaseEstimate(P, step);
  double start = std::isfinite(static_cast<double>(estimate)) ? static_cast<double>(estimate) : 1.0;
  if (!(start > 0.0)) start = std::ldexp(1.0, -60);  // rho = 0 only when Ad = 0; start above it
  std::vector<double> candidates;
  for (int k = 40; k >= 1; k -= 10) candidates.push_back(start * (1.0 + std::ldexp(1.0, -k)));
  for (int k = 1; k <= 8; ++k) candidates.push_back(std::ldexp(start, k));
  for (const double rho : candidates) {
    const Q gap = mpq_class(rho) * P - apa;
    if (verify::isPositiveDefinite(gap)) return rho;
  }
  return std::numeric_limits<double>::infinity();
}

DiscreteCertificate certifyDiscrete(const DiscreteLoop& loop, const Eigen::MatrixXd& P, double required) {
  DiscreteCertificate out;
  out.P = P;
  out.check = verify::startCertificate(
      "[[P - W, Ad^T P], [P Ad, P]] > 0 at every vertex of the sampled loop: V(z+) - V(z) <= -z^T W z");
  const int N = loop.dimension;
  if (P.rows() != N || P.cols() != N) throw std::invalid_argument("certifyDiscrete: P is not " + std::to_string(N) + " square");
  const Q p = Q::fromDouble(P);
  verify::requirePositiveDefinite(p, "P", out.check);
  const bool positive = out.check.worst == verify::CheckResult::Proven;
  // A P that is not exactly symmetric makes no block symmetric: nothing to prove then,
  // and finishCertificate refuses a certificate without vertices.
  const bool symmetric = (P.array() == P.transpose().array()).all();
  for (std::size_t v = 0; symmetric && v < loop.vertices.size(); ++v) {
    verify::VertexReport r;
    r.label = loop.vertices[v].label;
    r.parameters = loop.vertices[v].parameters;
    // The margin on D_v, whose scale does not shrink with h as S_v's Schur complement (O(h))
    // does; then the Schur form itself, exactly, unless D_v's proof already implies it: with
    // P > 0 proven, S_v > 0 exactly when its Schur complement P - W - Ad^T P Ad = -h D_v is,
    // and a proven margin >= 0 is D_v < 0.
    const std::size_t failuresBefore = out.check.failures.size();
    verify::judgeNegativeDefinite(r, decreaseBlock(loop, p, v), required, out.check);
    const bool implied = positive && loop.h > 0 && out.check.vertices.back().margin >= 0.0;
    if (!implied && !verify::isPositiveDefinite(schurBlock(loop, p, v))) {
      out.check.failures.insert(out.check.failures.begin() + static_cast<std::ptrdiff_t>(failuresBefore),
                                "vertex " + r.label + ": [[P - W, Ad^T P], [P Ad, P]] not positive definite (exact check)");
      out.check.worst = verify::CheckResult::NotDefinite;
    }
    if (positive) {
      out.rho.push_back(provenDecreaseRate(p, loop.vertices[v].step));
      out.rhoMax = std::max(out.rhoMax, out.rho.back());
    }
  }
  verify::finishCertificate(out.check);
  out.costBound = loop.z0.size() == N ? loop.z0.dot(P * loop.z0) : 0.0;
  return out;
}

}  // namespace obsctl::sampled
