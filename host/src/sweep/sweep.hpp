// `obsctl sweep`: the spec re-derived for each value of one named parameter, and every
// method (DMVT steps 1 and 2, classical Lipschitz, structured S-procedure) run on it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "solver/sdp.hpp"
#include "sweep/analytic_limits.hpp"
#include "sweep/outcome.hpp"

namespace obsctl::sweep {

struct SweepPoint {
  double value = 0.0;
  double lipschitz = 0.0;  // Lipschitz constant of f at this value (what the baselines use)
  AnalyticLimits limits;
  bool regional = false;
  double seconds = 0.0;
  std::vector<MethodOutcome> outcomes;  // dmvt 1, dmvt 2, lipschitz obs/ctrl, s-procedure obs/ctrl
};

struct SweepResult {
  std::string specPath;
  std::string parameter;
  std::vector<SweepPoint> points;
};

struct SweepSettings {
  int jobs = 1;                 // values solved at once, each in its own child process when > 1
  bool relaxationRows = false;  // DMVT once with every vertex and once with the D-scaled relaxation
};

// Called before each value (done = values finished so far) and once at the end.
using Progress = std::function<void(std::size_t done, std::size_t total, double value, double elapsedSeconds)>;

// Throws InputError for an unknown parameter or a spec that does not load at some value.
SweepResult runSweep(const std::string& specPath, const std::string& parameter, const std::vector<double>& values,
                     const solver::SdpSolver& solver, const solver::SdpOptions& options, const Progress& progress,
                     const SweepSettings& settings = {});

// One value, for tests and for callers that already hold the spec.
SweepPoint sweepPoint(const Spec& spec, double value, const solver::SdpSolver& solver,
                      const solver::SdpOptions& options, const SweepSettings& settings = {});

}  // namespace obsctl::sweep
