#include "audit/audit_text.hpp"

#include <cmath>

#include "pipeline/design_text.hpp"
#include "sampled_check/sampled_text.hpp"

namespace obsctl::audit {
namespace {

using pipeline::printCertificate;

void printPart(std::ostream& out, const PartAudit& part) {
  if (part.cert)
    printCertificate(out, *part.cert, true);
  else if (!part.unstable())
    out << "NOT CERTIFIED: no common Lyapunov matrix found (" << part.notFound << ")\n";
}

void printClosedLoop(std::ostream& out, const ClosedLoopAudit& c, bool verbose) {
  if (c.route == ClosedLoopRoute::NotAttempted) {
    out << "augmented closed loop: not attempted, a part above is not certified\n";
    return;
  }
  out << "augmented closed loop"
      << (c.route == ClosedLoopRoute::Searched                ? " (guaranteed cost), Lyapunov matrices searched"
          : c.route == ClosedLoopRoute::FileLyapunov          ? ", with the file's Pc and P0"
          : c.route == ClosedLoopRoute::RelaxedFileMultiplier ? ", with the file's Pc, P0 and D-scaled relaxation multiplier"
                                                              : ", with the file's Pc and P0 and a D-scaled relaxation multiplier searched")
      << ":\n";
  if (c.cert)
    printCertificate(out, *c.cert, verbose);
  else if (c.route == ClosedLoopRoute::Searched)
    out << "NOT CERTIFIED: no certificate found (" << c.notFound << ")\n";
  else
    out << "NOT CERTIFIED: " << c.notFound << "\n";
}

}  // namespace

void printAudit(std::ostream& out, const Spec& spec, const Polytope& poly, const std::string& gainsPath,
                const io::Gains& gains, const GainsAudit& a, bool verbose) {
  out << "verify " << gainsPath << " against " << spec.path << (gains.source.empty() ? "" : "\n  source: " + gains.source) << "\n";
  out << "K = " << pipeline::formatMatrix(gains.K) << "\nL = " << pipeline::formatMatrix(gains.L) << "\n";
  pipeline::printPolytope(out, poly);
  pipeline::printCostWeight(out, a.weight);
  if (a.partsSkipped) {
    out << "controller and observer: not checked separately (D-scaled relaxation: " << std::ldexp(1.0, static_cast<int>(poly.fCoords.size()))
        << " and " << std::ldexp(1.0, static_cast<int>(poly.fCoords.size() + poly.gCoords.size()))
        << " vertices); the closed-loop certificate below is the claim\n";
  } else {
    out << "controller (state feedback u = -K x):\n";
    pipeline::printModes(out, "A(a_c) - B K", a.controller.modes);
    if (a.controller.unstable()) out << "NOT CERTIFIED: an unstable vertex admits no quadratic certificate\n";
    printPart(out, a.controller);
    out << "observer (error dynamics e' = (A(a_o) - L G(b)) e):\n";
    pipeline::printModes(out, "A(a_o) - L G(b)", a.observer.modes);
    for (const auto& m : a.observer.modes)
      if (m.spectralAbscissa >= 0.0)
        out << "NOT CERTIFIED: at vertex " << m.label << " A - L G has an eigenvalue with real part " << m.spectralAbscissa
            << ", so no common quadratic certificate exists\n";
    printPart(out, a.observer);
  }
  printClosedLoop(out, a.closedLoop, verbose);
  sampled::printSampled(out, a.sampled, verbose);
  for (const std::string& line : a.overBound) out << "NOT WITHIN THE SPEC'S BOUNDS: " << line << "\n";
  for (const std::string& caveat : poly.warnings) out << "CAVEAT: " << caveat << "\n";
  out << "verdict: "
      << (a.partsSkipped ? std::string("controller and observer not checked separately")
                         : std::string("controller ") + (a.controller.certified() ? "certified" : "NOT certified") +
                               ", observer " + (a.observer.certified() ? "certified" : "NOT certified"))
      << ", closed loop " << (a.closedLoop.certified() ? "certified" : "NOT certified")
      << (a.overBound.empty() ? "" : ", gains over the spec's bounds")
      << (poly.warnings.empty() ? ""
                                : ", assuming " + std::to_string(poly.warnings.size()) +
                                      " user Jacobian bound(s) not proven (CAVEAT above)")
      << " (continuous); " << sampled::sampledSummary(a.sampled) << "\n";
}

}  // namespace obsctl::audit
