#include "sampled_check/sampled_text.hpp"

#include <iomanip>

namespace obsctl::sampled {

void printSampled(std::ostream& out, const SampledVerdict& v, bool verbose) {
  out << "sampled-data certificate (the firmware's Euler loop z+ = (I + h Phi) z at every vertex, exact):\n";
  if (!v.covered) {
    out << "  NOT COVERED: " << v.notCovered << "\n";
    return;
  }
  const auto line = [&](const RateVerdict& r) {
    if (!r.search.solved()) {
      out << "NOT CERTIFIED: no P found (" << solver::toString(r.search.solve.status) << ")\n";
      return;
    }
    const auto& c = r.cert;
    out << (c.certified() ? "CERTIFIED" : "NOT CERTIFIED") << ", " << c.check.vertices.size()
        << " vertices, smallest proven relative margin " << c.check.minRelativeMargin << ", V(z+) <= " << std::setprecision(8)
        << c.rhoMax << std::setprecision(6) << " V(z), sampled cost sum_k h [x;u]^T M+ [x;u] <= V(z0) = " << c.costBound << "\n";
    if (verbose)
      for (std::size_t k = 0; k < c.check.vertices.size(); ++k)
        out << "    vertex " << c.check.vertices[k].label << ": relative margin " << c.check.vertices[k].relativeMargin
            << (k < c.rho.size() ? ", rho " + std::to_string(c.rho[k]) : "") << "\n";
    for (std::size_t k = 0; k < c.check.failures.size() && k < 4; ++k) out << "    failure: " << c.check.failures[k] << "\n";
  };
  out << "  at " << hz(v.rateHz) << ", the solve's gains: ";
  line(v.solve);
  if (v.headerChecked) {
    out << "  at " << hz(v.rateHz) << ", the header's constants" << (v.headerSameP ? " (the same P)" : "") << ": ";
    line(v.header);
    if (v.headerDifferences.empty())
      out << "    the header's constants are the solve's doubles exactly\n";
    for (const std::string& d : v.headerDifferences) out << "    header differs from the solve: " << d << "\n";
    for (const std::string& d : v.headerApproximations) out << "    not from the header: " << d << "\n";
  }
  const RateRange& r = v.range;
  if (r.found && !r.searched) {
    out << "  certified rates: every rate >= " << hz(r.lowestHz) << " (where the P found at " << hz(v.rateHz)
        << " stops: proven at " << hz(r.lowestHz)
        << ", and so at every shorter step; lower rates not searched, obsctl verify searches them)\n";
  } else if (r.found) {
    out << "  certified rates: every rate >= " << hz(r.lowestHz) << " (proven at " << hz(r.lowestHz)
        << "; a P that holds at a step holds at every shorter one)";
    if (r.refusedHz > 0.0) out << "; refused at " << r.refusalReason;
    out << " [" << r.solves << " solves]\n";
  } else {
    out << "  certified rates: none up to " << hz(r.refusedHz) << " (" << r.refusalReason << ")\n";
  }
  if (!v.rateInRange()) out << "  firmware.rate_hz = " << v.rateHz << " is OUTSIDE the certified range\n";
  out << "  not covered: " << v.arithmeticNote << "; noise scenarios; the continuous plant between samples\n";
}

}  // namespace obsctl::sampled
