// Finds P for a discrete loop with its gains fixed (CSDP), for certifyDiscrete to prove:
// with the step matrices fixed, Ad_v^T P Ad_v - P + W < 0 is linear in P.
#pragma once

#include <Eigen/Dense>

#include "sampled/discrete_loop.hpp"
#include "solver/sdp.hpp"

namespace obsctl::sampled {

enum class LyapunovShape {
  BlockDiagonal,  // P = diag(Pc, P0), halves of loop.dimension (as the continuous certificate)
  Full,           // any symmetric P
};

struct DiscreteLyapunovSearch {
  solver::SdpResult solve;
  Eigen::MatrixXd P;  // original coordinates; set when solved
  bool solved() const {
    return solve.status == solver::SdpStatus::Optimal || solve.status == solver::SdpStatus::NearOptimal;
  }
  // Infeasible and CSDP's certificate of that proven exactly: since the LMI below is
  // homogeneous up to the cost term, then no P at all satisfies the strict inequalities.
  bool provenImpossible() const { return solve.status == solver::SdpStatus::Infeasible && solve.infeasibilityProven; }
};

// Minimises V(z0) = z0^T P z0 subject to P >= I and, at every vertex,
//   (Ad_v^T P Ad_v - P) / h + W / h <= -I
// (divided by h so that a fast loop, where Ad_v is near I, is as well conditioned as a
// slow one). Solved in the coordinates z = D zs, D = diag(d, d) with d from `scale`
// (empty: none), and in time t = tau ts (Phi_s = tau Phi, h_s = h / tau: the LMI times
// tau, so the same feasibility), P mapped back to the original coordinates.
DiscreteLyapunovSearch findDiscreteLyapunov(const DiscreteLoop& loop, LyapunovShape shape, const Eigen::VectorXd& scale,
                                            const solver::SdpSolver& solver, const solver::SdpOptions& options,
                                            double timeScale = 1.0);

}  // namespace obsctl::sampled
