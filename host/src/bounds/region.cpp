#include "bounds/region.hpp"

#include "bounds/ultimate_bound.hpp"

namespace obsctl::bounds {

RegionLevel levelInBox(const Spec& spec, const verify::RationalMatrix& P) {
  RegionLevel r;
  r.P = P;
  const int n = spec.n();
  if (!spec.box) {
    r.failure = "no box";
    return r;
  }
  for (int i = 0; i < n; ++i)
    if (!(spec.box->lo(i) < 0.0 && spec.box->hi(i) > 0.0)) {
      r.failure = "the box does not contain the origin inside it";
      return r;
    }
  const mpq_class c = largestLevelInside(inverse(P), {}, spec.box);
  mpq_class v0 = 0;
  std::vector<mpq_class> z0(static_cast<std::size_t>(2 * n));
  for (int i = 0; i < n; ++i) {
    z0[static_cast<std::size_t>(i)] = mpq_class(spec.design.x0(i));
    z0[static_cast<std::size_t>(n + i)] = mpq_class(spec.design.x0(i)) - mpq_class(spec.design.xhat0(i));
  }
  for (int a = 0; a < 2 * n; ++a)
    for (int b = 0; b < 2 * n; ++b) v0 += z0[static_cast<std::size_t>(a)] * P(a, b) * z0[static_cast<std::size_t>(b)];
  // Printed below the exact value, so that the number shown is inside the proven set.
  double shown = c.get_d();
  while (mpq_class(shown) > c) shown = std::nextafter(shown, 0.0);
  r.c = shown;
  r.v0 = v0.get_d();
  r.startInside = v0 <= c;
  r.proven = true;
  return r;
}

ProvenRegion provenRegion(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                          const Eigen::MatrixXd& Pc, const Eigen::MatrixXd& P0, bool certifiedContinuous,
                          const solver::SdpSolver& solver, const solver::SdpOptions& options) {
  ProvenRegion out;
  const int n = spec.n();
  if (certifiedContinuous) {
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    P.topLeftCorner(n, n) = Pc;
    P.bottomRightCorner(n, n) = P0;
    out.continuous = levelInBox(spec, verify::RationalMatrix::fromDouble(P));
  } else {
    out.continuous.failure = "the continuous certificate is not proven";
  }
  if (const std::string why = verticesNotCovered(spec, poly); !why.empty()) {
    out.discrete.failure = why;
    return out;
  }
  const DecayCertificate d = fastestDecay(loopVertices(spec, poly, K, L, Noise{}), spec.firmware.rateHz, solver, options, false);
  if (d.proven)
    out.discrete = levelInBox(spec, d.P);
  else
    out.discrete.failure = "no discrete certificate at rate_hz: " + d.failure;
  return out;
}

}  // namespace obsctl::bounds
