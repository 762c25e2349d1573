#include "sweep/sector_model.hpp"

#include <cmath>

namespace obsctl::sweep {

SectorModel classicalModel(const Spec& spec, const Polytope& poly, double gamma) {
  const Eigen::Index n = spec.A.rows();
  SectorModel m;
  m.A = spec.A;
  m.B = spec.B;
  m.C = poly.C;
  m.E = Eigen::MatrixXd::Identity(n, n);
  m.G = gamma * Eigen::MatrixXd::Identity(n, n);
  m.sharedMultiplier = true;
  return m;
}

SectorModel structuredModel(const Polytope& poly) {
  const Eigen::Index n = poly.A.rows();
  const auto k = static_cast<Eigen::Index>(poly.fCoords.size());
  SectorModel m;
  m.A = poly.A;
  m.B = poly.B;
  m.C = poly.C;
  m.E = Eigen::MatrixXd::Zero(n, k);
  m.G = Eigen::MatrixXd::Zero(k, n);
  for (Eigen::Index c = 0; c < k; ++c) {
    const PolytopeCoordinate& coord = poly.fCoords[static_cast<std::size_t>(c)];
    m.A(coord.row, coord.col) += 0.5 * (coord.lo + coord.hi);
    m.E(coord.row, c) = 1.0;
    m.G(c, coord.col) = 0.5 * (coord.hi - coord.lo);
  }
  return m;
}

SectorModel scaledModel(const SectorModel& m, const synth::Scaling& s) {
  const Eigen::MatrixXd D = s.d.asDiagonal();
  const Eigen::MatrixXd Dinv = s.d.cwiseInverse().asDiagonal();
  SectorModel out = m;
  out.A = s.tau * Dinv * m.A * D;
  out.B = s.tau * Dinv * m.B;
  out.C = m.C * D;
  out.E = s.tau * Dinv * m.E;
  out.G = m.G * D;
  const int k = m.channels();
  out.channelScale = Eigen::VectorXd::Ones(k);
  const auto powerOfTwo = [](double v) { return std::exp2(std::round(std::log2(v))); };
  if (m.sharedMultiplier) {
    const double e = out.E.norm();
    const double g = out.G.norm();
    if (e > 0.0 && g > 0.0) out.channelScale.setConstant(powerOfTwo(std::sqrt(g / e)));
  } else {
    for (int c = 0; c < k; ++c) {
      const double e = out.E.col(c).norm();
      const double g = out.G.row(c).norm();
      if (e > 0.0 && g > 0.0) out.channelScale(c) = powerOfTwo(std::sqrt(g / e));
    }
  }
  for (int c = 0; c < k; ++c) {
    out.E.col(c) *= out.channelScale(c);
    out.G.row(c) /= out.channelScale(c);
  }
  return out;
}

namespace {
Eigen::VectorXd scaleOf(const SectorModel& m) {
  return m.channelScale.size() ? m.channelScale : Eigen::VectorXd::Ones(m.channels());
}
}  // namespace

Eigen::MatrixXd observerMultiplierBack(const SectorModel& solved, const Eigen::MatrixXd& ts, double tau) {
  const Eigen::MatrixXd cInv = scaleOf(solved).cwiseInverse().asDiagonal();
  return cInv * ts * cInv / tau;
}

Eigen::MatrixXd controllerMultiplierBack(const SectorModel& solved, const Eigen::MatrixXd& ms, double tau) {
  const Eigen::MatrixXd c = scaleOf(solved).asDiagonal();
  return tau * c * ms * c;
}

}  // namespace obsctl::sweep
