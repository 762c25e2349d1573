#include "sampled_check/relaxed_check.hpp"

#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "codegen/header_model.hpp"
#include "sampled/relaxed_discrete_search.hpp"
#include "sampled_check/sampled_check.hpp"

namespace obsctl::sampled {
namespace {

using Eigen::MatrixXd;

// P's free variables above which its blocks are restricted to the continuous
// certificate's, each times a variable: CSDP's dense Schur complement grows as their
// square and its factorisation as their cube (the chain of 8: 8.2 CPU s with P free, 4.3
// with Pc restricted).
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

// The cheapest candidates first: the given P with only D solved for; then its blocks
// times a variable each (2 + 2q + r variables); then Pc that shape and P0 free, or all of
// P free while that is cheap (CSDP's dense Schur complement in n (n + 1) variables).
RateVerdict atRate(const DiscreteLft& loop, const MatrixXd* candidate, double required, const solver::SdpSolver& solver,
                   const solver::SdpOptions& options) {
  const int n = loop.n;
  RateVerdict last;
  const auto keep = [&](RateVerdict v) {
    if (v.search.solved() || !last.search.solved()) last = std::move(v);
    return last.certified;
  };
  MatrixXd sc, so;
  if (candidate != nullptr) {
    sc = candidate->topLeftCorner(n, n);
    so = candidate->bottomRightCorner(n, n);
    if (keep(proven(loop, findDiscreteMultiplier(loop, *candidate, solver, options), required))) return last;
    if (keep(proven(loop, findDiscreteLyapunovRelaxed(loop, solver, options, &sc, &so), required))) return last;
  }
  const double half = 0.5 * n * (n + 1.0);
  if (candidate == nullptr || 2 * half <= kFullDiscreteVariables)
    keep(proven(loop, findDiscreteLyapunovRelaxed(loop, solver, options), required));
  else if (half <= kFullDiscreteVariables)
    keep(proven(loop, findDiscreteLyapunovRelaxed(loop, solver, options, &sc, nullptr), required));
  return last;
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
    v.range.refusalReason = hz(v.rateHz) + ": " +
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

RelaxedDecayProof relaxedDecay(const Spec& spec, const Polytope& poly, const MatrixXd& K, const MatrixXd& L, const MatrixXd& Mplus,
                               const MatrixXd* continuousP, const SampledVerdict& fallback, const solver::SdpSolver& solver,
                               const solver::SdpOptions& options) {
  RelaxedDecayProof out;
  Eigen::VectorXd z0(2 * spec.n());
  z0 << spec.design.x0, spec.design.x0 - spec.design.xhat0;
  const DiscreteLft loop = withoutCost(discreteLft(idealModel(poly, K, L, spec.firmware.rateHz), Mplus, z0));
  const MatrixXd phi0 = loop.phi0.toDouble();
  const double alpha = -Eigen::EigenSolver<MatrixXd>(phi0, false).eigenvalues().real().maxCoeff();
  const int n = loop.n;
  const bool shaped = continuousP != nullptr && static_cast<double>(n) * (n + 1) > kFullDiscreteVariables;
  const MatrixXd sc = shaped ? MatrixXd(continuousP->topLeftCorner(n, n)) : MatrixXd();
  const MatrixXd so = shaped ? MatrixXd(continuousP->bottomRightCorner(n, n)) : MatrixXd();
  solver::SdpOptions quick = options;
  quick.checkInfeasibility = false;
  if (alpha > 0)
    for (const double fraction : {1.0, 0.5, 0.25}) {
      const RelaxedDiscreteSearch s =
          findDecayLyapunovRelaxed(loop, fraction * alpha, solver, quick, shaped ? &sc : nullptr, shaped ? &so : nullptr);
      if (!s.solved()) continue;
      const DiscreteCertificate c = certifyDiscreteRelaxed(loop, s.P, s.D, 0.0);
      if (!c.certified() || !(c.rhoMax < 1.0)) continue;
      out = {true, s.P, s.D, c.rhoMax, "a P solved for decay on the relaxation"};
      return out;
    }
  if (fallback.solve.certified && fallback.solve.cert.rhoMax < 1.0)
    out = {true, fallback.solve.cert.P, fallback.solve.multiplier, fallback.solve.cert.rhoMax,
           "the sampled-data certificate's P (no decay P proven)"};
  return out;
}

}  // namespace obsctl::sampled
