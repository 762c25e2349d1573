#include "run/rc_filter.hpp"

#include <cmath>
#include <stdexcept>

namespace obsctl::run {

RcFilter::RcFilter(const RcParams& rc, double clockHz, double outputInterval, bool initialLevel,
                   std::uint64_t startCycle)
    : rc_(rc), hz_(clockHz), interval_(outputInterval), level_(initialLevel), cycle_(startCycle), v_(rc.v0) {
  if (!(rc.tau() > 0) || !(clockHz > 0) || !(outputInterval > 0))
    throw std::invalid_argument("RC filter: tau, clock and output interval must be positive");
  duty_ = initialLevel ? 1.0 : 0.0;
  // The first point is the first output time at or after the start.
  nextPoint_ = static_cast<std::uint64_t>(std::ceil(static_cast<double>(startCycle) / clockHz / outputInterval));
}

double RcFilter::currentDuty(std::uint64_t cycle) const {
  // A pin that has not risen for two periods is idle (duty 0 disconnects it): its level is its duty.
  if (period_ == 0 || !lastRise_ || cycle - *lastRise_ > 2 * period_) return level_ ? 1.0 : 0.0;
  return duty_;
}

void RcFilter::evolveTo(std::uint64_t cycle) {
  const double target = level_ ? rc_.vHigh : 0.0;
  const double t0 = static_cast<double>(cycle_) / hz_;
  const double t1 = static_cast<double>(cycle) / hz_;
  const double v0 = v_;
  // Each point is evaluated from the segment's start, not from the previous point, so the
  // rounding does not accumulate across points.
  for (;;) {
    const double t = static_cast<double>(nextPoint_) * interval_;
    if (t > t1) break;
    points_.push_back({t, target + (v0 - target) * std::exp(-(t - t0) / rc_.tau()), currentDuty(cycle)});
    ++nextPoint_;
  }
  v_ = target + (v0 - target) * std::exp(-(t1 - t0) / rc_.tau());
  cycle_ = cycle;
}

void RcFilter::onEdge(const sim::Edge& edge) {
  if (edge.level == level_) return;
  if (edge.level) {
    if (lastRise_ && lastFall_ && *lastFall_ > *lastRise_) {
      period_ = edge.cycle - *lastRise_;
      duty_ = static_cast<double>(*lastFall_ - *lastRise_) / static_cast<double>(period_);
    }
    lastRise_ = edge.cycle;
  } else {
    lastFall_ = edge.cycle;
  }
  level_ = edge.level;
}

void RcFilter::advance(const std::vector<sim::Edge>& edges, std::uint64_t upTo) {
  for (const sim::Edge& e : edges) {
    if (e.cycle < cycle_) continue;  // already accounted for (a trace not cleared between calls)
    if (e.cycle > upTo) break;
    evolveTo(e.cycle);
    onEdge(e);
  }
  if (upTo > cycle_) evolveTo(upTo);
}

RcSteadyState steadyState(const RcParams& rc, double duty, double periodSeconds) {
  const double tau = rc.tau();
  const double V = rc.vHigh;
  const double high = duty * periodSeconds;
  const double low = periodSeconds - high;
  // expm1 keeps 1 - exp(-h) exact for the short PWM periods (T / tau ~ 1e-4).
  const double oneMinusEHigh = -std::expm1(-high / tau);
  const double oneMinusELow = -std::expm1(-low / tau);
  const double oneMinusEPeriod = -std::expm1(-periodSeconds / tau);
  // vMax = V + (vMin - V) eHigh and vMin = vMax eLow, solved for the fixed point.
  RcSteadyState s;
  s.vMax = V * oneMinusEHigh / oneMinusEPeriod;
  s.vMin = s.vMax * (1 - oneMinusELow);
  // Mean = (integral over the high part + integral over the low part) / T.
  const double highIntegral = V * high + (s.vMin - V) * tau * oneMinusEHigh;
  const double lowIntegral = s.vMax * tau * oneMinusELow;
  s.mean = (highIntegral + lowIntegral) / periodSeconds;
  return s;
}

}  // namespace obsctl::run
