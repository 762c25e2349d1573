// Steps 1 and 2 for the firmware's Euler loop at a rate, instead of for the continuous
// loop (docs/sampled-data.md, "Designing for the rate"): for a design that does not
// survive sampling. Same gain bounds, strictness and objectives as the continuous steps.
//   step 1: W = P^-1, Y = K W; at every vertex a_c, with Acl W = W + h (A(a_c) W - B Y),
//     [[W, (Acl W)^T, sqrt(h) (F Zc)^T], [Acl W, W, 0], [sqrt(h) F Zc, 0, I]] > 0,
//     Zc = [W; -Y], M+ = F^T F: the state-feedback loop's discrete guaranteed cost.
//   step 2 (K fixed): P = diag(Pc, P0), Z = P0 L; at every vertex (a_c, a_o, b),
//     [[P - h T^T M+ T, (P Ad)^T], [P Ad, P]] > 0, P Ad linear in (Pc, P0, Z).
// Nothing here is a certificate: the gains go to the exact check (certifyDiscrete).
#pragma once

#include <Eigen/Dense>

#include "solver/sdp.hpp"
#include "synth/scaling.hpp"

namespace obsctl::sampled {

struct DiscreteDesign {
  solver::SdpResult step1, step2;
  Eigen::MatrixXd K, L, Pc, P0, W;
  bool solved() const {
    const auto ok = [](const solver::SdpResult& r) {
      return r.status == solver::SdpStatus::Optimal || r.status == solver::SdpStatus::NearOptimal;
    };
    return ok(step1) && ok(step2);
  }
};

// data in the original coordinates (no scaling), at rateHz.
DiscreteDesign designDiscrete(const synth::DesignData& data, double rateHz, const solver::SdpSolver& solver,
                              const solver::SdpOptions& options);

}  // namespace obsctl::sampled
