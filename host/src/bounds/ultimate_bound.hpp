// The fixed-point loop's ultimate bound (docs/sampled-data.md, "Fixed-point rounding"):
// z_{k+1} = F_v z_k + w_k with V(F_v z) <= rho V(z) at every vertex (proven) and w_k inside
// the rounding box codegen::fixedPointRounding derives, part of it growing with |z|. With
// ||w||_P <= m + kappa sqrt(V(z)) (triangle inequality; |z_j| <= sqrt(V(z) (P^-1)_jj)),
//   sqrt(V(z+)) <= lambda sqrt(V(z)) + m,  lambda = sqrt(rho) + kappa,
// so when lambda < 1 the set {V <= c}, sqrt(c) = m / (1 - lambda), is invariant and every
// trajectory that starts in a level set where no state saturates approaches it:
// sqrt(V_k) <= lambda^k sqrt(V_0) + (1 - lambda^k) sqrt(c). On {V <= c},
// |z_i| <= sqrt(c (P^-1)_ii). Every step is exact rational arithmetic; square roots are
// replaced by rationals proven to lie above them.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "codegen/fixed_point_writer.hpp"
#include "spec/spec.hpp"
#include "verify/exact.hpp"

namespace obsctl::bounds {

struct UltimateBound {
  bool proven = false;
  mpq_class cExact;            // c itself
  std::string failure;         // why not, one line
  double rho = 1.0;            // V(F z) <= rho V(z)
  double lambda = 1.0;         // sqrt(rho) + kappa (upper)
  double kappa = 0.0;          // the state-proportional rounding, in V's norm (upper)
  double noiseNorm = 0.0;      // m: the constant rounding, in V's norm (upper)
  double c = 0.0;              // the invariant level (upper)
  std::vector<double> bound;   // 2n: |x_i| then |e_i| on {V <= c} (upper)
  std::vector<double> delta;   // 2n: max |w_i| of the constant part, for the report
  double cValid = 0.0;         // the largest level on which no state saturates (and inside the box)
  double v0 = 0.0;             // V(x0, x0 - xhat0) of the spec's start
  bool startInside = false;    // v0 <= cValid
};

// Exact P^-1 (Gauss-Jordan in rationals); P must be invertible.
verify::RationalMatrix inverse(const verify::RationalMatrix& P);

// max(0, max of w^T P w over the box lo <= w <= hi), exact (w^T P w is convex, so a vertex
// attains it). The vertices are screened in double first and only those that can attain the
// maximum are evaluated exactly (up to 20 coordinates; above, |w|^T |P| |w|, an upper bound).
mpq_class maxOverBox(const verify::RationalMatrix& P, const std::vector<mpq_class>& lo, const std::vector<mpq_class>& hi);

// A rational r >= sqrt(v), v >= 0, within a few ulps of double.
mpq_class sqrtAbove(const mpq_class& v);

// The largest c with {z^T P z <= c} inside the slabs |x_i| <= limit_i, |x_i - e_i| <= limit_i
// (xhat = x - e), and, with a box, x and xhat in [lo, hi] (0 inside it): min over the
// faces of h^2 / (a^T P^-1 a). Exact.
mpq_class largestLevelInside(const verify::RationalMatrix& Pinv, const std::vector<mpq_class>& limit,
                             const std::optional<StateBox>& box);

// The exact check of a claimed invariant level c: sqrt(rho) + kappa < 1 and
// (1 - sqrt(rho) - kappa) sqrt(c) >= m for the rounding given. ultimateBound's own c passes
// it; a c computed from a rounding box smaller than the step's is refused.
bool provesInvariantLevel(const verify::RationalMatrix& P, const mpq_class& rho, const codegen::FixedPointRounding& rounding,
                          const mpq_class& c);

UltimateBound ultimateBound(const Spec& spec, const verify::RationalMatrix& P, const mpq_class& rho,
                            const codegen::FixedPointRounding& rounding);

}  // namespace obsctl::bounds
