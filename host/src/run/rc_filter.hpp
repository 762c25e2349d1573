// The paper's RC filter on a PWM pin, reconstructed exactly from the pin's edges. The pin is a
// 0 / vHigh square wave, so between two edges the capacitor voltage is the exact solution
//   v(t) = V + (v0 - V) exp(-(t - t0) / tau),   V = 0 or vHigh, tau = R C,
// and no integration step is involved: points are evaluated at fixed output times.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "simavr/pin_trace.hpp"
#include "spec/pwm_channel.hpp"

namespace obsctl::run {

struct RcPoint {
  double t = 0.0;      // simulated seconds
  double volts = 0.0;  // RC output
  double duty = 0.0;   // high fraction of the last complete PWM period (0 or 1 when the pin is idle)
};

class RcFilter {
 public:
  // Output points at t = k * outputInterval (k >= 0) from cycle 0 of the simulation.
  RcFilter(const RcParams& rc, double clockHz, double outputInterval, bool initialLevel, std::uint64_t startCycle);

  // Edges in time order, none before the last call's `upTo`; then evolves to `upTo`,
  // emitting every output point at or before it.
  void advance(const std::vector<sim::Edge>& edges, std::uint64_t upTo);

  const std::vector<RcPoint>& points() const { return points_; }
  double volts() const { return v_; }

 private:
  void evolveTo(std::uint64_t cycle);
  void onEdge(const sim::Edge& edge);
  double currentDuty(std::uint64_t cycle) const;

  RcParams rc_;
  double hz_;
  double interval_;
  bool level_;
  std::uint64_t cycle_;  // where v_ holds
  double v_;
  std::uint64_t nextPoint_ = 0;  // index k of the next output point
  std::optional<std::uint64_t> lastRise_, lastFall_;
  std::uint64_t period_ = 0;  // cycles of the last complete period, 0 before one
  double duty_ = 0.0;
  std::vector<RcPoint> points_;
};

// Closed form of the periodic steady state under a constant duty d and period T: the
// voltage at the rising edge (minimum), at the falling edge (maximum), and the mean over a
// period (which is exactly d vHigh: no mean current flows into the capacitor).
struct RcSteadyState {
  double vMin = 0.0, vMax = 0.0, mean = 0.0;
};
RcSteadyState steadyState(const RcParams& rc, double duty, double periodSeconds);

}  // namespace obsctl::run
