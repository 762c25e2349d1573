// An audit (audit/gains_audit.hpp) as obsctl verify prints it: the gains, the polytope, each
// part's vertex modes and certificate, the closed loop, the sampled verdict, the verdict line.
#pragma once

#include <ostream>
#include <string>

#include "audit/gains_audit.hpp"

namespace obsctl::audit {

// verbose: every vertex of the closed-loop and sampled certificates.
void printAudit(std::ostream& out, const Spec& spec, const Polytope& poly, const std::string& gainsPath,
                const io::Gains& gains, const GainsAudit& a, bool verbose);

}  // namespace obsctl::audit
