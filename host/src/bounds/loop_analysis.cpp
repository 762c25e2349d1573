#include "bounds/loop_analysis.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>
#include <optional>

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

// The largest amplitude in [0, 1] that `proves`: a bisection to 1/256 on `finds` (cheaper,
// not exact), then the largest amplitude it found proven, stepping down the found ones
// until one is. refused is where the bisection ended.
template <typename Finds, typename Proves>
void bisectThenProve(const Finds& finds, const Proves& proves, AmplitudeRange& r) {
  std::vector<double> found;
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 8; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (finds(mid)) {
      lo = mid;
      found.push_back(mid);
    } else {
      hi = mid;
    }
  }
  r.refused = hi;
  for (auto a = found.rbegin(); a != found.rend(); ++a)
    if (proves(*a)) {
      r.proven = *a;
      break;
    }
}

AmplitudeRange largest(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                       bool onF, double rateHz, const solver::SdpSolver& solver, const solver::SdpOptions& options) {
  AmplitudeRange r;
  if (!certified(spec, poly, K, L, Noise{0.0, onF}, rateHz, solver, options)) {
    r.refused = 0.0;
    return r;
  }
  // The search steps by the solver alone; the exact check proves its end.
  bisectThenProve([&](double a) { return solverFinds(spec, poly, K, L, Noise{a, onF}, rateHz, solver, options); },
                  [&](double a) { return certified(spec, poly, K, L, Noise{a, onF}, rateHz, solver, options); }, r);
  return r;
}

// The vertex sets that every noise of the list lies inside: for each shape (noise on y
// alone, on y and f) the largest amplitude's vertices (a smaller amplitude's vertices are
// convex combinations of them, and the decay condition is concave in Phi), and the clean
// loop's when there is no noise. One P for their union serves every noise of the list.
// first marks the vertices of the shape with the larger amplitude: where the solve starts
// (solveDecay), as the likelier to bind.
struct Covering {
  std::vector<LoopVertex> vertices;
  std::vector<bool> first;
};
Covering coveringVertices(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                          const std::vector<Noise>& noises) {
  Noise largestY{0.0, false}, largestYF{0.0, true};
  for (const Noise& n : noises) {
    Noise& to = n.onF ? largestYF : largestY;
    to.amplitudeY = std::max(to.amplitudeY, n.amplitudeY);
  }
  const bool yfFirst = largestYF.amplitudeY >= largestY.amplitudeY;
  Covering out;
  for (const Noise& n : {largestY, largestYF})
    if (n.amplitudeY > 0)
      for (LoopVertex& v : loopVertices(spec, poly, K, L, n)) {
        out.vertices.push_back(std::move(v));
        out.first.push_back(n.onF == yfFirst);
      }
  if (out.vertices.empty()) {
    out.vertices = loopVertices(spec, poly, K, L, Noise{});
    out.first.clear();
  }
  return out;
}

// A P for the vertices with a fast decay, in a solve or two instead of fastestDecay's
// bisection: V cannot decay faster than e^(-2 alpha t) where alpha is the slowest vertex's
// distance of its eigenvalues from the imaginary axis, so the solve asks for half of
// that, then a quarter, then none.
std::optional<verify::RationalMatrix> commonDecayP(const Covering& covering, double rateHz, const solver::SdpSolver& solver,
                                                   const solver::SdpOptions& options) {
  const std::vector<LoopVertex>& vertices = covering.vertices;
  double alpha = std::numeric_limits<double>::infinity();
  for (const LoopVertex& v : vertices) {
    const Eigen::MatrixXd phi = v.phi.toLongDouble().cast<double>();
    alpha = std::min(alpha, -Eigen::EigenSolver<Eigen::MatrixXd>(phi, false).eigenvalues().real().maxCoeff());
  }
  if (!(alpha > 0)) return std::nullopt;
  for (const double fraction : {1.0, 0.5, 0.0})
    if (auto P = solveDecay(vertices, rateHz, fraction * alpha, solver, options, covering.first)) return P;
  return std::nullopt;
}

// The largest amplitude one P proves for a noise shape: a bisection to 1/256 on the
// double test (a Cholesky factorisation per vertex, no solve), then its largest passing
// amplitude proven exactly, stepping down the passing ones until one is.
AmplitudeRange largestWith(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                           bool onF, double rateHz, const verify::RationalMatrix& P) {
  AmplitudeRange r;
  r.withOneP = true;
  const Eigen::MatrixXd p = P.toLongDouble().cast<double>();
  const double h = rateHz > 0 ? 1.0 / rateHz : 0.0;
  // The vertices come in pairs sigma = -a, +a and Phi is affine in sigma: Phi = Phi0 +- a D.
  std::vector<std::pair<Eigen::MatrixXd, Eigen::MatrixXd>> affine;
  const std::vector<LoopVertex> unit = loopVertices(spec, poly, K, L, Noise{1.0, onF});
  for (std::size_t k = 0; k + 1 < unit.size(); k += 2) {
    const Eigen::MatrixXd minus = unit[k].phi.toLongDouble().cast<double>(), plus = unit[k + 1].phi.toLongDouble().cast<double>();
    affine.emplace_back(0.5 * (plus + minus), 0.5 * (plus - minus));
  }
  const auto passes = [&](double a) {
    for (const auto& [phi0, d] : affine)
      for (const double sigma : {-a, a}) {
        const Eigen::MatrixXd phi = phi0 + sigma * d;
        const Eigen::MatrixXd pphi = p * phi;
        const Eigen::MatrixXd block = -(pphi + pphi.transpose()) - h * phi.transpose() * pphi;
        if (Eigen::LLT<Eigen::MatrixXd>(block).info() != Eigen::Success) return false;
      }
    return true;
  };
  bisectThenProve(passes,
                  [&](double a) { return checkDecay(loopVertices(spec, poly, K, L, Noise{a, onF}), rateHz, P, 0).empty(); }, r);
  // The clean loop needs its own exact check only when no amplitude was proven: at sigma = 0
  // each Phi is the midpoint of its sigma = -a and +a vertices (Phi is affine in sigma, and
  // b'' enters only times sigma), and the set of Phi that P certifies is convex, so a proof
  // at any a > 0 proves a = 0.
  if (r.proven == 0.0 && !checkDecay(loopVertices(spec, poly, K, L, Noise{0.0, onF}), rateHz, P, 0).empty()) r.refused = 0.0;
  return r;
}

}  // namespace

std::vector<ScenarioBound> fixedPointBounds(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K,
                                            const Eigen::MatrixXd& L, const Eigen::VectorXd& peaks,
                                            const solver::SdpSolver& solver, const solver::SdpOptions& options,
                                            verify::RationalMatrix* commonP, const RelaxedDecay* relaxedDecay) {
  std::vector<ScenarioBound> out;
  if (spec.firmware.arithmetic != "fixed") return out;
  const bool noiseModelled = noiseNotCovered(spec).empty();
  if (const std::string why = verticesNotCovered(spec, poly); !why.empty()) {
    if (relaxedDecay == nullptr || spec.truePlant) {
      ScenarioBound b;
      b.scenario = "all";
      b.decay.failure = b.bound.failure = why;
      out.push_back(b);
      return out;
    }
    const std::vector<NoiseScenario> scenarios = noiseScenarios(spec);
    const mpq_class h = 1 / mpq_class(spec.firmware.rateHz);
    for (std::size_t s = 0; s < scenarios.size(); ++s) {
      ScenarioBound b;
      b.scenario = scenarios[s].name;
      const codegen::FixedPointRounding rounding = codegen::fixedPointRounding(spec, K, L, peaks, static_cast<int>(s));
      b.noise = Noise{rounding.amplitudeY.get_d(), rounding.amplitudeF > 0};
      if (b.noise.amplitudeY > 0) {
        b.decay.failure = b.bound.failure =
            "noise not modelled on the D-scaled relaxation: its factors are not coordinates of the sampled-data certificate";
      } else {
        b.decay.proven = true;
        b.decay.P = relaxedDecay->P;
        b.decay.rho = relaxedDecay->rho;
        b.decay.lambda = (1 - relaxedDecay->rho) / h;
        b.bound = ultimateBound(spec, b.decay.P, b.decay.rho, rounding);
      }
      out.push_back(std::move(b));
    }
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
  std::vector<codegen::FixedPointRounding> roundings;
  std::vector<Noise> modelled;
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    roundings.push_back(codegen::fixedPointRounding(spec, K, L, peaks, static_cast<int>(s)));
    const Noise noise{roundings.back().amplitudeY.get_d(), roundings.back().amplitudeF > 0};
    if (noise.amplitudeY == 0 || noiseModelled) modelled.push_back(noise);
  }
  // One solve for a P common to every scenario; each scenario's decay is then that P's,
  // proven over its own vertices. A scenario it does not prove gets its own search.
  const double rate = spec.firmware.rateHz;
  const std::optional<verify::RationalMatrix> common = commonDecayP(coveringVertices(spec, poly, K, L, modelled), rate, solver, options);
  if (commonP != nullptr && common) *commonP = *common;
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    ScenarioBound b;
    b.scenario = scenarios[s].name;
    const codegen::FixedPointRounding& rounding = roundings[s];
    b.noise = Noise{rounding.amplitudeY.get_d(), rounding.amplitudeF > 0};
    if (b.noise.amplitudeY > 0 && !noiseModelled) {
      b.decay.failure = "noise not modelled: " + noiseNotCovered(spec);
      b.bound.failure = b.decay.failure;
    } else {
      const std::vector<LoopVertex> vertices = loopVertices(spec, poly, K, L, b.noise);
      if (common) b.decay = decayOf(vertices, rate, *common);
      if (!b.decay.proven) b.decay = fastestDecay(vertices, rate, solver, options);
      if (b.decay.proven)
        b.bound = ultimateBound(spec, b.decay.P, b.decay.rho, rounding);
      else
        b.bound.failure = "no decay proven for the scenario's vertices: " + b.decay.failure;
    }
    out.push_back(std::move(b));
  }
  return out;
}

NoiseReport noiseVerdicts(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                          const verify::RationalMatrix* commonP, const solver::SdpSolver& solver,
                          const solver::SdpOptions& options) {
  NoiseReport r;
  r.notCovered = noiseNotCovered(spec);
  if (r.notCovered.empty()) r.notCovered = verticesNotCovered(spec, poly);
  if (!r.notCovered.empty()) return r;
  const double rate = spec.firmware.rateHz;
  std::vector<Noise> noises;
  for (const NoiseScenario& s : noiseScenarios(spec)) noises.push_back(Noise{s.amplitude, s.onF});
  std::optional<verify::RationalMatrix> P;
  if (commonP != nullptr) P = *commonP;
  if (!P) P = commonDecayP(coveringVertices(spec, poly, K, L, noises), rate, solver, options);
  if (P) {
    r.yContinuous = largestWith(spec, poly, K, L, false, 0.0, *P);
    r.yDiscrete = largestWith(spec, poly, K, L, false, rate, *P);
    r.yfContinuous = largestWith(spec, poly, K, L, true, 0.0, *P);
    r.yfDiscrete = largestWith(spec, poly, K, L, true, rate, *P);
  }
  for (const NoiseScenario& s : noiseScenarios(spec)) {
    NoiseVerdict v;
    v.scenario = s.name;
    v.noise = Noise{s.amplitude, s.onF};
    // A scenario's vertices are convex combinations of those of any larger amplitude of
    // its shape, and the set of Phi that P certifies is convex: the amplitude P proves
    // covers every smaller one.
    const AmplitudeRange& c = s.onF ? r.yfContinuous : r.yContinuous;
    const AmplitudeRange& d = s.onF ? r.yfDiscrete : r.yDiscrete;
    v.continuous = P && s.amplitude <= c.proven;
    v.discrete = P && s.amplitude <= d.proven;
    if (!v.continuous) v.continuous = certified(spec, poly, K, L, v.noise, 0.0, solver, options);
    if (!v.discrete) v.discrete = certified(spec, poly, K, L, v.noise, rate, solver, options);
    r.scenarios.push_back(v);
  }
  if (!P) {  // no common P: the search by solves
    r.yContinuous = largest(spec, poly, K, L, false, 0.0, solver, options);
    r.yDiscrete = largest(spec, poly, K, L, false, rate, solver, options);
    r.yfContinuous = largest(spec, poly, K, L, true, 0.0, solver, options);
    r.yfDiscrete = largest(spec, poly, K, L, true, rate, solver, options);
  }
  return r;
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
