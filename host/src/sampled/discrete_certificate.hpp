// The sampled-data certificate of a discrete loop (sampled/discrete_loop.hpp), proven in
// exact rational arithmetic: V(z) = z^T P z with P > 0 and, at every vertex v,
//   S_v = [[P - W, Ad_v^T P], [P Ad_v, P]] > 0          (W = the per-step cost weight),
// which (Schur complement, P > 0) is Ad_v^T P Ad_v - P + W < 0. S_v is affine in Ad_v,
// so the vertices cover the whole polytope, and it gives, along every trajectory,
//   V(z_k+1) - V(z_k) <= -z_k^T W z_k,   so   sum_k z_k^T W z_k <= V(z_0).
// docs/sampled-data.md says what this covers (the clean Euler step with the constants the
// model holds) and what it does not (RK4, fixed-point rounding, noise unless given as
// vertices).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "sampled/discrete_loop.hpp"
#include "verify/certificate.hpp"

namespace obsctl::sampled {

struct DiscreteCertificate {
  // P > 0 and every S_v > 0, exactly; and the required relative margin on
  //   D_v = (Ad_v^T P Ad_v - P + W) / h  <=  -margin I,  margin relative to ||D_v||_F
  // (D_v < 0 is the same claim as S_v > 0 given P > 0; its scale does not shrink with h,
  // while S_v's Schur complement is O(h), so a margin relative to S_v would fail any fast
  // enough loop). One VertexReport per vertex, in loop order, with D_v's margins.
  verify::Certificate check;
  Eigen::MatrixXd P;  // the certificate's P; the exact check used exactly these doubles
  // Per vertex, in loop order: a proven rho_v with Ad_v^T P Ad_v <= rho_v P, that is
  // V(z+) <= rho_v V(z) at that vertex (so at every point of the polytope,
  // V(z+) <= max_v rho_v V(z)). Empty when P is not positive definite.
  std::vector<double> rho;
  double rhoMax = 0.0;     // max_v rho_v: the proven per-step decrease of V over the polytope
  double costBound = 0.0;  // V(z0) = z0^T P z0 (double)
  bool certified() const { return check.certified; }
};

// S_v for vertex index v of loop, exactly.
RationalMatrix schurBlock(const DiscreteLoop& loop, const RationalMatrix& P, std::size_t v);
// D_v = (Ad_v^T P Ad_v - P + W) / h, exactly.
RationalMatrix decreaseBlock(const DiscreteLoop& loop, const RationalMatrix& P, std::size_t v);

// Proves P > 0 and every S_v > 0 (relative margin at least requiredRelativeMargin), and
// the per-vertex decrease rates. P must be loop.dimension square and exactly symmetric
// (a non-symmetric P is refused as not certified).
DiscreteCertificate certifyDiscrete(const DiscreteLoop& loop, const Eigen::MatrixXd& P, double requiredRelativeMargin);

// The same claim, yes or no, at two factorizations per vertex: every S_v > 0 (so P > 0, its
// corner) and D_v + m_v I < 0 with m_v = requiredRelativeMargin ||D_v||_F. No margins or
// decrease rates are reported; for searches that try many candidates.
bool provenDiscrete(const DiscreteLoop& loop, const Eigen::MatrixXd& P, double requiredRelativeMargin);

// A rho with rho P - Ad^T P Ad > 0 proven exactly: the first that proves of an estimate
// (the generalized eigenvalue, in long double) raised by 2^-40, 2^-30, ... 2^-1 and then
// doubled, so within about 2^-40 of the smallest when the estimate is good. +infinity
// when none proves (P not positive definite).
double provenDecreaseRate(const RationalMatrix& P, const RationalMatrix& step);

}  // namespace obsctl::sampled
