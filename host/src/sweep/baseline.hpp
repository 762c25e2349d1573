// Runs one baseline LMI (observer or controller) at one parameter value: unscaled, then
// with the same state and time scaling as the DMVT synthesis when that does not give a
// proven certificate, and classifies the outcome (outcome.hpp).
#pragma once

#include "solver/sdp.hpp"
#include "spec/spec.hpp"
#include "sweep/outcome.hpp"
#include "sweep/sector_model.hpp"

namespace obsctl::sweep {

struct BaselineRun {
  const Spec& spec;
  const Polytope& poly;
  const solver::SdpSolver& solver;
  solver::SdpOptions options;
};

// limit: a necessary bound on the model's gain (the analytic limit; infinity for none),
// compared with gamma to tell a proven D from an inconclusive one.
struct Necessary {
  double gamma = 0.0;
  double limit = 0.0;
  std::string what;  // "sigma_min(A N_C)"
};

MethodOutcome runObserverBaseline(const std::string& method, const SectorModel& model, const Necessary& necessary,
                                  const BaselineRun& run);
MethodOutcome runControllerBaseline(const std::string& method, const SectorModel& model, const Necessary& necessary,
                                    const BaselineRun& run);

}  // namespace obsctl::sweep
