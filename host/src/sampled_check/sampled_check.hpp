// The sampled-data verdict on a design (sampled/verdict.hpp): the certificate at the spec's
// rate for the solve's gains and for the float header's constants, and the certified rate
// range. What synth, verify and report run.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "polytope/polytope.hpp"
#include "sampled/verdict.hpp"
#include "solver/sdp.hpp"
#include "spec/spec.hpp"

namespace obsctl::sampled {

// One solve at the spec's rate finds P; the header's constants are checked with that same
// P first (solved for again only when it fails). searchRange: the certified rates by the
// bisection over rates (a dozen solves; proveRefusal checks CSDP's claim of infeasibility
// at the refused end exactly, seconds, so that "refused" means "no certificate exists");
// without it, the rates that the P found at the spec's rate certifies (no solve), and
// nothing is said about the rates below them. For a design on the D-scaled relaxation
// (relax::chooseRelaxation) the same claims are proven on the relaxation instead
// (checkSampledRelaxed); continuousP, the continuous certificate's diag(Pc, P0), is its
// first candidate P.
SampledVerdict checkSampled(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                            const Eigen::MatrixXd& Mplus, const solver::SdpSolver& solver, const solver::SdpOptions& options,
                            bool proveRefusal, bool searchRange = true, const Eigen::MatrixXd* continuousP = nullptr);

// One line: "discrete (Euler, 1000 Hz): certified; certified rates >= 51 Hz".
std::string sampledSummary(const SampledVerdict& v);

// "1000 Hz", with more digits than a default stream gives.
std::string hz(double v);

}  // namespace obsctl::sampled
