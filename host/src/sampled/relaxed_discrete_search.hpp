// Finds P and the multiplier D of the sampled-data relaxation (sampled/relaxed_discrete.hpp)
// for fixed gains, for certifyDiscreteRelaxed to prove; nothing here is trusted.
#pragma once

#include <Eigen/Dense>
#include <functional>

#include "sampled/rate_range.hpp"
#include "sampled/relaxed_discrete.hpp"
#include "solver/sdp.hpp"

namespace obsctl::sampled {

struct RelaxedDiscreteSearch {
  solver::SdpResult solve;
  Eigen::MatrixXd P;   // exactly symmetric
  Eigen::VectorXd D;   // 2q + r entries
  bool solved() const {
    return solve.status == solver::SdpStatus::Optimal || solve.status == solver::SdpStatus::NearOptimal;
  }
};

// P fixed (the continuous certificate's diag(Pc, P0), say): the D that maximises the margin
// m of R + m diag(I, 0) <= 0. 2q + r + 1 variables, one block of size 4n + 2q + r.
RelaxedDiscreteSearch findDiscreteMultiplier(const DiscreteLft& loop, const Eigen::MatrixXd& P, const solver::SdpSolver& solver,
                                             const solver::SdpOptions& options);

// P = diag(Pc, P0) and D together: least V(z0) (and a small trace term, as the continuous
// step 2) subject to R + diag(I, 0) <= 0 and P >= I, as findDiscreteLyapunov asks of
// every vertex. With a shape for a block, that block is the shape times a variable
// (one variable instead of n (n + 1) / 2): a restriction, so still sound, for plants where
// the full P costs too much.
RelaxedDiscreteSearch findDiscreteLyapunovRelaxed(const DiscreteLft& loop, const solver::SdpSolver& solver,
                                                  const solver::SdpOptions& options, const Eigen::MatrixXd* shapeC = nullptr,
                                                  const Eigen::MatrixXd* shapeO = nullptr);

// P and D for a fast decay alone (no cost term): least trace P >= I with
// R + lambda diag(P, 0) + 1e-7 diag(I, 0) <= 0 for the loop without its cost weight, so that
// V(z+) <= (1 - h lambda) V(z) on the box; shapes as for findDiscreteLyapunovRelaxed. For
// the fixed-point ultimate bound, which needs a fast decay and a round P, not a small V(z0).
RelaxedDiscreteSearch findDecayLyapunovRelaxed(const DiscreteLft& loop, double lambda, const solver::SdpSolver& solver,
                                               const solver::SdpOptions& options, const Eigen::MatrixXd* shapeC = nullptr,
                                               const Eigen::MatrixXd* shapeO = nullptr);

// The loop without its cost weight (Qt = 0): its certificate is a decay alone.
DiscreteLft withoutCost(DiscreteLft loop);

// The rates one proven (P, D) certifies, without a solve: [lowest, infinity), lowest where
// the double test (marginEstimate against verify_margin times the size bound) stops
// holding as the step grows, then proven exactly there (or at rates stepping up towards
// provenHz when that fails). A proof at one step is a proof at every shorter one
// (sampled/relaxed_discrete.hpp), so the range needs one exact proof. searched = false.
using LftAtRate = std::function<DiscreteLft(double rateHz)>;
RateRange rangeOfRelaxedCertificate(const LftAtRate& loopAt, const Eigen::MatrixXd& P, const Eigen::VectorXd& D, double provenHz,
                                    double requiredRelativeMargin, double minHz = 1.0);

}  // namespace obsctl::sampled
