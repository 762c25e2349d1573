#include <iostream>

#include "audit/audit_text.hpp"
#include "audit/gains_audit.hpp"
#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "io/gains_file.hpp"

namespace obsctl::cli {

// Audits gains from any source (audit/gains_audit.hpp) and prints what was found.
int runVerify(const std::string& specPath, const std::string& gainsPath, const CommonOptions& common,
              VerifySummary* summary) {
  const Spec spec = loadSpec(specPath);
  const Polytope poly = buildPolytope(spec);
  const io::Gains gains = io::readGains(gainsPath, spec.n(), spec.m(), spec.p());
  const auto solver = solver::makeCsdpSolver();
  solver::SdpOptions options;
  options.verbose = common.verbose;
  const audit::GainsAudit a = audit::auditGains(spec, poly, gains, *solver, options);
  audit::printAudit(std::cout, spec, poly, gainsPath, gains, a, common.verbose);
  if (summary != nullptr) {
    *summary = VerifySummary{a.controller.certified(), a.observer.certified(), a.closedLoop.certified(), "", 0.0, {}};
    summary->sampled = a.sampled;
    for (const auto& m : a.observer.modes)
      if (m.spectralAbscissa >= 0.0 && m.spectralAbscissa > summary->worstObserverAbscissa) {
        summary->worstObserverVertex = m.label;
        summary->worstObserverAbscissa = m.spectralAbscissa;
      }
  }
  return a.passed() ? exit_code::ok : exit_code::notCertified;
}

}  // namespace obsctl::cli
