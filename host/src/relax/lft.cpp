#include "relax/lft.hpp"

#include <cmath>

namespace obsctl::relax {
namespace {

DyadicMatrix scalar(double v) { return DyadicMatrix::fromDouble(Eigen::MatrixXd::Constant(1, 1, v)); }

}  // namespace

std::vector<Uncertain> uncertainEntries(const std::vector<PolytopeCoordinate>& coords) {
  std::vector<Uncertain> out;
  for (const auto& c : coords) out.push_back({c.row, c.col, 0.5 * (c.lo + c.hi), 0.5 * (c.hi - c.lo)});
  return out;
}

Eigen::MatrixXd centre(const Eigen::MatrixXd& base, const std::vector<PolytopeCoordinate>& coords) {
  Eigen::MatrixXd out = base;
  for (const auto& c : coords) out(c.row, c.col) += 0.5 * (c.lo + c.hi);
  return out;
}

DyadicMatrix exactCentre(const Eigen::MatrixXd& base, const std::vector<PolytopeCoordinate>& coords) {
  DyadicMatrix out = DyadicMatrix::fromDouble(base);
  for (const auto& c : coords) {
    const DyadicMatrix mid = 0.5 * (scalar(c.lo) + scalar(c.hi));
    out.setBlock(c.row, c.col, out.block(c.row, c.col, 1, 1) + mid);
  }
  return out;
}

std::vector<DyadicMatrix> exactRadii(const std::vector<PolytopeCoordinate>& coords) {
  std::vector<DyadicMatrix> out;
  for (const auto& c : coords) out.push_back(0.5 * (scalar(c.hi) - scalar(c.lo)));
  return out;
}

double augmentedVertexCount(const Polytope& poly) {
  return std::ldexp(1.0, static_cast<int>(2 * poly.fCoords.size() + poly.gCoords.size()));
}

}  // namespace obsctl::relax
