// Step 1 and step 2 with the D-scaled relaxation instead of one block per vertex
// (docs/relaxation.md). With the varying entries written as
// A(a) = Am + E diag(delta) F (relax/lft.hpp), a vertex block is N + He(U diag(delta) V);
// for a diagonal D > 0 and |delta_k| <= 1,
//   He(U diag(delta) V) <= U D^-1 U^T + V^T D V,
// so [[N + V^T D V, U], [U^T, -D]] < 0 implies every vertex block < 0 (and every block
// inside the box). One LMI of size n + r + q (step 1) or 2n + 2q + r (step 2) replaces
// 2^q (4^q 2^r) vertex blocks; it is only sufficient, so it can lose against them.
#pragma once

#include <Eigen/Dense>

#include "solver/sdp.hpp"
#include "synth/scaling.hpp"
#include "synth/synthesis.hpp"

namespace obsctl::relax {

// Step 1 in W = Pc^-1 coordinates. The multiplier of the Pc-form block
// [[He(Pc (Am - B K)) + ... + F^T D F, Pc E], [E^T Pc, -D]] is D = 1 / lambda, where
// lambda is the multiplier the W-form solve carries.
struct RelaxedController {
  synth::StepOutcome outcome;
  Eigen::MatrixXd K, W;
  Eigen::VectorXd multiplier;  // D of the Pc form, one entry per varying entry of df/dx
};
RelaxedController solveControllerRelaxed(const synth::DesignData& data, const solver::SdpSolver& solver,
                                         const solver::SdpOptions& options);

// Step 2 for a fixed K. The multiplier has 2q + r entries: a_c, a_o, then b. With
// pcShape, Pc is restricted to alpha * pcShape (alpha > 0 a variable; step 1's Pc is the
// natural shape): a restriction, so still sound, and the solve loses n (n + 1) / 2 - 1 of
// its about n^2 + n p variables, whose square (CSDP's dense Schur complement) and cube
// (its Cholesky factorisation) set the time at large n.
struct RelaxedObserver {
  synth::StepOutcome outcome;
  Eigen::MatrixXd L, Pc, P0;
  Eigen::VectorXd multiplier;
};
RelaxedObserver solveObserverRelaxed(const synth::DesignData& data, const Eigen::MatrixXd& K,
                                     const solver::SdpSolver& solver, const solver::SdpOptions& options,
                                     const Eigen::MatrixXd* pcShape = nullptr);

// For gains and Lyapunov matrices from elsewhere (a gains file without its multiplier):
// the multiplier D that maximises step 2's relaxation margin, in the original coordinates.
// A small LMI (2q + r + 1 variables, one block of size 2n + 2q + r); empty when the solve
// fails. Only a candidate: certifyAugmentedRelaxed proves or refuses it.
Eigen::VectorXd findAugmentedMultiplier(const synth::DesignData& data, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                        const Eigen::MatrixXd& Pc, const Eigen::MatrixXd& P0, const solver::SdpSolver& solver,
                                        const solver::SdpOptions& options);

// Multipliers mapped from solver coordinates (synth::Scaling) to the original ones, so
// that the original relaxation block is the scaled one mapped back by the same congruence.
Eigen::VectorXd controllerMultiplierBack(const synth::Scaling& s, const Polytope& original, const Eigen::VectorXd& d);
Eigen::VectorXd augmentedMultiplierBack(const synth::Scaling& s, const Polytope& original, const Eigen::VectorXd& d);

}  // namespace obsctl::relax
