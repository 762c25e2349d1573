#include "reference/noise_signal.hpp"

#include <cmath>

namespace obsctl::reference {
namespace {
double frac(double v) { return v - std::floor(v); }
}  // namespace

double NoiseSignal::phase(double t) const {
  if (s_.f0 == s_.f1) return frac(s_.f0 * t);
  const double T = s_.sweepSeconds;
  const double sweeps = std::floor(t / T);
  const double tau = t - sweeps * T;
  // Each whole sweep adds (f0 + f1) / 2 * T turns; then the chirp's own phase.
  const double whole = frac(sweeps * frac(0.5 * (s_.f0 + s_.f1) * T));
  return frac(whole + frac(s_.f0 * tau) + frac((s_.f1 - s_.f0) * tau * tau / (2.0 * T)));
}

double NoiseSignal::factor(double t) const {
  if (clean()) return 1.0;
  return 1.0 + s_.amplitude * std::sin(2.0 * M_PI * phase(t));
}

}  // namespace obsctl::reference
