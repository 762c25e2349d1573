// The cost weight M = [[Q, S], [S^T, R]] of J = int [x; u]^T M [x; u] dt.
#pragma once

#include <Eigen/Dense>

#include "spec/spec.hpp"

namespace obsctl::synth {

struct CostWeight {
  Eigen::MatrixXd M;
  // M itself when M >= 0; otherwise its PSD part (negative eigenvalues set to zero) plus a
  // tiny shift so that M+ - M > 0 holds exactly and can be proven: J(M) <= J(M+) <= bound.
  Eigen::MatrixXd Mplus;
  double minEigenvalue = 0.0;
  bool indefinite = false;
  // F with F^T F = M+ (rows for the positive eigenvalues only), for the Schur form of step 1.
  Eigen::MatrixXd factor() const;
};

CostWeight makeCostWeight(const DesignSettings& design);

}  // namespace obsctl::synth
