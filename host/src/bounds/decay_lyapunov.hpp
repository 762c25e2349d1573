// A common quadratic Lyapunov function for the Euler loop z_{k+1} = (I + h Phi_v) z_k over a
// vertex set, with the fastest decay the solver finds: V(z) = z^T P z, V(z_{k+1}) <= rho V(z_k).
// Written as -He(P Phi_v) - h Phi_v^T P Phi_v - lambda P > 0 (the same claim divided by h,
// rho = 1 - h lambda), so that rho near 1 costs no precision. The solver proposes P and
// lambda; the claim is then proven at every vertex by an exact LDL^T.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "bounds/loop_vertices.hpp"
#include "solver/sdp.hpp"
#include "verify/exact.hpp"

namespace obsctl::bounds {

// rateHz = 0 is continuous time (h = 0): -He(P Phi_v) - lambda P > 0, dV/dt < -lambda V.
struct DecayCertificate {
  bool proven = false;
  verify::RationalMatrix P;  // 2n x 2n, symmetric
  mpq_class lambda;          // proven at every vertex (strictly: rho < 1 even at lambda = 0)
  mpq_class rho;             // 1 - h lambda: V(z+) <= rho V(z) (discrete)
  std::string failure;       // why not proven, one line
};

// Searches lambda by bisection (each try one SDP), keeps the largest proven exactly; with
// fastest = false only lambda = 0 is tried (is there any common V at all?).
DecayCertificate fastestDecay(const std::vector<LoopVertex>& vertices, double rateHz, const solver::SdpSolver& solver,
                              const solver::SdpOptions& options, bool fastest = true);

// The decay a P in hand proves over vertices, without a solve: the largest lambda it allows,
// estimated in double (the smallest generalized eigenvalue of -He(P Phi_v) - h Phi_v^T P
// Phi_v against P over the vertices), lowered a little until the exact check proves it
// (at worst lambda = 0, still rho < 1 strictly). Not proven when even lambda = 0 fails.
DecayCertificate decayOf(const std::vector<LoopVertex>& vertices, double rateHz, const verify::RationalMatrix& P);

// P at a given lambda over vertices (least trace, P >= I); nothing when the solver finds
// none. Solved first over the vertices marked in `first` (all when empty), near-copies left
// out, then with the vertices its P misses in double added (the same minimiser when it
// meets them all), then over every vertex: usually one solve of a part. No exact check:
// decayOf or checkDecay proves what is claimed.
std::optional<verify::RationalMatrix> solveDecay(const std::vector<LoopVertex>& vertices, double rateHz, double lambda,
                                                 const solver::SdpSolver& solver, const solver::SdpOptions& options,
                                                 const std::vector<bool>& first = {});

// Whether the solver finds P for lambda = 0 (no exact check: for searches).
bool solvedDecay(const std::vector<LoopVertex>& vertices, double rateHz, const solver::SdpSolver& solver,
                 const solver::SdpOptions& options);

// The exact check alone: P > 0 and -He(P Phi_v) - h Phi_v^T P Phi_v - lambda P > 0 at every
// vertex. An empty string when it holds, else the first failure.
std::string checkDecay(const std::vector<LoopVertex>& vertices, double rateHz, const verify::RationalMatrix& P,
                       const mpq_class& lambda);

}  // namespace obsctl::bounds
