// The rates at which given gains stay certified: the lowest rate proven (exact check of
// the certificate found there) and, just below it, the highest rate refused.
//
// For the Euler loop with fixed gains the certified rates are an interval [lowest, inf):
// S_v(h) > 0 is Ad^T P Ad - P + h Qt = h (He(P Phi) + Qt + h Phi^T P Phi) < 0 with
// Phi^T P Phi >= 0, so a P that holds at step h holds, with the same relative margin of
// the bracket, at every shorter step. So one proven end is the whole claim above it.
#pragma once

#include <functional>

#include "sampled/discrete_certificate.hpp"
#include "sampled/discrete_lyapunov.hpp"

namespace obsctl::sampled {

using LoopAtRate = std::function<DiscreteLoop(double rateHz)>;

struct RateRangeOptions {
  double startHz = 1000.0;      // where the search starts (the spec's rate)
  double minHz = 1.0;           // no lower rate is tried
  double maxHz = 1e12;          // no higher rate is tried
  double resolution = 1e-3;     // stop when (refused, lowest] is narrower than this, relative (and 1 Hz)
  double requiredRelativeMargin = 0.0;
  LyapunovShape shape = LyapunovShape::BlockDiagonal;
  Eigen::VectorXd scale;        // state scaling for the solves (findDiscreteLyapunov)
  double timeScale = 1.0;       // and time scaling
  // The search's solves do not check a claim of infeasibility (seconds each); with this,
  // the refused end's claim is solved again and checked exactly (refusalProven).
  bool proveRefusal = false;
};

struct RateRange {
  bool found = false;        // some rate in [minHz, maxHz] is certified
  double lowestHz = 0.0;     // proven: certifyDiscrete holds there (whole Hz)
  double refusedHz = 0.0;    // the highest rate tried below lowestHz that was not certified (0: none)
  // At refusedHz CSDP reported the LMI infeasible and its certificate of that passed the
  // exact check: no quadratic certificate of this form exists there (not just none found).
  bool refusalProven = false;
  std::string refusalReason;  // one line: why refusedHz was refused
  DiscreteCertificate atLowest;  // the full check at lowestHz (certifiedRateRange only)
  int solves = 0;
  // Whether lower rates were searched (certifiedRateRange) or lowestHz is only where one P
  // given stops holding (rangeOfCertificate): then refusedHz is 0 and lowestHz says
  // nothing about the rates below it.
  bool searched = true;
};

RateRange certifiedRateRange(const LoopAtRate& loopAt, const RateRangeOptions& options, const solver::SdpSolver& solver,
                             const solver::SdpOptions& sdp);

// The rates one P already proven at provenHz certifies, without a solve: the longest step
// it allows, estimated in double at every vertex from the generalized eigenvalues of
// (Phi^T P Phi, -(He(P Phi) + W / h)), then proven exactly at the whole rate just above it
// (or, when that fails, at rates stepping up towards provenHz). searched = false.
RateRange rangeOfCertificate(const LoopAtRate& loopAt, const Eigen::MatrixXd& P, double provenHz,
                             const RateRangeOptions& options);

// Whether gains are certified at one rate: a P searched for and then proven, or nothing.
struct RateVerdict {
  bool certified = false;
  DiscreteLyapunovSearch search;
  DiscreteCertificate cert;  // set when the search solved (full: false leaves it empty)
  Eigen::VectorXd multiplier;  // the D-scaled relaxation's D (sampled/relaxed_discrete.hpp), when that proved it
};
// full: certifyDiscrete (margins, decrease rates); otherwise provenDiscrete only.
RateVerdict certifyAtRate(const DiscreteLoop& loop, const RateRangeOptions& options, const solver::SdpSolver& solver,
                          const solver::SdpOptions& sdp, bool full = true);

}  // namespace obsctl::sampled
