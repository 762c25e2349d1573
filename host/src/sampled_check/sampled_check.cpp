#include "sampled_check/sampled_check.hpp"

#include <iomanip>
#include <sstream>

#include "codegen/header_model.hpp"
#include "sampled_check/relaxed_check.hpp"
#include "relax/relaxed_design.hpp"
#include "synth/scaling.hpp"

namespace obsctl::sampled {
namespace {

Eigen::VectorXd z0Of(const Spec& spec) {
  Eigen::VectorXd z0(2 * spec.n());
  z0 << spec.design.x0, spec.design.x0 - spec.design.xhat0;
  return z0;
}

std::string arithmeticNote(const Spec& spec) {
  if (spec.firmware.arithmetic == "fixed")
    return "firmware.arithmetic = \"fixed\": the chip multiplies by 16-bit fixed-point coefficients, not by these float "
           "constants; their quantisation and every rounding of the step are not in this certificate, but in the "
           "fixed-point ultimate bound, which is proven for the chip's own coefficients and roundings";
  return "the float step's rounding of each product and sum is not in this certificate, only its constants";
}

}  // namespace

std::string hz(double v) {
  std::ostringstream s;
  s << std::setprecision(v < 1e7 ? 10 : 4) << v << " Hz";
  return s.str();
}

SampledVerdict checkSampled(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K,
                                     const Eigen::MatrixXd& L, const Eigen::MatrixXd& Mplus, const solver::SdpSolver& solver,
                                     const solver::SdpOptions& options, bool proveRefusal, bool searchRange,
                                     const Eigen::MatrixXd* continuousP) {
  SampledVerdict v;
  v.rateHz = spec.firmware.rateHz;
  if (spec.firmware.integrator != "euler") {
    v.notCovered = "firmware.integrator = \"" + spec.firmware.integrator +
                   "\": the sampled-data certificate is for the Euler step only; nothing is claimed for this integrator";
    return v;
  }
  // Where the design left the vertices for the D-scaled LMI because they cost too much, so
  // does this check: the same claim on the relaxation (sampled/relaxed_discrete.hpp).
  const relax::Choice relaxation = relax::chooseRelaxation(spec, poly);
  if (relaxation.relaxation != "vertices") {
    v = checkSampledRelaxed(spec, poly, K, L, Mplus, continuousP, solver, options);
    v.arithmeticNote = arithmeticNote(spec);
    return v;
  }
  v.covered = true;
  const Eigen::VectorXd z0 = z0Of(spec);
  RateRangeOptions opts;
  opts.startHz = v.rateHz;
  opts.requiredRelativeMargin = spec.design.verifyMargin;
  opts.proveRefusal = proveRefusal;
  // The same diagonal state scaling as the continuous solve uses for badly conditioned data.
  if (spec.design.scaling == "on" || (spec.design.scaling == "auto" && synth::Scaling::spread(poly) > 1e3)) {
    const synth::Scaling scaling = synth::Scaling::balance(poly);
    opts.scale = scaling.d;
    opts.timeScale = scaling.tau;
  }
  solver::SdpOptions quick = options;
  quick.checkInfeasibility = false;

  const auto idealAt = [&](double rate) {
    return augmentedLoop(idealModel(poly, K, L, rate), Mplus, z0);
  };
  v.solve = certifyAtRate(idealAt(v.rateHz), opts, solver, quick);
  if (searchRange || !v.solve.certified)
    v.range = certifiedRateRange(idealAt, opts, solver, options);
  else
    v.range = rangeOfCertificate(idealAt, v.solve.search.P, v.rateHz, opts);

  const codegen::HeaderModel header = codegen::floatHeaderModel(spec, poly, K, L);
  v.headerChecked = true;
  v.headerDifferences = header.differences;
  v.headerApproximations = header.approximations;
  const DiscreteLoop headerLoop = augmentedLoop(header.model, Mplus, z0);
  if (v.solve.certified) {
    // The header's constants differ from the solve's by float rounding; the P in hand
    // usually proves them too, and a solve is needed only when it does not.
    v.header.search = v.solve.search;
    v.header.cert = certifyDiscrete(headerLoop, v.solve.search.P, opts.requiredRelativeMargin);
    v.header.certified = v.header.cert.certified();
    v.headerSameP = v.header.certified;
  }
  if (!v.header.certified) v.header = certifyAtRate(headerLoop, opts, solver, quick);
  v.arithmeticNote = arithmeticNote(spec);
  return v;
}

std::string sampledSummary(const SampledVerdict& v) {
  std::ostringstream s;
  s << "discrete (Euler, " << hz(v.rateHz) << "): ";
  if (!v.covered) return s.str() + "not covered (" + v.notCovered + ")";
  s << (v.certifiedAtRate() ? "certified" : "NOT certified");
  if (v.relaxation != "vertices") s << " (" << v.relaxation << " relaxation)";
  if (v.range.found)
    s << "; certified rates >= " << hz(v.range.lowestHz);
  else
    s << "; no certified rate up to " << hz(v.range.refusedHz);
  return s.str();
}

}  // namespace obsctl::sampled
