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
#include "solver/sdp.hpp"
#include "spec/spec.hpp"
#include "verify/certificate.hpp"

namespace obsctl::report {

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
  double paperRunMinSlope = 0.0;   // the smallest DMVT slope of sin(2 x2) the paper gains' run meets
  double paperRunFinalError = 0.0; // max |x_i - xhat_i| at the end of that run
  double paperRunSeconds = 0.0;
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
