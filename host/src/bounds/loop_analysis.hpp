// What obsctl synth and verify prove about the loop beyond the certificate of the design:
// per noise scenario, the fixed-point step's ultimate bound (ultimate_bound.hpp), and the
// noise as polytope coordinates: is the loop certified for every noise sequence of a
// scenario's amplitude, and up to which amplitude (docs/sampled-data.md).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "bounds/decay_lyapunov.hpp"
#include "bounds/ultimate_bound.hpp"
#include "polytope/polytope.hpp"
#include "solver/sdp.hpp"
#include "spec/spec.hpp"

namespace obsctl::bounds {

struct ScenarioBound {
  std::string scenario;
  Noise noise;             // as the chip applies it (its Q15 amplitude)
  DecayCertificate decay;  // the Euler loop at rate_hz over the scenario's vertices
  UltimateBound bound;     // of the fixed-point step with that decay
};

// One solve finds a P common to every scenario (over the vertices that cover them all);
// each scenario's decay is that P's, proven exactly over its own vertices (decayOf), and a
// scenario it does not prove gets its own search (fastestDecay). commonP, when given,
// receives that P (unchanged when no solve found one), for noiseVerdicts.
// peaks as for the fixed-point header (codegen::loopPeaks). An empty list when the spec's
// arithmetic is not fixed.
//
// A design on the D-scaled relaxation has no vertices to enumerate: given relaxedDecay (the
// sampled-data certificate proven on the relaxation for the clean Euler loop at rate_hz,
// sampled/relaxed_discrete.hpp: V(z+) <= rho V(z) on the whole box), the clean scenario's
// bound is proven with that P and rho; a scenario with noise is not (its factors are not
// coordinates of that certificate), and says so. Without it, every scenario says why not.
struct RelaxedDecay {
  verify::RationalMatrix P;
  mpq_class rho;
};
std::vector<ScenarioBound> fixedPointBounds(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K,
                                            const Eigen::MatrixXd& L, const Eigen::VectorXd& peaks,
                                            const solver::SdpSolver& solver, const solver::SdpOptions& options,
                                            verify::RationalMatrix* commonP = nullptr,
                                            const RelaxedDecay* relaxedDecay = nullptr);

struct NoiseVerdict {
  std::string scenario;
  Noise noise;
  bool continuous = false;  // a common V with dV/dt < 0 at every vertex, noise included
  bool discrete = false;    // a common V with V(z+) < V(z) for the Euler loop at rate_hz
};

// The largest amplitude certified, found by bisection to 1/256, each end proven: `proven`
// is certified exactly, `refused` (when below 1) is where the search found no certificate
// (not a proof that none exists).
struct AmplitudeRange {
  double proven = 0.0;
  double refused = 1.0;
  // The search kept one P (noiseVerdicts): refused is where that P fails the double test,
  // which says nothing about other P's.
  bool withOneP = false;
};

struct NoiseReport {
  std::string notCovered;  // why the noise model does not apply to this spec; empty when it does
  std::vector<NoiseVerdict> scenarios;
  AmplitudeRange yContinuous, yDiscrete;    // noise on y only (sine140's shape)
  AmplitudeRange yfContinuous, yfDiscrete;  // on y and f by the same factor (sine240, sweep)
};

// The search by solves (a dozen per shape and time base, each end proven): what obsctl
// report runs.
NoiseReport noiseReport(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                        const solver::SdpSolver& solver, const solver::SdpOptions& options);

// What obsctl synth runs: the same verdicts, each proven exactly with one P common to every
// scenario (commonP, e.g. fixedPointBounds', or one solve when null), a scenario it does
// not prove solved for on its own; and the largest amplitude that P proves for each shape,
// by a bisection on the double test and an exact check of its end (no solve).
NoiseReport noiseVerdicts(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                          const verify::RationalMatrix* commonP, const solver::SdpSolver& solver,
                          const solver::SdpOptions& options);

}  // namespace obsctl::bounds
