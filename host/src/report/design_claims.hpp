// The robot example of the paper (specs/flexible_joint.toml): the spec against the paper's
// data, the cost weight, the audit of the published gains, and obsctl's certified design.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pipeline/design_run.hpp"
#include "polytope/polytope.hpp"
#include "report/paper_claims.hpp"
#include "report/section.hpp"
#include "sampled/verdict.hpp"
#include "solver/sdp.hpp"
#include "spec/spec.hpp"
#include "verify/certificate.hpp"

namespace obsctl::report {

// What the observer's error dynamics meet along a run: the DMVT slope b(t) of the sensor
// sin(2 x2) between x2 and xhat2 (NaN everywhere when the spec has no such sensor).
struct RunSlopes {
  double minSlope = 0.0, minSlopeTime = 0.0;
  double negativeSeconds = 0.0;  // how long b < 0
  double negativeError = 0.0;    // largest |x2 - xhat2| meanwhile
  double maxAbsState = 0.0;      // largest |x2|
  double finalError = 0.0;       // max_i |x_i - xhat_i| at the last sample
  double seconds = 0.0;          // the last sample's time
};

struct DesignFacts {
  Spec spec;
  Polytope poly;
  // the cost weight
  double minEigenvalueM = 0.0;
  double schurComplementMin = 0.0;  // smallest eigenvalue of R - S^T Q^-1 S
  bool indefinite = false;
  int rankMplus = 0;
  double minEigenvalueMplusMinusM = 0.0;  // M+ - M >= 0 makes J(M) <= J(M+)
  // the published gains
  Eigen::MatrixXd paperK, paperL;
  std::vector<verify::VertexModes> controllerModes, observerModes;
  std::optional<verify::Certificate> paperController;  // when a Pc was found for the paper's K
  std::string paperControllerSearch;                    // the solver's message otherwise
  // The paper's gains simulated (clean scenario), continuous and as the 1 kHz loop.
  RunSlopes paperContinuous, paperDiscrete;
  // The sampled-data certificate (the Euler loop at the spec's rate, exact) for the
  // paper's gains and for obsctl's design.
  sampled::SampledVerdict paperSampled, designSampled;
  // obsctl's design
  pipeline::DesignRun run;
  // the same design without gain bounds: the objective's optimum
  std::string unboundedStatus;
  double unboundedNormK = -1.0, unboundedNormL = -1.0;
  double unboundedBound = 0.0;  // the bound it was given in place of none
};

// Solves and verifies (seconds: the paper gains' host simulation, clean scenario).
// Throws InputError, std::runtime_error.
DesignFacts measureDesign(const std::string& specPath, const PaperClaims& paper, const solver::SdpSolver& solver,
                          const solver::SdpOptions& options, double seconds);

std::vector<Section> designSections(const DesignFacts& facts, const PaperClaims& paper);

}  // namespace obsctl::report
