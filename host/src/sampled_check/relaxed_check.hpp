// The sampled-data verdict of a design on the D-scaled relaxation: the certificate at the
// spec's rate for the solve's gains and the header's constants, and the rates the proven
// (P, D) certifies, all on the relaxation (sampled/relaxed_discrete.hpp), never on the
// 4^q 2^r vertices.
#pragma once

#include <Eigen/Dense>
#include <string>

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

// The clean Euler loop's decay at rate_hz on the relaxation, for the fixed-point ultimate
// bound: V(z+) <= rho V(z) on the whole box, proven (certifyDiscreteRelaxed on the loop
// without its cost weight). A P solved for decay (findDecayLyapunovRelaxed, asking for the
// centre loop's slowest rate, then half and a quarter of it); when none is proven, the
// sampled certificate's own P and rho (fallback, the verdict's solve), which also decay.
struct RelaxedDecayProof {
  bool proven = false;
  Eigen::MatrixXd P;
  Eigen::VectorXd D;  // the multiplier of its proof
  double rho = 1.0;
  std::string how;  // one line: which P
};
RelaxedDecayProof relaxedDecay(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                               const Eigen::MatrixXd& Mplus, const Eigen::MatrixXd* continuousP, const SampledVerdict& fallback,
                               const solver::SdpSolver& solver, const solver::SdpOptions& options);

}  // namespace obsctl::sampled
