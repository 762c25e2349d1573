// The multiplier search shared by every relaxation whose gains and Lyapunov matrix are
// fixed: D enters R(D) = R(0) + sum_k D_k (r_k^2 e_a e_a^T - e_k e_k^T), one diagonal entry
// per term, so the LMI is small (one variable per term and the margin).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "solver/sdp.hpp"

namespace obsctl::relax {

struct MultiplierTerms {
  std::vector<Eigen::Index> column;  // a_k: where term k's radius enters
  std::vector<double> radius;        // r_k
  Eigen::Index firstMultiplier = 0;  // term k's -D_k sits at firstMultiplier + k
  Eigen::Index marginRows = 0;       // the margin c is imposed on the first marginRows rows
};

struct MultiplierMargin {
  solver::SdpResult solve;
  Eigen::VectorXd D;  // empty when the solve failed
  bool solved() const {
    return solve.status == solver::SdpStatus::Optimal || solve.status == solver::SdpStatus::NearOptimal;
  }
};

// max c with R(D) + c diag(I_marginRows, 0) <= 0, D >= 0, and c at most R(0)'s largest
// entry in the margin rows (so the LMI stays bounded). R0 holds zeros at the multipliers.
MultiplierMargin maximiseMarginOverMultipliers(const Eigen::MatrixXd& R0, const MultiplierTerms& terms,
                                               const solver::SdpSolver& solver, const solver::SdpOptions& options);

}  // namespace obsctl::relax
