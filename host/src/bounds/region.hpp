// Proven regions for specs with a box (docs/sampled-data.md, "Proven regions"): the
// polytope's bounds hold while x and xhat = x - e stay in the box, so a certificate
// V(z) = z^T P z is only regional. The largest level set {V <= c} inside the 2n slabs
// (x_i and xhat_i between the box's faces) is invariant, because V decreases on it, so
// every start in it stays in the box and converges. c = min over the faces of
// h^2 / (a^T P^-1 a), in exact rationals.
#pragma once

#include <string>

#include "bounds/decay_lyapunov.hpp"
#include "polytope/polytope.hpp"
#include "solver/sdp.hpp"
#include "spec/spec.hpp"
#include "verify/exact.hpp"

namespace obsctl::bounds {

struct RegionLevel {
  bool proven = false;
  std::string failure;
  verify::RationalMatrix P;  // V(z) = z^T P z, z = (x, x - xhat)
  double c = 0.0;            // every start with V <= c converges (rounded down for print)
  double v0 = 0.0;           // V of the spec's x0, xhat0
  bool startInside = false;
};

// The level for a certificate P of the spec's loop (the caller proved its decrease).
RegionLevel levelInBox(const Spec& spec, const verify::RationalMatrix& P);

struct ProvenRegion {
  RegionLevel continuous;  // P = diag(Pc, P0) of the design's certificate
  RegionLevel discrete;    // the Euler loop at rate_hz: the fastest-decay P, proven
};

// Only for a spec with a box. certifiedContinuous: whether Pc, P0 passed the exact check.
ProvenRegion provenRegion(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                          const Eigen::MatrixXd& Pc, const Eigen::MatrixXd& P0, bool certifiedContinuous,
                          const solver::SdpSolver& solver, const solver::SdpOptions& options);

}  // namespace obsctl::bounds
