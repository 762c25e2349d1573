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
  return out;
}

}  // namespace obsctl::sweep
