#include "sampled/rate_range.hpp"

#include <cmath>
#include <sstream>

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
  double rate = std::max(options.minHz, std::round(options.startHz));
  if (tryRate(rate, v)) {
    ok = rate;
    okVerdict = v;
    while (bad == 0.0 && ok > options.minHz) {
      rate = std::max(options.minHz, std::floor(ok / 2));
      if (tryRate(rate, v)) {
        ok = rate;
        okVerdict = v;
      } else {
        bad = rate;
        badVerdict = v;
      }
    }
  } else {
    bad = rate;
    badVerdict = v;
    while (ok == 0.0 && bad < options.maxHz) {
      rate = std::min(options.maxHz, std::ceil(bad * 2));
      if (tryRate(rate, v)) {
        ok = rate;
        okVerdict = v;
      } else {
        bad = rate;
        badVerdict = v;
      }
    }
  }
  if (ok == 0.0) {
    refuse(bad, badVerdict);
    return out;
  }
  // Bisect (bad, ok] in whole Hz, geometrically, to the resolution.
  while (bad > 0.0 && ok - bad > std::max(1.0, options.resolution * ok)) {
    rate = std::round(std::sqrt(bad * ok));
    if (rate <= bad || rate >= ok) rate = std::floor((bad + ok) / 2);
    if (rate <= bad || rate >= ok) break;
    if (tryRate(rate, v)) {
      ok = rate;
      okVerdict = v;
    } else {
      bad = rate;
      badVerdict = v;
    }
  }
  out.found = true;
  out.lowestHz = ok;
  // The reported certificate at the lowest rate: the full check of the P found there.
  out.atLowest = certifyDiscrete(loopAt(ok), okVerdict.search.P, options.requiredRelativeMargin);
  if (bad > 0.0) refuse(bad, badVerdict);
  return out;
}

}  // namespace obsctl::sampled
