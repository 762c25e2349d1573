#include "sampled/rate_range.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Eigenvalues>

namespace obsctl::sampled {

RateVerdict certifyAtRate(const DiscreteLoop& loop, const RateRangeOptions& options, const solver::SdpSolver& solver,
                          const solver::SdpOptions& sdp, bool full) {
  RateVerdict v;
  v.search = findDiscreteLyapunov(loop, options.shape, options.scale, solver, sdp, options.timeScale);
  if (!v.search.solved()) return v;
  if (full) {
    v.cert = certifyDiscrete(loop, v.search.P, options.requiredRelativeMargin);
    v.certified = v.cert.certified();
  } else {
    v.certified = provenDiscrete(loop, v.search.P, options.requiredRelativeMargin);
  }
  return v;
}

namespace {

std::string reasonOf(double rate, const RateVerdict& v) {
  std::ostringstream s;
  s << rate << " Hz: ";
  if (!v.search.solved()) {
    s << "no P (" << solver::toString(v.search.solve.status)
      << (v.search.provenImpossible() ? ", infeasibility proven exactly: no quadratic certificate exists"
                                      : v.search.solve.status == solver::SdpStatus::Infeasible ? ", as CSDP claims; not proven exactly" : "")
      << ")";
  } else {
    s << "the P found does not pass the exact check"
      << (v.cert.check.failures.empty() ? "" : " (" + v.cert.check.failures.front() + ")");
  }
  return s.str();
}

}  // namespace

namespace {

// The longest step P allows at every vertex of loop, in double: -(He(P Phi) + Qt) >
// h Phi^T P Phi with Phi = (Ad - I) / h and Qt = W / h, both exact before the rounding.
// 0 when P fails even as h -> 0.
double longestStep(const DiscreteLoop& loop, const Eigen::MatrixXd& P) {
  const RationalMatrix I = RationalMatrix::identity(loop.dimension);
  const Eigen::MatrixXd Qt = ((1 / loop.h) * loop.costWeight).toLongDouble().cast<double>();
  double longest = std::numeric_limits<double>::infinity();
  for (const DiscreteVertex& v : loop.vertices) {
    const Eigen::MatrixXd phi = ((1 / loop.h) * (v.step - I)).toLongDouble().cast<double>();
    const Eigen::MatrixXd pphi = P * phi;
    const Eigen::MatrixXd a = -(pphi + pphi.transpose() + Qt);
    const Eigen::MatrixXd b = phi.transpose() * pphi;
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (b + b.transpose()), 0.5 * (a + a.transpose()),
                                                                  Eigen::EigenvaluesOnly);
    if (eig.info() != Eigen::Success) return 0.0;  // a is not positive definite
    const double largest = eig.eigenvalues().maxCoeff();
    if (largest > 0) longest = std::min(longest, 1 / largest);
  }
  return longest;
}

}  // namespace

RateRange rangeOfCertificate(const LoopAtRate& loopAt, const Eigen::MatrixXd& P, double provenHz,
                             const RateRangeOptions& options) {
  RateRange out;
  out.searched = false;
  out.found = true;
  out.lowestHz = provenHz;
  const double step = longestStep(loopAt(provenHz), P);
  double rate = step > 0 ? std::max(options.minHz, std::ceil(1 / step)) : provenHz;
  for (int tries = 0; rate < provenHz && tries < 8; ++tries) {
    if (provenDiscrete(loopAt(rate), P, options.requiredRelativeMargin)) {
      out.lowestHz = rate;
      break;
    }
    rate = std::ceil(rate + 0.25 * (provenHz - rate));  // towards the rate proven already
  }
  return out;  // atLowest stays empty: the check at lowestHz was provenDiscrete's
}

RateRange certifiedRateRange(const LoopAtRate& loopAt, const RateRangeOptions& options, const solver::SdpSolver& solver,
                             const solver::SdpOptions& sdp) {
  RateRange out;
  solver::SdpOptions quick = sdp;
  quick.checkInfeasibility = false;
  const auto tryRate = [&](double rate, RateVerdict& verdict) {
    ++out.solves;
    verdict = certifyAtRate(loopAt(rate), options, solver, quick, false);
    return verdict.certified;
  };
  const auto refuse = [&](double rate, RateVerdict& verdict) {
    if (options.proveRefusal && verdict.search.solve.status == solver::SdpStatus::Infeasible) {
      solver::SdpOptions checked = sdp;
      checked.checkInfeasibility = true;
      ++out.solves;
      verdict = certifyAtRate(loopAt(rate), options, solver, checked, false);
    }
    out.refusedHz = rate;
    out.refusalProven = verdict.search.provenImpossible();
    out.refusalReason = reasonOf(rate, verdict);
  };
  // Whole rates: the firmware's rate is a whole number of Hz.
  double ok = 0.0, bad = 0.0;
  RateVerdict okVerdict, badVerdict, v;
  // One rate tried: the certified end (ok) or the refused end (bad) moves to it.
  const auto probe = [&](double rate) {
    const bool certified = tryRate(rate, v);
    (certified ? ok : bad) = rate;
    (certified ? okVerdict : badVerdict) = v;
    return certified;
  };
  if (probe(std::max(options.minHz, std::round(options.startHz)))) {
    while (bad == 0.0 && ok > options.minHz) probe(std::max(options.minHz, std::floor(ok / 2)));
  } else {
    while (ok == 0.0 && bad < options.maxHz) probe(std::min(options.maxHz, std::ceil(bad * 2)));
  }
  if (ok == 0.0) {
    refuse(bad, badVerdict);
    return out;
  }
  // Bisect (bad, ok] in whole Hz, geometrically, to the resolution.
  while (bad > 0.0 && ok - bad > std::max(1.0, options.resolution * ok)) {
    double rate = std::round(std::sqrt(bad * ok));
    if (rate <= bad || rate >= ok) rate = std::floor((bad + ok) / 2);
    if (rate <= bad || rate >= ok) break;
    probe(rate);
  }
  out.found = true;
  out.lowestHz = ok;
  // The reported certificate at the lowest rate: the full check of the P found there.
  out.atLowest = certifyDiscrete(loopAt(ok), okVerdict.search.P, options.requiredRelativeMargin);
  if (bad > 0.0) refuse(bad, badVerdict);
  return out;
}

}  // namespace obsctl::sampled
