// The sampled-data verdict of a design on the D-scaled relaxation: the certificate at the
// spec's rate for the solve's gains and the header's constants, and the rates the proven
// (P, D) certifies, all on the relaxation (sampled/relaxed_discrete.hpp), never on the
// 4^q 2^r vertices.
#pragma once

#include <Eigen/Dense>

#include "polytope/polytope.hpp"
#include "sampled/verdict.hpp"
#include "solver/sdp.hpp"
#include "spec/spec.hpp"

namespace obsctl::sampled {

// P is searched for with the continuous certificate's diag(Pc, P0) first (continuousP,
// when given: only the multiplier is solved for, 2q + r + 1 variables), then with its
// blocks times a variable each, then with P0 (or all of P, for small plants) free. The
// header's constants are proven with the same P and D first.
SampledVerdict checkSampledRelaxed(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                   const Eigen::MatrixXd& Mplus, const Eigen::MatrixXd* continuousP,
                                   const solver::SdpSolver& solver, const solver::SdpOptions& options);

}  // namespace obsctl::sampled
