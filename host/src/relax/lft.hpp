// The polytope written as a linear fractional form: every varying Jacobian entry k is
// (row_k, col_k) with value mid_k + radius_k delta_k, |delta_k| <= 1, so
// A(a) = Am + sum_k radius_k delta_k e_row e_col^T = Am + E diag(delta) F, and likewise G(b).
// This is what the D-scaled relaxation (relax/relaxed_lmis.hpp) is written on.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "polytope/polytope.hpp"
#include "relax/dyadic.hpp"

namespace obsctl::relax {

struct Uncertain {
  int row = 0;
  int col = 0;
  double mid = 0.0;     // (lo + hi) / 2, rounded
  double radius = 0.0;  // (hi - lo) / 2, rounded
};

std::vector<Uncertain> uncertainEntries(const std::vector<PolytopeCoordinate>& coords);

// base + the mid value of every coordinate (double, for the solver).
Eigen::MatrixXd centre(const Eigen::MatrixXd& base, const std::vector<PolytopeCoordinate>& coords);

// The same, exact: mid = (lo + hi) / 2 and radius = (hi - lo) / 2 are dyadic, so the box
// |delta_k| <= 1 is exactly [lo_k, hi_k].
DyadicMatrix exactCentre(const Eigen::MatrixXd& base, const std::vector<PolytopeCoordinate>& coords);
std::vector<DyadicMatrix> exactRadii(const std::vector<PolytopeCoordinate>& coords);  // 1x1 each

// Step 2's blocks: 4^q 2^r when every vertex is enumerated, and 2q + r scalar
// multipliers in the relaxation.
double augmentedVertexCount(const Polytope& poly);

}  // namespace obsctl::relax
