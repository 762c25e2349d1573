#include "bounds/loop_analysis.hpp"

#include "codegen/fixed_point_writer.hpp"
#include "spec/noise_scenarios.hpp"

namespace obsctl::bounds {
namespace {

bool certified(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
               const Noise& noise, double rateHz, const solver::SdpSolver& solver, const solver::SdpOptions& options) {
  return fastestDecay(loopVertices(spec, poly, K, L, noise), rateHz, solver, options, false).proven;
}

// The solver alone (no exact check): what the amplitude search steps by.
bool solverFinds(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                 const Noise& noise, double rateHz, const solver::SdpSolver& solver, const solver::SdpOptions& options) {
  return solvedDecay(loopVertices(spec, poly, K, L, noise), rateHz, solver, options);
}

AmplitudeRange largest(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                       bool onF, double rateHz, const solver::SdpSolver& solver, const solver::SdpOptions& options) {
  AmplitudeRange r;
  if (!certified(spec, poly, K, L, Noise{0.0, onF}, rateHz, solver, options)) {
    r.refused = 0.0;
    return r;
  }
  // The search steps by the solver; then the largest amplitude it found is proven
  // exactly, stepping down the ones it found until one is.
  std::vector<double> found;
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 8; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (solverFinds(spec, poly, K, L, Noise{mid, onF}, rateHz, solver, options)) {
      lo = mid;
      found.push_back(mid);
    } else {
      hi = mid;
    }
  }
  r.refused = hi;
  for (auto a = found.rbegin(); a != found.rend(); ++a)
    if (certified(spec, poly, K, L, Noise{*a, onF}, rateHz, solver, options)) {
      r.proven = *a;
      break;
    }
  return r;
}

}  // namespace

std::vector<ScenarioBound> fixedPointBounds(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K,
                                            const Eigen::MatrixXd& L, const Eigen::VectorXd& peaks,
                                            const solver::SdpSolver& solver, const solver::SdpOptions& options) {
  std::vector<ScenarioBound> out;
  if (spec.firmware.arithmetic != "fixed") return out;
  const bool noiseModelled = noiseNotCovered(spec).empty();
  if (const std::string why = verticesNotCovered(spec, poly); !why.empty()) {
    ScenarioBound b;
    b.scenario = "all";
    b.decay.failure = b.bound.failure = why;
    out.push_back(b);
    return out;
  }
  if (spec.truePlant) {
    // The chip's plant step integrates [plant.true], the certificate the design model.
    ScenarioBound b;
    b.scenario = "all";
    b.decay.failure = b.bound.failure = "the emulated plant is [plant.true], not the design model the certificate is for";
    out.push_back(b);
    return out;
  }
  const std::vector<NoiseScenario> scenarios = noiseScenarios(spec);
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    ScenarioBound b;
    b.scenario = scenarios[s].name;
    const codegen::FixedPointRounding rounding = codegen::fixedPointRounding(spec, K, L, peaks, static_cast<int>(s));
    b.noise = Noise{rounding.amplitudeY.get_d(), rounding.amplitudeF > 0};
    if (b.noise.amplitudeY > 0 && !noiseModelled) {
      b.decay.failure = "noise not modelled: " + noiseNotCovered(spec);
      b.bound.failure = b.decay.failure;
    } else {
      b.decay = fastestDecay(loopVertices(spec, poly, K, L, b.noise), spec.firmware.rateHz, solver, options);
      if (b.decay.proven)
        b.bound = ultimateBound(spec, b.decay.P, b.decay.rho, rounding);
      else
        b.bound.failure = "no decay proven for the scenario's vertices: " + b.decay.failure;
    }
    out.push_back(std::move(b));
  }
  return out;
}

NoiseReport noiseReport(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                        const solver::SdpSolver& solver, const solver::SdpOptions& options) {
  NoiseReport r;
  r.notCovered = noiseNotCovered(spec);
  if (r.notCovered.empty()) r.notCovered = verticesNotCovered(spec, poly);
  if (!r.notCovered.empty()) return r;
  const double rate = spec.firmware.rateHz;
  for (const NoiseScenario& s : noiseScenarios(spec)) {
    NoiseVerdict v;
    v.scenario = s.name;
    v.noise = Noise{s.amplitude, s.onF};
    v.continuous = certified(spec, poly, K, L, v.noise, 0.0, solver, options);
    v.discrete = certified(spec, poly, K, L, v.noise, rate, solver, options);
    r.scenarios.push_back(v);
  }
  r.yContinuous = largest(spec, poly, K, L, false, 0.0, solver, options);
  r.yDiscrete = largest(spec, poly, K, L, false, rate, solver, options);
  r.yfContinuous = largest(spec, poly, K, L, true, 0.0, solver, options);
  r.yfDiscrete = largest(spec, poly, K, L, true, rate, solver, options);
  return r;
}

}  // namespace obsctl::bounds
