// A noise scenario as the continuous-time signal the paper means, not as the sampled
// loop applies it: factor(t) = 1 + a sin(2 pi phi(t)), phi in turns, with the sweep's
// frequency going linearly f0 -> f1 over sweepSeconds and then starting again (the phase
// runs on). Unlike the chip at 1 kHz, nothing aliases here: 3800 Hz is 3800 Hz.
#pragma once

#include "spec/noise_scenarios.hpp"

namespace obsctl::reference {

class NoiseSignal {
 public:
  explicit NoiseSignal(const NoiseScenario& scenario) : s_(scenario) {}
  bool clean() const { return s_.amplitude == 0.0; }
  bool onF() const { return s_.onF; }
  // Phase in turns, reduced to [0, 1) term by term so it keeps its precision for long t.
  double phase(double t) const;
  double factor(double t) const;

 private:
  NoiseScenario s_;
};

}  // namespace obsctl::reference
