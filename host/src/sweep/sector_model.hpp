// The baselines see the plant as xdot = A x + B u + E w, y = C x, with the nonlinearity
// w bounded by a quadratic constraint: classical Lipschitz ||w|| <= gamma ||x|| (E = I,
// G = gamma I, one multiplier), or structured |w_k| <= gamma_k |x_jk| with w_k entering
// row i_k (E = [e_ik], G = diag(gamma_k) [e_jk^T], one multiplier per channel). In that form
// the observer and controller LMIs of both baselines are the same matrix code.
#pragma once

#include <Eigen/Dense>

#include "polytope/polytope.hpp"
#include "spec/spec.hpp"
#include "synth/scaling.hpp"

namespace obsctl::sweep {

struct SectorModel {
  Eigen::MatrixXd A, B, C;
  Eigen::MatrixXd E;  // n x k: where each channel enters
  Eigen::MatrixXd G;  // k x n: |w_k| <= |(G x)_k|, or ||w|| <= ||G x|| when shared
  bool sharedMultiplier = false;
  int channels() const { return static_cast<int>(E.cols()); }
  int multipliers() const { return sharedMultiplier ? 1 : channels(); }
};

// A is the plant's A and all of f is the nonlinearity, with gamma its Lipschitz constant.
SectorModel classicalModel(const Spec& spec, const Polytope& poly, double gamma);
// One channel per varying Jacobian entry of f, about the midpoint of its interval.
SectorModel structuredModel(const Polytope& poly);

// x = D xs, t = tau ts: A -> tau D^-1 A D, B -> tau D^-1 B, C -> C D, E -> tau D^-1 E, G -> G D.
SectorModel scaledModel(const SectorModel& m, const synth::Scaling& s);

}  // namespace obsctl::sweep
