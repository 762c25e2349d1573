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
  // Channel k is stated as (E c_k, G / c_k): the same constraint, but the solver sees a
  // multiplier of order one (see scaledModel). Empty means all ones.
  Eigen::VectorXd channelScale;
  int channels() const { return static_cast<int>(E.cols()); }
  int multipliers() const { return sharedMultiplier ? 1 : channels(); }
};

// A is the plant's A and all of f is the nonlinearity, with gamma its Lipschitz constant.
SectorModel classicalModel(const Spec& spec, const Polytope& poly, double gamma);
// One channel per varying Jacobian entry of f, about the midpoint of its interval.
SectorModel structuredModel(const Polytope& poly);

// x = D xs, t = tau ts: A -> tau D^-1 A D, B -> tau D^-1 B, C -> C D, E -> tau D^-1 E, G -> G D;
// then each channel w_k -> w_k / c_k (E_k -> c_k E_k, G_k -> G_k / c_k) with c_k a power of two
// that makes ||E_k|| and ||G_k|| equal (one c for a shared multiplier). Without that last step
// the state scaling leaves E and G many orders apart (at gamma = 333300, |E| ~ 4e-6 and
// |G| ~ 650 for one channel), and since the multiplier is normalised to >= 1, G^T T G forces
// the Lyapunov matrix to a spread CSDP cannot handle (it then claims infeasibility).
SectorModel scaledModel(const SectorModel& m, const synth::Scaling& s);

// The multipliers of the original model from those the solver found for `solved`
// (= scaledModel(original, s)): the observer's T = C^-1 Ts C^-1 / tau and the
// controller's M = tau C Ms C, with C = diag(channelScale).
Eigen::MatrixXd observerMultiplierBack(const SectorModel& solved, const Eigen::MatrixXd& ts, double tau);
Eigen::MatrixXd controllerMultiplierBack(const SectorModel& solved, const Eigen::MatrixXd& ms, double tau);

}  // namespace obsctl::sweep
