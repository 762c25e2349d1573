// Necessary conditions of the classical Lipschitz LMIs, in closed form. Completing the
// square in the Schur complement of the observer LMI gives, on the null space of C,
// N^T (gamma^2 I - A^T A) N < 0, so gamma < sigma_min(A N_C) is necessary; the controller
// dual gives gamma < sigma_min(A^T N_B). Beyond them a D is proven without any solver.
#pragma once

#include <Eigen/Dense>

#include "polytope/polytope.hpp"
#include "spec/spec.hpp"

namespace obsctl::sweep {

// Orthonormal basis of the null space of m (columns); n x 0 when m has full column rank.
Eigen::MatrixXd nullSpaceBasis(const Eigen::MatrixXd& m);

// Smallest singular value of a N (infinity when N has no columns: no condition).
double smallestSingularValueOn(const Eigen::MatrixXd& a, const Eigen::MatrixXd& basis);

struct AnalyticLimits {
  double observer = 0.0;    // sigma_min(A N_C)
  double controller = 0.0;  // sigma_min(A^T N_B)
};
AnalyticLimits analyticLimits(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C);

// A Lipschitz constant of f: the largest spectral norm of df/dx over the polytope's
// vertices (the norm is convex, so its maximum over the polytope is at a vertex).
double lipschitzConstant(const Spec& spec, const Polytope& poly);

}  // namespace obsctl::sweep
