#include "report/noise_claims.hpp"

#include <sstream>

#include "bounds/loop_analysis.hpp"

namespace obsctl::report {
namespace {

std::string verdict(bool certified) { return certified ? "certified" : "not certified"; }

std::string range(const bounds::AmplitudeRange& r) {
  if (r.refused == 0.0) return "none (not certified without noise)";
  std::ostringstream s;
  s.precision(4);
  s << r.proven;
  if (r.refused < 1.0) s << " (" << r.refused << " not found by the solver)";
  else s << " (the whole range searched, below 1)";
  return s.str();
}

}  // namespace

Section noiseSection(const DesignFacts& f, const solver::SdpSolver& solver, const solver::SdpOptions& options) {
  Section s;
  s.title = "The paper's noise inside the certificate";
  s.intro =
      "The scenarios multiply y, and for sine240 and sweep also f, by 1 + a s with |s| <= 1. That is a bounded "
      "perturbation proportional to the state, so it enters the polytope as more coordinates (s, and the output's "
      "mean-value point between x and 0) instead of being judged by simulation. Certified means: one quadratic V "
      "decreases at every vertex, so the loop converges for every noise sequence of that amplitude, whatever its "
      "frequency (the chip's aliasing included); the guaranteed cost is not claimed under noise. The paper only "
      "simulated these runs. Continuous is the loop of the paper; Euler is the loop the firmware runs at rate_hz, in "
      "exact arithmetic (the fixed-point rounding is the subject of obsctl synth's ultimate bound). Each verdict and "
      "each largest amplitude is proven by an exact LDL^T; the amplitude just above it is where the solver found "
      "nothing, which is not a proof that nothing exists.";
  if (!f.run.certified()) {
    s.claims.add(measuredOnly("noise.design", "The shipped design", Value::missing("the design is not certified")));
    return s;
  }
  const bounds::NoiseReport r = bounds::noiseReport(f.spec, f.poly, f.run.design.K, f.run.design.L, solver, options);
  if (!r.notCovered.empty()) {
    s.claims.add(measuredOnly("noise.model", "The noise model applies to this spec", Value::text("no: " + r.notCovered)));
    return s;
  }
  for (const bounds::NoiseVerdict& v : r.scenarios) {
    if (v.noise.amplitudeY == 0.0) continue;
    std::ostringstream what;
    what << v.scenario << ": certified for every noise sequence of amplitude " << v.noise.amplitudeY << " on y"
         << (v.noise.onF ? " and f" : "");
    s.claims.add(measuredOnly("noise." + v.scenario, what.str(),
                              Value::text("continuous " + verdict(v.continuous) + "; Euler at " +
                                          std::to_string(static_cast<long>(f.spec.firmware.rateHz)) + " Hz " +
                                          verdict(v.discrete))));
  }
  s.claims.add(measuredOnly("noise.largest_y", "Largest amplitude certified, noise on y only (sine140's shape)",
                            Value::text("continuous " + range(r.yContinuous) + "; Euler " + range(r.yDiscrete))));
  s.claims.add(measuredOnly("noise.largest_yf", "Largest amplitude certified, noise on y and f (sine240's and sweep's shape)",
                            Value::text("continuous " + range(r.yfContinuous) + "; Euler " + range(r.yfDiscrete))));
  return s;
}

}  // namespace obsctl::report
