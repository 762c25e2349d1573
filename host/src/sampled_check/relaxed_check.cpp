#include "sampled_check/relaxed_check.hpp"

#include <stdexcept>

#include "codegen/header_model.hpp"
#include "sampled/relaxed_discrete_search.hpp"

namespace obsctl::sampled {
namespace {

using Eigen::MatrixXd;

// The P of the joint solve has n (n + 1) variables; above this many, CSDP's dense Schur
// complement costs tens of seconds (as step 2's, docs/relaxation.md), so P is restricted
// to the continuous certificate's blocks, each times a variable.
constexpr double kFullDiscreteVariables = 600;

RateVerdict proven(const DiscreteLft& loop, const RelaxedDiscreteSearch& s, double required) {
  RateVerdict v;
  v.search.solve = s.solve;
  if (!s.solved()) return v;
  v.search.P = s.P;
  v.multiplier = s.D;
  v.cert = certifyDiscreteRelaxed(loop, s.P, s.D, required);
  v.certified = v.cert.certified();
  return v;
}

RateVerdict atRate(const DiscreteLft& loop, const MatrixXd* candidate, double required, const solver::SdpSolver& solver,
                   const solver::SdpOptions& options) {
  RateVerdict v;
  if (candidate != nullptr) {
    v = proven(loop, findDiscreteMultiplier(loop, *candidate, solver, options), required);
    if (v.certified) return v;
  }
  // P free while CSDP's dense Schur complement in its variables is cheap; above that, Pc
  // the candidate's times a variable (the observer's block is what the step stresses:
  // h Phi^T P Phi grows with L), and above that P0 too.
  const int n = loop.n;
  const double half = 0.5 * n * (n + 1.0);
  const bool fixC = candidate != nullptr && 2 * half > kFullDiscreteVariables;
  const bool fixO = candidate != nullptr && half > kFullDiscreteVariables;
  const MatrixXd sc = fixC ? MatrixXd(candidate->topLeftCorner(n, n)) : MatrixXd();
  const MatrixXd so = fixO ? MatrixXd(candidate->bottomRightCorner(n, n)) : MatrixXd();
  RateVerdict joint = proven(loop, findDiscreteLyapunovRelaxed(loop, solver, options, fixC ? &sc : nullptr, fixO ? &so : nullptr),
                             required);
  if (joint.certified || !v.search.solved()) return joint;
  return v;
}

}  // namespace

SampledVerdict checkSampledRelaxed(const Spec& spec, const Polytope& poly, const MatrixXd& K, const MatrixXd& L,
                                   const MatrixXd& Mplus, const MatrixXd* continuousP, const solver::SdpSolver& solver,
                                   const solver::SdpOptions& options) {
  SampledVerdict v;
  v.rateHz = spec.firmware.rateHz;
  v.relaxation = "d-scaling";
  v.covered = true;
  const double required = spec.design.verifyMargin;
  Eigen::VectorXd z0(2 * spec.n());
  z0 << spec.design.x0, spec.design.x0 - spec.design.xhat0;
  solver::SdpOptions quick = options;
  quick.checkInfeasibility = false;
  const auto lftAt = [&](double rate) { return discreteLft(idealModel(poly, K, L, rate), Mplus, z0); };

  const DiscreteLft ideal = lftAt(v.rateHz);
  v.solve = atRate(ideal, continuousP, required, solver, quick);
  if (v.solve.certified) {
    v.range = rangeOfRelaxedCertificate(lftAt, v.solve.search.P, v.solve.multiplier, v.rateHz, required);
  } else {
    v.range.found = false;
    v.range.searched = false;
    v.range.refusedHz = v.rateHz;
    v.range.refusalReason = std::to_string(v.rateHz) + " Hz: " +
                            (v.solve.search.solved() ? "the P and multiplier found do not pass the exact check of the relaxation"
                                                     : "no P and multiplier found for the relaxation (" +
                                                           solver::toString(v.solve.search.solve.status) + ")") +
                            "; lower and higher rates not searched on the relaxation";
  }

  const codegen::HeaderModel header = codegen::floatHeaderModel(spec, poly, K, L);
  v.headerChecked = true;
  v.headerDifferences = header.differences;
  v.headerApproximations = header.approximations;
  try {
    const DiscreteLft headerLoop = discreteLft(header.model, Mplus, z0);
    if (v.solve.certified) {
      // The P and D in hand usually prove the header's rounded constants too.
      v.header = v.solve;
      v.header.cert = certifyDiscreteRelaxed(headerLoop, v.solve.search.P, v.solve.multiplier, required);
      v.header.certified = v.header.cert.certified();
      v.headerSameP = v.header.certified;
    }
    if (!v.header.certified) {
      const MatrixXd* candidate = v.solve.search.solved() ? &v.solve.search.P : continuousP;
      v.header = atRate(headerLoop, candidate, required, solver, quick);
    }
  } catch (const std::invalid_argument& e) {
    v.header = RateVerdict{};
    v.header.cert.check.failures.push_back(std::string("the header's constants are not dyadic: ") + e.what());
  }
  return v;
}

}  // namespace obsctl::sampled
