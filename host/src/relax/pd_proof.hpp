// Exact proofs that a symmetric dyadic matrix is positive definite, at the cost of a few
// exact matrix products instead of a rational LDL^T whose numbers grow with the size.
//
// A floating LDL^T of S gives X ~ L^-1 P (unit lower triangular times a permutation times a
// power-of-two scaling, so exactly nonsingular). M = X S X^T is then computed exactly and
// is close to diagonal; if M is strictly diagonally dominant after a positive diagonal
// scaling, M > 0, and so S > 0 by Sylvester's law of inertia. A matrix that is not
// positive definite is refuted by an exact v^T S v <= 0; only when neither works does the
// exact rational LDL^T (verify/exact.hpp) decide.
#pragma once

#include "relax/dyadic.hpp"

namespace obsctl::relax {

struct MarginProof {
  // The largest candidate m with S - m J > 0 proven (0: only S > 0); -1: S is proven not
  // positive definite.
  double margin = -1.0;
  bool exactFallback = false;  // the rational LDL^T decided (the congruence did not)
};

// Candidates, tried in decreasing order: required (the threshold the caller needs),
// estimate and values just below it, estimate / 2^k; J must be positive semidefinite
// (an empty J means the identity).
MarginProof provePositiveMargin(const DyadicMatrix& S, const DyadicMatrix& J, double estimate, double required);

bool provePositiveDefinite(const DyadicMatrix& S);

}  // namespace obsctl::relax
