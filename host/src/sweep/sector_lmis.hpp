// The baselines' LMIs, written as matrix code. Both are homogeneous in their variables,
// so "block <= -I" is as feasible as "block < 0" and fixes the scale. What the exact check
// measures is the margin relative to the block's size, so that is what is optimised:
// -s Mt <= block <= -Mt, minimise s, where Mt = diag(metric) (n + k entries: state part,
// then channels) is the congruence that maps the solver's block to the original one, so
// that the block in the ORIGINAL coordinates lies between -s I and -I. The gain is bounded
// as in the DMVT steps (||L|| <= maxGain, ||K|| <= maxGain, in the solver's coordinates),
// which keeps that objective well posed. (The previous objective, trace of the Lyapunov
// variable plus ||Z||, drove P to its floor: ||L|| = 3.4e11 at gamma = 3330 and relative
// margins near 1e-11 at 33300.)
#pragma once

#include <Eigen/Dense>

#include "solver/sdp.hpp"
#include "sweep/sector_model.hpp"

namespace obsctl::sweep {

// Observer, e' = (A - L C) e + E w: [[He(P A - Z C) + G^T T G, P E], [E^T P, -T]] < 0,
// P > 0, T = diag(tau) > 0; L = P^-1 Z.
struct SectorObserver {
  solver::SdpResult solve;
  Eigen::MatrixXd P, L, T;
};
SectorObserver solveSectorObserver(const SectorModel& m, const Eigen::VectorXd& metric, double maxGain, double eps,
                                   const solver::SdpSolver& solver,
                                   const solver::SdpOptions& options);

// Controller, x' = (A - B K) x + E w, in W = P^-1, Y = K W:
// [[He(A W - B Y) + E M E^T, W G^T], [G W, -M]] < 0, W > 0, M = diag(mu) > 0; K = Y W^-1.
struct SectorController {
  solver::SdpResult solve;
  Eigen::MatrixXd W, K, M;
};
SectorController solveSectorController(const SectorModel& m, const Eigen::VectorXd& metric, double maxGain,
                                       double eps, const solver::SdpSolver& solver,
                                       const solver::SdpOptions& options);

// T (or M) as a k x k diagonal from the multiplier values.
Eigen::MatrixXd multiplierMatrix(const SectorModel& m, const Eigen::VectorXd& values);

}  // namespace obsctl::sweep
