// The observer designed with the noise in its polytope (docs/sampled-data.md, "Designing
// with the noise"): step 2 of the method, K fixed, over the loop's vertices with the
// noise coordinates added (loop_vertices.hpp) at amplitude a, both shapes (noise on y
// alone, and on y and f by the same factor). Its certificate then holds for every noise
// sequence of amplitude up to a, cost bound included, and without noise (sigma = 0 lies
// between the vertices).
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>

#include "polytope/polytope.hpp"
#include "solver/sdp.hpp"
#include "spec/spec.hpp"

namespace obsctl::bounds {

struct NoiseDesign {
  Eigen::MatrixXd L, Pc, P0;
  double costBound = 0.0;  // x0^T Pc x0 + e0^T P0 e0
};

// He(P Phi_v) + T^T M+ T <= -eps I at every noisy vertex, P = diag(Pc, P0), Z = P0 L,
// ||L|| <= the spec's L_max, least cost bound. Nothing when the solver finds no solution.
// The caller proves the result (certifyAugmented, and the noise verdict at a).
std::optional<NoiseDesign> designObserverForNoise(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K,
                                                  const Eigen::MatrixXd& Mplus, double amplitude,
                                                  const solver::SdpSolver& solver, const solver::SdpOptions& options,
                                                  std::string& message);

}  // namespace obsctl::bounds
