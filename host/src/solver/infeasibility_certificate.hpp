// An independent, exact check of a claimed certificate that an LMI is empty.
//
// X_b >= 0 with sum_b tr(F_ib X_b) = 0 for every variable i and sum_b tr(F0_b X_b) < 0
// proves that no y makes every F_b(y) = F0_b + sum_i y_i F_ib positive semidefinite: for
// such a y, sum_b tr(F_b(y) X_b) would be >= 0, yet it equals sum_b tr(F0_b X_b) < 0.
// A solver's X meets the equalities only to its tolerance, and an approximate certificate
// proves nothing (a feasible LMI with a badly conditioned feasible set has approximate
// ones). So X is corrected, in exact rational arithmetic, by the least-norm
// Delta = -sum_j mu_j F_j that zeroes the residuals (Gram system solved exactly), and the
// three conditions are then proven for X + Delta with an exact LDL^T: the claim holds for
// the LMI exactly as given (its double data, symmetrised as CSDP reads it).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "solver/sdp.hpp"

namespace obsctl::solver {

struct InfeasibilityProof {
  bool proven = false;
  std::string account;  // one line: what was proven, or which condition failed and by how much
};

// X: one symmetric matrix per block of `problem`. Problems with more than maxVariables
// variables are not checked (the exact Gram solve grows as its cube) and come back
// unproven, saying so.
InfeasibilityProof checkInfeasibilityCertificate(const SdpProblem& problem, const std::vector<Eigen::MatrixXd>& X,
                                                 int maxVariables = 400);

}  // namespace obsctl::solver
