// Exact proof of a D-scaled certificate (relax/relaxed_lmis.hpp) in the original
// coordinates, at a cost polynomial in the number of varying entries.
//
// What is proven, exactly (dyadic arithmetic, relax/pd_proof.hpp):
//   1. Pc > 0, P0 > 0 (and M+ - M >= 0 when they differ);
//   2. the multiplier D is diagonal (by construction) and the relaxation block
//      R = [[N + V^T D V, U], [U^T, -D]] satisfies R + m diag(I, 0) < 0, with N the block at
//      the box's centre and U, V built from exact mids and radii ((lo + hi) / 2, (hi - lo) / 2
//      are dyadic, so |delta_k| <= 1 is exactly lo_k <= a_k <= hi_k).
// The lemma then gives, for every point of the box and so for every vertex,
//   block(delta) = N + He(U diag(delta) V) <= N + U D^-1 U^T + V^T D V <= -m I,
// the last step being the Schur complement of R + m diag(I, 0) (its -D part is < 0).
// ||block(delta)||_F <= ||N||_F + sum_k ||He(u_k v_k^T)||_F =: size for every delta, so
// m / size is a proven lower bound on every vertex's relative margin; the certificate
// holds when it reaches the spec's verify_margin, the same test the vertex check applies.
#pragma once

#include <Eigen/Dense>

#include "polytope/polytope.hpp"
#include "verify/certificate.hpp"

namespace obsctl::relax {

// Step 1: He(Pc (A(a) - B K)) + [I; -K]^T M+ [I; -K] + 2 mu Pc < 0 on the box; D has one
// entry per varying entry of df/dx.
verify::Certificate certifyControllerRelaxed(const Polytope& poly, const verify::CostTerms& cost, const Eigen::MatrixXd& K,
                                             const Eigen::MatrixXd& Pc, const Eigen::VectorXd& D, double requiredRelativeMargin);

// Step 2: the augmented claim of verify::certifyAugmented on the box; D has 2q + r entries
// (a_c, a_o, b).
verify::Certificate certifyAugmentedRelaxed(const Polytope& poly, const verify::CostTerms& cost, const Eigen::MatrixXd& K,
                                            const Eigen::MatrixXd& L, const Eigen::MatrixXd& Pc, const Eigen::MatrixXd& P0,
                                            const Eigen::VectorXd& D, double requiredRelativeMargin);

}  // namespace obsctl::relax
